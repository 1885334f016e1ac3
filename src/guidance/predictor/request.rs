//! What a prediction is asked (state, bank profile, vehicle model) and what it answers.

use aerocap_kernels::actuator::Via;

/// The vehicle and atmosphere a prediction flies (the guidance's model, not the truth).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VehicleModel {
    /// Nominal model density x this factor...
    pub density_scale: f64,
    /// ... x exp(this x altitude), 1/km (0: the factor is the same at every altitude).
    pub density_gradient_per_km: f64,
    pub lift_to_drag: f64,
    pub ballistic_coefficient_kg_m2: f64,
}

/// A bank profile: `first_rad` until `switch_after_s` after the prediction starts, then
/// `second_rad` (constant: `switch_after_s` = inf). Signed banks, rad.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BankProfile {
    pub first_rad: f64,
    pub switch_after_s: f64,
    pub second_rad: f64,
    /// The way the actuator moves to each bank of the profile.
    pub via: Via,
}

impl BankProfile {
    pub fn constant(bank_rad: f64) -> BankProfile {
        BankProfile {
            first_rad: bank_rad,
            switch_after_s: f64::INFINITY,
            second_rad: bank_rad,
            via: Via::Shorter,
        }
    }
    pub fn two_phase(first_rad: f64, switch_after_s: f64, second_rad: f64) -> BankProfile {
        BankProfile {
            first_rad,
            switch_after_s,
            second_rad,
            via: Via::Shorter,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PredictionRequest {
    pub profile: BankProfile,
    pub model: VehicleModel,
}

/// Where a prediction starts: the lane's state and its actuator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Job {
    /// Time since entry at the start (time-dependent atmospheres).
    pub t_s: f64,
    pub r_km: [f64; 3],
    pub v_km_s: [f64; 3],
    pub bank_rad: f64,
    pub bank_rate_rad_s: f64,
    pub request: PredictionRequest,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PredictedEnd {
    Exited,
    Crashed,
    /// Energy below the interface's escape-to-interface level: can never exit.
    Trapped,
    TimeLimit,
}

/// What a prediction found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Prediction {
    pub end: PredictedEnd,
    /// Altitude of the first apoapsis after exit, km: +inf hyperbolic, -inf when it never
    /// exits.
    pub apoapsis_altitude_km: f64,
    /// Periapsis altitude of the orbit at that apoapsis (at exit if hyperbolic), km (NaN
    /// when it never exits).
    pub periapsis_altitude_km: f64,
    /// Unit angular momentum there (zero when it never exits).
    pub orbit_normal: [f64; 3],
    /// Time from the prediction's start to its end, s.
    pub duration_s: f64,
    pub steps: u64,
}

/// Vector-step counters.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PredictorCounters {
    /// Vector RK4 steps (each advances every slot).
    pub group_steps: u64,
    /// Sum over slots of the steps taken while predicting.
    pub lane_steps: u64,
}
