//! `aerocap aim`'s files: `aim.json` (the report), `aim_success` (target-match rate
//! against the entry angle, both corridors and the recommended aim marked) and `report.md`.

use super::AimReport;
use crate::campaign::CampaignError;
use crate::plots::{line_plot, Series};
use crate::scenario::Scenario;
use std::path::Path;

/// Write `aim.json` and the success plot into `dir`.
pub fn write(dir: &Path, s: &Scenario, r: &AimReport, law: &str) -> Result<(), CampaignError> {
    std::fs::create_dir_all(dir).map_err(|e| CampaignError::io(dir, e))?;
    let json = serde_json::to_string_pretty(r)?;
    crate::output::write_text_atomic(&dir.join("aim.json"), &(json + "\n"))?;
    let pct = |x: f64| 100.0 * x;
    let (lo, hi) = r.candidates.iter().fold((100.0f64, 100.0f64), |(a, b), c| {
        (a.min(pct(c.target_match_rate)), b)
    });
    let vline = |label: String, x: f64| Series {
        label,
        points: vec![(x, lo.min(90.0)), (x, hi)],
    };
    let mut series = vec![Series {
        label: format!("target match, {} cases each, seed {}", r.cases, r.seed),
        points: r
            .candidates
            .iter()
            .map(|c| (c.flight_path_angle_deg, pct(c.target_match_rate)))
            .collect(),
    }];
    series.push(vline(
        "guided corridor (steep)".into(),
        r.guided_fpa_steep_deg,
    ));
    series.push(vline(
        "guided corridor (shallow)".into(),
        r.guided_fpa_shallow_deg,
    ));
    if let Some(x) = r.theoretical_fpa_steep_deg {
        series.push(vline("theoretical corridor (steep)".into(), x));
    }
    if let Some(x) = r.theoretical_fpa_shallow_deg {
        series.push(vline("theoretical corridor (shallow)".into(), x));
    }
    series.push(vline(
        format!("recommended aim {:.3} deg", r.recommended_fpa_deg),
        r.recommended_fpa_deg,
    ));
    let title = format!(
        "{law} on {}: L/D {}, beta {} kg/m^2, {:.2} km/s, target {} x {} km",
        s.planet.name,
        s.vehicle.lift_to_drag,
        s.vehicle.ballistic_coefficient_kg_m2,
        s.entry.speed_km_s(),
        s.target.apoapsis_altitude_km,
        s.target.periapsis_altitude_km
    );
    line_plot(
        &dir.join("aim_success"),
        &title,
        "entry flight-path angle [deg]",
        "Monte Carlo target match [%]",
        &series,
    )?;
    crate::output::write_text_atomic(&dir.join("report.md"), &report(r, &title))?;
    Ok(())
}

/// `report.md`: the corridors, the recommendation with its margins, every candidate.
fn report(r: &AimReport, title: &str) -> String {
    use std::fmt::Write;
    let deg = |x: Option<f64>| x.map_or("not found".to_string(), |v| format!("{v:.3}"));
    let mut o = format!(
        "# Where to aim: {title}

"
    );
    let _ = writeln!(
        o,
        "- theoretical corridor (full lift up .. full lift down): {} .. {} deg",
        deg(r.theoretical_fpa_steep_deg),
        deg(r.theoretical_fpa_shallow_deg)
    );
    let _ = writeln!(
        o,
        "- guided corridor (the closed loop matches the target on the nominal entry): {:.3} .. {:.3} deg",
        r.guided_fpa_steep_deg, r.guided_fpa_shallow_deg
    );
    let best = &r.recommended;
    let _ = writeln!(
        o,
        "- recommended `entry.flight_path_angle_deg = {:.3}`: target match {:.2} % (>= {:.2} % at 90 %), delta-V p99 {} m/s, over {} cases of seed {} (common draws for every candidate)",
        r.recommended_fpa_deg,
        100.0 * best.target_match_rate,
        100.0 * best.target_match_rate_lower_90,
        best.dv_total_p99_m_s.map_or("-".into(), |v| format!("{v:.1}")),
        r.cases,
        r.seed
    );
    let _ = writeln!(
        o,
        "- 3-sigma delivery error {:.3} deg; margin beyond it to the steep edge {:.3} deg, to the shallow edge {:.3} deg (negative: the 3-sigma delivery reaches past that edge)\n",
        r.delivery_3sigma_deg, r.margin_to_steep_deg, r.margin_to_shallow_deg
    );
    let _ = writeln!(
        o,
        "| entry angle (deg) | target match | >= at 90 % | delta-V p99 (m/s) |\n|---|---|---|---|"
    );
    for c in &r.candidates {
        let _ = writeln!(
            o,
            "| {:.3} | {:.2} % | {:.2} % | {} |",
            c.flight_path_angle_deg,
            100.0 * c.target_match_rate,
            100.0 * c.target_match_rate_lower_90,
            c.dv_total_p99_m_s.map_or("-".into(), |v| format!("{v:.1}"))
        );
    }
    let _ = writeln!(
        o,
        "\n![target match against the entry angle](aim_success.svg)\n\nThe {} candidates' target match (all shown) against the entry angle, both corridors and the recommended aim marked.",
        r.candidates.len()
    );
    o
}
