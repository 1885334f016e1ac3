//! `start:stop:step` ranges and speed x flight-path-angle grids.

use crate::campaign::CampaignError;
use crate::engine::{CaseSpec, RunConfig};
use crate::scenario::{Scenario, ScenarioError};
use crate::setup::validate;
use crate::simulate::case_from_scenario;

#[derive(Debug, Clone, PartialEq)]
pub struct Range {
    pub start: f64,
    pub stop: f64,
    pub step: f64,
}

/// Values per axis, and cases per grid: the grid is one batch held in memory (~0.5 kB per
/// case with its result); larger designs run as case-table campaigns (`run --cases`).
pub const MAX_AXIS_VALUES: f64 = 1.0e6;
pub const MAX_GRID_CASES: usize = 1_000_000;
/// Smallest bisection tolerance, deg: ~1e5 double-precision ulps of the 80 deg bracket, so
/// that the bisection always ends (in at most 37 halvings).
pub const MIN_TOLERANCE_DEG: f64 = 1e-9;

impl Range {
    /// How many values, computed without building them (f64: huge ranges stay finite).
    pub fn count(&self) -> f64 {
        ((self.stop - self.start) / self.step + 1e-6).floor() + 1.0
    }
    /// Inclusive values start, start + step, ... up to stop (within step/1e6).
    pub fn values(&self) -> Vec<f64> {
        let n = self.count() as usize;
        (0..n).map(|i| self.start + i as f64 * self.step).collect()
    }
}

/// Both axes of a speed x angle grid, sizes checked before anything is allocated.
pub fn grid_axes(speeds: &str, fpas: &str) -> Result<(Vec<f64>, Vec<f64>), CampaignError> {
    let (a, b) = (
        parse_range("--speeds", speeds)?,
        parse_range("--fpas", fpas)?,
    );
    let n = a.count() * b.count();
    if n > MAX_GRID_CASES as f64 {
        return Err(CampaignError::input("speeds", format!(
            "--speeds {speeds} x --fpas {fpas}: {n:.0} cases, at most {MAX_GRID_CASES} in one grid (a larger design runs as a case table: aerocap run --cases FILE)"
        )));
    }
    Ok((a.values(), b.values()))
}

/// A bisection tolerance in [`MIN_TOLERANCE_DEG`], 10] deg.
pub fn check_tolerance(flag: &str, tol_deg: f64) -> Result<(), CampaignError> {
    if tol_deg.is_finite() && (MIN_TOLERANCE_DEG..=10.0).contains(&tol_deg) {
        Ok(())
    } else {
        Err(CampaignError::input(field_of(flag), format!(
            "{flag} = {tol_deg}: allowed range [{MIN_TOLERANCE_DEG}, 10] deg (below, double precision cannot halve the bracket further)"
        )))
    }
}

/// Parse `start:stop:step` (e.g. `5:7:0.25`, `-30:-5:0.5`); a single number is a one-point range.
pub fn parse_range(flag: &str, s: &str) -> Result<Range, CampaignError> {
    parse_range_text(flag, s).map_err(|m| CampaignError::input(field_of(flag), m))
}

/// The input a flag sets: `--theoretical-tol-deg` -> `theoretical_tol_deg`.
fn field_of(flag: &str) -> String {
    flag.trim_start_matches('-').replace('-', "_")
}

fn parse_range_text(flag: &str, s: &str) -> Result<Range, String> {
    let parts: Vec<&str> = s.split(':').collect();
    let num = |x: &str| {
        x.trim()
            .parse::<f64>()
            .map_err(|_| format!("{flag} = {s}: `{x}` is not a number (expected start:stop:step)"))
    };
    let r = match parts.as_slice() {
        [a] => {
            let v = num(a)?;
            Range {
                start: v,
                stop: v,
                step: 1.0,
            }
        }
        [a, b, c] => Range {
            start: num(a)?,
            stop: num(b)?,
            step: num(c)?,
        },
        _ => return Err(format!("{flag} = {s}: expected start:stop:step")),
    };
    if !(r.start.is_finite() && r.stop.is_finite() && r.step.is_finite())
        || r.step <= 0.0
        || r.stop < r.start
    {
        return Err(format!(
            "{flag} = {s}: need finite start <= stop and step > 0"
        ));
    }
    let n = r.count();
    if n > MAX_AXIS_VALUES {
        return Err(format!(
            "{flag} = {s}: {n:.0} values, at most {MAX_AXIS_VALUES:.0}"
        ));
    }
    Ok(r)
}

/// One case of a grid with the inputs it varies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridPoint {
    pub speed_km_s: f64,
    pub flight_path_angle_deg: f64,
}

/// The speed x FPA grid (speed-major), each point a validated scenario.
pub fn speed_fpa_grid(
    s: &Scenario,
    cfg: &RunConfig,
    speeds: &[f64],
    fpas: &[f64],
) -> Result<(Vec<GridPoint>, Vec<CaseSpec>), ScenarioError> {
    if speeds.is_empty() || fpas.is_empty() {
        return Err(ScenarioError::range(
            "grid",
            "empty",
            "at least one speed and one flight-path angle",
        ));
    }
    let mut pts = Vec::with_capacity(speeds.len() * fpas.len());
    let mut cases = Vec::with_capacity(pts.capacity());
    for &v in speeds {
        for &g in fpas {
            let mut c = s.clone();
            c.entry.set_speed_km_s(v);
            c.entry.flight_path_angle_deg = g;
            validate(&c)?;
            cases.push(case_from_scenario(&c, cfg, false));
            pts.push(GridPoint {
                speed_km_s: v,
                flight_path_angle_deg: g,
            });
        }
    }
    Ok((pts, cases))
}
