//! One row per case: the varied inputs plus every summary key of `simulate`.

use crate::engine::Summary;
use crate::output::Column;

/// Summary columns in the documented order (docs/datasets.md).
pub fn summary_columns(s: &[&Summary]) -> Vec<Column> {
    let f = |name: &'static str, g: &dyn Fn(&Summary) -> Option<f64>| {
        Column::F64(name, s.iter().map(|x| g(x)).collect())
    };
    vec![
        Column::Str(
            "outcome",
            s.iter().map(|x| x.outcome.as_str().to_string()).collect(),
        ),
        Column::Bool("captured", s.iter().map(|x| x.captured).collect()),
        f("apoapsis_altitude_km", &|x| x.apoapsis_altitude_km),
        f("periapsis_altitude_km", &|x| x.periapsis_altitude_km),
        f("inclination_deg", &|x| x.inclination_deg),
        f("exit_time_s", &|x| x.exit_time_s),
        f("time_to_apoapsis_s", &|x| x.time_to_apoapsis_s),
        f("min_altitude_km", &|x| Some(x.min_altitude_km)),
        f("peak_g_load", &|x| Some(x.peak_g_load)),
        f("peak_heat_flux_w_cm2", &|x| Some(x.peak_heat_flux_w_cm2)),
        f("heat_load_kj_cm2", &|x| Some(x.heat_load_kj_cm2)),
        f("peak_dynamic_pressure_kpa", &|x| {
            Some(x.peak_dynamic_pressure_kpa)
        }),
        f("dv_periapsis_raise_m_s", &|x| x.dv_periapsis_raise_m_s),
        f("dv_apoapsis_correction_m_s", &|x| {
            x.dv_apoapsis_correction_m_s
        }),
        f("dv_plane_change_m_s", &|x| x.dv_plane_change_m_s),
        f("dv_total_m_s", &|x| x.dv_total_m_s),
        f("phase_change_time_s", &|x| x.phase_change_time_s),
        Column::U64(
            "bank_reversals",
            s.iter().map(|x| x.bank_reversals as u64).collect(),
        ),
        Column::U64(
            "guidance_predictions",
            s.iter().map(|x| x.guidance_predictions).collect(),
        ),
        Column::U64(
            "predictor_steps",
            s.iter().map(|x| x.predictor_steps).collect(),
        ),
        Column::Str(
            "status",
            s.iter().map(|x| x.status.as_str().to_string()).collect(),
        ),
        Column::Str(
            "failure_reason",
            s.iter()
                .map(|x| x.failure_reason.clone().unwrap_or_default())
                .collect(),
        ),
        f("final_time_s", &|x| Some(x.final_time_s)),
        Column::U64("steps", s.iter().map(|x| x.steps).collect()),
    ]
}
