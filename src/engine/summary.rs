//! Per-case summary and the outcome classes (thesis section 4.4, in its order).

use super::config::RunConfig;
use super::diagnostics::{CaseDiagnostics, FailureSignature};
use crate::orbit::{post_capture_dv, Elements};
use aerocap_kernels::{coast, DensityModel, LANES, V3};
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
    /// From entry to the first apoapsis after exit (the run's coast, `sim.coast`).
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
    /// Guidance and density-perturbation diagnostics (null where they do not apply).
    #[serde(flatten)]
    pub diagnostics: CaseDiagnostics,
    /// Why a case is not a target match, from its outcome and diagnostics (None: a match).
    pub failure_signature: Option<FailureSignature>,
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
    /// The first atmospheric exit (time, inertial state), also when the flight went on.
    pub exit: Option<ExitState>,
    /// Unit normal of the target plane for this case.
    pub target_normal: DVec3,
    pub diagnostics: CaseDiagnostics,
}

/// A located atmospheric exit.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ExitState {
    pub t_s: f64,
    pub r: DVec3,
    pub v: DVec3,
}

/// The orbit after exit, at its first apoapsis.
struct CaptureOrbit {
    captured: bool,
    apoapsis_radius_km: Option<f64>,
    /// Osculating periapsis at the apoapsis (at exit when not captured).
    periapsis_radius_km: f64,
    normal: DVec3,
    inclination_deg: f64,
    /// From the state the coast starts from.
    coast_time_s: Option<f64>,
}

/// The orbits after exit of `states` (r, v) by the run's coast (`sim.coast`): the osculating
/// orbit of a state that is not elliptic or under a two-body coast, else the zonal coast to
/// the first apoapsis, flown a vector of states at a time (a coast depends only on its own
/// state: the same bits whatever shares its vector).
fn capture_orbits(cfg: &RunConfig, states: &[(DVec3, DVec3)]) -> Vec<CaptureOrbit> {
    let mu = cfg.planet.mu_km3_s2;
    let osculating = |el: &Elements, dt: Option<f64>| CaptureOrbit {
        captured: el.is_elliptic(),
        apoapsis_radius_km: el.apoapsis_radius_km,
        periapsis_radius_km: el.periapsis_radius_km,
        normal: el.h.normalize_or_zero(),
        inclination_deg: el.inclination_rad.to_degrees(),
        coast_time_s: dt,
    };
    let mut orbits: Vec<Option<CaptureOrbit>> = Vec::with_capacity(states.len());
    let mut zonal = Vec::new();
    for (i, &(r, v)) in states.iter().enumerate() {
        let at_exit = Elements::from_rv(mu, r, v);
        if !at_exit.is_elliptic() || cfg.coast == super::config::Coast::TwoBody {
            orbits.push(Some(osculating(&at_exit, at_exit.time_to_apoapsis_s())));
        } else {
            orbits.push(None);
            zonal.push(i);
        }
    }
    for batch in zonal.chunks(LANES) {
        // Unused lanes repeat the batch's last state.
        let at = |k: usize| states[batch[k.min(batch.len() - 1)]];
        let r = V3::from_lanes(std::array::from_fn(|k| at(k).0.to_array()));
        let v = V3::from_lanes(std::array::from_fn(|k| at(k).1.to_array()));
        let apo = coast::to_apoapsis(&cfg.planet, r, v, coast::COAST_STEPS);
        for (k, &i) in batch.iter().enumerate() {
            let (ra, dt) = (apo.radius_km.to_array()[k], apo.dt_s.to_array()[k]);
            let there =
                Elements::from_rv(mu, DVec3::from(apo.r.lane(k)), DVec3::from(apo.v.lane(k)));
            orbits[i] = Some(CaptureOrbit {
                apoapsis_radius_km: Some(ra),
                // At r.v = 0 the osculating orbit has its apsides at r: the other one is the
                // periapsis.
                periapsis_radius_km: there.periapsis_radius_km.min(ra),
                ..osculating(&there, Some(dt))
            });
        }
    }
    orbits
        .into_iter()
        .map(|o| o.expect("every state has its orbit"))
        .collect()
}

