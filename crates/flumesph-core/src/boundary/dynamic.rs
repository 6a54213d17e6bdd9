//! Dynamic boundary particles (Dalrymple & Knio 2001, Proc. Coastal Dynamics '01,
//! doi:10.1061/40566(260)80; Crespo, Gómez-Gesteira & Dalrymple 2007): wall particles
//! obey the continuity equation and the EOS of the fluid but do not move; the pressure
//! they build as fluid approaches repels it. As in SPHysics, their density is clamped to
//! ρ ≥ ρ₀ so a wall never pulls fluid towards it.
use crate::Real;

#[inline(always)]
pub fn clamp_density(rho: Real, rho0: Real) -> Real {
    rho.max(rho0)
}
