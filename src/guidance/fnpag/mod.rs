//! FNPAG, the fully numerical predictor-corrector aerocapture guidance of Lu, Cerimele,
//! Tigges & Matz ("Optimal Aerocapture Guidance", JGCD 38(4), 2015), as applied to Mars by
//! Matz et al. (NTRS 20160014583): the bang-bang structure of the minimum-delta-V solution
//! (sigma0 near lift up, then sigma_d near lift down) with the switching time and then
//! sigma_d solved every cycle by numerical predictions. Per-lane state machines
//! ([`FnpagLane`]); predictions run in the shared SIMD predictor.
//!
//! Frames and units as in the engine; banks in radians inside, signed.

mod derive;
mod lane;
mod params;
pub mod solve;

pub use lane::{FnpagLane, Phase};
pub use params::{FnpagParams, LateralMode, RULES};

use super::entry::{LawContext, LawEntry, ReserveSide, ReserveSpec, Tunable};
use super::law::{GuidanceLaw, LaneGuidance, LaneStart};
use super::predictor::PredictorSettings;

/// What `aerocap tune` searches: the plan's two banks.
const TUNABLE: &[Tunable] = &[
    Tunable {
        key: "sigma_d_deg",
        candidates: &[90.0, 100.0, 110.0, 120.0, 130.0, 140.0, 150.0, 160.0],
        words: None,
    },
    Tunable {
        key: "sigma0_deg",
        candidates: &[0.0, 15.0, 30.0],
        words: None,
    },
];
use crate::scenario::ScenarioError;
use std::sync::Arc;

/// The registry entry.
pub const LAW: LawEntry = LawEntry {
    name: "fnpag",
    defaults_toml: include_str!("../../../data/guidance/fnpag.toml"),
    build,
    derive: derive::derive,
    tunable: TUNABLE,
    estimator_period_key: "guidance_period_s",
    reserve: Some(ReserveSpec {
        key: "sigma_d_deg",
        side: ReserveSide::LiftDown,
        alternative: None,
        range_deg: (90.0, 180.0),
    }),
};

fn build(table: &toml::Table, ctx: &LawContext) -> Result<Arc<dyn GuidanceLaw>, ScenarioError> {
    Ok(Arc::new(Fnpag {
        params: Arc::new(FnpagParams::from_table(table, ctx)?),
    }))
}

/// The law with its run-time constants.
#[derive(Debug, Clone)]
pub struct Fnpag {
    pub params: Arc<FnpagParams>,
}

impl GuidanceLaw for Fnpag {
    fn name(&self) -> &'static str {
        "fnpag"
    }
    fn pass_every_steps(&self) -> u64 {
        self.params.every_steps
    }
    fn refill_alignment_steps(&self) -> u64 {
        self.params.every_steps
    }
    fn predictor(&self) -> PredictorSettings {
        self.params.predictor
    }
    fn bank_limits_rad(&self) -> (f64, f64) {
        (self.params.bank_min_rad, self.params.bank_max_rad)
    }
    fn new_lane(&self, start: &LaneStart) -> Box<dyn LaneGuidance> {
        Box::new(FnpagLane::new(Arc::clone(&self.params), start))
    }
}
