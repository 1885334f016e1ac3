//! The lockstep struct-of-arrays engine.
//!
//! A batch of cases is cut into chunks; each chunk is flown by one lane group of four SIMD
//! lanes (`sim.lanes_per_group` of them used) that refills a lane with the next pending case
//! as soon as its case ends, so lanes stay busy in large batches. rayon spreads chunks over
//! cores. Every lane's arithmetic is independent of its neighbours, so a case's result is
//! bit-identical alone, in any slot, in any batch and with any thread count. A single
//! trajectory is a batch of one: there is no second engine.

mod batch;
mod case;
mod config;
mod events;
mod group;
mod record;
mod summary;

pub use batch::{run_batch, run_batch_with_stats, BatchStats};
pub use case::{BankProgram, CaseSpec, GaussMarkov};
pub use config::{RunConfig, RunConfigError, G0_M_S2};
pub use record::{Trajectory, TrajectoryRow};
pub use summary::{LaneStatus, Outcome, Summary};

/// What the engine returns for one case.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseOutput {
    pub summary: Summary,
    pub trajectory: Option<Trajectory>,
}
