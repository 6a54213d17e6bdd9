//! SPHysics 2D Verlet scheme (Verlet 1967, Phys. Rev. 159, 98-103; as in SPHysics and
//! DualSPHysics): one force evaluation per step, at φⁿ.
//!   r^{n+1} = rⁿ + Δt (dr/dt)ⁿ + ½ Δt² aⁿ
//!   v^{n+1} = v^{n−1} + 2Δt aⁿ,   ρ^{n+1} = ρ^{n−1} + 2Δt (dρ/dt)ⁿ
//! and every `verlet_interval` steps a corrective step v^{n+1} = vⁿ + Δt aⁿ,
//! ρ^{n+1} = ρⁿ + Δt (dρ/dt)ⁿ, which stops the even and odd steps drifting apart. The first
//! step is corrective too (φ^{n−1} is not known yet). (dr/dt)ⁿ is vⁿ plus the XSPH
//! correction. As in SPHysics, Δt may change from step to step and the leapfrog form uses
//! the current one. Wall particles update ρ only (clamped to ρ ≥ ρ₀).
use rayon::prelude::*;

use crate::boundary::dynamic::clamp_density;
use crate::eos::Eos;
use crate::forces::Rates;
use crate::neighbours::Periodic;
use crate::state::{ParticleKind, Particles};
use crate::Real;

/// One Verlet step from φⁿ (the state) and φ^{n−1} (`*_prev`), which then becomes φⁿ.
pub fn advance(p: &mut Particles, rates: &[Rates], dt: Real, corrective: bool, eos: &Eos, periodic: Periodic) {
    let rho0 = eos.rho0;
    let chunk = crate::neighbours::CHUNK;
    let Particles {
        x,
        y,
        u,
        v,
        rho,
        p: pressure,
        kind,
        u_prev,
        v_prev,
        rho_prev,
        ..
    } = p;
    let step = if corrective { dt } else { 2.0 * dt };
    x.par_chunks_mut(chunk)
        .zip(y.par_chunks_mut(chunk))
        .zip(u.par_chunks_mut(chunk))
        .zip(v.par_chunks_mut(chunk))
        .zip(rho.par_chunks_mut(chunk))
        .zip(pressure.par_chunks_mut(chunk))
        .zip(u_prev.par_chunks_mut(chunk))
        .zip(v_prev.par_chunks_mut(chunk))
        .zip(rho_prev.par_chunks_mut(chunk))
        .enumerate()
        .for_each(|(ci, ((((((((x, y), u), v), rho), pressure), up), vp), rp))| {
            let base = ci * chunk;
            for k in 0..x.len() {
                let i = base + k;
                let r = &rates[i];
                let (rho_n, u_n, v_n) = (rho[k], u[k], v[k]);
                let (rho_from, u_from, v_from) = if corrective { (rho_n, u_n, v_n) } else { (rp[k], up[k], vp[k]) };
                let rho_new = rho_from + step * r.drho;
                if kind[i] == ParticleKind::Fluid {
                    x[k] = periodic.wrap(x[k] + dt * r.vx + 0.5 * dt * dt * r.ax);
                    y[k] += dt * r.vy + 0.5 * dt * dt * r.ay;
                    u[k] = u_from + step * r.ax;
                    v[k] = v_from + step * r.ay;
                    rho[k] = rho_new;
                } else {
                    rho[k] = clamp_density(rho_new, rho0);
                }
                (up[k], vp[k], rp[k]) = (u_n, v_n, rho_n);
                pressure[k] = eos.pressure(rho[k]);
            }
        });
}
