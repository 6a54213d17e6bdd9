//! Lo & Shao (2002) laminar viscosity, ν₀∇²v, SPHysics eq. 1.12
//! (Lo, E.Y.M. & Shao, S. 2002, Appl. Ocean Res. 24(5), 275-286, doi:10.1016/S0141-1187(03)00002-6):
//! (ν₀∇²v)_a = Σ_b m_b · 4ν₀ (r_ab·∇_a W_ab) / ((ρ_a+ρ_b)(|r_ab|²+η²)) · v_ab
//! ν₀ [m²/s] kinematic viscosity; η² = 0.01h² keeps the sum finite as r_ab → 0.
use crate::Real;

/// The scalar multiplying v_ab for one pair, 1/s. With ∇_a W_ab = F r_ab,
/// r_ab·∇_a W_ab = F |r_ab|².
#[inline(always)]
pub fn pair_factor(
    mass_b: Real,
    nu0: Real,
    r2: Real,
    f: Real,
    rho_a: Real,
    rho_b: Real,
    eta2: Real,
) -> Real {
    mass_b * 4.0 * nu0 * r2 * f / ((rho_a + rho_b) * (r2 + eta2))
}
