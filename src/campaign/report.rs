//! `DIR/report.md` of a Monte Carlo campaign (`montecarlo`, `run`, `merge`, each law of
//! `compare`): what flew, the counts with their confidence bounds, the statistics, and the
//! plots with captions that count what each shows and leaves out. Every number is the run's.

use super::error::CampaignError;
use super::plot_data::PlotData;
use super::stats::{McStats, Percentiles};
use std::fmt::Write;
use std::path::Path;

/// The report's file name in a campaign directory.
pub const REPORT_FILE: &str = "report.md";

fn meta<'a>(md: &'a [(String, String)], key: &str) -> Option<&'a str> {
    md.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str())
}

fn cell(x: Option<f64>, digits: usize) -> String {
    x.map_or("-".into(), |v| format!("{v:.digits$}"))
}

fn stat_row(o: &mut String, name: &str, p: &Percentiles, digits: usize) {
    let _ = writeln!(
        o,
        "| {name} | {} | {} | {} | {} | {} | {} | {} |",
        p.count,
        cell(p.mean, digits),
        cell(p.p1, digits),
        cell(p.p50, digits),
        cell(p.p99, digits),
        cell(p.cvar99_9, digits),
        cell(p.max, digits)
    );
}

/// The counts: outcomes, rates with their bounds, the requirement, the failure signatures.
fn counts(o: &mut String, st: &McStats) {
    let _ = writeln!(
        o,
        "- target match: {} of {} cases, {}",
        st.target_matches,
        st.cases,
        st.target_match_text()
    );
    let _ = writeln!(
        o,
        "- captured: {} of {} cases, {:.2} % (95 % CI {:.2}-{:.2} %)",
        st.captured,
        st.cases,
        100.0 * st.capture_rate,
        100.0 * st.capture_rate_lower_95,
        100.0 * st.capture_rate_upper_95
    );
    if let Some(r) = st.requirement_text() {
        let _ = writeln!(o, "- the campaign {r}");
    }
    if let Some(w) = &st.warning {
        let _ = writeln!(o, "- **{}**", w.message);
    }
    let _ = writeln!(o, "\n| outcome | cases |\n|---|---|");
    for (k, n) in &st.outcome_counts {
        let _ = writeln!(o, "| {k} | {n} |");
    }
    if !st.failure_signatures.is_empty() {
        let _ = writeln!(o, "\n| failure signature | cases |\n|---|---|");
        for (k, n) in &st.failure_signatures {
            let _ = writeln!(o, "| {k} | {n} |");
        }
    }
}

/// The plots, each caption counting what it shows and what it leaves out.
fn figures(o: &mut String, st: &McStats, p: &PlotData) {
    let _ = writeln!(
        o,
        "\n![delta-V](dv_cdf.svg)\n\nDelta-V CDF of the {} captured cases.\n",
        st.dv_total_m_s.count
    );
    let shown: usize = p.counts.iter().sum();
    let _ = writeln!(
        o,
        "![apoapsis](apoapsis_hist.svg)\n\nApoapsis of the captured cases: {shown} of {} in the plotted range {:.0} .. {:.0} km ({} outside it, not shown); the target band {:.0} .. {:.0} km marked.\n",
        p.captured_apoapses,
        p.lo,
        p.hi,
        p.captured_apoapses - shown,
        p.band.0,
        p.band.1
    );
    if p.scatter.is_empty() {
        return;
    }
    let per: Vec<String> = p
        .scatter
        .iter()
        .map(|(k, v)| format!("{k} {}", v.len()))
        .collect();
    let sampled = if p.stride > 1 {
        format!("every {}th case", p.stride)
    } else {
        "every case".to_string()
    };
    let _ = writeln!(
        o,
        "![entry angle vs apoapsis](fpa_vs_apoapsis.svg)\n\nEntry angle against apoapsis, {sampled}: {}; not shown {} (no apoapsis: crash or hyperbolic exit; or off scale).",
        per.join(", "),
        p.off_plot
    );
}

/// Write `dir/report.md` (atomically).
pub(super) fn write_report(
    dir: &Path,
    st: &McStats,
    p: &PlotData,
    md: &[(String, String)],
) -> Result<(), CampaignError> {
    let mut o = String::new();
    let _ = writeln!(o, "# Monte Carlo: {}\n", p.caption);
    if let Some(c) = meta(md, "aerocap.command_line") {
        let _ = writeln!(o, "`{c}`\n");
    }
    let facts = [
        ("seed", meta(md, "aerocap.seed")),
        ("cases", meta(md, "aerocap.cases")),
        ("shard", meta(md, "aerocap.shard")),
        ("campaign", meta(md, "aerocap.campaign")),
        ("build", meta(md, "aerocap.build_commit")),
    ];
    let listed: Vec<String> = facts
        .iter()
        .filter_map(|(k, v)| v.map(|v| format!("{k} {v}")))
        .collect();
    let _ = writeln!(
        o,
        "{}; the scenario is in `cases.parquet`'s metadata (`aerocap.scenario_toml`).\n",
        listed.join(", ")
    );
    counts(&mut o, st);
    let _ = writeln!(
        o,
        "\n| quantity (captured cases) | cases | mean | p1 | p50 | p99 | CVaR99.9 | max |\n|---|---|---|---|---|---|---|---|"
    );
    stat_row(&mut o, "delta-V (m/s)", &st.dv_total_m_s, 1);
    stat_row(&mut o, "apoapsis - target (km)", &st.apoapsis_error_km, 1);
    stat_row(&mut o, "peak g-load (g)", &st.peak_g_load, 2);
    stat_row(
        &mut o,
        "peak heat flux (W/cm^2)",
        &st.peak_heat_flux_w_cm2,
        1,
    );
    stat_row(&mut o, "heat load (kJ/cm^2)", &st.heat_load_kj_cm2, 2);
    figures(&mut o, st, p);
    crate::output::write_text_atomic(&dir.join(REPORT_FILE), &o)?;
    Ok(())
}
