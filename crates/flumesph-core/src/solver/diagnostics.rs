//! Whole-domain quantities for the time series.
use super::Solver;
use crate::state::ParticleKind;
use crate::Real;

/// Whole-domain quantities for time series, all SI.
#[derive(Debug, Clone, Copy, Default)]
pub struct Diagnostics {
    pub time: Real,
    pub steps: u64,
    pub dt: Real,
    pub total_mass: Real,
    pub fluid_mass: Real,
    pub kinetic_energy: Real,
    /// Mean streamwise velocity of the fluid particles (each represents equal volume).
    pub mean_u: Real,
    pub max_speed: Real,
    pub min_rho: Real,
    pub max_rho: Real,
    pub n_fluid: usize,
    pub n_wall: usize,
}

impl Solver {
    pub fn diagnostics(&self) -> Diagnostics {
        let p = &self.particles;
        let mut d = Diagnostics {
            time: self.time,
            steps: self.steps,
            dt: self.dt,
            min_rho: Real::INFINITY,
            max_rho: Real::NEG_INFINITY,
            ..Default::default()
        };
        let mut sum_u = 0.0;
        for i in 0..p.len() {
            d.total_mass += p.mass[i];
            d.min_rho = d.min_rho.min(p.rho[i]);
            d.max_rho = d.max_rho.max(p.rho[i]);
            if p.kind[i] == ParticleKind::Fluid {
                let s2 = p.u[i] * p.u[i] + p.v[i] * p.v[i];
                d.fluid_mass += p.mass[i];
                d.kinetic_energy += 0.5 * p.mass[i] * s2;
                d.max_speed = d.max_speed.max(s2.sqrt());
                sum_u += p.u[i];
                d.n_fluid += 1;
            } else {
                d.n_wall += 1;
            }
        }
        d.mean_u = if d.n_fluid > 0 {
            sum_u / d.n_fluid as Real
        } else {
            0.0
        };
        d
    }
}
