//! The shared SIMD predictor (thesis 3.3.10-3.3.11, figures 3.11-3.12; Lu et al. 2015's
//! numerical predictor): fly a lane's current state forward along a bank profile with the
//! guidance's own model (nominal atmosphere x the estimated density factor, estimated L/D,
//! nominal ballistic coefficient), RK4 with the truth's kernels, until
//! - atmospheric exit (climbing above the interface): the orbit is carried to its first
//!   apoapsis by the run's coast ([`aerocap_kernels::coast`] under the zonal field, or the
//!   exit state's two-body orbit); apoapsis +inf if hyperbolic;
//! - capture, apoapsis -inf: descending through the law's floor altitude (0: the surface;
//!   a few km above it on Mars, where no descending prediction comes back out), or inertial
//!   energy below -mu / r_interface (the vehicle can never climb back to the interface: drag
//!   only removes energy), or the prediction outlasting `max_time_s`.
//!
//! The bank follows the profile through the actuator model ([`aerocap_kernels::actuator`]),
//! so a prediction carries the rate-limited reversal its law is about to command (held at
//! its mid-step bank with the step capped, or, in the adaptive predictor under a rate limit
//! alone, flown exactly: the bank at each stage's time, the step cut where the slew ends). A
//! step that would cross a profile switch is shortened to end on it, so the apoapsis is a
//! continuous function of the switch time.
//!
//! [`serve`] packs requests from any number of lanes into full SIMD vectors: a vector slot
//! that finishes is refilled at once from the queue (or with the follow-up its lane asks for).
//! A prediction's result depends on its own inputs only, whatever it shares a vector with.

mod lanes;
mod request;
mod serve;
mod step;
mod table;
mod tiers;

pub use request::{
    BankProfile, Job, PredictedEnd, Prediction, PredictionRequest, PredictorCounters, VehicleModel,
};
pub use serve::{predict_all, serve};
pub use table::{
    Adaptive, PredictorFallbacks, PredictorSettings, PredictorTable,
    POSITION_PER_VELOCITY_TOLERANCE_S, PREDICTOR_RULES,
};
pub use tiers::{StepRule, StepTiers, MAX_STEP_TIERS, MIN_STEP_FRACTION};
