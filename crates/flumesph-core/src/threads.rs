//! Thread pools that hold up on a shared machine.
//!
//! A step is a chain of about ten fork-join passes of ~0.1 ms each. When another process
//! keeps one core busy, the worker that shares that core is descheduled for whole time
//! slices, and every pass waits for it at its join, so 2 threads run *slower* than 1
//! (docs/performance.md, "A busy machine": 1.60·10⁶ against 2.21·10⁶ particle-steps/s).
//!
//! So the solver keeps two pools, the full one and a single thread, and measures: it steps
//! in segments of `SEGMENT` steps on the active pool and keeps their mean time per step;
//! after the first `WARM` segments and then every `EXPLORE_EVERY` steps it runs `TRIAL`
//! segments on the other pool, which becomes active when it was at least `MARGIN` faster
//! per step. A trial costs about TRIAL·SEGMENT/EXPLORE_EVERY ≈ 3 % of the steps at worst
//! (when the trial pool is half as fast). Each trial that loses doubles the interval, up to
//! `EXPLORE_MAX` steps (≈ 0.4 %), and a switch starts it again at `EXPLORE_EVERY`: a machine
//! whose load does not change stops paying for the trials, and a change of load is still
//! seen within `EXPLORE_MAX` steps (≈ 15-60 s of wall time at 0.5-2 ms a step). Results
//! do not depend on the choice: every thread count gives the same bits (tests/integration/determinism.rs),
//! so switching changes only the speed.
use std::sync::Arc;
use std::time::Duration;

use rayon::ThreadPool;

use crate::error::CoreError;

/// Steps per measured segment.
pub const SEGMENT: u64 = 64;
/// Segments of the active pool averaged for the comparison.
pub const WARM: usize = 4;
/// Segments per trial of the other pool.
pub const TRIAL: usize = 2;
/// Steps between trials after a switch (and at the start).
pub const EXPLORE_EVERY: u64 = 4096;
/// The longest interval between trials, reached after three trials lost in a row.
pub const EXPLORE_MAX: u64 = 8 * EXPLORE_EVERY;
/// A trial must beat the active pool's time per step by this fraction to take over.
pub const MARGIN: f64 = 0.05;

pub struct Threads {
    /// [full, single]; one entry when the full pool has one thread or adaptation is off.
    pools: Vec<Arc<ThreadPool>>,
    active: usize,
    /// Steps on the active pool since the last trial (starts at the interval, so the first
    /// trial comes as soon as WARM segments are measured).
    since_explore: u64,
    /// Steps between trials now: EXPLORE_EVERY, doubled by each trial lost, up to EXPLORE_MAX.
    explore_every: u64,
    /// Time per step of the active pool's last complete segments, s (newest last).
    recent: Vec<f64>,
    /// Time per step of the current trial's segments, s.
    trial: Vec<f64>,
    /// Steps and seconds of a segment still being assembled from pieces, per pool: a drive
    /// ended by a time target or by the caller's wall budget (100 ms between signal checks)
    /// hands over a short piece, and at ~2 ms a step every segment is cut that way.
    pending: [(u64, f64); 2],
    /// Steps run on each pool since the start (trials included).
    steps_run: [u64; 2],
}

/// A look for work that found none (with a `sched_yield`) and took longer than this means
/// another thread had this core meanwhile: the keep-awake job then ends.
pub(crate) const DESCHEDULED: Duration = Duration::from_micros(200);

/// Runs `work` on the current pool of two threads with the other worker kept awake until
/// it returns.
///
/// A step's passes are short (≈ 30-500 µs on the paper's channel) and separated by serial
/// work, and an idle rayon worker soon goes to sleep; waking it again (a futex, and in a VM
/// an interrupt to a halted virtual CPU) is paid at every pass. Here the other worker runs a
/// job that keeps taking pending work (`rayon::yield_now`) until `work` is done, so it is
/// already looking when the next pass starts (docs/performance.md, "The other worker kept
/// awake": the ghost-node fits and the packing, passes of 30-100 µs, gain most).
///
/// Why this cannot deadlock: the job is spawned before `work` pushes anything, so a thief
/// (which takes the oldest job first) takes it first, at the bottom of its stack, where
/// nothing waits on it; if the thread running `work` pops the job itself (in a join's wait),
/// the job returns at once instead of spinning until its own caller has finished. With more
/// than two threads a worker could also take a second such job in the middle of a stolen
/// piece of work that others wait on, so other pools run `work` as it is. Which worker runs
/// what never changes the results: each pass's output is fixed per particle.
///
/// On a shared core a worker that never sleeps loses what the scheduler gives a thread
/// that wakes from sleep (it runs first), so each time it is preempted holding a stolen
/// piece of a pass the pass waits a whole time slice: with a busy loop on one core, a job
/// that spins between looks makes a fixed two-thread pool 5× slower than one thread
/// (docs/performance.md, "Levers tried and not kept"). So each idle look yields the core
/// (`sched_yield`, ≈ 1 µs when nothing else wants it), and the job ends as soon as one look
/// took longer than `DESCHEDULED`; the rest of `work` runs as without it.
pub(crate) fn with_workers_awake<R: Send>(work: impl FnOnce() -> R + Send) -> R {
    awake_unless_slower_than(DESCHEDULED, work)
}

