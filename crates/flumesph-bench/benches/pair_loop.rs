//! Criterion benches of the stages of a step on the paper's channel (preset `flume`:
//! 4389 particles, Δx = 1.5 mm, Smagorinsky SPS, MLS every 30 steps), one thread:
//! the neighbour search, one force evaluation in each precision, and one full step.
//! `cargo bench -p flumesph-bench --bench pair_loop`; results in docs/performance.md.
use criterion::{criterion_group, criterion_main, Criterion};
use flumesph_core::config::Precision;
use flumesph_core::forces::{self, PairParams};
use flumesph_core::neighbours::{NeighbourList, Periodic};
use flumesph_core::Solver;

#[path = "../examples/common/channel.rs"]
mod common;

fn channel(precision: Precision) -> Solver {
    let mut c = common::config();
    c.threads = 1;
    c.adaptive_threads = false;
    c.precision = precision;
    common::solver(c, 2, 50)
}

fn stages(cr: &mut Criterion) {
    // The stage functions run on rayon's global pool: make it one thread, like the solver.
    let _ = rayon::ThreadPoolBuilder::new().num_threads(1).build_global();
    let s = channel(Precision::F64);
    let c = s.config.clone();
    let periodic = Periodic { length: c.periodic_length, height: c.periodic_height };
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
            forces::pack(&p, s.eos(), None, &mut d64);
            forces::evaluate(&params, &list, &d64[..], &mut rates);
        })
    });
    let mut d32 = forces::mixed::MixedData::default();
    cr.bench_function("force evaluation mixed (pack + pair loop)", |b| {
        b.iter(|| {
            forces::mixed::pack(&p, s.eos(), None, &mut d32, params.shift_rho());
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
