//! `report.md` of `aerocap feasibility`: the axes, how many points have a corridor, the
//! widest and narrowest, and the charts with what each leaves out.

use super::feasibility::{FeasibilityAxes, FeasibilityPoint, MAX_CHARTED_BALLISTIC_COEFFICIENTS};
use crate::scenario::Scenario;
use std::fmt::Write;

fn axis(v: &[f64]) -> String {
    match (v.first(), v.last()) {
        (Some(a), Some(b)) if v.len() > 1 => format!("{a} .. {b} ({} values)", v.len()),
        (Some(a), _) => format!("{a}"),
        _ => "-".into(),
    }
}

/// The report's text for the chart of `pts` over `axes`, with the chart stems written.
pub fn report(
    s: &Scenario,
    axes: &FeasibilityAxes,
    pts: &[FeasibilityPoint],
    charts: &[String],
    command_line: &str,
) -> String {
    let mut o = format!(
        "# Feasibility: {}, {} x {} km target\n\n`{command_line}`\n\n",
        s.planet.name, s.target.apoapsis_altitude_km, s.target.periapsis_altitude_km
    );
    match &axes.v_infinity_km_s {
        Some(v) => {
            let _ = writeln!(o, "- arrival v-infinity: {} km/s", axis(v));
        }
        None => {
            let _ = writeln!(
                o,
                "- entry speed ({:?} frame): {} km/s",
                s.entry.frame,
                axis(&axes.speeds_km_s)
            );
        }
    }
    let _ = writeln!(o, "- L/D: {}", axis(&axes.lift_to_drag));
    let _ = writeln!(
        o,
        "- ballistic coefficient: {} kg/m^2",
        axis(&axes.ballistic_coefficient_kg_m2)
    );
    let widths: Vec<(f64, &FeasibilityPoint)> = pts
        .iter()
        .filter_map(|p| p.corridor.width_deg.map(|w| (w, p)))
        .collect();
    let _ = writeln!(
        o,
        "- {} points, {} with a theoretical corridor (full lift up .. full lift down), {} without",
        pts.len(),
        widths.len(),
        pts.len() - widths.len()
    );
    let describe = |(w, p): &(f64, &FeasibilityPoint)| {
        format!(
            "{w:.3} deg at {:.2} km/s, L/D {}, beta {} kg/m^2",
            p.point.speed_km_s, p.point.lift_to_drag, p.point.ballistic_coefficient_kg_m2
        )
    };
    let widest = widths.iter().max_by(|a, b| a.0.total_cmp(&b.0));
    let narrowest = widths.iter().min_by(|a, b| a.0.total_cmp(&b.0));
    if let (Some(w), Some(n)) = (widest, narrowest) {
        let _ = writeln!(o, "- widest {}; narrowest {}", describe(w), describe(n));
    }
    let charted = axes
        .ballistic_coefficient_kg_m2
        .len()
        .min(MAX_CHARTED_BALLISTIC_COEFFICIENTS);
    let _ = writeln!(
        o,
        "\nThe table of every point is `feasibility.parquet`. Charts: the width over speed x L/D with the limiting trajectories' contours, for the first {charted} of {} ballistic coefficients (blank cells: no corridor).\n",
        axes.ballistic_coefficient_kg_m2.len()
    );
    for stem in charts {
        let _ = writeln!(o, "![{stem}]({stem}.svg)\n");
    }
    if charts.is_empty() {
        let _ = writeln!(
            o,
            "No chart: a chart needs at least two speeds and two L/D values."
        );
    }
    o
}
