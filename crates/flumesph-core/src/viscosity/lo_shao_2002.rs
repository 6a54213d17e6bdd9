//! Lo & Shao (2002) laminar viscosity, ν₀∇²v, SPHysics eq. 1.12
//! (Lo, E.Y.M. & Shao, S. 2002, Appl. Ocean Res. 24(5), 275-286, doi:10.1016/S0141-1187(03)00002-6):
//! (ν₀∇²v)_a = Σ_b m_b · 4ν₀ (r_ab·∇_a W_ab) / ((ρ_a+ρ_b)(|r_ab|²+η²)) · v_ab
//! ν₀ [m²/s] kinematic viscosity; η² = 0.01h² keeps the sum finite as r_ab → 0.
use crate::lane::Lane;

/// The factor multiplying m_b v_ab for one pair, m/(kg s), in any lane type. With
/// ∇_a W_ab = F r_ab, r_ab·∇_a W_ab = F |r_ab|². The pair loops form the reciprocals
/// `inv_r2eta` = 1/(|r_ab|²+η²) and `inv_rho_sum` = 1/(ρ_a+ρ_b) from one division that they
/// share with other terms, so they are passed in; `four_nu0` is 4ν₀.
#[inline(always)]
pub fn pair_factor<F: Lane>(four_nu0: F, r2: F, f: F, inv_r2eta: F, inv_rho_sum: F) -> F {
    four_nu0 * r2 * f * inv_r2eta * inv_rho_sum
}
