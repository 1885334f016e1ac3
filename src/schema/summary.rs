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

pub const SUMMARY: &[Field<Summary>] = &[
    Field::string("outcome", "target_match, target_miss, crash, structure_failure, max_heat_flux, burnout (thesis 4.4 order), failed (non-finite), time_limit (still in the atmosphere at sim.max_time_s: not captured, no orbit, no delta-V)", |s: &Summary| s.outcome.as_str().to_string()),
    Field::boolean("captured", "elliptic orbit after the pass", |s: &Summary| s.captured),
    opt!(apoapsis_altitude_km, "km", "two-body orbit at exit (null: not captured / crash)"),
    opt!(periapsis_altitude_km, "km", "two-body orbit at exit (null: not captured / crash)"),
    opt!(inclination_deg, "deg", "of the exit orbit"),
    opt!(exit_time_s, "s", "atmospheric exit (null: none)"),
    opt!(time_to_apoapsis_s, "s", "from entry to the first apoapsis (Kepler coast after exit)"),
    val!(min_altitude_km, "km", "lowest altitude"),
    val!(peak_g_load, "g", "peak sensed aerodynamic load"),
    val!(peak_heat_flux_w_cm2, "W/cm^2", "peak stagnation heat flux"),
    val!(heat_load_kj_cm2, "kJ/cm^2", "integrated heat load"),
    val!(peak_dynamic_pressure_kpa, "kPa", "peak dynamic pressure"),
    opt!(dv_periapsis_raise_m_s, "m/s", "post-capture burn at apoapsis raising the periapsis (null: not captured)"),
    opt!(dv_apoapsis_correction_m_s, "m/s", "post-capture burn at periapsis correcting the apoapsis (null: not captured)"),
    opt!(dv_plane_change_m_s, "m/s", "plane change to the target inclination (null: not captured)"),
    opt!(dv_total_m_s, "m/s", "sum of the three burns (null: not captured)"),
    opt!(phase_change_time_s, "s", "PredGuid energy management -> targeting (null: other laws, open loop, none)"),
    Field::u64("bank_reversals", "-", "bank reversals commanded", |s: &Summary| s.bank_reversals as u64),
    Field::u64("guidance_predictions", "-", "predictions the law asked for", |s: &Summary| s.guidance_predictions),
    Field::u64("predictor_steps", "-", "predictor integration steps (the guidance cost)", |s: &Summary| s.predictor_steps),
    Field::string("status", "exited, crashed, time_limit, failed", |s: &Summary| s.status.as_str().to_string()),
    Field::string("failure_reason", "why a lane failed (empty otherwise)", |s: &Summary| s.failure_reason.clone().unwrap_or_default()),
    val!(final_time_s, "s", "where integration ended"),
    Field::u64("steps", "-", "integration steps", |s: &Summary| s.steps),
];
