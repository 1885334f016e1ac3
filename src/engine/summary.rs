//! Per-case summary and the outcome classes (thesis section 4.4, in its order).

use super::config::RunConfig;
use crate::orbit::{post_capture_dv, Elements};
use aerocap_kernels::DensityModel;
use glam::DVec3;
use serde::Serialize;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, PartialOrd, Ord)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    TargetMatch,
    TargetMiss,
    Crash,
    StructureFailure,
    MaxHeatFlux,
    Burnout,
    /// The lane went non-finite (numerical failure); see `failure_reason`.
    Failed,
    /// Still inside the atmosphere at `sim.max_time_s`: not captured, no orbit, no delta-V.
    TimeLimit,
}

impl Outcome {
    pub fn as_str(self) -> &'static str {
        match self {
            Outcome::TargetMatch => "target_match",
            Outcome::TargetMiss => "target_miss",
            Outcome::Crash => "crash",
            Outcome::StructureFailure => "structure_failure",
            Outcome::MaxHeatFlux => "max_heat_flux",
            Outcome::Burnout => "burnout",
            Outcome::Failed => "failed",
            Outcome::TimeLimit => "time_limit",
        }
    }
    pub const ALL: [Outcome; 8] = [
        Outcome::TargetMatch,
        Outcome::TargetMiss,
        Outcome::Crash,
        Outcome::StructureFailure,
        Outcome::MaxHeatFlux,
        Outcome::Burnout,
        Outcome::Failed,
        Outcome::TimeLimit,
    ];
}

/// How a lane's integration ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LaneStatus {
    /// Climbed through the atmospheric interface (event located inside the step).
    Exited,
    /// Reached altitude 0 (event located inside the step).
    Crashed,
    /// Reached sim.max_time_s without another event.
    TimeLimit,
    /// Went non-finite.
    Failed,
}

impl LaneStatus {
    pub fn as_str(self) -> &'static str {
        match self {
            LaneStatus::Exited => "exited",
            LaneStatus::Crashed => "crashed",
            LaneStatus::TimeLimit => "time_limit",
            LaneStatus::Failed => "failed",
        }
    }
}

/// One case's result. Optional values are `null` in JSON where they do not exist
/// (no exit, hyperbolic orbit, crash).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    pub outcome: Outcome,
    pub captured: bool,
    pub apoapsis_altitude_km: Option<f64>,
    pub periapsis_altitude_km: Option<f64>,
    pub inclination_deg: Option<f64>,
    pub exit_time_s: Option<f64>,
    /// From entry to the first apoapsis after exit (Kepler coast).
    pub time_to_apoapsis_s: Option<f64>,
    pub min_altitude_km: f64,
    pub peak_g_load: f64,
    pub peak_heat_flux_w_cm2: f64,
    pub heat_load_kj_cm2: f64,
    pub peak_dynamic_pressure_kpa: f64,
    pub dv_periapsis_raise_m_s: Option<f64>,
    pub dv_apoapsis_correction_m_s: Option<f64>,
    pub dv_plane_change_m_s: Option<f64>,
    pub dv_total_m_s: Option<f64>,
    /// PredGuid: energy management -> targeting switch time.
    pub phase_change_time_s: Option<f64>,
    pub bank_reversals: u32,
    pub guidance_predictions: u64,
    pub predictor_steps: u64,
    pub status: LaneStatus,
    pub failure_reason: Option<String>,
    pub final_time_s: f64,
    pub steps: u64,
    /// Inertial state where integration ended (exit, crash or time limit), km and km/s.
    pub final_position_km: [f64; 3],
    pub final_velocity_km_s: [f64; 3],
}

/// What the group hands over when a lane ends.
pub(crate) struct LaneEnd {
    pub status: LaneStatus,
    pub failure_reason: Option<String>,
    pub t_s: f64,
    pub r: [f64; 3],
    pub v: [f64; 3],
    pub heat_load_j_cm2: f64,
    pub min_altitude_km: f64,
    pub peak_g_load: f64,
    pub peak_heat_flux_w_cm2: f64,
    pub peak_dynamic_pressure_pa: f64,
    pub steps: u64,
    pub phase_change_time_s: Option<f64>,
    pub bank_reversals: u32,
    pub guidance_predictions: u64,
    pub predictor_steps: u64,
}

