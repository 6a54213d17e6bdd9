//! Monaghan (1992) artificial viscosity (Annu. Rev. Astron. Astrophys. 30, 543-574,
//! doi:10.1146/annurev.aa.30.090192.002551), SPHysics eq. 1.9:
//! dv_a/dt += −Σ_b m_b Π_ab ∇_a W_ab, with
//! Π_ab = −α c̄_ab μ_ab / ρ̄_ab when v_ab·r_ab < 0 (else 0),
//! μ_ab = h v_ab·r_ab / (|r_ab|² + η²), c̄ and ρ̄ the pair means.
//! α [-] (SPHysics cases use 0.01-0.1), c [m/s], ρ [kg/m³].
use crate::Real;

/// Π_ab, m⁵/(kg s²) (units of P/ρ²).
#[inline(always)]
pub fn pi_ab(
    alpha: Real,
    h: Real,
    v_dot_r: Real,
    r2: Real,
    eta2: Real,
    c_a: Real,
    c_b: Real,
    rho_a: Real,
    rho_b: Real,
) -> Real {
    if v_dot_r < 0.0 {
        let mu = h * v_dot_r / (r2 + eta2);
        -alpha * 0.5 * (c_a + c_b) * mu / (0.5 * (rho_a + rho_b))
    } else {
        0.0
    }
}
