//! Corridor map like thesis figure 4.28: one coloured cell per (flight-path angle, speed)
//! case, by outcome class, with the theoretical corridor's edges (full lift up reaching the
//! target, full lift down) and the steep edge of the corridor within the load limits drawn
//! over the cells, speed by speed.

use super::bands::TheoreticalCorridor;
use super::grid::GridPoint;
use crate::engine::{Outcome, Summary};
use crate::plots::PlotResult;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

pub fn outcome_color(o: Outcome) -> RGBColor {
    match o {
        Outcome::TargetMatch => RGBColor(46, 160, 67),
        Outcome::TargetMiss => RGBColor(120, 170, 230),
        Outcome::Crash => RGBColor(60, 60, 60),
        Outcome::StructureFailure => RGBColor(220, 50, 47),
        Outcome::MaxHeatFlux => RGBColor(245, 150, 30),
        Outcome::Burnout => RGBColor(150, 80, 180),
        Outcome::Failed => RGBColor(255, 0, 255),
        Outcome::TimeLimit => RGBColor(120, 120, 120),
    }
}

/// The theoretical corridor's edges (undershoot, overshoot) on the map.
pub const THEORETICAL_EDGE_COLOR: RGBColor = RGBColor(0, 0, 0);
/// The steep edge of the corridor within the limits, where it is steeper-bounded by a limit.
pub const LIMIT_EDGE_COLOR: RGBColor = RGBColor(255, 215, 0);

/// One edge to draw: its legend entry (None: it shares the entry of the edge before it, as
/// the lift-down edge shares the lift-up edge's colour and "theoretical corridor"), colour,
/// and the (FPA, speed) point of each speed that has it.
struct Edge {
    legend: Option<&'static str>,
    color: RGBColor,
    points: Vec<(f64, f64)>,
}

/// The edges to draw.
fn edges(theoretical: &[TheoreticalCorridor]) -> [Edge; 3] {
    let line = |f: fn(&TheoreticalCorridor) -> Option<f64>| -> Vec<(f64, f64)> {
        theoretical
            .iter()
            .filter_map(|t| Some((f(t)?, t.speed_km_s)))
            .collect()
    };
    [
        Edge {
            legend: Some("theoretical corridor"),
            color: THEORETICAL_EDGE_COLOR,
            points: line(|t| t.fpa_undershoot_deg),
        },
        Edge {
            legend: None,
            color: THEORETICAL_EDGE_COLOR,
            points: line(|t| t.fpa_overshoot_deg),
        },
        Edge {
            legend: Some("within the limits"),
            color: LIMIT_EDGE_COLOR,
            points: line(|t| t.fpa_constrained_steep_deg),
        },
    ]
}

fn step_of(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v.dedup();
    v.windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::INFINITY, f64::min)
        .min(1.0e9)
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    (title, speed_label): (&str, &str),
    pts: &[GridPoint],
    sums: &[&Summary],
    theoretical: &[TheoreticalCorridor],
) -> PlotResult {
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| crate::plots::PlotError::draw(x);
    let xs: Vec<f64> = pts.iter().map(|p| p.flight_path_angle_deg).collect();
    let ys: Vec<f64> = pts.iter().map(|p| p.speed_km_s).collect();
    let (dx, dy) = (step_of(xs.clone()), step_of(ys.clone()));
    let dx = if dx.is_finite() { dx } else { 1.0 };
    let dy = if dy.is_finite() { dy } else { 0.25 };
    let (x0, x1) = (
        xs.iter().cloned().fold(f64::INFINITY, f64::min) - dx / 2.0,
        xs.iter().cloned().fold(f64::NEG_INFINITY, f64::max) + dx / 2.0,
    );
    let (y0, y1) = (
        ys.iter().cloned().fold(f64::INFINITY, f64::min) - dy / 2.0,
        ys.iter().cloned().fold(f64::NEG_INFINITY, f64::max) + dy / 2.0,
    );
    let (plot, legend) = root.split_horizontally(root.dim_in_pixel().0 - 190);
    let mut chart = ChartBuilder::on(&plot)
        .caption(title, ("sans-serif", 20))
        .margin(10)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_label_formatter(&crate::plots::tick_label)
        .y_label_formatter(&crate::plots::tick_label)
        .x_desc("entry flight-path angle [deg]")
        .y_desc(speed_label)
        .disable_mesh()
        .draw()
        .map_err(e)?;
    chart
        .draw_series(pts.iter().zip(sums).map(|(p, s)| {
            let (x, y) = (p.flight_path_angle_deg, p.speed_km_s);
            Rectangle::new(
                [(x - dx / 2.0, y - dy / 2.0), (x + dx / 2.0, y + dy / 2.0)],
                outcome_color(s.outcome).filled(),
            )
        }))
        .map_err(e)?;
    let lines = edges(theoretical);
    for Edge { color, points, .. } in &lines {
        let inside = points
            .iter()
            .filter(|(x, y)| (x0..=x1).contains(x) && (y0..=y1).contains(y));
        chart
            .draw_series(LineSeries::new(inside.copied(), color.stroke_width(3)))
            .map_err(e)?;
    }
    let present: Vec<Outcome> = Outcome::ALL
        .iter()
        .copied()
        .filter(|o| sums.iter().any(|s| s.outcome == *o))
        .collect();
    draw_legend(&legend, &present, &lines)
}

/// The legend: each outcome present, then each edge drawn.
fn draw_legend<DB: DrawingBackend>(
    legend: &DrawingArea<DB, Shift>,
    present: &[Outcome],
    lines: &[Edge],
) -> PlotResult {
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| crate::plots::PlotError::draw(x);
    for (i, o) in present.iter().enumerate() {
        let y = 60 + 28 * i as i32;
        legend
            .draw(&Rectangle::new(
                [(10, y), (30, y + 18)],
                outcome_color(*o).filled(),
            ))
            .map_err(e)?;
        legend
            .draw(&Text::new(
                o.as_str().to_string(),
                (38, y + 2),
                ("sans-serif", 15),
            ))
            .map_err(e)?;
    }
    let mut y = 60 + 28 * present.len() as i32 + 14;
    // One legend entry per colour: the lift-down edge shares the lift-up edge's.
    let shown = lines
        .iter()
        .filter(|l| !l.points.is_empty())
        .filter_map(|l| Some((l.legend?, l.color)));
    for (text, color) in shown {
        legend
            .draw(&Rectangle::new([(10, y + 7), (30, y + 11)], color.filled()))
            .map_err(e)?;
        legend
            .draw(&Text::new(text, (38, y + 2), ("sans-serif", 15)))
            .map_err(e)?;
        y += 28;
    }
    Ok(())
}

/// Write `<stem>.svg` and `<stem>.png`.
pub fn corridor_map(
    stem: &Path,
    (title, speed_label): (&str, &str),
    pts: &[GridPoint],
    sums: &[&Summary],
    theoretical: &[TheoreticalCorridor],
) -> PlotResult {
    crate::plots::svg_and_png(
        stem,
        (900, 520),
        |r| draw(r, (title, speed_label), pts, sums, theoretical),
        |r| draw(r, (title, speed_label), pts, sums, theoretical),
    )
}
