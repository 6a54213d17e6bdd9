//! SPHysics 2D Verlet scheme (Verlet 1967, Phys. Rev. 159, 98-103; as in SPHysics and
//! DualSPHysics): one force evaluation per step, at φⁿ.
//!   r^{n+1} = rⁿ + Δt (dr/dt)ⁿ + ½ Δt² aⁿ
//!   v^{n+1} = v^{n−1} + 2Δt aⁿ,   ρ^{n+1} = ρ^{n−1} + 2Δt (dρ/dt)ⁿ
//! and every `verlet_interval` steps a corrective step v^{n+1} = vⁿ + Δt aⁿ,
//! ρ^{n+1} = ρⁿ + Δt (dρ/dt)ⁿ, which stops the even and odd steps drifting apart. The first
//! step is corrective too (φ^{n−1} is not known yet). (dr/dt)ⁿ is vⁿ plus the XSPH
//! correction. As in SPHysics, Δt may change from step to step and the leapfrog form uses
//! the current one. Wall particles update ρ only (clamped to ρ ≥ ρ₀).
use super::Update;
use crate::eos::Eos;
use crate::rates::Rates;
use crate::neighbours::Periodic;
use crate::state::Particles;
use crate::Real;

/// One Verlet step from φⁿ (the state) and φ^{n−1} (`*_prev`), which then becomes φⁿ.
pub fn advance(p: &mut Particles, rates: &[Rates], dt: Real, corrective: bool, eos: &Eos, periodic: Periodic, walls_evolve: bool) {
    let step = if corrective { dt } else { 2.0 * dt };
    super::update_each(p, eos, periodic, walls_evolve, |i, s| {
        let r = &rates[i];
        let (rho_from, u_from, v_from) = if corrective { (s.rho, s.u, s.v) } else { (*s.rho_prev, *s.u_prev, *s.v_prev) };
        (*s.u_prev, *s.v_prev, *s.rho_prev) = (s.u, s.v, s.rho);
        Update {
            x: s.x + dt * r.vx + 0.5 * dt * dt * r.ax,
            y: s.y + dt * r.vy + 0.5 * dt * dt * r.ay,
            u: u_from + step * r.ax,
            v: v_from + step * r.ay,
            rho: rho_from + step * r.drho,
        }
    });
}
