//! Guidance. Open-loop bank programs live in `engine::BankProgram`; closed-loop laws plug in
//! through the interface of [`law`] and are listed in [`registry`]:
//! - [`predguid`]: the thesis's numerical predictor-corrector (section 3.3);
//! - [`fnpag`]: Lu et al.'s fully numerical predictor-corrector aerocapture guidance (2015).
//!
//! Every law shares the [`predictor`] (the engine packs all lanes' requests into its SIMD
//! vectors) and may use the [`common`] estimator and lateral logic. `src/engine/` names no law.

pub mod common;
pub mod derived;
pub mod entry;
pub mod fnpag;
pub mod law;
pub mod predguid;
pub mod predictor;
pub mod registry;
pub mod similarity;

pub use law::{
    BankCommand, GuidanceLaw, LaneGuidance, LaneStart, LawCounters, Nav, Request, Telemetry, Via,
};
