//! The lockstep struct-of-arrays engine.
//!
//! A batch of cases is cut into chunks; each chunk is flown by several lane groups of
//! `kernels::LANES` SIMD lanes (8 in the default build; `sim.lanes_per_group` of them used)
//! stepped in lockstep, each lane refilled with the next pending case as soon as its case
//! ends, so lanes stay busy in large batches. Closed loop, the prediction requests of every
//! lane of a chunk fly densely packed in the shared predictor. rayon spreads chunks over
//! cores. Every lane's arithmetic is independent of its neighbours, so a case's result is
//! bit-identical alone, in any slot, in any batch and with any thread count. A single
//! trajectory is a batch of one: there is no second engine.

mod adaptive;
mod batch;
mod case;
mod chunk;
mod config;
mod diagnostics;
mod events;
mod gauss_markov;
mod group;
mod lanes;
mod limit;
mod navigation;
mod pass;
mod record;
mod summary;

pub use batch::{resolve_threads, run_batch, run_batch_observed, run_batch_with_stats, BatchStats};
pub use case::{BankProgram, CaseSpec, DensityStep, GaussMarkov, NavigationErrors};
pub use chunk::GROUPS_PER_CHUNK;
pub use config::{AdaptiveTruth, Coast, RunConfig, TargetPlane, TruthIntegrator, G0_M_S2};
pub use diagnostics::{CaseDiagnostics, FailureSignature};
pub use limit::{measure_step_cost, stepping_alone_cases_per_s, PredictorKernel, StepCost};
pub use record::{RowSink, SinkError, SinkHandle, Trajectory, TrajectoryRow, STREAM_ROWS};
pub use summary::{LaneStatus, Outcome, Summary};

/// What the engine returns for one case.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseOutput {
    pub summary: Summary,
    pub trajectory: Option<Trajectory>,
}
