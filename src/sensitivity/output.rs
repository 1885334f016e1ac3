//! `aerocap sensitivity`'s files: `sensitivity.json` and the delta-V p99 tornado chart.

use super::SensitivityReport;
use crate::campaign::CampaignError;
use crate::plots::{tornado, TornadoRow};
use crate::scenario::Scenario;
use std::path::Path;

pub fn write(dir: &Path, s: &Scenario, r: &SensitivityReport) -> Result<(), CampaignError> {
    std::fs::create_dir_all(dir).map_err(|e| CampaignError::io(dir, e))?;
    let json = serde_json::to_string_pretty(r).map_err(|e| CampaignError::Data(e.to_string()))?;
    crate::output::write_text_atomic(&dir.join("sensitivity.json"), &(json + "\n"))?;
    let p99 = |st: &crate::campaign::McStats| st.dv_total_m_s.p99.unwrap_or(f64::NAN);
    let rows: Vec<TornadoRow> = r
        .one_at_a_time
        .iter()
        .map(|o| TornadoRow {
            label: o.factor.clone(),
            alone: p99(&o.alone),
            all_but: p99(&o.all_but),
        })
        .collect();
    let title = format!(
        "{} on {}: delta-V p99, {} cases each, seed {} (L/D {}, beta {} kg/m^2)",
        s.guidance.mode,
        s.planet.name,
        r.cases,
        r.seed,
        s.vehicle.lift_to_drag,
        s.vehicle.ballistic_coefficient_kg_m2
    );
    Ok(tornado(
        &dir.join("tornado_dv_p99"),
        &title,
        "post-capture delta-V p99 [m/s]",
        p99(&r.all),
        &rows,
    )?)
}
