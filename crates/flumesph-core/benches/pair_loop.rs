//! Criterion benches of the stages of a step on the paper's channel (preset `flume`:
//! 4389 particles, Δx = 1.5 mm, Smagorinsky SPS, MLS every 30 steps), one thread:
//! the neighbour search, one force evaluation in each precision, and one full step.
//! `cargo bench -p flumesph-core --bench pair_loop`; results in docs/performance.md.
use criterion::{criterion_group, criterion_main, Criterion};
use flumesph_core::config::{FilterKind, Precision, TurbulenceKind};
use flumesph_core::forces::{self, PairParams};
use flumesph_core::geometry::{GeometrySpec, InitialVelocity};
use flumesph_core::neighbours::{NeighbourList, Periodic};
use flumesph_core::{Solver, SolverConfig};

fn channel(precision: Precision) -> Solver {
    let mut c = SolverConfig::with_dx(0.0015);
    c.threads = 1;
    c.adaptive_threads = false;
    c.turbulence = TurbulenceKind::Smagorinsky;
    c.density_filter = FilterKind::Mls;
    c.filter_interval = 30;
    c.precision = precision;
    let theta = 0.004f64.atan();
    c.gravity = [9.81 * theta.sin(), -9.81 * theta.cos()];
    let spec = GeometrySpec::Flume { length: 0.2, depth: 0.046 };
    let mut s = Solver::from_geometry(c, &spec, 2, &InitialVelocity::Uniform { u: 0.28 }).unwrap();
    for _ in 0..50 {
        s.step().unwrap();
    }
    s
}

fn stages(cr: &mut Criterion) {
    // The stage functions run on rayon's global pool: make it one thread, like the solver.
    let _ = rayon::ThreadPoolBuilder::new().num_threads(1).build_global();
    let s = channel(Precision::F64);
    let c = s.config.clone();
    let periodic = Periodic { length: c.periodic_length };
    let mut p = s.particles.clone();
    let mut list = NeighbourList::default();
    cr.bench_function("neighbour list rebuild (4389 particles)", |b| {
        b.iter(|| list.rebuild(&mut p, c.support(), c.neighbour_skin, periodic))
    });
    let params = PairParams::new(&c, *s.kernel());
    let mut rates = Vec::new();
    let mut d64 = Vec::new();
    cr.bench_function("force evaluation f64 (pack + pair loop)", |b| {
        b.iter(|| {
            forces::pack(&p, s.eos(), &mut d64);
            forces::evaluate(&params, &list, &d64[..], &mut rates);
        })
    });
    let mut d32 = forces::mixed::MixedData::default();
    cr.bench_function("force evaluation mixed (pack + pair loop)", |b| {
        b.iter(|| {
            forces::mixed::pack(&p, s.eos(), &mut d32);
            forces::evaluate(&params, &list, &d32, &mut rates);
        })
    });
    for (name, precision) in [("step f64", Precision::F64), ("step mixed", Precision::Mixed)] {
        let mut s = channel(precision);
        cr.bench_function(name, |b| b.iter(|| s.step().unwrap()));
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30);
    targets = stages
}
criterion_main!(benches);
