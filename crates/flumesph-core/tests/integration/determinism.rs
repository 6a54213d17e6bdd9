//! The same bits however the work is split: serial and parallel runs, and a run restored
//! from a checkpoint against the uninterrupted one.
use flumesph_core::config::{FilterKind, IntegratorKind, KernelKind, ViscosityKind};
use flumesph_core::geometry::{GeometrySpec, InitialVelocity};
use flumesph_core::{Particles, Real, Solver};

use crate::common::*;

fn run_with_threads(threads: usize) -> Particles {
    let dx = 1.0e-3;
    let mut c = config_all_terms(dx, KernelKind::CubicSpline);
    c.threads = threads;
    c.density_filter = FilterKind::Mls;
    c.filter_interval = 4;
    c.gravity = [0.05, -9.81];
    c.xsph_epsilon = 0.3;
    let spec = GeometrySpec::Flume {
        length: 0.04,
        depth: 0.015,
    };
    let mut s = Solver::from_geometry(c, &spec, 2, &InitialVelocity::Uniform { u: 0.1 }).unwrap();
    for _ in 0..40 {
        s.step().unwrap();
    }
    s.particles.clone()
}

#[test]
fn serial_and_parallel_give_the_same_bits() {
    // Every particle's sums are gathered by one thread in list order, so the thread
    // count cannot change the result: demand bit equality.
    let a = run_with_threads(1);
    let b = run_with_threads(2);
    let c = run_with_threads(3);
    for other in [&b, &c] {
        assert_eq!(a.x, other.x);
        assert_eq!(a.u, other.u);
        assert_eq!(a.v, other.v);
        assert_eq!(a.rho, other.rho);
        assert_eq!(a.id, other.id);
    }
}
#[test]
fn a_restored_checkpoint_continues_with_the_same_bits() {
    // Mixing length with the column depth (bins between updates), drag, MLS and SPS lag:
    // every piece of carried state (with Verlet, φ^{n−1} too). Save at step 23 (not a
    // multiple of the filter, depth or Verlet intervals), continue both the original and a
    // fresh solver loaded from the bytes.
    for integrator in [IntegratorKind::PredictorCorrector, IntegratorKind::Verlet] {
        restored_checkpoint_case(integrator, false, false);
    }
    // where the viscous bound shortens Verlet's corrective interval, the steps since the
    // last corrective step are carried state (they are not the step count mod the interval)
    restored_checkpoint_case(IntegratorKind::Verlet, false, true);
    // with the shift in the continuity equation, the last evaluation's shift velocities
    // are carried state too
    restored_checkpoint_case(IntegratorKind::Verlet, true, false);
}

fn restored_checkpoint_case(integrator: IntegratorKind, shift_continuity: bool, viscous: bool) {
    let dx = 1.0e-3;
    let mut c = config_all_terms(dx, KernelKind::CubicSpline);
    if shift_continuity {
        (c.kernel, c.shifting, c.shifting_continuity) = (KernelKind::WendlandC2, 2.0, true);
    }
    c.density_filter = FilterKind::Mls;
    c.filter_interval = 4;
    c.gravity = [0.05, -9.81];
    c.turbulence = flumesph_core::config::TurbulenceKind::MixingLength;
    c.mixing_length.depth_update_interval = 5;
    c.mixing_length.total_depth = 0.015;
    c.bed_drag.enabled = true;
    c.bed_drag.roughness_height = 0.004;
    c.integrator = integrator;
    c.verlet_interval = 10;
    if viscous {
        (c.viscosity, c.nu) = (ViscosityKind::Laminar, 1.5e-2);
    }
    let spec = GeometrySpec::Flume { length: 0.04, depth: 0.015 };
    let init = InitialVelocity::Uniform { u: 0.1 };
    let mut a = Solver::from_geometry(c.clone(), &spec, 2, &init).unwrap();
    for _ in 0..23 {
        a.step().unwrap();
    }
    if viscous {
        let bound = flumesph_core::timestep::viscous_bound(c.h, c.nu);
        let interval = (bound / a.dt).floor();
        assert!((2.0..10.0).contains(&interval), "the viscous bound does not set the interval between 2 and 10 steps: Δt {} against Δt_ν {bound}", a.dt);
    }
    let bytes = a.save_state();
    let mut other = c.clone();
    other.threads = 2;
    let mut b = Solver::from_geometry(other, &spec, 2, &init).unwrap();
    b.load_state(&bytes).unwrap();
    assert_eq!(b.save_state(), bytes, "save ∘ load is the identity");
    // what the outputs read right after a resume is what the uninterrupted run reads: the
    // probe's shear stress takes the last evaluation's velocity gradient, the particles' ∇·r
    // its divergence (with them zero the resumed run's first stress profile differed)
    let (xs, ys): (Vec<Real>, Vec<Real>) = (0..12).map(|k| (0.003 * k as Real + 0.001, 0.002 + 0.001 * k as Real)).unzip();
    let (pa, pb) = (a.probe(&xs, &ys), b.probe(&xs, &ys));
    assert_eq!(pa.tau_xy, pb.tau_xy);
    assert!(pa.tau_xy.iter().any(|t| *t != 0.0));
    let div = |s: &Solver| s.rates().iter().map(|r| r.div_r).collect::<Vec<Real>>();
    assert_eq!(div(&a), div(&b));
    for _ in 0..30 {
        a.step().unwrap();
        b.step().unwrap();
    }
    assert_eq!((a.time, a.steps, a.dt), (b.time, b.steps, b.dt));
    assert_eq!(a.particles.x, b.particles.x);
    assert_eq!(a.particles.u, b.particles.u);
    assert_eq!(a.particles.rho, b.particles.rho);
    assert_eq!(a.particles.tau_xy, b.particles.tau_xy);
    assert_eq!(a.particles.rho_prev, b.particles.rho_prev);
    assert_eq!(a.particles.shift_u, b.particles.shift_u);
    assert_eq!(a.particles.id, b.particles.id);
    if shift_continuity {
        assert!(a.particles.shift_u.iter().any(|s| *s != 0.0), "nothing was shifted");
    }
    // damaged or foreign checkpoints are refused without touching the state
    let before = b.save_state();
    assert!(b.load_state(&bytes[..bytes.len() - 3]).is_err());
    assert!(b.load_state(b"not a checkpoint").is_err());
    let mut foreign = c.clone();
    foreign.cfl = 0.2;
    let mut f = Solver::from_geometry(foreign, &spec, 2, &init).unwrap();
    assert!(f.load_state(&bytes).is_err());
    assert_eq!(b.save_state(), before);
}