/// `with_workers_awake` with the idle look's limit as a parameter (tests set it out of
/// reach, so that the job ends only when `work` is done).
fn awake_unless_slower_than<R: Send>(limit: Duration, work: impl FnOnce() -> R + Send) -> R {
    let owner = rayon::current_thread_index();
    if rayon::current_num_threads() != 2 || owner.is_none() {
        return work();
    }
    let done = std::sync::atomic::AtomicBool::new(false);
    let done = &done;
    rayon::scope(|s| {
        s.spawn(move |_| {
            if rayon::current_thread_index() == owner {
                return;
            }
            while !done.load(std::sync::atomic::Ordering::Acquire) {
                let look = std::time::Instant::now();
                if rayon::yield_now() == Some(rayon::Yield::Executed) {
                    continue;
                }
                // Nothing to take: offer the core to anything else that wants it. On a
                // shared core the look then lasts a time slice, and the job ends.
                std::thread::yield_now();
                if look.elapsed() > limit {
                    return;
                }
            }
        });
        // Set on the way out even if `work` panics: the scope waits for the job before it
        // passes the panic on.
        struct Done<'a>(&'a std::sync::atomic::AtomicBool);
        impl Drop for Done<'_> {
            fn drop(&mut self) {
                self.0.store(true, std::sync::atomic::Ordering::Release);
            }
        }
        let _done = Done(done);
        work()
    })
}

fn build(n: usize) -> Result<Arc<ThreadPool>, CoreError> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build()
        .map(Arc::new)
        .map_err(|e| CoreError::config("numerics.threads", format!("cannot start {n} threads: {e}")))
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

impl Threads {
    pub fn new(threads: usize, adaptive: bool) -> Result<Self, CoreError> {
        let mut pools = vec![build(threads)?];
        if adaptive && threads > 1 {
            pools.push(build(1)?);
        }
        Ok(Threads { pools, active: 0, since_explore: EXPLORE_EVERY, explore_every: EXPLORE_EVERY, recent: Vec::new(), trial: Vec::new(), pending: [(0, 0.0); 2], steps_run: [0; 2] })
    }

    /// Threads of the full pool.
    pub fn threads(&self) -> usize {
        self.pools[0].current_num_threads()
    }

    /// Threads of the pool in use now.
    pub fn active_threads(&self) -> usize {
        self.pools[self.active].current_num_threads()
    }

    /// Steps run on the single-thread fallback since the start, trials included (0 without
    /// adaptation). On a quiet machine the trials only: ≈ 3 % of the first steps, ≈ 0.4 % once
    /// the interval has grown to EXPLORE_MAX; on a busy one most of the steps.
    pub fn fallback_steps(&self) -> u64 {
        self.steps_run[1] // only a second pool, the fallback, is ever recorded as index 1
    }

    pub fn active_pool(&self) -> Arc<ThreadPool> {
        self.pools[self.active].clone()
    }

    fn trial_due(&self) -> bool {
        self.pools.len() > 1
            && (!self.trial.is_empty()
                || (self.recent.len() >= WARM && self.since_explore >= self.explore_every))
    }

    /// The pool (index) and the number of steps of the next segment (what is left of it
    /// when a piece of it has run already).
    pub fn next_segment(&self) -> (usize, u64) {
        let index = if self.trial_due() { 1 - self.active } else { self.active };
        (index, SEGMENT - self.pending[index].0)
    }

    pub fn pool(&self, index: usize) -> Arc<ThreadPool> {
        self.pools[index].clone()
    }

