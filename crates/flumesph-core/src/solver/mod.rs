//! The `Solver`: particle state + configuration, advanced in time. It never writes files.
use std::time::{Duration, Instant};

use rayon::prelude::*;

use crate::config::{BoundaryKind, FilterKind, IntegratorKind, Precision, SolverConfig, TurbulenceKind};
use crate::eos::Eos;
use crate::error::CoreError;
use crate::forces::{self, NeighbourData, PairParams, Rates};
use crate::geometry::{self, GeometrySpec, InitialVelocity};
use crate::integrator::predictor_corrector::{self, Saved};
use crate::integrator::verlet;
use crate::kernel::Kernel;
use crate::neighbours::{NeighbourList, Periodic};
use crate::state::{ParticleKind, Particles};
use crate::turbulence::closure::{Closure, ColumnDepths};
use crate::threads::Threads;
use crate::{filter, Real};

mod checks;
mod diagnostics;

use checks::Bounds;
pub use diagnostics::Diagnostics;

/// Accumulated wall time per stage, s.
#[derive(Debug, Clone, Copy, Default)]
pub struct StageTimes {
    pub neighbours: f64,
    pub forces: f64,
    pub turbulence: f64,
    pub integrate: f64,
    pub filter: f64,
    pub checks: f64,
}



pub struct Solver {
    pub config: SolverConfig,
    pub particles: Particles,
    pub time: Real,
    pub steps: u64,
    pub dt: Real,
    pub times: StageTimes,
    pub mls_fallbacks: u64,
    kernel: Kernel,
    eos: Eos,
    params: PairParams,
    periodic: Periodic,
    list: NeighbourList,
    data: Vec<NeighbourData>,
    /// The pair loop's data in mixed precision.
    data32: forces::mixed::MixedData,
    rates: Vec<Rates>,
    saved: Saved,
    filtered: Vec<Real>,
    closure: Closure,
    depths: ColumnDepths,
    bounds: Bounds,
    /// (max fluid speed, max fluid acceleration) at the last Δt pass.
    motion_bounds: (Real, Real),
    /// The viscous Δt bound at the last Δt pass, s.
    viscous_dt: Real,
    /// Verlet: steps since the last corrective step (0 before the first step).
    since_corrective: u64,
    pool: Threads,
    mdbc: crate::boundary::modified::Scratch,
}

impl Solver {
    /// Builds the geometry and a solver for it.
    pub fn from_geometry(
        mut config: SolverConfig,
        spec: &GeometrySpec,
        wall_layers: usize,
        initial: &InitialVelocity,
    ) -> Result<Self, CoreError> {
        if config.boundary != BoundaryKind::Dynamic {
            // Layers Δx/2 apart from the wall line down to the first fluid row's reach (it sits
            // Δx/2 inside the fluid and reaches 2h): mDBC walls do not compress to make up for
            // missing ones.
            let needed = (2.0 * (2.0 * config.h / config.dx - 0.5) - 1e-9).ceil() as usize + 1;
            if wall_layers < needed {
                return Err(CoreError::config(
                    "numerics.wall_layers",
                    format!(
                        "{wall_layers} is too few for numerics.boundary = \"mdbc\": its walls must fill the kernel's reach 2h = {:.2} Δx below the first fluid row, which takes at least {needed} layers (Δx/2 apart)",
                        2.0 * config.h / config.dx
                    ),
                ));
            }
        }
        let eos = Eos::new(config.eos, config.rho0, config.c0, config.gamma).with_background(config.background_pressure);
        // g cosθ, the bed-normal component of gravity, sets the hydrostatic start.
        let g_normal = -config.gravity[1];
        let layout = geometry::build(spec, config.dx, wall_layers, config.wall_offset, &eos, g_normal, initial)?;
        config.periodic_length = layout.periodic_length;
        config.periodic_height = layout.periodic_height;
        config.wall_planes = layout.wall_planes;
        if config.pressure_gradient == crate::config::PressureGradient::Split {
            if !matches!(spec, GeometrySpec::Flume { .. } | GeometrySpec::SphereBed { .. } | GeometrySpec::Channel { .. }) {
                return Err(CoreError::config(
                    "numerics.pressure_gradient",
                    "\"split\" hangs a hydrostatic reference from the still-water surface at start, which only a flume or a channel keeps; use \"symmetric\" or \"corrected\" here",
                ));
            }
            config.split_surface = Some(config.split_surface_below(layout.surface));
        }
        // None where the rows are Δx apart, so checkpoints written before the field resume.
        config.row_spacing = (layout.row_spacing != config.dx).then_some(layout.row_spacing);
        Self::new(config, layout.particles)
    }

