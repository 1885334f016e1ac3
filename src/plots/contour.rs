//! A filled grid with contour lines over it: the feasibility chart's corridor width
//! (colour) with one load's contours (lines by marching squares, each level labelled).

use super::PlotResult;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// A value per node of an `xs` x `ys` grid (x-major: `z[i * ys.len() + j]`).
pub struct Grid<'a> {
    pub xs: &'a [f64],
    pub ys: &'a [f64],
    pub z: &'a [Option<f64>],
}

impl Grid<'_> {
    fn at(&self, i: usize, j: usize) -> Option<f64> {
        self.z[i * self.ys.len() + j]
    }

    fn range(&self) -> Option<(f64, f64)> {
        let vals = self.z.iter().flatten().copied().filter(|v| v.is_finite());
        vals.fold(None, |r, v| {
            Some(r.map_or((v, v), |(a, b): (f64, f64)| (a.min(v), b.max(v))))
        })
    }
}

/// Labels and units of a chart.
pub struct ChartText<'a> {
    pub title: &'a str,
    pub x_desc: &'a str,
    pub y_desc: &'a str,
    /// The fill's name and unit (colour bar).
    pub fill_desc: &'a str,
    /// The contours' name and unit.
    pub lines_desc: &'a str,
}

/// Five contour levels over [lo, hi], rounded to two significant digits.
pub fn levels(lo: f64, hi: f64) -> Vec<f64> {
    // Also empty for a NaN bound.
    if hi.partial_cmp(&lo) != Some(std::cmp::Ordering::Greater) {
        return vec![];
    }
    let mut out: Vec<f64> = (1..=5)
        .map(|k| {
            let v = lo + (hi - lo) * k as f64 / 6.0;
            let mag = 10f64.powf(v.abs().log10().floor() - 1.0);
            (v / mag).round() * mag
        })
        .collect();
    out.dedup();
    out
}

/// Colour of a fill value in [lo, hi]: pale yellow to dark blue.
fn ramp(t: f64) -> RGBColor {
    let t = t.clamp(0.0, 1.0);
    let mix = |a: f64, b: f64| (a + (b - a) * t).round() as u8;
    RGBColor(mix(255.0, 37.0), mix(255.0, 52.0), mix(204.0, 148.0))
}

/// Where level `l` crosses the edge from node a to node b (linear), if it does.
fn crossing(a: (f64, f64, f64), b: (f64, f64, f64), l: f64) -> Option<(f64, f64)> {
    if (a.2 - l) * (b.2 - l) >= 0.0 || a.2 == b.2 {
        return None;
    }
    let t = (l - a.2) / (b.2 - a.2);
    Some((a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1)))
}

/// The segments of level `l` over the grid (marching squares; a saddle's four crossings
/// are joined in edge order).
pub fn segments(g: &Grid, l: f64) -> Vec<((f64, f64), (f64, f64))> {
    let mut out = vec![];
    for i in 0..g.xs.len().saturating_sub(1) {
        for j in 0..g.ys.len().saturating_sub(1) {
            let node = |di: usize, dj: usize| {
                g.at(i + di, j + dj)
                    .map(|z| (g.xs[i + di], g.ys[j + dj], z))
            };
            let (Some(a), Some(b), Some(c), Some(d)) =
                (node(0, 0), node(1, 0), node(1, 1), node(0, 1))
            else {
                continue;
            };
            let pts: Vec<(f64, f64)> = [(a, b), (b, c), (c, d), (d, a)]
                .iter()
                .filter_map(|&(p, q)| crossing(p, q, l))
                .collect();
            for pair in pts.chunks_exact(2) {
                out.push((pair[0], pair[1]));
            }
        }
    }
    out
}

/// Write `<stem>.svg` and `<stem>.png`.
pub fn contour_chart(stem: &Path, text: &ChartText, fill: &Grid, lines: &Grid) -> PlotResult {
    super::svg_and_png(
        stem,
        (900, 600),
        |r| draw(r, text, fill, lines),
        |r| draw(r, text, fill, lines),
    )
}

