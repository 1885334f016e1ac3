//! The summary columns of every per-case dataset (corridor, Monte Carlo, case tables): every
//! key of `aerocap simulate --json` but the final state vector.

use super::Field;
use crate::engine::Summary;

/// A nullable (`opt`) or always-defined (`val`) float summary key.
macro_rules! opt {
    ($name:ident, $unit:expr, $meaning:expr) => {
        Field::f64(stringify!($name), $unit, $meaning, |s: &Summary| s.$name)
    };
}
macro_rules! val {
    ($name:ident, $unit:expr, $meaning:expr) => {
        Field::f64(stringify!($name), $unit, $meaning, |s: &Summary| {
            Some(s.$name)
        })
    };
}

/// A nullable diagnostics key (`Summary::diagnostics`).
macro_rules! diag {
    ($name:ident, $unit:expr, $meaning:expr) => {
        Field::f64(stringify!($name), $unit, $meaning, |s: &Summary| {
            s.diagnostics.$name
        })
    };
}

pub const SUMMARY: &[Field<Summary>] = &[
    Field::string("outcome", "target_match, target_miss, crash, structure_failure, max_heat_flux, burnout (thesis 4.4 order), failed (non-finite), time_limit (still in the atmosphere at sim.max_time_s: not captured, no orbit, no delta-V)", |s: &Summary| s.outcome.as_str().to_string()),
    Field::boolean("captured", "elliptic orbit after the pass", |s: &Summary| s.captured),
    opt!(apoapsis_altitude_km, "km", "first apoapsis after exit, coasted under the planet's zonal gravity (sim.coast = \"zonal\"; \"two-body\": the exit state's Kepler orbit); above planet.radius_km"),
    opt!(periapsis_altitude_km, "km", "osculating periapsis of the orbit at that apoapsis (the orbit the periapsis-raise burn acts on); at exit when hyperbolic"),
    opt!(inclination_deg, "deg", "of the orbit at that apoapsis (at exit when hyperbolic)"),
    opt!(exit_time_s, "s", "first atmospheric exit, also when the flight went on (sim.stop_at_exit = false)"),
    opt!(time_to_apoapsis_s, "s", "from entry to the first apoapsis after exit (the coast)"),
    val!(min_altitude_km, "km", "lowest altitude"),
    val!(peak_g_load, "g", "peak sensed aerodynamic load"),
    val!(peak_heat_flux_w_cm2, "W/cm^2", "peak stagnation heat flux"),
    val!(heat_load_kj_cm2, "kJ/cm^2", "integrated heat load"),
    val!(peak_dynamic_pressure_kpa, "kPa", "peak dynamic pressure"),
    opt!(dv_periapsis_raise_m_s, "m/s", "post-capture burn at apoapsis raising the periapsis (null: not captured)"),
    opt!(dv_apoapsis_correction_m_s, "m/s", "post-capture burn at periapsis correcting the apoapsis (null: not captured)"),
    opt!(dv_plane_change_m_s, "m/s", "plane change 2 V sin(eps/2), eps the angle between the orbit normal at apoapsis and the target plane's (thesis eq. 4.6-4.7; [target] plane) (null: not captured)"),
    opt!(dv_total_m_s, "m/s", "sum of the three burns (null: not captured)"),
    opt!(phase_change_time_s, "s", "the law's phase switch: PredGuid energy management -> targeting, FNPAG phase 1 -> phase 2 (null: open loop, or no switch)"),
    Field::u64("bank_reversals", "-", "bank reversals commanded", |s: &Summary| s.bank_reversals as u64),
    Field::u64("guidance_predictions", "-", "predictions the law asked for", |s: &Summary| s.guidance_predictions),
    Field::u64("predictor_steps", "-", "predictor integration steps (the guidance cost)", |s: &Summary| s.predictor_steps),
    Field::string("failure_signature", "why a case is not a target match (empty for a match): overshoot_at_lift_down_limit, overshoot, undershoot_at_lift_up_limit, undershoot (apoapsis above / below the band, with or without time at the law's bank limit on that side), hyperbolic, crash, time_limit, g_load_limit, heat_flux_limit, heat_load_limit, numerical_failure", |s: &Summary| s.failure_signature.map_or(String::new(), |f| f.as_str().to_string())),
    diag!(guidance_start_time_s, "s", "first bank command of the closed-loop law (null: open loop, or never commanded)"),
    diag!(saturated_lift_up_s, "s", "time the commanded bank sat at the law's lift-up limit (its smallest bank) while the dynamic pressure was at least 10 % of its peak so far (null: open loop)"),
    diag!(saturated_lift_down_s, "s", "time the commanded bank sat at the law's lift-down limit (its largest bank) while the dynamic pressure was at least 10 % of its peak so far (null: open loop)"),
    diag!(density_factor_error_peak_q, "-", "estimated density factor / truth - 1 at the command pass of peak dynamic pressure (the truth as the estimator sees it: truth density / model x nominal / truth beta; null: open loop)"),
    diag!(lift_to_drag_error_peak_q, "-", "estimated L/D / truth - 1 at the command pass of peak dynamic pressure"),
    diag!(density_factor_error_exit, "-", "estimated density factor / truth - 1 at the last command pass before exit"),
    diag!(lift_to_drag_error_exit, "-", "estimated L/D / truth - 1 at the last command pass before exit"),
    diag!(last_predicted_apoapsis_km, "km", "the law's last predicted apoapsis altitude (compare apoapsis_altitude_km; null: no prediction)"),
    diag!(density_perturbation_mean, "-", "mean over the integration steps (the adaptive truth: weighted by their durations) of the Gauss-Markov density perturbation flown (truth factor 1 + this on density_bias; null: none)"),
    diag!(density_perturbation_at_peak_q, "-", "the Gauss-Markov density perturbation at the step of peak dynamic pressure (null: none)"),
    Field::string("status", "exited, crashed, time_limit, failed", |s: &Summary| s.status.as_str().to_string()),
    Field::string("failure_reason", "why a lane failed (empty otherwise)", |s: &Summary| s.failure_reason.clone().unwrap_or_default()),
    val!(final_time_s, "s", "where integration ended"),
    Field::u64("steps", "-", "integration steps of the truth (accepted ones, adaptive truth)", |s: &Summary| s.steps),
];

