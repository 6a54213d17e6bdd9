//! What one force evaluation gives each particle: the rates the integrator advances with,
//! and the diagnostics the closure, the shift, the probe and the time step read.
use crate::Real;

/// Rates and diagnostics of one evaluation, per particle.
#[derive(Debug, Clone, Copy, Default)]
#[repr(C)]
pub struct Rates {
    pub ax: Real,
    pub ay: Real,
    pub drho: Real,
    /// dr/dt (velocity + XSPH correction).
    pub vx: Real,
    pub vy: Real,
    /// [∂u/∂x, ∂u/∂y, ∂v/∂x, ∂v/∂y].
    pub grad: [Real; 4],
    /// ∇·r = −Σ_b (m_b/ρ_b) r_ab·∇_a W_ab (2 inside the fluid in 2D).
    pub div_r: Real,
    pub mu_max: Real,
    /// The particle-shifting velocity u_s included in (vx, vy) (shifting.rs).
    pub shift: [Real; 2],
}
