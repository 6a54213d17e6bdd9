//! δ-SPH density diffusion (Molteni, D. & Colagrossi, A. 2009, Comput. Phys. Commun. 180(6),
//! 861-872, doi:10.1016/j.cpc.2008.12.004), with the hydrostatic correction of Fourtakas,
//! G., Dominguez, J.M., Vacondio, R. & Rogers, B.D. (2019), Comput. Fluids 190, 346-361,
//! doi:10.1016/j.compfluid.2019.06.009:
//!   (dρ/dt)_a += D Σ_b V_b φ_ab (r_ab·∇_a W_ab)/(|r_ab|²+η²),
//!   φ_ab = (ρ_a − ρ_b) − H y_ab,   D = 2δ h c₀,
//! with H = ρ₀ g_y/c₀² (Fourtakas: the hydrostatic density difference per metre of height,
//! from the linearised EOS) or 0 (Molteni). The sum is 2 Σ_b V_b φ_ab F, the SPH Laplacian
//! of φ, so D/2 · ∇²ρ: a diffusion of ρ with diffusivity δ h c₀. Between fluid particles
//! only (the wall's density is the boundary condition's).
use crate::config::{DiffusionKind, SolverConfig};
use crate::lane::Lane;
use crate::Real;

/// (D, H) of the configuration; D = 0: off.
pub fn coefficients(config: &SolverConfig) -> (Real, Real) {
    let d = match config.density_diffusion {
        DiffusionKind::None => 0.0,
        _ => 2.0 * config.diffusion_delta * config.h * config.c0,
    };
    let hyd = match config.density_diffusion {
        DiffusionKind::Fourtakas => config.rho0 * config.gravity[1] / (config.c0 * config.c0),
        _ => 0.0,
    };
    (d, hyd)
}

/// One pair's term added to `drho`: `rho_diff` is ρ_a − ρ_b (each may be taken from a
/// reference density the loop chooses), `dy` = y_a − y_b, `fluid_b` 1 for a fluid
/// neighbour and 0 for a wall; the loop's `r2`, F and 1/(r²+η²) are passed in.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn add_pair<F: Lane>(drho: F, d: F, hyd: F, vol_b: F, fluid_b: F, rho_diff: F, dy: F, r2: F, f: F, inv_r2eta: F) -> F {
    let phi = rho_diff - hyd * dy;
    (d * vol_b * fluid_b * phi).mul_add(r2 * f * inv_r2eta, drho)
}
