//! Feasibility charts (AMAT's headline product): the theoretical corridor width over a grid
//! of arrival speeds, L/D and ballistic coefficients, with the peak g-load, heat flux and
//! heat load along each limiting trajectory (full lift up at the undershoot angle, full lift
//! down at the overshoot angle). Every point's bisections advance together as one lockstep
//! batch ([`super::bands::theoretical_at`]); the limiting trajectories fly as one more.

use super::bands::{theoretical_at, CorridorPoint, OpenLoop, TheoreticalCorridor};
use crate::engine::Summary;
use crate::scenario::{arrival, Scenario, ScenarioError};

/// The grid's axes: each value of each axis against every value of the others.
#[derive(Debug, Clone, PartialEq)]
pub struct FeasibilityAxes {
    /// Arrival speeds, km/s (None: `speeds_km_s` are interface speeds).
    pub v_infinity_km_s: Option<Vec<f64>>,
    /// Interface speeds in the scenario's entry frame (from `v_infinity_km_s` when given).
    pub speeds_km_s: Vec<f64>,
    pub lift_to_drag: Vec<f64>,
    pub ballistic_coefficient_kg_m2: Vec<f64>,
}

impl FeasibilityAxes {
    /// Axes over interface speeds, or over arrival speeds (vis-viva at the interface of `s`).
    pub fn new(
        s: &Scenario,
        speeds: Speeds,
        lift_to_drag: Vec<f64>,
        ballistic_coefficient_kg_m2: Vec<f64>,
    ) -> FeasibilityAxes {
        let (v_inf, speeds_km_s) = match speeds {
            Speeds::Interface(v) => (None, v),
            Speeds::VInfinity(v) => {
                let at = |x: f64| arrival::interface_speed_km_s(&s.entry, &s.planet, x);
                (Some(v.clone()), v.iter().map(|&x| at(x)).collect())
            }
        };
        FeasibilityAxes {
            v_infinity_km_s: v_inf,
            speeds_km_s,
            lift_to_drag,
            ballistic_coefficient_kg_m2,
        }
    }

    pub fn points(&self) -> usize {
        self.speeds_km_s.len() * self.lift_to_drag.len() * self.ballistic_coefficient_kg_m2.len()
    }
}

/// The axes as the user writes them (`start:stop:step` each).
#[derive(Debug, Clone, Copy)]
pub struct AxesText<'a> {
    pub v_infinity: Option<&'a str>,
    pub speeds: Option<&'a str>,
    pub lift_to_drag: &'a str,
    /// None: the scenario's ballistic coefficient.
    pub ballistic_coefficients: Option<&'a str>,
}

impl FeasibilityAxes {
    /// Parse the axes of `text` over the scenario `s`, at most [`MAX_FEASIBILITY_POINTS`]
    /// points; `name` spells each input's name as the caller's user wrote it (a flag or a
    /// keyword argument), and errors start with it.
    pub fn parse(
        s: &Scenario,
        text: AxesText,
        name: impl Fn(&str) -> String,
    ) -> Result<FeasibilityAxes, crate::campaign::CampaignError> {
        use crate::campaign::CampaignError;
        let axis = |key: &str, v: &str| super::parse_range(&name(key), v).map(|r| r.values());
        let speeds = match (text.v_infinity, text.speeds) {
            (Some(v), _) => Speeds::VInfinity(axis("v_infinity", v)?),
            (None, Some(v)) => Speeds::Interface(axis("speeds", v)?),
            (None, None) => {
                return Err(CampaignError::input(
                    "speeds",
                    format!(
                        "{}: give the speed axis, {} or {} (start:stop:step)",
                        name("speeds"),
                        name("v_infinity"),
                        name("speeds")
                    ),
                ))
            }
        };
        let betas = match text.ballistic_coefficients {
            Some(b) => axis("ballistic_coefficients", b)?,
            None => vec![s.vehicle.ballistic_coefficient_kg_m2],
        };
        let axes = FeasibilityAxes::new(s, speeds, axis("lift_to_drag", text.lift_to_drag)?, betas);
        if axes.points() > MAX_FEASIBILITY_POINTS {
            return Err(CampaignError::input(
                "points",
                format!(
                    "points: {} > {MAX_FEASIBILITY_POINTS} (the most in one chart)",
                    axes.points()
                ),
            ));
        }
        Ok(axes)
    }
}

/// How the speed axis is given.
#[derive(Debug, Clone, PartialEq)]
pub enum Speeds {
    Interface(Vec<f64>),
    VInfinity(Vec<f64>),
}

/// The loads along one limiting trajectory.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Loads {
    pub peak_g_load: Option<f64>,
    pub peak_heat_flux_w_cm2: Option<f64>,
    pub heat_load_kj_cm2: Option<f64>,
}

impl Loads {
    fn of(s: &Summary) -> Loads {
        Loads {
            peak_g_load: Some(s.peak_g_load),
            peak_heat_flux_w_cm2: Some(s.peak_heat_flux_w_cm2),
            heat_load_kj_cm2: Some(s.heat_load_kj_cm2),
        }
    }
}

