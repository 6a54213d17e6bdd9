//! XSPH velocity correction (Monaghan 1989, J. Comput. Phys. 82, 1-15,
//! doi:10.1016/0021-9991(89)90032-6): dr_a/dt = v_a + ε Σ_b (m_b/ρ̄_ab) v_ba W_ab,
//! ρ̄_ab = (ρ_a + ρ_b)/2, over fluid neighbours. ε [-]; the paper uses ε = 0 (off).
use crate::lane::Lane;

/// Weight multiplying v_ba for one pair, 1/m² · m³/kg · kg = dimensionless per m²·m².
#[inline(always)]
pub fn pair_weight<F: Lane>(epsilon: F, mass_b: F, rho_a: F, rho_b: F, w: F) -> F {
    epsilon * mass_b * w / (F::of(0.5) * (rho_a + rho_b))
}
