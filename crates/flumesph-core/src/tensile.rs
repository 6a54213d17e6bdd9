//! Monaghan (2000) tensile-instability correction (J. Comput. Phys. 159, 290-311,
//! doi:10.1006/jcph.2000.6439), as SPHysics 2D applies it with the cubic spline:
//! the pressure term P_a/ρ_a² + P_b/ρ_b² gains R_ab f_ab⁴ with f_ab = W(r_ab)/W(Δx) and
//! R_ab = R_a + R_b, R_a = 0.2|P_a|/ρ_a² for P_a < 0, 0.01 P_a/ρ_a² otherwise.
use crate::lane::Lane;

/// R_a, m⁵/(kg s²).
#[inline(always)]
pub fn coefficient<F: Lane>(p_over_rho2: F) -> F {
    p_over_rho2.select_lt(F::ZERO, F::of(-0.2), F::of(0.01)) * p_over_rho2
}

/// f_ab⁴ = (W_ab/W(Δx))⁴.
#[inline(always)]
pub fn factor<F: Lane>(w: F, inv_w_dx: F) -> F {
    let f = w * inv_w_dx;
    let f2 = f * f;
    f2 * f2
}
