//! The end-of-step scan: the first broken particle, the Δt bound and the motion bounds the
//! neighbour-list check reads, and the error that names a blow-up.
use rayon::prelude::*;

use super::Solver;
use crate::error::CoreError;
use crate::state::ParticleKind;
use crate::{timestep, Real};

/// What the end-of-step scan finds (see `Solver::scan`).
#[derive(Debug, Clone, Copy)]
pub(super) struct Scan {
    /// Lowest index of a broken particle, or usize::MAX.
    pub(super) broken: usize,
    /// min over fluid of min(Δt_f, Δt_cv), s.
    pub(super) dt_bound: Real,
    pub(super) nu_t_max: Real,
    pub(super) speed2_max: Real,
    pub(super) accel2_max: Real,
}

impl Scan {
    pub(super) const EMPTY: Scan = Scan {
        broken: usize::MAX,
        dt_bound: Real::INFINITY,
        nu_t_max: 0.0,
        speed2_max: 0.0,
        accel2_max: 0.0,
    };

    /// Exact (min/max only), so the result does not depend on how rayon splits the work.
    fn merge(a: Scan, b: Scan) -> Scan {
        Scan {
            broken: a.broken.min(b.broken),
            dt_bound: a.dt_bound.min(b.dt_bound),
            nu_t_max: a.nu_t_max.max(b.nu_t_max),
            speed2_max: a.speed2_max.max(b.speed2_max),
            accel2_max: a.accel2_max.max(b.accel2_max),
        }
    }
}

/// Domain bounds outside which a fluid particle has escaped through a wall.
#[derive(Debug, Clone, Copy)]
pub(super) struct Bounds {
    pub(super) x: [Real; 2],
    pub(super) y_min: Real,
}

impl Solver {
    /// One pass over all particles after a step: the first broken particle (if any), the
    /// Δt bound, and the speed and acceleration bounds for the next neighbour-list check.
    pub(super) fn scan(&self) -> Scan {
        let p = &self.particles;
        let rho0 = self.config.rho0;
        let band = self.config.density_band;
        let b = self.bounds;
        let h = self.config.h;
        let eos = &self.eos;
        let rates = &self.rates;
        (0..p.len())
            .into_par_iter()
            .with_min_len(crate::neighbours::CHUNK)
            .map(|i| {
                let fluid = p.kind[i] == ParticleKind::Fluid;
                let finite = p.x[i].is_finite()
                    && p.y[i].is_finite()
                    && p.u[i].is_finite()
                    && p.v[i].is_finite()
                    && p.rho[i].is_finite();
                let broken = !finite
                    || (p.rho[i] / rho0 - 1.0).abs() > band
                    || (fluid && (p.y[i] < b.y_min || p.x[i] < b.x[0] || p.x[i] > b.x[1]));
                let r = &rates[i];
                if !fluid {
                    return Scan {
                        broken: if broken { i } else { usize::MAX },
                        ..Scan::EMPTY
                    };
                }
                Scan {
                    broken: if broken { i } else { usize::MAX },
                    dt_bound: timestep::particle_bound(h, r.ax, r.ay, eos.sound_speed(p.rho[i]), r.mu_max),
                    nu_t_max: p.nu_t[i],
                    speed2_max: p.u[i] * p.u[i] + p.v[i] * p.v[i],
                    accel2_max: r.ax * r.ax + r.ay * r.ay,
                }
            })
            .reduce(|| Scan::EMPTY, Scan::merge)
    }

    /// Δt for the next step and the motion bounds, from a scan.
    pub(super) fn apply_scan(&mut self, s: &Scan) {
        let nu = if self.params.laminar {
            self.config.nu
        } else {
            0.0
        } + s.nu_t_max;
        self.viscous_dt = timestep::viscous_bound(self.config.h, nu);
        self.dt = (self.config.cfl * s.dt_bound).min(self.viscous_dt);
        self.motion_bounds = (s.speed2_max.sqrt(), s.accel2_max.sqrt());
    }

    /// Verlet's leapfrog form amplifies diffusion: the stiffest viscous mode grows by about
    /// 1 + Δt/Δt_ν per step between corrective steps (Δt_ν the viscous bound). The steps
    /// between corrective steps are therefore numerics.verlet_interval or Δt_ν/Δt, whichever
    /// is fewer (growth ≲ e between corrective steps, and at least one step).
    pub(super) fn corrective_interval(&self) -> u64 {
        let bound = (self.viscous_dt / self.dt).floor().max(1.0);
        (self.config.verlet_interval as u64).min(if bound < u64::MAX as Real { bound as u64 } else { u64::MAX })
    }

    /// The error for broken particle i: non-finite values, density out of band, or
    /// escape through a wall.
    pub(super) fn instability(&self, i: usize) -> CoreError {
        let p = &self.particles;
        let rho0 = self.config.rho0;
        let band = self.config.density_band;
        let b = self.bounds;
        {
            let (field, value, hint) = if !p.u[i].is_finite() || !p.v[i].is_finite() {
                (
                    "velocity",
                    if p.u[i].is_finite() { p.v[i] } else { p.u[i] },
                    "raise fluid.sound_speed or lower numerics.cfl",
                )
            } else if !p.x[i].is_finite() || !p.y[i].is_finite() {
                (
                    "position",
                    if p.x[i].is_finite() { p.y[i] } else { p.x[i] },
                    "raise fluid.sound_speed or lower numerics.cfl",
                )
            } else if !p.rho[i].is_finite() || (p.rho[i] / rho0 - 1.0).abs() > band {
                (
                    "density",
                    p.rho[i],
                    "raise fluid.sound_speed, lower numerics.cfl, or widen numerics.density_band",
                )
            } else {
                (
                    "position (left the domain through a wall)",
                    if p.y[i] < b.y_min { p.y[i] } else { p.x[i] },
                    "lower numerics.cfl, raise fluid.sound_speed, or add numerics.wall_layers",
                )
            };
            CoreError::Instability {
                time: self.time,
                step: self.steps,
                particle: p.id[i] as u64,
                field: field.into(),
                value,
                hint: hint.into(),
            }
        }
    }
}
