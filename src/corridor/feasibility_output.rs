//! What `aerocap feasibility` writes: `feasibility.parquet`, the width charts with the
//! limiting trajectories' load contours, and `report.md` (`super::feasibility_report`).

use super::feasibility::{
    feasibility_columns, FeasibilityAxes, FeasibilityPoint, MAX_CHARTED_BALLISTIC_COEFFICIENTS,
};
use crate::scenario::Scenario;

/// `feasibility.parquet` (one row per point) and, for each of the first
/// [`MAX_CHARTED_BALLISTIC_COEFFICIENTS`] ballistic coefficients, the width charts with the
/// g-load, heat-flux and heat-load contours of the limiting trajectories.
pub fn write_feasibility(
    dir: &std::path::Path,
    s: &Scenario,
    axes: &FeasibilityAxes,
    pts: &[FeasibilityPoint],
    command_line: &str,
) -> Result<Vec<String>, crate::campaign::CampaignError> {
    std::fs::create_dir_all(dir).map_err(|e| crate::campaign::CampaignError::io(dir, e))?;
    let cols = feasibility_columns(axes, pts);
    let md = crate::output::standard_metadata(&s.to_toml(), s.entry.frame.name(), command_line);
    crate::output::write_parquet_atomic(&dir.join("feasibility.parquet"), cols, &md)?;
    let stems = charts(dir, s, axes, pts)?;
    let text = super::feasibility_report::report(s, axes, pts, &stems, command_line);
    crate::output::write_text_atomic(&dir.join("report.md"), &text)?;
    Ok(stems)
}

/// The width charts of each charted ballistic coefficient; their file stems.
fn charts(
    dir: &std::path::Path,
    s: &Scenario,
    axes: &FeasibilityAxes,
    pts: &[FeasibilityPoint],
) -> Result<Vec<String>, crate::campaign::CampaignError> {
    use crate::plots::{contour_chart, ChartText, Grid};
    let (nl, nb) = (
        axes.lift_to_drag.len(),
        axes.ballistic_coefficient_kg_m2.len(),
    );
    let xs = axes
        .v_infinity_km_s
        .clone()
        .unwrap_or_else(|| axes.speeds_km_s.clone());
    let x_desc = match axes.v_infinity_km_s {
        Some(_) => "arrival v-infinity [km/s]".to_string(),
        None => s.entry.frame.speed_axis_label(),
    };
    let mut stems = vec![];
    if xs.len() < 2 || nl < 2 {
        return Ok(stems);
    }
    for (k, beta) in axes
        .ballistic_coefficient_kg_m2
        .iter()
        .enumerate()
        .take(MAX_CHARTED_BALLISTIC_COEFFICIENTS)
    {
        // The points of this coefficient, speed-major then L/D: x-major as Grid wants.
        let of = |g: &dyn Fn(&FeasibilityPoint) -> Option<f64>| -> Vec<Option<f64>> {
            pts.iter()
                .enumerate()
                .filter(|(i, _)| i % nb == k)
                .map(|(_, p)| g(p))
                .collect()
        };
        let width = of(&|p| p.corridor.width_deg);
        let fill = Grid {
            xs: &xs,
            ys: &axes.lift_to_drag,
            z: &width,
        };
        for (name, desc, values) in [
            (
                "g_load",
                "peak g-load, full lift up at the undershoot [g]",
                of(&|p| p.undershoot.peak_g_load),
            ),
            (
                "heat_flux",
                "peak heat flux, full lift up at the undershoot [W/cm^2]",
                of(&|p| p.undershoot.peak_heat_flux_w_cm2),
            ),
            (
                "heat_load",
                "heat load, full lift down at the overshoot [kJ/cm^2]",
                of(&|p| p.overshoot.heat_load_kj_cm2),
            ),
        ] {
            let stem = format!("feasibility_beta{beta}_{name}");
            let title = format!(
                "Theoretical corridor width, {} (beta {beta} kg/m^2, target {} x {} km)",
                s.planet.name, s.target.apoapsis_altitude_km, s.target.periapsis_altitude_km
            );
            let text = ChartText {
                title: &title,
                x_desc: &x_desc,
                y_desc: "lift-to-drag ratio L/D [-]",
                fill_desc: "width [deg]",
                lines_desc: desc,
            };
            let lines = Grid {
                xs: &xs,
                ys: &axes.lift_to_drag,
                z: &values,
            };
            contour_chart(&dir.join(&stem), &text, &fill, &lines)?;
            stems.push(stem);
        }
    }
    Ok(stems)
}
