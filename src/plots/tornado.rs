//! A tornado chart: per factor, a bar from the baseline to the value with that factor
//! alone and one to the value with all but it.

use super::PlotResult;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// One factor's two values.
pub struct TornadoRow {
    pub label: String,
    pub alone: f64,
    pub all_but: f64,
}

/// Write `<stem>.svg` and `<stem>.png`.
pub fn tornado(
    stem: &Path,
    title: &str,
    x_desc: &str,
    base: f64,
    rows: &[TornadoRow],
) -> PlotResult {
    super::svg_and_png(
        stem,
        (900, 120 + 46 * rows.len() as u32),
        |r| draw(r, title, x_desc, base, rows),
        |r| draw(r, title, x_desc, base, rows),
    )
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    x_desc: &str,
    base: f64,
    rows: &[TornadoRow],
) -> PlotResult {
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| super::PlotError::draw(x);
    let vals = rows
        .iter()
        .flat_map(|r| [r.alone, r.all_but])
        .chain([base])
        .filter(|v| v.is_finite());
    let (lo, hi) = vals.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    let pad = 0.05 * (hi - lo).max(1e-9);
    let n = rows.len() as f64;
    let mut chart = ChartBuilder::on(root)
        .caption(title, ("sans-serif", 16))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(200)
        .build_cartesian_2d((lo - pad)..(hi + pad), 0.0..n)
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_label_formatter(&super::tick_label)
        .x_desc(x_desc)
        .disable_y_axis()
        .disable_y_mesh()
        .draw()
        .map_err(e)?;
    let blue = RGBColor(31, 119, 180);
    let orange = RGBColor(255, 127, 14);
    for (i, r) in rows.iter().enumerate() {
        let y = n - i as f64 - 0.5;
        let (px, py) = chart.backend_coord(&(lo - pad, y));
        root.draw(&Text::new(
            r.label.clone(),
            (10, py - 7),
            ("sans-serif", 14),
        ))
        .map_err(e)?;
        let _ = px;
        for (v, dy, c, name) in [
            (r.alone, 0.2, blue, "this factor alone"),
            (r.all_but, -0.2, orange, "all but this factor"),
        ] {
            let (a, b) = (base.min(v), base.max(v));
            let bar = Rectangle::new([(a, y + dy - 0.17), (b, y + dy + 0.17)], c.filled());
            let drawn = chart.draw_series(std::iter::once(bar)).map_err(e)?;
            if i == 0 {
                drawn.label(name).legend(move |(x, y)| {
                    Rectangle::new([(x, y - 5), (x + 14, y + 5)], c.filled())
                });
            }
        }
    }
    chart
        .draw_series(std::iter::once(PathElement::new(
            vec![(base, 0.0), (base, n)],
            BLACK.stroke_width(2),
        )))
        .map_err(e)?
        .label(format!("all dispersions: {base:.1}"))
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 14, y)], BLACK.stroke_width(2)));
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(e)?;
    Ok(())
}
