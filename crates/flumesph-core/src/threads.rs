//! Thread pools that hold up on a shared machine.
//!
//! A step is a chain of about ten fork-join passes of ~0.1 ms each. When another process
//! keeps one core busy, the worker that shares that core is descheduled for whole time
//! slices, and every pass waits for it at its join: measured on the paper's channel, 2
//! threads then ran 1.5-1.8× *slower* than 1 (1.4-1.6·10⁶ against 2.4·10⁶ particle-steps/s).
//!
//! So the solver keeps two pools, the full one and a single thread, and measures: it steps
//! in segments of `SEGMENT` steps on the active pool and keeps their mean time per step;
//! after the first `WARM` segments and then every `EXPLORE_EVERY` steps it runs `TRIAL`
//! segments on the other pool, which becomes active when it was at least `MARGIN` faster
//! per step. A trial costs about TRIAL·SEGMENT/EXPLORE_EVERY ≈ 3 % of the steps at worst
//! (when the trial pool is half as fast). Results do not depend on the choice: every thread
//! count gives the same bits (tests/properties.rs), so switching changes only the speed.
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
/// Steps between trials.
pub const EXPLORE_EVERY: u64 = 4096;
/// A trial must beat the active pool's time per step by this fraction to take over.
pub const MARGIN: f64 = 0.05;

pub struct Threads {
    /// [full, single]; one entry when the full pool has one thread or adaptation is off.
    pools: Vec<Arc<ThreadPool>>,
    active: usize,
    since_explore: u64,
    /// Time per step of the active pool's last complete segments, s (newest last).
    recent: Vec<f64>,
    /// Time per step of the current trial's segments, s.
    trial: Vec<f64>,
    explored: bool,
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
        Ok(Threads { pools, active: 0, since_explore: 0, recent: Vec::new(), trial: Vec::new(), explored: false })
    }

    /// Threads of the full pool.
    pub fn threads(&self) -> usize {
        self.pools[0].current_num_threads()
    }

    /// Threads of the pool in use now.
    pub fn active_threads(&self) -> usize {
        self.pools[self.active].current_num_threads()
    }

    pub fn active_pool(&self) -> Arc<ThreadPool> {
        self.pools[self.active].clone()
    }

    fn trial_due(&self) -> bool {
        self.pools.len() > 1
            && (!self.trial.is_empty()
                || (self.recent.len() >= WARM && (!self.explored || self.since_explore >= EXPLORE_EVERY)))
    }

    /// The pool (index) and the number of steps of the next segment.
    pub fn next_segment(&self) -> (usize, u64) {
        if self.trial_due() {
            (1 - self.active, SEGMENT)
        } else {
            (self.active, SEGMENT)
        }
    }

    pub fn pool(&self, index: usize) -> Arc<ThreadPool> {
        self.pools[index].clone()
    }

    /// Records a segment: `steps` steps on pool `index` took `elapsed`. Only complete
    /// segments count as measurements (a short one ended at a target or a budget).
    pub fn record(&mut self, index: usize, steps: u64, elapsed: Duration) {
        if steps == 0 {
            return;
        }
        let per_step = elapsed.as_secs_f64() / steps as f64;
        if index == self.active {
            self.since_explore += steps;
            if steps == SEGMENT {
                self.recent.push(per_step);
                if self.recent.len() > WARM {
                    self.recent.remove(0);
                }
            }
            return;
        }
        if steps < SEGMENT {
            return; // an interrupted trial segment: try again next time
        }
        self.trial.push(per_step);
        if self.trial.len() < TRIAL {
            return;
        }
        let (t, r) = (mean(&self.trial), mean(&self.recent));
        if t < (1.0 - MARGIN) * r {
            self.active = index;
            self.recent = self.trial.clone();
        }
        self.trial.clear();
        self.since_explore = 0;
        self.explored = true;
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
    fn keeps_the_active_pool_within_the_margin_and_ignores_short_segments() {
        let mut t = Threads::new(2, true).unwrap();
        for _ in 0..WARM {
            t.record(0, SEGMENT, seg(1e-3));
        }
        t.record(1, 3, seg(1e-6)); // short: not a measurement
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
}
