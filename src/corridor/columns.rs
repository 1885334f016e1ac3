//! The corridor datasets: `cases.parquet` (one row per grid point, then the summary columns)
//! and `corridor.parquet` (one row per speed).

use super::bands::{CapturableBand, Coverage, TheoreticalCorridor};
use super::grid::GridPoint;
use crate::schema::{Field, CASE_ID};

/// A grid case: its id and point.
pub type GridCase = (u64, GridPoint);

pub const GRID_POINT: &[Field<GridCase>] = &[
    Field::u64(
        CASE_ID,
        "-",
        "0-based index in the grid (speed-major)",
        |c: &GridCase| c.0,
    ),
    Field::f64(
        "entry_speed_km_s",
        "km/s",
        "entry speed of the case, as the scenario's `entry.frame` reads it (metadata `aerocap.entry_frame`)",
        |c: &GridCase| Some(c.1.speed_km_s),
    ),
    Field::f64(
        "flight_path_angle_deg",
        "deg",
        "entry flight-path angle of the case",
        |c: &GridCase| Some(c.1.flight_path_angle_deg),
    ),
];

/// One speed of the corridor: the capturable band, the theoretical corridor (absent where
/// it was not computed) and the coverage of both by target matches.
pub struct CorridorRow {
    pub band: CapturableBand,
    pub theoretical: Option<TheoreticalCorridor>,
    pub coverage: Option<(Coverage, Coverage)>,
}

macro_rules! theo {
    ($name:expr, $field:ident, $meaning:expr) => {
        Field::f64($name, "deg", $meaning, |r: &CorridorRow| {
            r.theoretical.as_ref().and_then(|t| t.$field)
        })
    };
}

pub const CORRIDOR: &[Field<CorridorRow>] = &[
    Field::f64("entry_speed_km_s", "km/s", "grid speed (the scenario's `entry.frame`, metadata `aerocap.entry_frame`)", |r: &CorridorRow| Some(r.band.speed_km_s)),
    Field::f64("capturable_fpa_steep_deg", "deg", "steep end of the widest band of consecutive grid angles giving target match (null: none)", |r: &CorridorRow| r.band.fpa_steep_deg),
    Field::f64("capturable_fpa_shallow_deg", "deg", "shallow end of that band (null: none)", |r: &CorridorRow| r.band.fpa_shallow_deg),
    Field::f64("capturable_width_deg", "deg", "shallow - steep (0 when none)", |r: &CorridorRow| Some(r.band.width_deg)),
    Field::u64("target_matches", "-", "target matches at this speed (any angle)", |r: &CorridorRow| r.band.target_matches as u64),
    theo!("theoretical_fpa_undershoot_deg", fpa_undershoot_deg, "steepest entry reaching the target apoapsis at full lift up (bisection to --theoretical-tol-deg)"),
    theo!("theoretical_fpa_overshoot_deg", fpa_overshoot_deg, "shallowest entry brought down to the target apoapsis at full lift down"),
    theo!("theoretical_width_deg", width_deg, "overshoot - undershoot"),
    theo!("load_limit_fpa_deg", fpa_load_limit_deg, "steepest entry whose full-lift-up pass stays within the g, heat-flux and heat-load limits (null: within them over the whole bracket)"),
    theo!("constrained_fpa_steep_deg", fpa_constrained_steep_deg, "steep end of the theoretical corridor within the limits: max(undershoot, load limit)"),
    theo!("constrained_width_deg", constrained_width_deg, "overshoot - constrained steep end"),
    Field::f64("target_match_fraction_theoretical", "-", "fraction of this speed's grid cases inside the theoretical corridor that give target match", |r: &CorridorRow| r.coverage.and_then(|c| c.0.fraction())),
    Field::f64("target_match_fraction_constrained", "-", "the same inside the corridor within the limits", |r: &CorridorRow| r.coverage.and_then(|c| c.1.fraction())),
];
