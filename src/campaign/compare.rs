//! `aerocap compare`: the same Monte Carlo (scenario, seed, cases) flown by several guidance
//! laws, then the laws side by side. The dispersion draws depend on (seed, case, parameter)
//! only, so case k is the same vehicle and atmosphere under every law and the differences
//! are paired: per case, law B minus law A.

use super::error::CampaignError;
use super::run::{run, McOptions};
use super::runner::read_summary;
use super::stats::{McStats, Percentiles};
use crate::output::read_f64_columns;
use crate::plots::{line_plot, Series};
use crate::scenario::{GuidanceMode, Scenario};
use serde::Serialize;
use std::fmt::Write;
use std::path::{Path, PathBuf};

#[derive(Debug, Clone, Serialize)]
pub struct LawResult {
    pub mode: String,
    pub dir: PathBuf,
    pub stats: McStats,
    pub cases_per_s: f64,
}

/// Law `mode` minus the first law, over the cases both captured.
#[derive(Debug, Clone, Serialize)]
pub struct Paired {
    pub mode: String,
    pub versus: String,
    pub cases_both_captured: usize,
    pub dv_total_difference_m_s: Percentiles,
    pub heat_load_difference_kj_cm2: Percentiles,
    /// Fraction of those cases where this law needs less delta-V.
    pub fraction_lower_dv: f64,
}

#[derive(Debug, Clone, Serialize)]
pub struct CompareReport {
    pub cases: u64,
    pub seed: u64,
    pub laws: Vec<LawResult>,
    pub paired: Vec<Paired>,
}

/// The statistics of a finished campaign directory.
/// Per case id: (captured, delta-V, heat load) from a campaign's cases.parquet.
fn per_case(dir: &Path) -> Result<Vec<(bool, f64, f64)>, CampaignError> {
    let cols = read_f64_columns(
        &dir.join("cases.parquet"),
        &["dv_total_m_s", "heat_load_kj_cm2"],
    )?;
    Ok(cols
        .captured
        .iter()
        .zip(&cols.values[0])
        .zip(&cols.values[1])
        .map(|((&c, dv), q)| (c, dv.unwrap_or(f64::NAN), q.unwrap_or(f64::NAN)))
        .collect())
}

pub fn compare(
    s: &Scenario,
    modes: &[String],
    o: &McOptions,
) -> Result<CompareReport, CampaignError> {
    if modes.len() < 2 {
        return Err(CampaignError::input(
            "modes",
            format!(
                "--modes = {}: name at least two guidance modes, comma-separated",
                modes.join(",")
            ),
        ));
    }
    // Every mode is checked before any flies: a bad or repeated name costs nothing.
    let mut scenarios = Vec::with_capacity(modes.len());
    for (i, mode) in modes.iter().enumerate() {
        if let Some(j) = modes[..i].iter().position(|m| m == mode) {
            return Err(CampaignError::input("modes", format!(
                "--modes = {}: \"{mode}\" is named twice (positions {} and {}); each law flies once",
                modes.join(","),
                j + 1,
                i + 1
            )));
        }
        let mut sm = s.clone();
        sm.guidance.mode = GuidanceMode::from(mode.as_str());
        crate::setup::validate(&sm)?;
        scenarios.push(sm);
    }
    let mut laws = vec![];
    for (mode, sm) in modes.iter().zip(scenarios) {
        let mut om = o.clone();
        om.out = o.out.join(mode);
        om.label = format!("compare {mode}");
        let r = run(&sm, &om)?;
        let stats = match r.stats {
            Some(st) => st,
            None if r.already_complete => read_summary(&om.out)?,
            None => {
                return Err(CampaignError::Data(format!(
                    "{mode}: the campaign did not complete"
                )))
            }
        };
        laws.push(LawResult {
            mode: mode.clone(),
            dir: om.out,
            stats,
            cases_per_s: r.cases_per_s,
        });
    }
    let base = per_case(&laws[0].dir)?;
    let mut paired = vec![];
    for law in &laws[1..] {
        let other = per_case(&law.dir)?;
        let both: Vec<(f64, f64)> = base
            .iter()
            .zip(&other)
            .filter(|(a, b)| a.0 && b.0)
            .map(|(a, b)| (b.1 - a.1, b.2 - a.2))
            .collect();
        let lower = both.iter().filter(|d| d.0 < 0.0).count();
        paired.push(Paired {
            mode: law.mode.clone(),
            versus: laws[0].mode.clone(),
            cases_both_captured: both.len(),
            dv_total_difference_m_s: Percentiles::of(both.iter().map(|d| d.0).collect()),
            heat_load_difference_kj_cm2: Percentiles::of(both.iter().map(|d| d.1).collect()),
            fraction_lower_dv: lower as f64 / both.len().max(1) as f64,
        });
    }
    let report = CompareReport {
        cases: o.cases,
        seed: o.seed,
        laws,
        paired,
    };
    write_outputs(&o.out, &report, s)?;
    Ok(report)
}

