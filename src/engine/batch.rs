//! Batches over threads: chunks of cases, a few lane groups per chunk, rayon over chunks.

use super::case::CaseSpec;
use super::chunk::run_chunk;
use super::config::RunConfig;
use super::group::GroupCounters;
use super::CaseOutput;
use rayon::prelude::*;
use std::sync::atomic::AtomicU64;
use std::time::Instant;

/// Cases per chunk job (flown by `GROUPS_PER_CHUNK` lane groups), at most. Any value gives
/// the same bits (lanes are independent); this one keeps every lane busy through most of
/// the chunk. Smaller batches get smaller chunks, at least 4 per thread, so that every core
/// has work.
pub const CASES_PER_CHUNK: usize = 512;
const MIN_CASES_PER_CHUNK: usize = 16;

fn chunk_size(cases: usize, threads: usize) -> usize {
    (cases / (4 * threads.max(1))).clamp(MIN_CASES_PER_CHUNK, CASES_PER_CHUNK)
}

#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct BatchStats {
    pub cases: usize,
    pub threads: usize,
    pub wall_s: f64,
    pub group_steps: u64,
    pub lane_steps: u64,
    pub group_derivative_evals: u64,
    pub predictor_group_steps: u64,
    pub predictor_lane_steps: u64,
    pub idle_lane_steps: u64,
    pub lanes_per_group: usize,
}

impl BatchStats {
    pub fn cases_per_s(&self) -> f64 {
        self.cases as f64 / self.wall_s
    }
    /// Fraction of lane slots doing useful work (1 = every group step advanced 4 cases).
    pub fn lane_utilization(&self) -> f64 {
        self.lane_steps as f64 / (self.group_steps as f64 * aerocap_kernels::LANES as f64)
    }
    /// The same for the predictor's steps.
    pub fn predictor_utilization(&self) -> f64 {
        self.predictor_lane_steps as f64
            / (self.predictor_group_steps as f64 * aerocap_kernels::LANES as f64)
    }
}

pub fn resolve_threads(requested: usize) -> usize {
    if requested > 0 {
        requested
    } else {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    }
}

pub fn run_batch(cfg: &RunConfig, cases: &[CaseSpec]) -> Vec<CaseOutput> {
    run_batch_with_stats(cfg, cases).0
}

pub fn run_batch_with_stats(cfg: &RunConfig, cases: &[CaseSpec]) -> (Vec<CaseOutput>, BatchStats) {
    run_batch_observed(cfg, cases, None)
}

/// As [`run_batch_with_stats`], adding 1 to `done` as each case ends (progress reports).
pub fn run_batch_observed(
    cfg: &RunConfig,
    cases: &[CaseSpec],
    done: Option<&AtomicU64>,
) -> (Vec<CaseOutput>, BatchStats) {
    let threads = resolve_threads(cfg.threads);
    let start = Instant::now();
    let work = || {
        cases
            .par_chunks(chunk_size(cases.len(), threads))
            .map(|chunk| {
                let mut c = GroupCounters::default();
                let out = run_chunk(cfg, chunk, &mut c, done);
                (out, c)
            })
            .collect::<Vec<_>>()
    };
    let parts = match rayon::ThreadPoolBuilder::new().num_threads(threads).build() {
        Ok(pool) => pool.install(work),
        Err(_) => work(),
    };
    let mut counters = GroupCounters::default();
    let mut outputs = Vec::with_capacity(cases.len());
    for (out, c) in parts {
        counters.add(&c);
        outputs.extend(out);
    }
    let stats = BatchStats {
        cases: cases.len(),
        threads,
        wall_s: start.elapsed().as_secs_f64(),
        group_steps: counters.group_steps,
        lane_steps: counters.lane_steps,
        group_derivative_evals: counters.group_derivative_evals,
        predictor_group_steps: counters.predictor_group_steps,
        predictor_lane_steps: counters.predictor_lane_steps,
        idle_lane_steps: counters.idle_lane_steps,
        lanes_per_group: cfg.lanes_per_group,
    };
    (outputs, stats)
}
