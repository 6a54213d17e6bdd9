//! SPHysics predictor-corrector (Monaghan 1989, J. Comput. Phys. 82, 1-15), for φ ∈ {v, ρ, r}:
//! predict   φ^{n+½} = φⁿ + (Δt/2) (dφ/dt)ⁿ
//! correct   φ^{n+½} = φⁿ + (Δt/2) (dφ/dt)^{n+½},  then  φ^{n+1} = 2φ^{n+½} − φⁿ = φⁿ + Δt (dφ/dt)^{n+½}.
//! Wall particles update ρ only (clamped to ρ ≥ ρ₀, see boundary/dynamic.rs).
//! The pressure P(ρ) of the EOS is updated in the same pass.
use super::Update;
use crate::eos::Eos;
use crate::rates::Rates;
use crate::neighbours::Periodic;
use crate::state::Particles;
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
    walls_evolve: bool,
) {
    super::update_each(p, eos, periodic, walls_evolve, |i, _| {
        let r = &rates[i];
        Update {
            x: saved.x[i] + theta * r.vx,
            y: saved.y[i] + theta * r.vy,
            u: saved.u[i] + theta * r.ax,
            v: saved.v[i] + theta * r.ay,
            rho: saved.rho[i] + theta * r.drho,
        }
    });
}
