//! The SPS closure as the solver applies it after each force evaluation: the eddy viscosity
//! ν_t of the configured model (Smagorinsky, or the mixing length with the depth of the
//! particle's column), then the SPS stress from it. The column depths are the free-surface
//! height per x-bin (mixing_length::column_surface), refreshed every
//! `depth_update_interval` steps.
use crate::config::{DepthSource, MixingLengthConfig, SolverConfig, TurbulenceKind};
use crate::state::{ParticleKind, Particles};
use crate::turbulence::{mixing_length, sps_stress};
use crate::Real;

/// The column depth of each x-bin, m above the flume bed, for the mixing length.
#[derive(Debug, Clone, Default)]
pub struct ColumnDepths {
    /// Depth per bin (empty until the first update, or where the closure does not use it).
    pub bins: Vec<Real>,
    /// Bin width, m (periodic domains: the period divided into whole bins).
    pub width: Real,
    /// x of the first bin's left edge, m (0 in a periodic domain, the lowest particle x in a
    /// closed one, whose walls do not move).
    pub x0: Real,
}

impl ColumnDepths {
    pub fn new(width: Real) -> Self {
        ColumnDepths { bins: Vec::new(), width, x0: 0.0 }
    }

    /// Recomputes the bins from the particles: the highest fluid particle of each bin plus
    /// half a row spacing, `half_dy`.
    pub fn update(&mut self, particles: &Particles, periodic_length: Option<Real>, half_dy: Real) {
        let x0 = Self::origin(particles, periodic_length);
        let nbins = match periodic_length {
            Some(l) => ((l / self.width).floor() as usize).max(1),
            None => {
                let b = particles.x.iter().cloned().fold(Real::NEG_INFINITY, Real::max);
                (((b - x0) / self.width).floor() as usize + 1).max(1)
            }
        };
        if let Some(l) = periodic_length {
            self.width = l / nbins as Real;
        }
        self.x0 = x0;
        let fluid: Vec<bool> = particles.kind.iter().map(|k| *k == ParticleKind::Fluid).collect();
        mixing_length::column_surface(
            &particles.x,
            &particles.y,
            &fluid,
            self.width,
            x0,
            nbins,
            periodic_length.is_some(),
            half_dy,
            &mut self.bins,
        );
    }

    /// x of the first bin's left edge, m: 0 in a periodic domain, the lowest particle x in a
    /// closed one (a wall's, which does not move).
    pub fn origin(particles: &Particles, periodic_length: Option<Real>) -> Real {
        match periodic_length {
            Some(_) => 0.0,
            None => particles.x.iter().cloned().fold(Real::INFINITY, Real::min),
        }
    }

    /// The depth of the column at x, or `fallback` before the first update.
    #[inline(always)]
    pub fn at(&self, x: Real, fallback: Real) -> Real {
        if self.bins.is_empty() {
            return fallback;
        }
        let b = (((x - self.x0) / self.width).floor().max(0.0) as usize).min(self.bins.len() - 1);
        self.bins[b]
    }
}

/// The closure's constants, from the configuration.
#[derive(Debug, Clone, Copy)]
pub struct Closure {
    pub model: TurbulenceKind,
    cs: Real,
    ci: Real,
    delta: Real,
    ml: MixingLengthConfig,
}

impl Closure {
    pub fn new(c: &SolverConfig) -> Self {
        Closure { model: c.turbulence, cs: c.smagorinsky_cs, ci: c.sps_ci, delta: c.sps_delta, ml: c.mixing_length }
    }

    /// Whether ν_t reads the column depths (and they must be kept up to date).
    pub fn uses_column_depths(&self) -> bool {
        self.model == TurbulenceKind::MixingLength && self.ml.depth_source == DepthSource::Column
    }

    /// Steps between updates of the column depths.
    pub fn depth_update_interval(&self) -> u32 {
        self.ml.depth_update_interval
    }

    /// [τ_xx, τ_xy, τ_yy, ν_t] of a fluid particle at (x, y) with density ρ and velocity
    /// gradient g = [∂u/∂x, ∂u/∂y, ∂v/∂x, ∂v/∂y].
    #[inline(always)]
    pub fn stress(&self, depths: &ColumnDepths, x: Real, y: Real, rho: Real, g: &[Real; 4]) -> [Real; 4] {
        let s = sps_stress::strain_rate_magnitude(g);
        let nut = match self.model {
            TurbulenceKind::Smagorinsky => sps_stress::smagorinsky_nu_t(self.cs, self.delta, s),
            TurbulenceKind::MixingLength => {
                let ml = &self.ml;
                let depth = match ml.depth_source {
                    DepthSource::Initial => ml.total_depth,
                    DepthSource::Column => depths.at(x, ml.total_depth),
                };
                mixing_length::nu_t(y - ml.origin, depth - ml.origin, ml.kappa, ml.lambda, s)
            }
            TurbulenceKind::None => 0.0,
        };
        let (sxx, sxy, syy) = sps_stress::stress(g, rho, nut, self.ci, self.delta);
        [sxx, sxy, syy, nut]
    }
}
