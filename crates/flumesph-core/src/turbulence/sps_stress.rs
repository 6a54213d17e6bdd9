//! SPS stress (Gotoh, Shibahara & Sakai 2001, Coast. Eng. J. 43(4), 193-210; Dalrymple &
//! Rogers 2006, Coast. Eng. 53, 141-147, doi:10.1016/j.coastaleng.2005.10.004), Favre-averaged:
//! τ_ij/ρ = ν_t (2 S_ij − (2/3) S_kk δ_ij) − (2/3) C_I Δ² δ_ij |S|²,  |S| = (2 S_ij S_ij)^½,
//! with the strain rate from the SPH velocity gradient
//! ∂u_i/∂x_j|_a = Σ_b (m_b/ρ_b)(u_i,b − u_i,a) ∂W_ab/∂x_j,a.
//! Momentum: dv_a/dt += Σ_b m_b (τ_b/ρ_b² + τ_a/ρ_a²)·∇_a W_ab.
//! Closures for ν_t: Smagorinsky (C_s Δ)²|S| (Δ = Δx/√2 in SPHysics, C_s = 0.12), or the
//! mixing length l_m²|S| of the paper (see mixing_length.rs).
//! As in SPHysics, τ is computed from the gradients of one force evaluation and used in
//! the next; wall particles carry τ = 0.
use crate::Real;

/// Velocity gradient [∂u/∂x, ∂u/∂y, ∂v/∂x, ∂v/∂y], 1/s.
pub type VelocityGradient = [Real; 4];

/// |S| = (2 S_ij S_ij)^½ in 2D, 1/s.
#[inline(always)]
pub fn strain_rate_magnitude(g: &VelocityGradient) -> Real {
    let sxx = g[0];
    let syy = g[3];
    let sxy = 0.5 * (g[1] + g[2]);
    (2.0 * (sxx * sxx + syy * syy + 2.0 * sxy * sxy)).sqrt()
}

/// τ (Pa) = ρ · τ/ρ for eddy viscosity ν_t [m²/s], C_I [-], filter width Δ [m].
#[inline(always)]
pub fn stress(
    g: &VelocityGradient,
    rho: Real,
    nu_t: Real,
    ci: Real,
    delta: Real,
) -> (Real, Real, Real) {
    let sxx = g[0];
    let syy = g[3];
    let sxy = 0.5 * (g[1] + g[2]);
    let s2 = 2.0 * (sxx * sxx + syy * syy + 2.0 * sxy * sxy);
    let skk = sxx + syy;
    let iso = (2.0 / 3.0) * ci * delta * delta * s2;
    let txx = nu_t * (2.0 * sxx - (2.0 / 3.0) * skk) - iso;
    let tyy = nu_t * (2.0 * syy - (2.0 / 3.0) * skk) - iso;
    let txy = nu_t * 2.0 * sxy;
    (rho * txx, rho * txy, rho * tyy)
}

/// Smagorinsky eddy viscosity (C_s Δ)²|S|, m²/s.
#[inline(always)]
pub fn smagorinsky_nu_t(cs: Real, delta: Real, s: Real) -> Real {
    let l = cs * delta;
    l * l * s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn simple_shear() {
        // u = γ y: |S| = γ, τ_xy = ρ ν_t γ, τ_xx = τ_yy = −(2/3) ρ C_I Δ² γ².
        let g = [0.0, 2.0, 0.0, 0.0];
        assert!((strain_rate_magnitude(&g) - 2.0).abs() < 1e-14);
        let (txx, txy, tyy) = stress(&g, 1000.0, 1e-4, 0.0066, 1e-3);
        assert!((txy - 1000.0 * 1e-4 * 2.0).abs() < 1e-12);
        let iso = -(2.0 / 3.0) * 1000.0 * 0.0066 * 1e-6 * 4.0;
        assert!((txx - iso).abs() < 1e-15 && (tyy - iso).abs() < 1e-15);
    }
}
