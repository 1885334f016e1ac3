use crate::engine::Summary;
use std::fmt::Write;

fn opt(v: Option<f64>, digits: usize, unit: &str) -> String {
    match v {
        Some(x) => format!("{x:.digits$} {unit}"),
        None => "-".to_string(),
    }
}

/// A readable one-case summary.
pub fn render_summary(s: &Summary) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "outcome            {}{}",
        s.outcome.as_str(),
        if s.captured {
            " (captured)"
        } else {
            " (not captured)"
        }
    );
    if let Some(r) = &s.failure_reason {
        let _ = writeln!(o, "failure            {r}");
    }
    let _ = writeln!(
        o,
        "apoapsis altitude  {}",
        opt(s.apoapsis_altitude_km, 2, "km")
    );
    let _ = writeln!(
        o,
        "periapsis altitude {}",
        opt(s.periapsis_altitude_km, 2, "km")
    );
    let _ = writeln!(o, "inclination        {}", opt(s.inclination_deg, 3, "deg"));
    let _ = writeln!(o, "exit time          {}", opt(s.exit_time_s, 2, "s"));
    let _ = writeln!(
        o,
        "time to apoapsis   {}",
        opt(s.time_to_apoapsis_s, 1, "s")
    );
    let _ = writeln!(o, "min altitude       {:.3} km", s.min_altitude_km);
    let _ = writeln!(o, "peak g-load        {:.3} g", s.peak_g_load);
    let _ = writeln!(o, "peak heat flux     {:.2} W/cm^2", s.peak_heat_flux_w_cm2);
    let _ = writeln!(o, "heat load          {:.3} kJ/cm^2", s.heat_load_kj_cm2);
    let _ = writeln!(
        o,
        "peak dyn. pressure {:.3} kPa",
        s.peak_dynamic_pressure_kpa
    );
    let _ = writeln!(
        o,
        "delta-V (m/s)      periapsis raise {}, apoapsis correction {}, plane change {}, total {}",
        opt(s.dv_periapsis_raise_m_s, 1, ""),
        opt(s.dv_apoapsis_correction_m_s, 1, ""),
        opt(s.dv_plane_change_m_s, 1, ""),
        opt(s.dv_total_m_s, 1, "")
    );
    if s.guidance_predictions > 0 {
        let _ = writeln!(
            o,
            "guidance           phase change {}, {} bank reversals, {} predictions, {} predictor steps",
            opt(s.phase_change_time_s, 1, "s"),
            s.bank_reversals,
            s.guidance_predictions,
            s.predictor_steps
        );
    }
    o
}