/// One point of the chart.
#[derive(Debug, Clone, PartialEq)]
pub struct FeasibilityPoint {
    pub v_infinity_km_s: Option<f64>,
    pub point: CorridorPoint,
    pub corridor: TheoreticalCorridor,
    /// Full lift up at the undershoot angle (None without one).
    pub undershoot: Loads,
    /// Full lift down at the overshoot angle.
    pub overshoot: Loads,
}

/// Most points of one chart (each point flies five bisections of about 17 halvings).
pub const MAX_FEASIBILITY_POINTS: usize = 100_000;

/// The chart over `axes` (speed-major, then L/D, then ballistic coefficient), bisected in
/// `bracket` (deg) to `tol_deg`.
pub fn feasibility(
    s: &Scenario,
    axes: &FeasibilityAxes,
    bracket: (f64, f64),
    tol_deg: f64,
) -> Result<Vec<FeasibilityPoint>, ScenarioError> {
    let ol = OpenLoop::new(s)?;
    let mut grid = vec![];
    for (i, &v) in axes.speeds_km_s.iter().enumerate() {
        for &ld in &axes.lift_to_drag {
            for &beta in &axes.ballistic_coefficient_kg_m2 {
                let v_inf = axes.v_infinity_km_s.as_ref().map(|a| a[i]);
                grid.push((
                    v_inf,
                    CorridorPoint {
                        speed_km_s: v,
                        lift_to_drag: ld,
                        ballistic_coefficient_kg_m2: beta,
                    },
                ));
            }
        }
    }
    let points: Vec<CorridorPoint> = grid.iter().map(|g| g.1).collect();
    let corridors = theoretical_at(&ol, &points, bracket, tol_deg)?;
    // The limiting trajectories: lift up at each undershoot root, lift down at each
    // overshoot root (where there is one).
    let mut flights = vec![];
    for (p, c) in points.iter().zip(&corridors) {
        if let Some(u) = c.fpa_undershoot_deg {
            flights.push((*p, u, 0.0));
        }
        if let Some(d) = c.fpa_overshoot_deg {
            flights.push((*p, d, 180.0));
        }
    }
    let mut flown = ol.fly(&flights)?.into_iter();
    Ok(grid
        .into_iter()
        .zip(corridors)
        .map(|((v_inf, point), corridor)| {
            let mut next = |root: Option<f64>| {
                root.and_then(|_| flown.next())
                    .map_or(Loads::default(), |s| Loads::of(&s))
            };
            let undershoot = next(corridor.fpa_undershoot_deg);
            let overshoot = next(corridor.fpa_overshoot_deg);
            FeasibilityPoint {
                v_infinity_km_s: v_inf,
                point,
                corridor,
                undershoot,
                overshoot,
            }
        })
        .collect())
}

/// The columns of `feasibility.parquet` (one row per point).
pub fn feasibility_columns(
    axes: &FeasibilityAxes,
    pts: &[FeasibilityPoint],
) -> Vec<crate::output::Column> {
    use crate::output::Column;
    let f = |g: &dyn Fn(&FeasibilityPoint) -> Option<f64>| pts.iter().map(g).collect::<Vec<_>>();
    let mut cols = vec![];
    if axes.v_infinity_km_s.is_some() {
        cols.push(Column::F64("v_infinity_km_s", f(&|p| p.v_infinity_km_s)));
    }
    cols.extend([
        Column::F64("entry_speed_km_s", f(&|p| Some(p.point.speed_km_s))),
        Column::F64("lift_to_drag", f(&|p| Some(p.point.lift_to_drag))),
        Column::F64(
            "ballistic_coefficient_kg_m2",
            f(&|p| Some(p.point.ballistic_coefficient_kg_m2)),
        ),
        Column::F64(
            "theoretical_fpa_undershoot_deg",
            f(&|p| p.corridor.fpa_undershoot_deg),
        ),
        Column::F64(
            "theoretical_fpa_overshoot_deg",
            f(&|p| p.corridor.fpa_overshoot_deg),
        ),
        Column::F64("theoretical_width_deg", f(&|p| p.corridor.width_deg)),
        Column::F64(
            "constrained_fpa_steep_deg",
            f(&|p| p.corridor.fpa_constrained_steep_deg),
        ),
        Column::F64(
            "constrained_width_deg",
            f(&|p| p.corridor.constrained_width_deg),
        ),
        Column::F64("peak_g_load_undershoot", f(&|p| p.undershoot.peak_g_load)),
        Column::F64(
            "peak_heat_flux_w_cm2_undershoot",
            f(&|p| p.undershoot.peak_heat_flux_w_cm2),
        ),
        Column::F64(
            "heat_load_kj_cm2_undershoot",
            f(&|p| p.undershoot.heat_load_kj_cm2),
        ),
        Column::F64("peak_g_load_overshoot", f(&|p| p.overshoot.peak_g_load)),
        Column::F64(
            "peak_heat_flux_w_cm2_overshoot",
            f(&|p| p.overshoot.peak_heat_flux_w_cm2),
        ),
        Column::F64(
            "heat_load_kj_cm2_overshoot",
            f(&|p| p.overshoot.heat_load_kj_cm2),
        ),
    ]);
    cols
}

/// Charts drawn per ballistic coefficient (the first ones of the axis).
pub const MAX_CHARTED_BALLISTIC_COEFFICIENTS: usize = 4;
