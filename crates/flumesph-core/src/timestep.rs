//! Variable time step (Monaghan & Kos 1999, J. Waterw. Port Coastal Ocean Eng. 125(3),
//! 145-154, doi:10.1061/(ASCE)0733-950X(1999)125:3(145)), as in SPHysics:
//! Δt = CFL · min(Δt_f, Δt_cv), Δt_f = min_a (h/|f_a|)^½,
//! Δt_cv = min_a h / (c_a + max_b |h v_ab·r_ab / (|r_ab|² + η²)|).
//! Added here (not in SPHysics): the explicit viscous-diffusion limit
//! Δt_ν = 0.125 h²/(ν₀ + max ν_t) (Morris, Fox & Zhu 1997), which only binds for very
//! viscous cases such as the Poiseuille and laminar-incline verification problems.
use crate::Real;

/// Per-particle bound min(Δt_f, Δt_cv) before the CFL factor, s.
#[inline(always)]
pub fn particle_bound(h: Real, ax: Real, ay: Real, c_a: Real, mu_max: Real) -> Real {
    let f = (ax * ax + ay * ay).sqrt();
    let dt_f = if f > 0.0 {
        (h / f).sqrt()
    } else {
        Real::INFINITY
    };
    let dt_cv = h / (c_a + mu_max);
    dt_f.min(dt_cv)
}

/// Viscous diffusion bound, s.
pub fn viscous_bound(h: Real, nu: Real) -> Real {
    if nu > 0.0 {
        0.125 * h * h / nu
    } else {
        Real::INFINITY
    }
}
