//! Corridors.
//!
//! - Capturable corridor (thesis 4.4): per speed, the band of consecutive grid flight-path
//!   angles that all give a target match (the widest such band).
//! - Theoretical corridor (AMAT's corridor width): per speed, the steepest entry that still
//!   reaches the target apoapsis at full lift up (undershoot limit) and the shallowest that
//!   still gets down to it at full lift down (overshoot limit), by batched bisection to
//!   `tol_deg`; width = overshoot - undershoot.
//! - The theoretical corridor within the limits: its steep end moved to where the
//!   full-lift-up trajectory stops breaking the g-load, heat-flux or heat-load limit.

use super::grid::GridPoint;
use crate::engine::{run_batch, Outcome, RunConfig, Summary};
use crate::scenario::{GuidanceMode, Scenario, ScenarioError};
use crate::simulate::case_from_scenario;

#[derive(Debug, Clone, PartialEq)]
pub struct CapturableBand {
    pub speed_km_s: f64,
    /// `None` where no grid angle matches.
    pub fpa_steep_deg: Option<f64>,
    pub fpa_shallow_deg: Option<f64>,
    pub width_deg: f64,
    pub target_matches: usize,
}

/// Per speed (in first-seen order), the widest run of consecutive target matches in FPA.
pub fn capturable(points: &[GridPoint], summaries: &[&Summary]) -> Vec<CapturableBand> {
    let mut speeds: Vec<f64> = vec![];
    for p in points {
        if !speeds.contains(&p.speed_km_s) {
            speeds.push(p.speed_km_s);
        }
    }
    speeds
        .into_iter()
        .map(|v| {
            let mut row: Vec<(f64, bool)> = points
                .iter()
                .zip(summaries)
                .filter(|(p, _)| p.speed_km_s == v)
                .map(|(p, s)| (p.flight_path_angle_deg, s.outcome == Outcome::TargetMatch))
                .collect();
            row.sort_by(|a, b| a.0.total_cmp(&b.0));
            let (mut best, mut cur): (Option<(usize, usize)>, Option<usize>) = (None, None);
            for (i, &(_, ok)) in row.iter().enumerate() {
                if ok {
                    let start = *cur.get_or_insert(i);
                    if best.is_none_or(|(a, b)| i - start > b - a) {
                        best = Some((start, i));
                    }
                } else {
                    cur = None;
                }
            }
            let (steep, shallow) = match best {
                Some((a, b)) => (Some(row[a].0), Some(row[b].0)),
                None => (None, None),
            };
            CapturableBand {
                speed_km_s: v,
                fpa_steep_deg: steep,
                fpa_shallow_deg: shallow,
                width_deg: match (steep, shallow) {
                    (Some(a), Some(b)) => b - a,
                    _ => 0.0,
                },
                target_matches: row.iter().filter(|r| r.1).count(),
            }
        })
        .collect()
}

#[derive(Debug, Clone, PartialEq)]
pub struct TheoreticalCorridor {
    pub speed_km_s: f64,
    /// Full lift up: steepest FPA reaching the target apoapsis (None: no root in the bracket).
    pub fpa_undershoot_deg: Option<f64>,
    /// Full lift down: shallowest FPA still brought down to the target apoapsis.
    pub fpa_overshoot_deg: Option<f64>,
    pub width_deg: Option<f64>,
    /// The steepest FPA at which the full-lift-up trajectory stays within the g-load,
    /// heat-flux and heat-load limits (None: within them over the whole bracket).
    pub fpa_load_limit_deg: Option<f64>,
    /// The theoretical corridor within the limits: [max(undershoot, load limit), overshoot].
    /// Inside it some bank profile reaches the target and full lift up, the gentlest, keeps
    /// the loads legal; steeper, even full lift up breaks a limit.
    pub fpa_constrained_steep_deg: Option<f64>,
    pub constrained_width_deg: Option<f64>,
}

/// What a bisection job finds the boundary of, along the entry flight-path angle.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Criterion {
    /// Apoapsis miss: negative on the steep side (crash or trapped = -inf), hyperbolic +inf.
    Apoapsis,
    /// Limit minus the peak value (negative where the limit is broken, on the steep side).
    GLoad,
    HeatFlux,
    HeatLoad,
}

