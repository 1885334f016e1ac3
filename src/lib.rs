//! aerocap: a lockstep struct-of-arrays aerocapture engine.
//!
//! Data flow: scenario TOML -> [`scenario::Scenario`] (validated) -> [`setup`] (derived
//! guidance constants, the law) -> [`engine::RunConfig`] + [`engine::CaseSpec`]s ->
//! [`engine::run_batch`] (lane groups of `aerocap_kernels::F64v` kernels, `wide::f64x8` by
//! default, from `aerocap-kernels`, rayon over groups) -> [`engine::Summary`] per case (+ optional
//! trajectory) -> JSON / Parquet ([`output`]). See ARCHITECTURE.md.

pub mod aim;
pub mod budget;
pub mod campaign;
pub mod corridor;
pub mod data_files;
pub mod datasets;
pub mod engine;
pub mod files;
pub mod frames;
pub mod guidance;
pub mod orbit;
pub mod output;
pub mod plots;
pub mod rng;
pub mod scenario;
pub mod schema;
pub mod sensitivity;
pub mod setup;
pub mod simulate;
pub mod store;
pub mod study;
pub mod tune;

pub use aerocap_kernels as kernels;