pub(crate) fn summarize(cfg: &RunConfig, end: LaneEnd) -> Summary {
    let mu = cfg.planet.mu_km3_s2;
    let radius = cfg.planet.radius_km;
    let heat_load_kj_cm2 = end.heat_load_j_cm2 * 1e-3;
    let mut s = Summary {
        outcome: Outcome::Failed,
        captured: false,
        apoapsis_altitude_km: None,
        periapsis_altitude_km: None,
        inclination_deg: None,
        exit_time_s: None,
        time_to_apoapsis_s: None,
        min_altitude_km: end.min_altitude_km,
        peak_g_load: end.peak_g_load,
        peak_heat_flux_w_cm2: end.peak_heat_flux_w_cm2,
        heat_load_kj_cm2,
        peak_dynamic_pressure_kpa: end.peak_dynamic_pressure_pa * 1e-3,
        dv_periapsis_raise_m_s: None,
        dv_apoapsis_correction_m_s: None,
        dv_plane_change_m_s: None,
        dv_total_m_s: None,
        phase_change_time_s: end.phase_change_time_s,
        bank_reversals: end.bank_reversals,
        guidance_predictions: end.guidance_predictions,
        predictor_steps: end.predictor_steps,
        status: end.status,
        failure_reason: end.failure_reason,
        final_time_s: end.t_s,
        steps: end.steps,
        final_position_km: end.r,
        final_velocity_km_s: end.v,
    };
    match end.status {
        LaneStatus::Failed => return s,
        LaneStatus::Crashed => {
            s.outcome = Outcome::Crash;
            return s;
        }
        LaneStatus::Exited => s.exit_time_s = Some(end.t_s),
        LaneStatus::TimeLimit => {
            // Inside the atmosphere the osculating orbit is not the one the vehicle gets.
            let altitude_km = DVec3::from(end.r).length() - radius;
            if cfg.atmosphere_enabled && altitude_km < cfg.atmosphere.interface_altitude_km() {
                s.outcome = Outcome::TimeLimit;
                return s;
            }
        }
    }
    let el = Elements::from_rv(mu, DVec3::from(end.r), DVec3::from(end.v));
    let inc_deg = el.inclination_rad.to_degrees();
    s.inclination_deg = Some(inc_deg);
    s.periapsis_altitude_km = Some(el.periapsis_radius_km - radius);
    s.captured = el.is_elliptic();
    if let Some(ra) = el.apoapsis_radius_km {
        s.apoapsis_altitude_km = Some(ra - radius);
        s.time_to_apoapsis_s = el.time_to_apoapsis_s().map(|dt| end.t_s + dt);
        let wedge = (inc_deg - cfg.target_inclination_deg).abs().to_radians();
        let dv = post_capture_dv(
            mu,
            el.periapsis_radius_km,
            ra,
            radius + cfg.target_periapsis_altitude_km,
            radius + cfg.target_apoapsis_altitude_km,
            wedge,
        );
        s.dv_periapsis_raise_m_s = Some(dv.periapsis_raise_km_s * 1e3);
        s.dv_apoapsis_correction_m_s = Some(dv.apoapsis_correction_km_s * 1e3);
        s.dv_plane_change_m_s = Some(dv.plane_change_km_s * 1e3);
        s.dv_total_m_s = Some(dv.total_km_s * 1e3);
    }
    s.outcome = if s.peak_g_load >= cfg.max_g_load {
        Outcome::StructureFailure
    } else if s.peak_heat_flux_w_cm2 >= cfg.max_heat_flux_w_cm2 {
        Outcome::MaxHeatFlux
    } else if heat_load_kj_cm2 >= cfg.max_heat_load_kj_cm2 {
        Outcome::Burnout
    } else if s
        .apoapsis_altitude_km
        .is_some_and(|a| (a - cfg.target_apoapsis_altitude_km).abs() <= cfg.apoapsis_tolerance_km)
    {
        Outcome::TargetMatch
    } else {
        Outcome::TargetMiss
    };
    s
}
