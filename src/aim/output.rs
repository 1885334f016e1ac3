//! `aerocap aim`'s files: `aim.json` (the report) and `aim_success` (target-match rate
//! against the entry angle, both corridors and the recommended aim marked).

use super::AimReport;
use crate::campaign::CampaignError;
use crate::plots::{line_plot, Series};
use crate::scenario::Scenario;
use std::path::Path;

/// Write `aim.json` and the success plot into `dir`.
pub fn write(dir: &Path, s: &Scenario, r: &AimReport, law: &str) -> Result<(), CampaignError> {
    std::fs::create_dir_all(dir).map_err(|e| CampaignError::io(dir, e))?;
    let json = serde_json::to_string_pretty(r).map_err(|e| CampaignError::Data(e.to_string()))?;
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
    Ok(line_plot(
        &dir.join("aim_success"),
        &title,
        "entry flight-path angle [deg]",
        "Monte Carlo target match [%]",
        &series,
    )?)
}
