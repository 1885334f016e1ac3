//! The `corridor` job: one lockstep batch over the grid, its dataset, map and corridors.

use super::bands::{
    capturable, coverage, theoretical, CapturableBand, Coverage, TheoreticalCorridor,
};
use super::columns::{CorridorRow, GridCase, CORRIDOR, GRID_POINT};
use super::grid::{speed_fpa_grid, GridPoint};
use crate::campaign::CampaignError;
use crate::engine::{run_batch_observed, BatchStats, Summary};
use crate::output::{standard_metadata, write_parquet_atomic, Column, Progress, ProgressMode};
use crate::scenario::Scenario;
use crate::schema::summary_columns;
use serde::Serialize;
use std::path::Path;

/// Bisection bracket of the theoretical corridor, deg: steep enough that any bank crashes,
/// shallow enough that any bank skips out (checked per speed; a speed without a sign change
/// reports no boundary).
pub const THEORETICAL_STEEP_DEG: f64 = -80.0;
pub const THEORETICAL_SHALLOW_DEG: f64 = -1.0;

pub struct CorridorRun {
    pub points: Vec<GridPoint>,
    pub summaries: Vec<Summary>,
    pub capturable: Vec<CapturableBand>,
    pub theoretical: Vec<TheoreticalCorridor>,
    /// Per speed: target-match coverage of the theoretical corridor and of it within limits.
    pub coverage: Vec<(Coverage, Coverage)>,
    pub stats: BatchStats,
}

/// Fly the grid; compute both corridors (theoretical by bisection over the grid's FPA span).
pub fn corridor(
    s: &Scenario,
    speeds: &[f64],
    fpas: &[f64],
    theoretical_tol_deg: f64,
    progress: ProgressMode,
) -> Result<CorridorRun, CampaignError> {
    if speeds.len() * fpas.len() > super::MAX_GRID_CASES {
        return Err(CampaignError::input(
            "speeds",
            format!(
                "{} x {} grid: at most {} cases",
                speeds.len(),
                fpas.len(),
                super::MAX_GRID_CASES
            ),
        ));
    }
    let cfg = crate::setup::run_config(s)?;
    let (points, cases) = speed_fpa_grid(s, &cfg, speeds, fpas)?;
    let bar = Progress::start(progress, "corridor", cases.len() as u64, 0);
    let (outs, stats) = run_batch_observed(&cfg, &cases, Some(bar.counter()));
    bar.finish();
    let summaries: Vec<Summary> = outs.into_iter().map(|o| o.summary).collect();
    let refs: Vec<&Summary> = summaries.iter().collect();
    let cap = capturable(&points, &refs);
    let theo = theoretical(
        s,
        speeds,
        THEORETICAL_STEEP_DEG,
        THEORETICAL_SHALLOW_DEG,
        theoretical_tol_deg,
    )?;
    let cov = coverage(&points, &refs, &theo);
    Ok(CorridorRun {
        points,
        summaries,
        capturable: cap,
        theoretical: theo,
        coverage: cov,
        stats,
    })
}

pub fn cases_columns(run: &CorridorRun) -> Vec<Column> {
    let refs: Vec<&Summary> = run.summaries.iter().collect();
    let grid: Vec<GridCase> = (0u64..).zip(run.points.iter().copied()).collect();
    let mut cols = crate::schema::columns(GRID_POINT, &grid);
    cols.extend(summary_columns(&refs));
    cols
}

/// One row per speed (`columns::CORRIDOR`).
pub fn corridor_columns(run: &CorridorRun) -> Vec<Column> {
    let rows: Vec<CorridorRow> = run
        .capturable
        .iter()
        .map(|b| {
            let i = run
                .theoretical
                .iter()
                .position(|t| t.speed_km_s == b.speed_km_s);
            CorridorRow {
                band: b.clone(),
                theoretical: i.map(|i| run.theoretical[i].clone()),
                coverage: i.and_then(|i| run.coverage.get(i).copied()),
            }
        })
        .collect();
    crate::schema::columns(CORRIDOR, &rows)
}