/// The summaries of lane ends (their zonal coasts flown together, [`capture_orbits`]).
pub(crate) fn summarize_all(cfg: &RunConfig, ends: Vec<LaneEnd>) -> Vec<Summary> {
    let sources: Vec<Result<ExitState, Outcome>> =
        ends.iter().map(|e| orbit_source(cfg, e)).collect();
    let states: Vec<(DVec3, DVec3)> = sources
        .iter()
        .filter_map(|s| s.as_ref().ok().map(|f| (f.r, f.v)))
        .collect();
    let mut orbits = capture_orbits(cfg, &states).into_iter();
    ends.into_iter()
        .zip(sources)
        .map(|(end, source)| {
            let target_normal = end.target_normal;
            let mut s = unclassified(end);
            match source {
                Err(outcome) => s.outcome = outcome,
                Ok(from) => {
                    let orbit = orbits.next().expect("an orbit per exit state");
                    add_orbit(cfg, &mut s, &from, &orbit, target_normal);
                    s.outcome = outcome(cfg, &s);
                }
            }
            s.failure_signature = FailureSignature::of(&s, cfg.target_apoapsis_altitude_km);
            s
        })
        .collect()
}

/// The state the orbit is read from: the first exit when the flight went on after it
/// (stop_at_exit false), the end state in vacuum runs; or the outcome of a lane that has no
/// orbit (failed, crashed, inside the atmosphere at the time limit).
fn orbit_source(cfg: &RunConfig, end: &LaneEnd) -> Result<ExitState, Outcome> {
    match end.status {
        LaneStatus::Failed => Err(Outcome::Failed),
        LaneStatus::Crashed => Err(Outcome::Crash),
        LaneStatus::Exited | LaneStatus::TimeLimit => {
            // Inside the atmosphere at the time limit: not the orbit the vehicle gets.
            let altitude_km = DVec3::from(end.r).length() - cfg.planet.radius_km;
            let inside = altitude_km < cfg.atmosphere.interface_altitude_km();
            if end.status == LaneStatus::TimeLimit && cfg.atmosphere_enabled && inside {
                return Err(Outcome::TimeLimit);
            }
            Ok(end.exit.unwrap_or(ExitState {
                t_s: end.t_s,
                r: DVec3::from(end.r),
                v: DVec3::from(end.v),
            }))
        }
    }
}

/// The summary of a lane's end before its orbit and outcome (outcome Failed).
fn unclassified(end: LaneEnd) -> Summary {
    Summary {
        outcome: Outcome::Failed,
        captured: false,
        apoapsis_altitude_km: None,
        periapsis_altitude_km: None,
        inclination_deg: None,
        exit_time_s: end.exit.map(|e| e.t_s),
        time_to_apoapsis_s: None,
        min_altitude_km: end.min_altitude_km,
        peak_g_load: end.peak_g_load,
        peak_heat_flux_w_cm2: end.peak_heat_flux_w_cm2,
        heat_load_kj_cm2: end.heat_load_j_cm2 * 1e-3,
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
        diagnostics: end.diagnostics,
        failure_signature: None,
    }
}

/// The orbit after the pass from `from` and its post-capture delta-V to the target.
fn add_orbit(
    cfg: &RunConfig,
    s: &mut Summary,
    from: &ExitState,
    orbit: &CaptureOrbit,
    target_normal: DVec3,
) {
    let radius = cfg.planet.radius_km;
    s.inclination_deg = Some(orbit.inclination_deg);
    s.periapsis_altitude_km = Some(orbit.periapsis_radius_km - radius);
    s.captured = orbit.captured;
    let Some(ra) = orbit.apoapsis_radius_km else {
        return;
    };
    s.apoapsis_altitude_km = Some(ra - radius);
    s.time_to_apoapsis_s = orbit.coast_time_s.map(|dt| from.t_s + dt);
    // Thesis eq. 4.7: the wedge between the final orbit normal and the target plane's.
    let wedge = orbit.normal.dot(target_normal).clamp(-1.0, 1.0).acos();
    let dv = post_capture_dv(
        cfg.planet.mu_km3_s2,
        orbit.periapsis_radius_km,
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

/// The outcome of a pass that left the atmosphere: the limits first, then the target band.
fn outcome(cfg: &RunConfig, s: &Summary) -> Outcome {
    if s.peak_g_load >= cfg.max_g_load {
        Outcome::StructureFailure
    } else if s.peak_heat_flux_w_cm2 >= cfg.max_heat_flux_w_cm2 {
        Outcome::MaxHeatFlux
    } else if s.heat_load_kj_cm2 >= cfg.max_heat_load_kj_cm2 {
        Outcome::Burnout
    } else if s
        .apoapsis_altitude_km
        .is_some_and(|a| (a - cfg.target_apoapsis_altitude_km).abs() <= cfg.apoapsis_tolerance_km)
    {
        Outcome::TargetMatch
    } else {
        Outcome::TargetMiss
    }
}
