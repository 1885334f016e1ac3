//! The drawn inputs of a Monte Carlo case (`cases.parquet` of `aerocap montecarlo`, before
//! the summary columns).

use super::Drawn;
use crate::schema::{Field, CASE_ID};

/// A case id with its draws.
pub type CaseRef = (u64, Drawn);

macro_rules! drawn {
    ($name:ident, $unit:expr, $meaning:expr) => {
        Field::f64(stringify!($name), $unit, $meaning, |c: &CaseRef| {
            Some(c.1.$name)
        })
    };
}

pub const DRAWS: &[Field<CaseRef>] = &[
    Field::u64(
        CASE_ID,
        "-",
        "case index; the draws depend on (seed, case_id) only",
        |c: &CaseRef| c.0,
    ),
    drawn!(
        entry_speed_km_s,
        "km/s",
        "dispersed entry speed, as the scenario's `entry.frame` reads it (metadata `aerocap.entry_frame`)"
    ),
    drawn!(
        flight_path_angle_deg,
        "deg",
        "dispersed entry flight-path angle"
    ),
    drawn!(heading_deg, "deg", "dispersed entry heading"),
    drawn!(latitude_deg, "deg", "dispersed entry latitude"),
    drawn!(
        density_bias,
        "-",
        "truth density factor 1 + draw, before the Gauss-Markov perturbation"
    ),
    drawn!(
        wind_scale_factor,
        "-",
        "truth wind factor 1 + draw on atmosphere.wind_scale (1: not dispersed)"
    ),
    drawn!(
        density_profile_weight,
        "-",
        "truth density profile weight: -1 low, 0 mean, +1 high envelope profile of the table"
    ),
    drawn!(
        lift_to_drag_scale,
        "-",
        "truth L/D factor (guidance keeps the nominal)"
    ),
    drawn!(
        ballistic_coefficient_scale,
        "-",
        "truth ballistic-coefficient factor (guidance keeps the nominal)"
    ),
    drawn!(nose_radius_m, "m", "truth nose radius"),
    drawn!(
        nav_position_error_km,
        "km",
        "navigation: initial position knowledge error magnitude (0: perfect navigation)"
    ),
    drawn!(
        nav_velocity_error_m_s,
        "m/s",
        "navigation: initial velocity knowledge error magnitude"
    ),
    drawn!(
        accel_bias_m_s2,
        "m/s^2",
        "navigation: accelerometer bias magnitude (inertial, constant)"
    ),
    drawn!(
        accel_scale,
        "-",
        "navigation: accelerometer scale-factor error (fraction)"
    ),
];