fn half_step(v: &[f64]) -> f64 {
    if v.len() < 2 {
        return 0.5;
    }
    0.5 * (v[1] - v[0])
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    text: &ChartText,
    fill: &Grid,
    lines: &Grid,
) -> PlotResult {
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| super::PlotError::draw(x);
    let (hx, hy) = (half_step(fill.xs), half_step(fill.ys));
    let (x0, x1) = (fill.xs[0] - hx, fill.xs[fill.xs.len() - 1] + hx);
    let (y0, y1) = (fill.ys[0] - hy, fill.ys[fill.ys.len() - 1] + hy);
    let (plot, bar) = root.split_horizontally(root.dim_in_pixel().0 - 170);
    let mut chart = ChartBuilder::on(&plot)
        .caption(text.title, ("sans-serif", 17))
        .margin(10)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_label_formatter(&crate::plots::tick_label)
        .y_label_formatter(&crate::plots::tick_label)
        .x_desc(text.x_desc)
        .y_desc(text.y_desc)
        .disable_mesh()
        .draw()
        .map_err(e)?;
    let (lo, hi) = fill.range().unwrap_or((0.0, 1.0));
    let span = (hi - lo).max(1e-12);
    let cells = fill.xs.iter().enumerate().flat_map(|(i, &x)| {
        fill.ys.iter().enumerate().map(move |(j, &y)| {
            let c = fill
                .at(i, j)
                .map_or(RGBColor(200, 200, 200), |z| ramp((z - lo) / span));
            Rectangle::new([(x - hx, y - hy), (x + hx, y + hy)], c.filled())
        })
    });
    chart.draw_series(cells).map_err(e)?;
    if let Some((a, b)) = lines.range() {
        for l in levels(a, b) {
            let segs = segments(lines, l);
            let style = ShapeStyle::from(&RED).stroke_width(2);
            chart
                .draw_series(
                    segs.iter()
                        .map(|&(p, q)| PathElement::new(vec![p, q], style)),
                )
                .map_err(e)?;
            if let Some(&(p, q)) = segs.get(segs.len() / 2) {
                let mid = (0.5 * (p.0 + q.0), 0.5 * (p.1 + q.1));
                chart
                    .draw_series(std::iter::once(Text::new(
                        label(l),
                        mid,
                        ("sans-serif", 13).into_font().color(&RED),
                    )))
                    .map_err(e)?;
            }
        }
    }
    let t = |s: String, x: i32, y: i32| Text::new(s, (x, y), ("sans-serif", 13));
    bar.draw(&t(text.fill_desc.to_string(), 8, 40)).map_err(e)?;
    for k in 0..=10 {
        let v = hi - span * k as f64 / 10.0;
        let y = 60 + 22 * k;
        bar.draw(&Rectangle::new(
            [(8, y), (28, y + 20)],
            ramp((v - lo) / span).filled(),
        ))
        .map_err(e)?;
        bar.draw(&t(format!("{v:.3}"), 34, y + 3)).map_err(e)?;
    }
    bar.draw(&Rectangle::new(
        [(8, 310), (28, 330)],
        RGBColor(200, 200, 200).filled(),
    ))
    .map_err(e)?;
    bar.draw(&t("no corridor".into(), 34, 313)).map_err(e)?;
    for (k, line) in wrap(&format!("red lines: {}", text.lines_desc), 22)
        .iter()
        .enumerate()
    {
        bar.draw(&t(line.clone(), 8, 350 + 16 * k as i32))
            .map_err(e)?;
    }
    Ok(())
}

/// A level as its two significant digits show it.
fn label(v: f64) -> String {
    let decimals = (1.0 - v.abs().max(1e-300).log10().floor()).max(0.0) as usize;
    format!("{v:.decimals$}")
}

/// Words of `s` in lines of at most `width` characters.
fn wrap(s: &str, width: usize) -> Vec<String> {
    let mut lines: Vec<String> = vec![];
    for w in s.split(' ') {
        match lines.last_mut() {
            Some(l) if l.len() + 1 + w.len() <= width => {
                l.push(' ');
                l.push_str(w);
            }
            _ => lines.push(w.to_string()),
        }
    }
    lines
}
