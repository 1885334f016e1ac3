//! PredGuid (thesis section 3.3, figures 3.2-3.14) as per-lane state machines.
//!
//! Each lane owns a [`PredGuidLane`]: initialization (desired plane from the entry state),
//! aerodynamic property estimation (density factor and L/D from the sensed acceleration),
//! energy management (Fuhry constant-altitude cruise), phase check, targeting with the
//! seven-case corrector, lateral control (bank reversals) and command incorporation.
//! Predictions are not run here: a lane returns a request and the engine flies every lane
//! that asked, together, in the shared SIMD predictor, then feeds each its result.
//!
//! Frames and units as in the engine: inertial km, km/s; banks in radians inside, signed
//! (positive = lift to the right of the relative velocity).

mod corrector;
mod derive;
mod energy;
mod lane;
mod params;

pub use corrector::{Corrector, Step};
pub use lane::{Phase, PredGuidLane};
pub use params::{thesis, PredGuidParams, RULES};

use super::entry::{LawContext, LawEntry, ReserveSide, ReserveSpec, Tunable};
use super::law::{GuidanceLaw, LaneGuidance, LaneStart};
use super::predictor::PredictorSettings;

/// `energy_management` as tune writes it (1 = cruise, 0 = none).
fn energy_word(v: f64) -> &'static str {
    if v > 0.5 {
        "cruise"
    } else {
        "none"
    }
}

/// What `aerocap tune` searches: the structure, the phase-check plan bank, the corridor.
const TUNABLE: &[Tunable] = &[
    Tunable {
        key: "energy_management",
        candidates: &[1.0, 0.0],
        words: Some(energy_word),
    },
    Tunable {
        key: "phase_check_bank_deg",
        candidates: &[30.0, 40.0, 50.0, 60.0, 70.0, 80.0, 90.0],
        words: None,
    },
];
use crate::scenario::ScenarioError;
use std::sync::Arc;

/// The registry entry.
pub const LAW: LawEntry = LawEntry {
    name: "predguid",
    defaults_toml: include_str!("../../../data/guidance/predguid.toml"),
    build,
    derive: derive::derive,
    tunable: TUNABLE,
    estimator_period_key: "command_period_s",
    reserve: Some(ReserveSpec {
        key: "phase_check_bank_deg",
        side: ReserveSide::LiftUp,
        alternative: Some(("energy_management", 0.0)),
        range_deg: (30.0, 90.0),
    }),
};

fn build(table: &toml::Table, ctx: &LawContext) -> Result<Arc<dyn GuidanceLaw>, ScenarioError> {
    Ok(Arc::new(PredGuid {
        params: Arc::new(PredGuidParams::from_table(table, ctx)?),
    }))
}

/// The law with its run-time constants.
#[derive(Debug, Clone)]
pub struct PredGuid {
    pub params: Arc<PredGuidParams>,
}

impl GuidanceLaw for PredGuid {
    fn name(&self) -> &'static str {
        "predguid"
    }
    fn pass_every_steps(&self) -> u64 {
        self.params.command_every_steps
    }
    fn refill_alignment_steps(&self) -> u64 {
        self.params.refill_alignment_steps()
    }
    fn predictor(&self) -> PredictorSettings {
        self.params.predictor
    }
    fn bank_limits_rad(&self) -> (f64, f64) {
        (self.params.bank_min_rad, self.params.bank_max_rad)
    }
    fn new_lane(&self, start: &LaneStart) -> Box<dyn LaneGuidance> {
        Box::new(PredGuidLane::new(Arc::clone(&self.params), start))
    }
}