/// Which optional summary columns are null, and when (`docs/datasets.md` "Null rules"; the
/// tests fly a case of every row and check it).
pub struct NullRule {
    pub when: &'static str,
    pub null: &'static [&'static str],
}

/// The diagnostics columns (their null rule is stated in docs/datasets.md: open loop, no
/// Gauss-Markov perturbation).
pub const DIAGNOSTIC_COLUMNS: &[&str] = &[
    "guidance_start_time_s",
    "saturated_lift_up_s",
    "saturated_lift_down_s",
    "density_factor_error_peak_q",
    "lift_to_drag_error_peak_q",
    "density_factor_error_exit",
    "lift_to_drag_error_exit",
    "last_predicted_apoapsis_km",
    "density_perturbation_mean",
    "density_perturbation_at_peak_q",
];

/// The orbit and delta-V columns: they exist only for an orbit the vehicle really gets.
pub const ORBIT_COLUMNS: &[&str] = &[
    "apoapsis_altitude_km",
    "periapsis_altitude_km",
    "inclination_deg",
    "time_to_apoapsis_s",
    "dv_periapsis_raise_m_s",
    "dv_apoapsis_correction_m_s",
    "dv_plane_change_m_s",
    "dv_total_m_s",
];

pub const NULL_RULES: &[NullRule] = &[
    NullRule {
        when: "captured = true (target_match, target_miss, structure_failure, max_heat_flux, burnout on an elliptic orbit)",
        null: &[],
    },
    NullRule {
        when: "exited on a hyperbolic orbit (captured = false; target_miss or a limit class)",
        null: &[
            "apoapsis_altitude_km",
            "time_to_apoapsis_s",
            "dv_periapsis_raise_m_s",
            "dv_apoapsis_correction_m_s",
            "dv_plane_change_m_s",
            "dv_total_m_s",
        ],
    },
    NullRule {
        when: "crash, failed, time_limit",
        null: ORBIT_COLUMNS,
    },
];
