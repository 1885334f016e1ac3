//! `aerocap sensitivity`'s files: `sensitivity.json`, the delta-V p99 tornado chart and
//! `report.md`.

use super::SensitivityReport;
use crate::campaign::CampaignError;
use crate::plots::{tornado, TornadoRow};
use crate::scenario::Scenario;
use std::path::Path;

pub fn write(dir: &Path, s: &Scenario, r: &SensitivityReport) -> Result<(), CampaignError> {
    std::fs::create_dir_all(dir).map_err(|e| CampaignError::io(dir, e))?;
    let json = serde_json::to_string_pretty(r)?;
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
    tornado(
        &dir.join("tornado_dv_p99"),
        &title,
        "post-capture delta-V p99 [m/s]",
        p99(&r.all),
        &rows,
    )?;
    crate::output::write_text_atomic(&dir.join("report.md"), &report(r, &title))?;
    Ok(())
}

fn opt(x: Option<f64>, digits: usize) -> String {
    x.map_or("-".into(), |v| format!("{v:.digits$}"))
}

/// `report.md`: the whole campaign's counts, the rank correlations and deciles of every
/// input, the one-at-a-time campaigns.
fn report(r: &SensitivityReport, title: &str) -> String {
    use std::fmt::Write;
    let mut o = format!("# What drives failure and the delta-V tail: {title}\n\n");
    let _ = writeln!(
        o,
        "All dispersions: {} of {} cases match the target, {}; delta-V p99 {} m/s.\n",
        r.all.target_matches,
        r.all.cases,
        r.all.target_match_text(),
        opt(r.all.dv_total_m_s.p99, 1)
    );
    let _ = writeln!(
        o,
        "| input | Spearman: delta-V | apoapsis error | peak g | heat load | failure rate by decile (lowest first) |\n|---|---|---|---|---|---|"
    );
    for i in &r.inputs {
        let deciles: Vec<String> = i
            .failure_rate_by_decile
            .iter()
            .map(|x| x.map_or("-".into(), |v| format!("{:.1} %", 100.0 * v)))
            .collect();
        let _ = writeln!(
            o,
            "| {} | {} | {} | {} | {} | {} |",
            i.input,
            opt(i.spearman_dv_total_m_s, 3),
            opt(i.spearman_apoapsis_error_km, 3),
            opt(i.spearman_peak_g_load, 3),
            opt(i.spearman_heat_load_kj_cm2, 3),
            deciles.join(", ")
        );
    }
    let _ = writeln!(
        o,
        "\n| factor | alone: target match | alone: delta-V p99 (m/s) | all but it: target match | all but it: delta-V p99 (m/s) |\n|---|---|---|---|---|"
    );
    for f in &r.one_at_a_time {
        let _ = writeln!(
            o,
            "| {} | {:.2} % | {} | {:.2} % | {} |",
            f.factor,
            100.0 * f.alone.target_match_rate,
            opt(f.alone.dv_total_m_s.p99, 1),
            100.0 * f.all_but.target_match_rate,
            opt(f.all_but.dv_total_m_s.p99, 1)
        );
    }
    let missing = r
        .one_at_a_time
        .iter()
        .filter(|f| f.alone.dv_total_m_s.p99.is_none() || f.all_but.dv_total_m_s.p99.is_none())
        .count();
    let _ = writeln!(
        o,
        "\n![tornado](tornado_dv_p99.svg)\n\nDelta-V p99 of each factor alone and of all but it, against all dispersions ({} factors; {missing} without a captured case in one of its campaigns, drawn without that bar).",
        r.one_at_a_time.len()
    );
    o
}