/// Write DIR/cases.parquet, DIR/corridor.parquet and DIR/<map_stem>.{svg,png}.
pub fn write_corridor(
    dir: &Path,
    run: &CorridorRun,
    s: &Scenario,
    command_line: &str,
    title: &str,
    map_stem: &str,
) -> Result<(), CampaignError> {
    let md = standard_metadata(&s.to_toml(), s.entry.frame.name(), command_line);
    write_parquet_atomic(&dir.join("cases.parquet"), cases_columns(run), &md)?;
    write_parquet_atomic(&dir.join("corridor.parquet"), corridor_columns(run), &md)?;
    let refs: Vec<&Summary> = run.summaries.iter().collect();
    Ok(super::map::corridor_map(
        &dir.join(map_stem),
        (title, &s.entry.frame.speed_axis_label()),
        &run.points,
        &refs,
        &run.theoretical,
    )?)
}

/// One speed of a corridor run, as reported.
#[derive(Debug, Clone, Serialize)]
pub struct CorridorSpeed {
    pub speed_km_s: f64,
    pub capturable_fpa_steep_deg: Option<f64>,
    pub capturable_fpa_shallow_deg: Option<f64>,
    pub target_matches: usize,
    pub theoretical_fpa_undershoot_deg: Option<f64>,
    pub theoretical_fpa_overshoot_deg: Option<f64>,
    pub constrained_fpa_steep_deg: Option<f64>,
    pub cases_in_theoretical: usize,
    pub matches_in_theoretical: usize,
    pub cases_in_constrained: usize,
    pub matches_in_constrained: usize,
}

/// A corridor run's result (`corridor --json`).
#[derive(Debug, Clone, Serialize)]
pub struct CorridorReport {
    pub dir: std::path::PathBuf,
    pub cases: usize,
    pub outcome_counts: std::collections::BTreeMap<String, usize>,
    pub speeds: Vec<CorridorSpeed>,
}

impl CorridorRun {
    pub fn report(&self, dir: &Path) -> CorridorReport {
        let mut counts = std::collections::BTreeMap::new();
        for x in &self.summaries {
            *counts
                .entry(x.outcome.as_str().to_string())
                .or_insert(0usize) += 1;
        }
        let speeds = self
            .capturable
            .iter()
            .zip(&self.theoretical)
            .zip(&self.coverage)
            .map(|((b, t), (full, legal))| CorridorSpeed {
                speed_km_s: b.speed_km_s,
                capturable_fpa_steep_deg: b.fpa_steep_deg,
                capturable_fpa_shallow_deg: b.fpa_shallow_deg,
                target_matches: b.target_matches,
                theoretical_fpa_undershoot_deg: t.fpa_undershoot_deg,
                theoretical_fpa_overshoot_deg: t.fpa_overshoot_deg,
                constrained_fpa_steep_deg: t.fpa_constrained_steep_deg,
                cases_in_theoretical: full.cases,
                matches_in_theoretical: full.target_matches,
                cases_in_constrained: legal.cases,
                matches_in_constrained: legal.target_matches,
            })
            .collect();
        CorridorReport {
            dir: dir.to_path_buf(),
            cases: self.summaries.len(),
            outcome_counts: counts,
            speeds,
        }
    }
}

impl CorridorReport {
    /// The readable account.
    pub fn text(&self) -> String {
        let f = |x: Option<f64>, d: usize| x.map_or("-".into(), |x| format!("{x:.d$}"));
        let pct = |m: usize, n: usize| {
            if n == 0 {
                "-".to_string()
            } else {
                format!("{:.1} %", 100.0 * m as f64 / n as f64)
            }
        };
        let mut t = format!("{} cases: {:?}\n", self.cases, self.outcome_counts);
        for s in &self.speeds {
            t.push_str(&format!(
                "  {:.2} km/s: capturable {} .. {} deg ({} matches); theoretical {} .. {} deg ({} of {} cases match: {}); within limits {} .. {} deg ({} of {}: {})\n",
                s.speed_km_s,
                f(s.capturable_fpa_steep_deg, 2),
                f(s.capturable_fpa_shallow_deg, 2),
                s.target_matches,
                f(s.theoretical_fpa_undershoot_deg, 3),
                f(s.theoretical_fpa_overshoot_deg, 3),
                s.matches_in_theoretical,
                s.cases_in_theoretical,
                pct(s.matches_in_theoretical, s.cases_in_theoretical),
                f(s.constrained_fpa_steep_deg, 3),
                f(s.theoretical_fpa_overshoot_deg, 3),
                s.matches_in_constrained,
                s.cases_in_constrained,
                pct(s.matches_in_constrained, s.cases_in_constrained),
            ));
        }
        t.push_str(&format!(
            "wrote {}/cases.parquet, corridor.parquet, corridor_map.svg/.png\n",
            self.dir.display()
        ));
        t
    }
}
