//! Monte Carlo dispersion campaigns (and case tables) on the lockstep engine.
//!
//! Every case draws from streams derived from (seed, case_id, parameter) alone
//! ([`crate::rng`]), so a case can be re-run by itself, shards compose, and resumed runs
//! continue exactly. Cases run in parts; each part is written atomically with a sidecar
//! (case range, content hash) that `--resume` checks; the directory holds a manifest (the
//! campaign's identity) and a lock (one writer). At the end the parts are published, one row
//! group each, into `DIR/cases.parquet`, with ids checked unique and complete, and the
//! statistics into `DIR/summary.json`. `merge` combines shard directories into the dataset
//! of the one-machine run.

pub mod columns;
mod compare;
pub mod confidence;
mod draw;
mod error;
mod memory;
mod merge;
mod plot_data;
pub mod publish;
mod report;
mod run;
mod runner;
pub mod sampling;
pub mod stats;
mod table;

pub use compare::{compare, table_markdown, CompareReport, LawResult, Paired};
pub use draw::{draw_case, sampler_of, Drawn};
pub use error::CampaignError;
pub use memory::MemoryCampaign;
pub use merge::{merge, MergeReport};
pub use run::{campaign_metadata, identity, run, McOptions};
pub use runner::{
    run_campaign, CampaignOptions, CampaignReport, CaseSource, HistorySelection, Shard,
    OUTPUT_FILES,
};
pub use stats::{
    percentile, MatchWarning, McStats, Percentiles, Quantiles, StatRow, StatsAccumulator,
    LOW_MATCH_RATE,
};
pub use table::{run_table, TableOptions};
