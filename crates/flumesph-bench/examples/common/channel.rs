//! The paper's smooth-bed channel as the `flume` preset builds it (Δx = 1.5 mm, 0.2 m long,
//! 46 mm deep, slope 0.004, Smagorinsky SPS, MLS every 30 steps, uniform start at 0.28 m/s),
//! shared by the Rust examples and the criterion benches (`#[path]`-included).
use flumesph_core::config::{FilterKind, TurbulenceKind};
use flumesph_core::geometry::{GeometrySpec, InitialVelocity};
use flumesph_core::{Solver, SolverConfig};

/// The channel's configuration; callers set threads, precision and boundary on it.
pub fn config() -> SolverConfig {
    let mut c = SolverConfig::with_dx(0.0015);
    c.turbulence = TurbulenceKind::Smagorinsky;
    c.density_filter = FilterKind::Mls;
    c.filter_interval = 30;
    let theta = 0.004f64.atan();
    c.gravity = [9.81 * theta.sin(), -9.81 * theta.cos()];
    c
}

/// The channel built with `wall_layers` rows of wall particles and stepped `warm_up` steps.
pub fn solver(c: SolverConfig, wall_layers: usize, warm_up: usize) -> Solver {
    let spec = GeometrySpec::Flume { length: 0.2, depth: 0.046 };
    let mut s = Solver::from_geometry(c, &spec, wall_layers, &InitialVelocity::Uniform { u: 0.28 }).unwrap();
    for _ in 0..warm_up {
        s.step().unwrap();
    }
    s
}