fn f(x: Option<f64>, d: usize) -> String {
    x.map_or("-".into(), |v| format!("{v:.d$}"))
}

/// The comparison table as markdown, built from the numbers of this run.
pub fn table_markdown(r: &CompareReport) -> String {
    let mut md = String::new();
    let _ = writeln!(
        md,
        "| law | target match | delta-V mean / p50 / p99 / CVaR99.9 [m/s] | apoapsis error p1 / p50 / p99 [km] | peak g p99 / max | peak heat flux p99 / max [W/cm^2] | heat load mean / p99 [kJ/cm^2] |\n|---|---|---|---|---|---|---|"
    );
    for l in &r.laws {
        let s = &l.stats;
        let _ = writeln!(
            md,
            "| {} | {} ({} of {}) | {} / {} / {} / {} | {} / {} / {} | {} / {} | {} / {} | {} / {} |",
            l.mode,
            s.target_match_text(),
            s.target_matches,
            s.cases,
            f(s.dv_total_m_s.mean, 1),
            f(s.dv_total_m_s.p50, 1),
            f(s.dv_total_m_s.p99, 1),
            f(s.dv_total_m_s.cvar99_9, 1),
            f(s.apoapsis_error_km.p1, 1),
            f(s.apoapsis_error_km.p50, 1),
            f(s.apoapsis_error_km.p99, 1),
            f(s.peak_g_load.p99, 2),
            f(s.peak_g_load.max, 2),
            f(s.peak_heat_flux_w_cm2.p99, 1),
            f(s.peak_heat_flux_w_cm2.max, 1),
            f(s.heat_load_kj_cm2.mean, 2),
            f(s.heat_load_kj_cm2.p99, 2),
        );
    }
    for p in &r.paired {
        let _ = writeln!(
            md,
            "\nPaired, {} minus {} over the {} cases both captured: delta-V {} m/s mean ({} p50, {} p99), lower for {:.1} % of the cases; heat load {} kJ/cm^2 mean ({} p50).",
            p.mode,
            p.versus,
            p.cases_both_captured,
            f(p.dv_total_difference_m_s.mean, 1),
            f(p.dv_total_difference_m_s.p50, 1),
            f(p.dv_total_difference_m_s.p99, 1),
            100.0 * p.fraction_lower_dv,
            f(p.heat_load_difference_kj_cm2.mean, 2),
            f(p.heat_load_difference_kj_cm2.p50, 2),
        );
    }
    md
}

/// CDF vertices of the finite values (every k-th order statistic, at most ~2,000).
fn cdf(mut v: Vec<f64>) -> Vec<(f64, f64)> {
    v.retain(|x| x.is_finite());
    v.sort_by(f64::total_cmp);
    let n = v.len().max(1) as f64;
    let k = (v.len() / 2000).max(1);
    v.iter()
        .enumerate()
        .filter(|(i, _)| i % k == 0 || *i + 1 == v.len())
        .map(|(i, &x)| (x, (i + 1) as f64 / n))
        .collect()
}

fn write_outputs(dir: &Path, r: &CompareReport, s: &Scenario) -> Result<(), CampaignError> {
    std::fs::create_dir_all(dir).map_err(|e| CampaignError::io(dir, e))?;
    let json = serde_json::to_string_pretty(r)?;
    crate::output::write_text_atomic(&dir.join("compare.json"), &(json + "\n"))?;
    let mut md = format!(
        "# Guidance comparison\n\n{} cases, seed {}, the same dispersion draws for every law (scenario: L/D {}, beta {} kg/m^2, bank rate limit {} deg/s, target {} x {} km).\n\n",
        r.cases,
        r.seed,
        s.vehicle.lift_to_drag,
        s.vehicle.ballistic_coefficient_kg_m2,
        s.vehicle.max_bank_rate_deg_s,
        s.target.apoapsis_altitude_km,
        s.target.periapsis_altitude_km
    );
    md.push_str(&table_markdown(r));
    md.push_str("\n![delta-V](compare_dv_cdf.png)\n\n![heat load](compare_heat_load_cdf.png)\n");
    crate::output::write_text_atomic(&dir.join("compare.md"), &md)?;
    let mut dv = vec![];
    let mut heat = vec![];
    for l in &r.laws {
        let rows = per_case(&l.dir)?;
        dv.push(Series {
            label: l.mode.clone(),
            points: cdf(rows.iter().filter(|x| x.0).map(|x| x.1).collect()),
        });
        heat.push(Series {
            label: l.mode.clone(),
            points: cdf(rows.iter().map(|x| x.2).collect()),
        });
    }
    line_plot(
        &dir.join("compare_dv_cdf"),
        "Post-capture delta-V (captured cases)",
        "delta-V [m/s]",
        "cumulative fraction",
        &dv,
    )
    .map_err(CampaignError::Plot)?;
    line_plot(
        &dir.join("compare_heat_load_cdf"),
        "Heat load",
        "heat load [kJ/cm^2]",
        "cumulative fraction",
        &heat,
    )
    .map_err(CampaignError::Plot)
}