    /// Records a segment: `steps` steps on pool `index` took `elapsed`. Short pieces (a
    /// segment ended at a target or a budget) add up: a measurement is taken when a pool
    /// has `SEGMENT` steps together, so a trial completes however the caller slices time.
    pub fn record(&mut self, index: usize, steps: u64, elapsed: Duration) {
        if steps == 0 {
            return;
        }
        self.steps_run[index] += steps;
        if index == self.active {
            self.since_explore += steps;
        }
        let pending = &mut self.pending[index];
        pending.0 += steps;
        pending.1 += elapsed.as_secs_f64();
        if pending.0 < SEGMENT {
            return;
        }
        let per_step = pending.1 / pending.0 as f64;
        *pending = (0, 0.0);
        if index == self.active {
            self.recent.push(per_step);
            if self.recent.len() > WARM {
                self.recent.remove(0);
            }
            return;
        }
        self.trial.push(per_step);
        if self.trial.len() < TRIAL {
            return;
        }
        let (t, r) = (mean(&self.trial), mean(&self.recent));
        if t < (1.0 - MARGIN) * r {
            self.active = index;
            self.recent = self.trial.clone();
            self.explore_every = EXPLORE_EVERY;
        } else {
            self.explore_every = (2 * self.explore_every).min(EXPLORE_MAX);
        }
        self.trial.clear();
        self.pending = [(0, 0.0); 2];
        self.since_explore = 0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn seg(s: f64) -> Duration {
        Duration::from_secs_f64(s * SEGMENT as f64)
    }

    #[test]
    fn switches_to_the_faster_pool_and_back() {
        let mut t = Threads::new(2, true).unwrap();
        for _ in 0..WARM {
            assert_eq!(t.next_segment().0, 0);
            t.record(0, SEGMENT, seg(2e-3)); // the full pool is slow (busy machine)
        }
        for _ in 0..TRIAL {
            assert_eq!(t.next_segment().0, 1);
            t.record(1, SEGMENT, seg(1e-3));
        }
        assert_eq!(t.active_threads(), 1);
        // the machine frees up: after EXPLORE_EVERY steps the full pool is tried and wins
        while t.next_segment().0 == 1 {
            t.record(1, SEGMENT, seg(1e-3));
        }
        for _ in 0..TRIAL {
            t.record(0, SEGMENT, seg(0.6e-3));
        }
        assert_eq!(t.active_threads(), 2);
    }

    #[test]
    fn keeps_the_active_pool_within_the_margin() {
        let mut t = Threads::new(2, true).unwrap();
        for _ in 0..WARM {
            t.record(0, SEGMENT, seg(1e-3));
        }
        for _ in 0..TRIAL {
            t.record(1, SEGMENT, seg(0.97e-3));
        }
        assert_eq!(t.active_threads(), 2);
        assert!(Threads::new(1, true).unwrap().next_segment().0 == 0);
        let mut off = Threads::new(2, false).unwrap();
        for _ in 0..10 {
            off.record(0, SEGMENT, seg(1.0));
            assert_eq!(off.next_segment().0, 0);
        }
    }

    /// Every piece cut short (a 2 ms step under the 100 ms budget between signal checks,
    /// so ≈ 50 steps a piece): the pieces still make up segments, the trial completes and
    /// the solver does not stay on the trial pool (a trial that never completes would be
    /// retried forever, and the run would step on one thread with the second idle).
    #[test]
    fn pieces_cut_short_make_up_segments() {
        let mut t = Threads::new(2, true).unwrap();
        let mut on_single = 0;
        let mut steps = 0;
        while steps < 20 * EXPLORE_EVERY {
            let (index, n) = t.next_segment();
            assert!(n >= 1 && n <= SEGMENT);
            let piece = n.min(50);
            // the full pool is twice as fast: 1 ms a step against 2 ms
            let per_step = if index == 0 { 1e-3 } else { 2e-3 };
            t.record(index, piece, Duration::from_secs_f64(per_step * piece as f64));
            if index == 1 {
                on_single += piece;
            }
            steps += piece;
        }
        assert_eq!(t.active_threads(), 2);
        assert!(t.fallback_steps() >= TRIAL as u64 * SEGMENT, "no trial ran");
        assert_eq!(t.fallback_steps(), on_single);
        // trials only: TRIAL segments per EXPLORE_EVERY steps at first (≈ 3 %), then fewer
        // as the interval doubles up to EXPLORE_MAX (≈ 0.4 %)
        let share = on_single as f64 / steps as f64;
        assert!(share < 0.02, "{share}");
        assert_eq!(t.explore_every, EXPLORE_MAX);
        // and the other way round: the single thread wins when the full pool is slow
        let mut t = Threads::new(2, true).unwrap();
        for _ in 0..200 {
            let (index, n) = t.next_segment();
            let piece = n.min(30);
            let per_step = if index == 0 { 3e-3 } else { 2e-3 };
            t.record(index, piece, Duration::from_secs_f64(per_step * piece as f64));
        }
        assert_eq!(t.active_threads(), 1);
    }

    /// A machine whose load does not change: the trials thin out to one per EXPLORE_MAX
    /// steps. When the load changes after that, the other pool takes over at the next trial,
    /// and the interval starts again from EXPLORE_EVERY.
    #[test]
    fn trials_thin_out_while_the_load_holds() {
        let mut t = Threads::new(2, true).unwrap();
        let mut per_step = [1e-3, 1.8e-3]; // quiet: the full pool is faster
        let run = |t: &mut Threads, steps: u64, per_step: [f64; 2]| {
            let mut done = 0;
            while done < steps {
                let (index, n) = t.next_segment();
                t.record(index, n, Duration::from_secs_f64(per_step[index] * n as f64));
                done += n;
            }
        };
        run(&mut t, 40 * EXPLORE_EVERY, per_step);
        assert_eq!((t.active_threads(), t.explore_every), (2, EXPLORE_MAX));
        let before = t.fallback_steps();
        run(&mut t, 10 * EXPLORE_MAX, per_step);
        let share = (t.fallback_steps() - before) as f64 / (10 * EXPLORE_MAX) as f64;
        assert!(share < 0.005, "{share}"); // TRIAL · SEGMENT / EXPLORE_MAX ≈ 0.4 %
        // another process takes a core: the full pool is now the slower one
        per_step = [2.5e-3, 1.8e-3];
        run(&mut t, EXPLORE_MAX + 4 * SEGMENT, per_step);
        assert_eq!(t.active_threads(), 1);
        // restarted from EXPLORE_EVERY at the switch (one more lost trial may have doubled it)
        assert!(t.explore_every <= 2 * EXPLORE_EVERY, "{}", t.explore_every);
    }

    /// Runs `f` on its own thread and fails if it has not finished within a minute (a
    /// deadlock in `with_workers_awake` would hang the test otherwise).
    fn within_a_minute<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> T {
        let (tx, rx) = std::sync::mpsc::channel();
        std::thread::spawn(move || tx.send(f()).unwrap());
        rx.recv_timeout(Duration::from_secs(60)).expect("with_workers_awake did not return")
    }

    #[test]
    fn passes_run_with_the_other_worker_awake() {
        use rayon::prelude::*;
        let (sums, helpers) = within_a_minute(|| {
            let pool = build(2).unwrap();
            pool.install(|| {
                let owner = rayon::current_thread_index();
                let helped = std::sync::atomic::AtomicUsize::new(0);
                let sums: Vec<u64> = with_workers_awake(|| {
                    (0..2000u64)
                        .map(|k| {
                            (0..4096u32)
                                .into_par_iter()
                                .with_max_len(64)
                                .map(|i| {
                                    if rayon::current_thread_index() != owner {
                                        helped.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                                    }
                                    i as u64 * k
                                })
                                .sum()
                        })
                        .collect()
                });
                (sums, helped.into_inner())
            })
        });
        for (k, s) in sums.iter().enumerate() {
            assert_eq!(*s, k as u64 * 4095 * 4096 / 2);
        }
        // Not guaranteed on a loaded machine, but 2000 passes with none taken by the other
        // worker would mean it never ran: print rather than fail.
        println!("items run by the other worker: {helpers} of {}", 2000 * 4096);
    }

    #[test]
    fn the_keep_awake_job_returns_at_once_on_the_thread_it_serves() {
        // Hold the other worker in a job of its own, so that the keep-awake job stays in this
        // thread's queue, then pop it here as a join's wait would: it must return instead of
        // waiting for `work` (this thread) to finish.
        let popped = within_a_minute(|| {
            let pool = build(2).unwrap();
            pool.install(|| {
                let (started_tx, started_rx) = std::sync::mpsc::channel();
                let (release_tx, release_rx) = std::sync::mpsc::channel::<()>();
                rayon::spawn(move || {
                    started_tx.send(()).unwrap();
                    release_rx.recv().unwrap();
                });
                started_rx.recv().unwrap();
                let popped = awake_unless_slower_than(Duration::MAX, rayon::yield_local);
                release_tx.send(()).unwrap();
                popped
            })
        });
        assert_eq!(popped, Some(rayon::Yield::Executed));
    }

    #[test]
    fn a_panic_in_the_work_is_passed_on_not_hung() {
        let caught = within_a_minute(|| {
            let pool = build(2).unwrap();
            pool.install(|| {
                std::panic::catch_unwind(|| {
                    awake_unless_slower_than(Duration::MAX, || {
                        // Let the other worker take the keep-awake job first.
                        let (tx, rx) = std::sync::mpsc::channel();
                        rayon::spawn(move || tx.send(()).unwrap());
                        rx.recv().unwrap();
                        std::thread::sleep(Duration::from_millis(20));
                        panic!("in the work")
                    })
                })
                .is_err()
            })
        });
        assert!(caught);
    }

    #[test]
    fn other_pool_sizes_run_the_work_as_it_is() {
        for n in [1, 3] {
            let pool = build(n).unwrap();
            assert_eq!(pool.install(|| with_workers_awake(|| 7)), 7);
        }
        assert_eq!(with_workers_awake(|| 8), 8); // outside any pool
    }
}