    pub fn new(config: SolverConfig, mut particles: Particles) -> Result<Self, CoreError> {
        config.check()?;
        let kernel = Kernel::new(config.kernel, config.h);
        let eos = Eos::new(config.eos, config.rho0, config.c0, config.gamma).with_background(config.background_pressure);
        let params = PairParams::new(&config, kernel);
        let periodic = Periodic {
            length: config.periodic_length,
            height: config.periodic_height,
        };
        let threads = if config.threads == 0 {
            std::thread::available_parallelism()
                .map(|n| n.get())
                .unwrap_or(1)
        } else {
            config.threads
        };
        let pool = Threads::new(threads, config.adaptive_threads)?;
        for i in 0..particles.len() {
            particles.p[i] = eos.pressure(particles.rho[i]);
        }
        let walls_x = (0..particles.len())
            .filter(|&i| particles.kind[i] == ParticleKind::Wall)
            .map(|i| particles.x[i]);
        let (wx0, wx1) = walls_x.fold((Real::INFINITY, Real::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
        let wy0 = (0..particles.len())
            .filter(|&i| particles.kind[i] == ParticleKind::Wall)
            .map(|i| particles.y[i])
            .fold(Real::INFINITY, Real::min);
        let margin = 2.0 * config.h;
        let bounds = Bounds {
            x: if periodic.length.is_some() || !wx0.is_finite() {
                [Real::NEG_INFINITY, Real::INFINITY]
            } else {
                [wx0 - margin, wx1 + margin]
            },
            y_min: if wy0.is_finite() {
                wy0 - margin
            } else {
                Real::NEG_INFINITY
            },
        };
        let closure = Closure::new(&config);
        let depths = ColumnDepths::new(config.support());
        let mut solver = Solver {
            config,
            particles,
            time: 0.0,
            steps: 0,
            dt: 0.0,
            times: StageTimes::default(),
            mls_fallbacks: 0,
            kernel,
            eos,
            params,
            periodic,
            list: NeighbourList::default(),
            data: Vec::new(),
            data32: Default::default(),
            rates: Vec::new(),
            saved: Saved::default(),
            filtered: Vec::new(),
            closure,
            depths,
            bounds,
            motion_bounds: (0.0, 0.0),
            viscous_dt: Real::INFINITY,
            since_corrective: 0,
            pool,
            mdbc: Default::default(),
        };
        let pool = solver.pool.active_pool();
        pool.install(|| {
            solver.rebuild();
            solver.update_column_surface();
            solver.evaluate();
            let scan = solver.scan();
            solver.apply_scan(&scan);
            // The first step's reach check: speeds are known, accelerations from here.
        });
        Ok(solver)
    }

    /// Threads of the full pool (numerics.threads).
    pub fn threads(&self) -> usize {
        self.pool.threads()
    }

    /// Threads of the pool in use now (1 when a busy machine made one thread faster).
    pub fn active_threads(&self) -> usize {
        self.pool.active_threads()
    }

    /// Steps run on the adaptive pool's single-thread fallback since this solver was built
    /// (threads.rs; trials included).
    pub fn fallback_steps(&self) -> u64 {
        self.pool.fallback_steps()
    }

    pub fn kernel(&self) -> &Kernel {
        &self.kernel
    }

    pub fn eos(&self) -> &Eos {
        &self.eos
    }

    /// Rates of the last force evaluation, in the current particle order.
    pub fn rates(&self) -> &[Rates] {
        &self.rates
    }

    pub fn neighbour_builds(&self) -> u64 {
        self.list.builds
    }

    pub fn neighbour_entries(&self) -> usize {
        self.list.entries()
    }

    fn rebuild(&mut self) {
        let t = Instant::now();
        self.list.skip_wall_lists = self.config.boundary != BoundaryKind::Dynamic;
        self.list.rebuild(
            &mut self.particles,
            self.config.support(),
            self.config.neighbour_skin,
            self.periodic,
        );
        self.times.neighbours += t.elapsed().as_secs_f64();
    }

    /// Rebuilds if a pair might have entered the support during the coming step:
    /// two particles approach by at most 2(d_max + Δt·v_max) since the last build.
    fn maybe_rebuild(&mut self) {
        let t = Instant::now();
        let d = self.list.max_displacement(&self.particles, self.periodic);
        // Speeds and accelerations of the state after the last step (from its scan).
        let (vmax, amax) = self.motion_bounds;
        let reach = d + self.dt * vmax + self.dt * self.dt * amax;
        self.times.neighbours += t.elapsed().as_secs_f64();
        if 2.0 * reach >= self.config.support() * self.config.neighbour_skin {
            self.rebuild();
        }
    }

    fn update_column_surface(&mut self) {
        if !self.closure.uses_column_depths() {
            return;
        }
        let half_dy = 0.5 * self.config.row_spacing.unwrap_or(self.config.dx);
        self.depths.update(&self.particles, self.periodic.length, half_dy);
    }

    /// Packs the state and evaluates all rates; in the same pass, the SPS stress that the
    /// next evaluation will use (from this evaluation's velocity gradient).
    fn evaluate(&mut self) {
        let t = Instant::now();
        if self.config.boundary == BoundaryKind::Modified {
            self.apply_mdbc();
        }
        let mixed = self.config.precision == Precision::Mixed;
        if mixed {
            forces::mixed::pack(&self.particles, &self.eos, self.params.split, &mut self.data32, self.params.shift_rho());
        } else {
            forces::pack(&self.particles, &self.eos, self.params.split, &mut self.data);
        }
        // The pair loop on the data of the configured precision: one body for both.
        macro_rules! with_pair_data {
            (|$data:ident| $body:expr) => {
                if mixed {
                    let $data = &self.data32;
                    $body
                } else {
                    let $data = &self.data[..];
                    $body
                }
            };
        }
        if self.closure.model == TurbulenceKind::None {
            with_pair_data!(|data| forces::evaluate(&self.params, &self.list, data, &mut self.rates));
        } else {
            let (closure, depths) = (&self.closure, &self.depths);
            let Particles { x, y, rho, kind, tau_xx, tau_xy, tau_yy, nu_t, .. } = &mut self.particles;
            let (x, y, rho, kind) = (&*x, &*y, &*rho, &*kind);
            let sps = |i: usize, r: &Rates| -> Option<[Real; 4]> {
                (kind[i] == ParticleKind::Fluid).then(|| closure.stress(depths, x[i], y[i], rho[i], &r.grad))
            };
            let fields = forces::PostFields { tau_xx, tau_xy, tau_yy, nu_t };
            with_pair_data!(|data| forces::evaluate_then(&self.params, &self.list, data, &mut self.rates, fields, sps));
        }
        self.keep_shift();
        self.times.forces += t.elapsed().as_secs_f64();
    }

    /// The shift velocities of this evaluation, for the next one's continuity sum
    /// (numerics.shifting_continuity).
    fn keep_shift(&mut self) {
        if !self.params.shift_continuity {
            return;
        }
        let p = &mut self.particles;
        p.shift_u.par_iter_mut().zip(p.shift_v.par_iter_mut()).zip(self.rates.par_iter()).for_each(|((su, sv), r)| {
            (*su, *sv) = (r.shift[0], r.shift[1]);
        });
    }

    /// One time step (predictor-corrector or Verlet, as configured).
    pub fn step(&mut self) -> Result<(), CoreError> {
        let target = self.steps + 1;
        self.drive(|s| s.steps < target, None).map(|_| ())
    }

    /// `n` steps (in measured segments, see threads.rs).
    pub fn steps_n(&mut self, n: u64) -> Result<(), CoreError> {
        let target = self.steps + n;
        self.drive(|s| s.steps < target, None).map(|_| ())
    }

    /// Steps while `more(self)` holds, in segments on the pool that threads.rs chooses,
    /// stopping early once `wall_budget` has passed. Returns false if the budget stopped it.
    fn drive(&mut self, more: impl Fn(&Solver) -> bool + Sync, wall_budget: Option<Duration>) -> Result<bool, CoreError> {
        let start = Instant::now();
        while more(self) {
            if let Some(b) = wall_budget {
                if start.elapsed() >= b {
                    return Ok(false);
                }
            }
            let (index, n) = self.pool.next_segment();
            let pool = self.pool.pool(index);
            let t0 = Instant::now();
            let mut done = 0;
            let result = pool.install(|| {
                crate::threads::with_workers_awake(|| {
                    while done < n && more(self) {
                        self.step_inner()?;
                        done += 1;
                        if let Some(b) = wall_budget {
                            if start.elapsed() >= b {
                                break;
                            }
                        }
                    }
                    Ok(())
                })
            });
            self.pool.record(index, done, t0.elapsed());
            result?;
        }
        Ok(true)
    }

    fn step_inner(&mut self) -> Result<(), CoreError> {
        self.maybe_rebuild();
        if self.closure.model == TurbulenceKind::MixingLength && self.steps % self.closure.depth_update_interval() as u64 == 0 {
            self.update_column_surface();
        }
        let dt = self.dt;
        match self.config.integrator {
            IntegratorKind::PredictorCorrector => {
                let t = Instant::now();
                self.saved.save(&self.particles);
                self.times.integrate += t.elapsed().as_secs_f64();
                // The rates at n are those of the last evaluation when nothing changed since
                // (positions, velocities, densities at n): true after the previous corrector
                // only if we evaluate at n here, as SPHysics does.
                self.evaluate();
                self.advance_from_saved(0.5 * dt); // predictor
                self.evaluate();
                self.advance_from_saved(dt); // corrector and extrapolation
            }
            IntegratorKind::Verlet => {
                self.evaluate();
                let t = Instant::now();
                let corrective = self.since_corrective == 0 || self.since_corrective >= self.corrective_interval();
                self.since_corrective = if corrective { 1 } else { self.since_corrective + 1 };
                let walls = self.config.boundary == BoundaryKind::Dynamic;
                verlet::advance(&mut self.particles, &self.rates, dt, corrective, &self.eos, self.periodic, walls);
                self.times.integrate += t.elapsed().as_secs_f64();
            }
        }
        self.steps += 1;
        self.time += dt;
        if self.config.density_filter != FilterKind::None
            && self.steps % self.config.filter_interval as u64 == 0
        {
            self.apply_filter();
        }
        let t = Instant::now();
        let scan = self.scan();
        if scan.broken != usize::MAX {
            return Err(self.instability(scan.broken));
        }
        self.apply_scan(&scan);
        self.times.checks += t.elapsed().as_secs_f64();
        if !(self.dt >= self.config.dt_min) {
            return Err(CoreError::Instability {
                time: self.time,
                step: self.steps,
                particle: 0,
                field: "dt".into(),
                value: self.dt,
                hint: format!("the time step fell below numerics.dt_min = {:e} s; lower numerics.cfl or raise fluid.sound_speed", self.config.dt_min),
            });
        }
        Ok(())
    }

    /// φ = φⁿ + θ (dφ/dt) from the saved state and the last rates (and P from the EOS).
    fn advance_from_saved(&mut self, theta: Real) {
        let t = Instant::now();
        let walls = self.config.boundary == BoundaryKind::Dynamic;
        predictor_corrector::advance(&mut self.particles, &self.saved, &self.rates, theta, &self.eos, self.periodic, walls);
        self.times.integrate += t.elapsed().as_secs_f64();
    }

    fn update_pressure(&mut self) {
        let eos = self.eos;
        self.particles
            .p
            .par_iter_mut()
            .zip(&self.particles.rho)
            .for_each(|(p, &rho)| *p = eos.pressure(rho));
    }

    /// Wall densities from the fluid (boundary/modified.rs).
    fn apply_mdbc(&mut self) {
        crate::boundary::modified::apply(
            &mut self.particles,
            &self.kernel,
            &self.eos,
            self.config.gravity[1],
            self.periodic,
            &self.config.wall_planes.unwrap_or_default(),
            self.list.builds,
            self.config.neighbour_skin,
            &mut self.mdbc,
        );
    }

    fn apply_filter(&mut self) {
        let t = Instant::now();
        forces::pack(&self.particles, &self.eos, self.params.split, &mut self.data);
        let fallbacks = filter::apply(
            self.config.density_filter,
            &self.params,
            &self.list,
            &self.data,
            &mut self.filtered,
        );
        self.mls_fallbacks += fallbacks as u64;
        // Verlet carries ρ^{n−1} too: it gets the same correction, so the filter acts on
        // both of the interleaved sequences the leapfrog form advances.
        let verlet = self.config.integrator == IntegratorKind::Verlet;
        let p = &mut self.particles;
        for i in 0..p.len() {
            if p.kind[i] == ParticleKind::Fluid {
                if verlet {
                    p.rho_prev[i] += self.filtered[i] - p.rho[i];
                }
                p.rho[i] = self.filtered[i];
            }
        }
        self.update_pressure();
        self.times.filter += t.elapsed().as_secs_f64();
    }

    /// Steps until `time ≥ t_target` (the last step is not shortened, so the final time
    /// may exceed the target by less than one Δt) or until `wall_budget` has passed.
    /// Returns true when the target was reached.
    pub fn advance_to(
        &mut self,
        t_target: Real,
        wall_budget: Option<Duration>,
    ) -> Result<bool, CoreError> {
        self.drive(|s| s.time < t_target, wall_budget)
    }

    /// Shepard-interpolated fields at points (see probe.rs).
    pub fn probe(&self, xs: &[Real], ys: &[Real]) -> crate::probe::ProbeResult {
        let fields = crate::probe::Fields { particles: &self.particles, rates: &self.rates, kernel: self.kernel, periodic: self.periodic, nu0: self.config.nu };
        self.pool.active_pool().install(|| crate::probe::probe(&fields, xs, ys))
    }

    /// What a checkpoint holds besides the particles (checkpoint.rs).
    pub(crate) fn internals(&self) -> Internals {
        Internals {
            list_radius: self.list.radius,
            list_builds: self.list.builds,
            x_built: self.list.x_built.clone(),
            y_built: self.list.y_built.clone(),
            chunks: self.list.chunks.clone(),
            column_depths: self.depths.bins.clone(),
            column_width: self.depths.width,
            motion_bounds: self.motion_bounds,
            since_corrective: self.since_corrective,
        }
    }

    pub(crate) fn restore_internals(&mut self, saved: Internals) {
        self.list.radius = saved.list_radius;
        self.list.builds = saved.list_builds;
        self.list.x_built = saved.x_built;
        self.list.y_built = saved.y_built;
        self.list.chunks = saved.chunks;
        self.depths.bins = saved.column_depths;
        self.depths.width = saved.column_width;
        if !self.depths.bins.is_empty() {
            self.depths.x0 = ColumnDepths::origin(&self.particles, self.periodic.length);
        }
        self.motion_bounds = saved.motion_bounds;
        self.since_corrective = saved.since_corrective;
        // The rates of the last evaluation are not part of the state: every step starts
        // with an evaluation. Keep the buffer sized.
        self.rates.resize(self.particles.len(), Rates::default());
    }

    /// The velocity gradient [∂u/∂x, ∂u/∂y, ∂v/∂x, ∂v/∂y] and ∇·r of the last evaluation, as
    /// a checkpoint saved them (the other rates are recomputed by the next step).
    pub(crate) fn restore_observables(&mut self, grad: [&Vec<Real>; 4], div_r: &Vec<Real>) {
        for (i, r) in self.rates.iter_mut().enumerate() {
            r.grad = [grad[0][i], grad[1][i], grad[2][i], grad[3][i]];
            r.div_r = div_r[i];
        }
    }

}

/// The neighbour list and the bookkeeping a checkpoint saves with the particles (the
/// list's grid and scratch are rebuilt from the case).
pub(crate) struct Internals {
    pub list_radius: Real,
    pub list_builds: u64,
    /// Positions when the list was built, m.
    pub x_built: Vec<Real>,
    pub y_built: Vec<Real>,
    pub chunks: Vec<crate::neighbours::NeighbourChunk>,
    pub column_depths: Vec<Real>,
    pub column_width: Real,
    /// (max fluid speed, max fluid acceleration) at the last Δt pass.
    pub motion_bounds: (Real, Real),
    /// Verlet: steps since the last corrective step.
    pub since_corrective: u64,
}
