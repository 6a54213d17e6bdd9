//! Quick throughput check of the paper's channel: `cargo run --release -p flumesph-bench --example throughput -- THREADS STEPS [f64|mixed] [dbc|mdbc] [adaptive|fixed]`
//! (dbc: the paper's 2 wall layers; mdbc: the modified DBC on 6, as the condition presets;
//! fixed: no single-thread trials (threads.rs), so that short A/B runs time one pool only).
#[path = "common/channel.rs"]
mod channel;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let threads: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(2);
    let steps: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(500);
    let mut c = channel::config();
    c.threads = threads;
    if args.get(3).map(String::as_str) == Some("mixed") {
        c.precision = flumesph_core::config::Precision::Mixed;
    }
    let mdbc = args.get(4).map(String::as_str) == Some("mdbc");
    if mdbc {
        c.boundary = flumesph_core::config::BoundaryKind::Modified;
    }
    c.adaptive_threads = args.get(5).map(String::as_str) != Some("fixed");
    let mut s = channel::solver(c, if mdbc { 6 } else { 2 }, 20);
    let t0 = s.times;
    let start = std::time::Instant::now();
    for _ in 0..steps {
        s.step().unwrap();
    }
    let el = start.elapsed().as_secs_f64();
    let n = s.particles.len();
    println!(
        "threads {threads} n {n} steps {steps}: {:.3} ms/step, {:.3e} particle-steps/s; forces {:.2}s nb {:.2}s integ {:.2}s filt {:.2}s turb {:.2}s checks {:.2}s; list entries/particle {:.1}, builds {}",
        1e3 * el / steps as f64,
        (n * steps) as f64 / el,
        s.times.forces - t0.forces,
        s.times.neighbours - t0.neighbours,
        s.times.integrate - t0.integrate,
        s.times.filter - t0.filter,
        s.times.turbulence - t0.turbulence,
        s.times.checks - t0.checks,
        s.neighbour_entries() as f64 / n as f64,
        s.neighbour_builds()
    );
}