/// The signed value of a criterion, negative on the steep side of its boundary.
fn signed(c: Criterion, s: &Summary, cfg: &RunConfig) -> f64 {
    match c {
        Criterion::Apoapsis => match (s.outcome, s.apoapsis_altitude_km) {
            // Trapped in the atmosphere at sim.max_time_s is on the steep side too.
            (Outcome::Crash | Outcome::Failed | Outcome::TimeLimit, _) => f64::NEG_INFINITY,
            (_, Some(a)) => a - cfg.target_apoapsis_altitude_km,
            (_, None) => f64::INFINITY,
        },
        Criterion::GLoad => cfg.max_g_load - s.peak_g_load,
        Criterion::HeatFlux => cfg.max_heat_flux_w_cm2 - s.peak_heat_flux_w_cm2,
        Criterion::HeatLoad => cfg.max_heat_load_kj_cm2 - s.heat_load_kj_cm2,
    }
}

/// One vehicle at one entry speed whose theoretical corridor is sought.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CorridorPoint {
    /// Entry speed in the scenario's entry frame, km/s.
    pub speed_km_s: f64,
    pub lift_to_drag: f64,
    pub ballistic_coefficient_kg_m2: f64,
}

/// One bracket per (point, bank, criterion): the bank (deg) and what it bisects.
const JOBS: [(f64, Criterion); 5] = [
    (0.0, Criterion::Apoapsis),
    (180.0, Criterion::Apoapsis),
    (0.0, Criterion::GLoad),
    (0.0, Criterion::HeatFlux),
    (0.0, Criterion::HeatLoad),
];

/// The open-loop scenario and run settings every corridor flight shares.
pub(crate) struct OpenLoop {
    base: Scenario,
    cfg: RunConfig,
}

impl OpenLoop {
    pub(crate) fn new(s: &Scenario) -> Result<OpenLoop, ScenarioError> {
        let mut base = s.clone();
        base.guidance.mode = GuidanceMode::ConstantBank;
        let cfg = crate::setup::run_config(&base)
            .map_err(|e| ScenarioError::range("atmosphere", e.to_string(), "a loadable model"))?;
        Ok(OpenLoop { base, cfg })
    }

    /// Fly each (point, entry angle deg, bank deg) in one batch.
    pub(crate) fn fly(
        &self,
        flights: &[(CorridorPoint, f64, f64)],
    ) -> Result<Vec<Summary>, ScenarioError> {
        let cases = flights
            .iter()
            .map(|&(p, fpa, bank)| {
                let mut c = self.base.clone();
                c.entry.set_speed_km_s(p.speed_km_s);
                c.vehicle.lift_to_drag = p.lift_to_drag;
                c.vehicle.ballistic_coefficient_kg_m2 = p.ballistic_coefficient_kg_m2;
                c.entry.flight_path_angle_deg = fpa;
                c.guidance.constant_bank_deg = bank;
                crate::setup::validate(&c)?;
                Ok(case_from_scenario(&c, &self.cfg, false))
            })
            .collect::<Result<Vec<_>, ScenarioError>>()?;
        Ok(run_batch(&self.cfg, &cases)
            .into_iter()
            .map(|o| o.summary)
            .collect())
    }
}

/// Batched bisection over all speeds, both bank limits and the load limits at once, in
/// [fpa_lo, fpa_hi]. A load limit that holds over the whole bracket binds nowhere.
pub fn theoretical(
    s: &Scenario,
    speeds: &[f64],
    fpa_lo: f64,
    fpa_hi: f64,
    tol_deg: f64,
) -> Result<Vec<TheoreticalCorridor>, ScenarioError> {
    let points: Vec<CorridorPoint> = speeds
        .iter()
        .map(|&v| CorridorPoint {
            speed_km_s: v,
            lift_to_drag: s.vehicle.lift_to_drag,
            ballistic_coefficient_kg_m2: s.vehicle.ballistic_coefficient_kg_m2,
        })
        .collect();
    theoretical_at(&OpenLoop::new(s)?, &points, (fpa_lo, fpa_hi), tol_deg)
}

/// The brackets after bisection: (lo, hi) per job, whether its ends straddled the root,
/// and the shallow end's value (a limit broken over the whole bracket).
struct Brackets {
    lo: Vec<f64>,
    hi: Vec<f64>,
    valid: Vec<bool>,
    f_hi: Vec<f64>,
}

