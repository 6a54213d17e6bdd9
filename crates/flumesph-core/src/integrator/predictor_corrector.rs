//! SPHysics predictor-corrector (Monaghan 1989, J. Comput. Phys. 82, 1-15), for φ ∈ {v, ρ, r}:
//! predict   φ^{n+½} = φⁿ + (Δt/2) (dφ/dt)ⁿ
//! correct   φ^{n+½} = φⁿ + (Δt/2) (dφ/dt)^{n+½},  then  φ^{n+1} = 2φ^{n+½} − φⁿ = φⁿ + Δt (dφ/dt)^{n+½}.
//! Wall particles update ρ only (clamped to ρ ≥ ρ₀, see boundary/dynamic.rs).
//! The pressure P(ρ) of the EOS is updated in the same pass.
use rayon::prelude::*;

use crate::boundary::dynamic::clamp_density;
use crate::eos::Eos;
use crate::forces::Rates;
use crate::neighbours::Periodic;
use crate::state::{ParticleKind, Particles};
use crate::Real;

/// State at the start of the step, kept for the corrector.
#[derive(Debug, Clone, Default)]
pub struct Saved {
    pub x: Vec<Real>,
    pub y: Vec<Real>,
    pub u: Vec<Real>,
    pub v: Vec<Real>,
    pub rho: Vec<Real>,
}

impl Saved {
    pub fn save(&mut self, p: &Particles) {
        for (dst, src) in [
            (&mut self.x, &p.x),
            (&mut self.y, &p.y),
            (&mut self.u, &p.u),
            (&mut self.v, &p.v),
            (&mut self.rho, &p.rho),
        ] {
            dst.clear();
            dst.extend_from_slice(src);
        }
    }
}

/// φ = φⁿ + θ (dφ/dt): θ = Δt/2 for the predictor, Δt for the final update; then P(ρ).
pub fn advance(
    p: &mut Particles,
    saved: &Saved,
    rates: &[Rates],
    theta: Real,
    eos: &Eos,
    periodic: Periodic,
) {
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
        ..
    } = p;
    x.par_chunks_mut(chunk)
        .zip(y.par_chunks_mut(chunk))
        .zip(u.par_chunks_mut(chunk))
        .zip(v.par_chunks_mut(chunk))
        .zip(rho.par_chunks_mut(chunk))
        .zip(pressure.par_chunks_mut(chunk))
        .enumerate()
        .for_each(|(ci, (((((x, y), u), v), rho), pressure))| {
            let base = ci * chunk;
            for k in 0..x.len() {
                let i = base + k;
                let r = &rates[i];
                let rho_new = saved.rho[i] + theta * r.drho;
                if kind[i] == ParticleKind::Fluid {
                    x[k] = periodic.wrap(saved.x[i] + theta * r.vx);
                    y[k] = saved.y[i] + theta * r.vy;
                    u[k] = saved.u[i] + theta * r.ax;
                    v[k] = saved.v[i] + theta * r.ay;
                    rho[k] = rho_new;
                } else {
                    rho[k] = clamp_density(rho_new, rho0);
                }
                pressure[k] = eos.pressure(rho[k]);
            }
        });
}
