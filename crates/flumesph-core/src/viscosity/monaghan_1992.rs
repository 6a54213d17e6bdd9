//! Monaghan (1992) artificial viscosity (Annu. Rev. Astron. Astrophys. 30, 543-574,
//! doi:10.1146/annurev.aa.30.090192.002551), SPHysics eq. 1.9:
//! dv_a/dt += −Σ_b m_b Π_ab ∇_a W_ab, with
//! Π_ab = −α c̄_ab μ_ab / ρ̄_ab when v_ab·r_ab < 0 (else 0),
//! μ_ab = h v_ab·r_ab / (|r_ab|² + η²), c̄ and ρ̄ the pair means.
//! α [-] (SPHysics cases use 0.01-0.1), c [m/s], ρ [kg/m³].
use crate::lane::Lane;

/// Π_ab, m⁵/(kg s²) (units of P/ρ²), in any lane type. The halves of the two pair means
/// cancel: Π_ab = −α (c_a+c_b) μ_ab/(ρ_a+ρ_b). The pair loops pass the reciprocals
/// `inv_r2eta` = 1/(|r_ab|²+η²) and `inv_rho_sum` = 1/(ρ_a+ρ_b), which they form from one
/// shared division, and `c_sum` = c_a + c_b.
#[inline(always)]
pub fn pi_ab<F: Lane>(alpha: F, h: F, v_dot_r: F, inv_r2eta: F, c_sum: F, inv_rho_sum: F) -> F {
    let mu = h * v_dot_r * inv_r2eta;
    let pi = -alpha * c_sum * mu * inv_rho_sum;
    v_dot_r.select_lt(F::ZERO, pi, F::ZERO)
}