/// Every (point, job) bracket of `points` bisected together, one batch per step.
fn bisect(
    ol: &OpenLoop,
    points: &[CorridorPoint],
    (fpa_lo, fpa_hi): (f64, f64),
    tol_deg: f64,
) -> Result<Brackets, ScenarioError> {
    let jobs: Vec<(CorridorPoint, f64, Criterion)> = points
        .iter()
        .flat_map(|&p| JOBS.iter().map(move |&(b, c)| (p, b, c)))
        .collect();
    let eval = |fpas: &[f64]| -> Result<Vec<f64>, ScenarioError> {
        let flights: Vec<_> = jobs.iter().zip(fpas).map(|(j, &g)| (j.0, g, j.1)).collect();
        Ok(ol
            .fly(&flights)?
            .iter()
            .zip(&jobs)
            .map(|(sum, j)| signed(j.2, sum, &ol.cfg))
            .collect())
    };
    let tol_deg = tol_deg.max(super::grid::MIN_TOLERANCE_DEG);
    let mut lo = vec![fpa_lo; jobs.len()];
    let mut hi = vec![fpa_hi; jobs.len()];
    let f_lo = eval(&lo)?;
    let f_hi = eval(&hi)?;
    let valid: Vec<bool> = f_lo
        .iter()
        .zip(&f_hi)
        .map(|(a, b)| *a < 0.0 && *b >= 0.0)
        .collect();
    while lo.iter().zip(&hi).any(|(a, b)| b - a > tol_deg) {
        let mid: Vec<f64> = lo.iter().zip(&hi).map(|(a, b)| 0.5 * (a + b)).collect();
        let f = eval(&mid)?;
        for i in 0..jobs.len() {
            if hi[i] - lo[i] > tol_deg {
                if f[i] < 0.0 {
                    lo[i] = mid[i];
                } else {
                    hi[i] = mid[i];
                }
            }
        }
    }
    Ok(Brackets {
        lo,
        hi,
        valid,
        f_hi,
    })
}

/// The theoretical corridor of each point, every bisection of every point in lockstep.
pub(crate) fn theoretical_at(
    ol: &OpenLoop,
    points: &[CorridorPoint],
    bracket: (f64, f64),
    tol_deg: f64,
) -> Result<Vec<TheoreticalCorridor>, ScenarioError> {
    let b = bisect(ol, points, bracket, tol_deg)?;
    let n = JOBS.len();
    Ok(points
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let root = |i: usize| {
                let j = k * n + i;
                b.valid[j].then(|| 0.5 * (b.lo[j] + b.hi[j]))
            };
            let (up, down) = (root(0), root(1));
            // A limit broken over the whole bracket leaves no legal entry: its boundary is
            // the shallow end.
            let limit = |i: usize| root(i).or((b.f_hi[k * n + i] < 0.0).then_some(bracket.1));
            let load = [limit(2), limit(3), limit(4)]
                .into_iter()
                .flatten()
                .reduce(f64::max);
            let steep = up.map(|u| load.map_or(u, |l| u.max(l)));
            TheoreticalCorridor {
                speed_km_s: p.speed_km_s,
                fpa_undershoot_deg: up,
                fpa_overshoot_deg: down,
                width_deg: up.zip(down).map(|(u, d)| d - u),
                fpa_load_limit_deg: load,
                fpa_constrained_steep_deg: steep,
                constrained_width_deg: steep.zip(down).map(|(u, d)| (d - u).max(0.0)),
            }
        })
        .collect())
}

/// How much of a corridor the grid's guided cases capture: target matches over the grid
/// cases whose entry angle lies inside it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Coverage {
    pub cases: usize,
    pub target_matches: usize,
}

impl Coverage {
    pub fn fraction(&self) -> Option<f64> {
        (self.cases > 0).then(|| self.target_matches as f64 / self.cases as f64)
    }
}

/// Per speed (in the order of `theo`): coverage of the theoretical corridor and of the
/// theoretical corridor within the limits.
pub fn coverage(
    points: &[GridPoint],
    summaries: &[&Summary],
    theo: &[TheoreticalCorridor],
) -> Vec<(Coverage, Coverage)> {
    theo.iter()
        .map(|t| {
            let mut full = Coverage::default();
            let mut legal = Coverage::default();
            for (p, s) in points.iter().zip(summaries) {
                if p.speed_km_s != t.speed_km_s {
                    continue;
                }
                let g = p.flight_path_angle_deg;
                let matched = (s.outcome == Outcome::TargetMatch) as usize;
                let inside = |lo: Option<f64>| {
                    lo.zip(t.fpa_overshoot_deg)
                        .is_some_and(|(a, b)| g >= a && g <= b)
                };
                if inside(t.fpa_undershoot_deg) {
                    full.cases += 1;
                    full.target_matches += matched;
                }
                if inside(t.fpa_constrained_steep_deg) {
                    legal.cases += 1;
                    legal.target_matches += matched;
                }
            }
            (full, legal)
        })
        .collect()
}
