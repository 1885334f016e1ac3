//! Figures as SVG and PNG (plotters). PNG text uses the embedded DejaVu Sans
//! (data/fonts, free license), so no system fonts are needed.

mod contour;
mod histories;
mod lines;
mod tornado;

pub use contour::{contour_chart, levels, segments, ChartText, Grid};
pub use histories::history_plots;

/// What flew, for the titles of a scenario's plots: law, planet, vehicle, target.
pub fn scenario_caption(s: &crate::scenario::Scenario) -> String {
    format!(
        "{}, {}, L/D {}, beta {} kg/m^2, {} x {} km",
        s.guidance.mode,
        s.planet.name,
        s.vehicle.lift_to_drag,
        s.vehicle.ballistic_coefficient_kg_m2,
        s.target.apoapsis_altitude_km,
        s.target.periapsis_altitude_km
    )
}
/// A tick label as a person writes the number: "400", "0.25", "-12.5", not "400.0" or
/// "0.30000000000000004" (six decimals at most, trailing zeros dropped; scientific below
/// 1e-4).
pub fn tick_label(v: &f64) -> String {
    let v = *v;
    if v != 0.0 && v.abs() < 1e-4 {
        return format!("{v:e}");
    }
    let text = format!("{v:.6}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    match text {
        "-0" => "0".to_string(),
        t => t.to_string(),
    }
}

pub use lines::{line_plot, scatter_plot, Series};
pub use tornado::{tornado, TornadoRow};
// PlotError and PlotResult are defined below.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters_backend::DrawingErrorKind;
use std::path::{Path, PathBuf};
use std::sync::Once;

static FONT: &[u8] = include_bytes!("../../data/fonts/DejaVuSans.ttf");
static INIT: Once = Once::new();

fn init_font() {
    INIT.call_once(|| {
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// Why a figure was not written.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// Writing the file failed (its I/O or image-encoder error is the source).
    #[error("plot {path}: {source}")]
    Io {
        path: String,
        #[source]
        source: Box<dyn std::error::Error + Send + Sync + 'static>,
    },
    #[error("plot: {0}")]
    Draw(String),
    /// The dataset a plot reads could not be read.
    #[error("plot: {0}")]
    Data(#[from] crate::output::OutputError),
}

impl PlotError {
    fn io(path: &Path, e: impl std::error::Error + Send + Sync + 'static) -> PlotError {
        PlotError::Io {
            path: path.display().to_string(),
            source: Box::new(e),
        }
    }
    /// A drawing-backend error.
    pub fn draw(e: impl std::fmt::Display) -> PlotError {
        PlotError::Draw(e.to_string())
    }
}

pub type PlotResult = Result<(), PlotError>;

fn tmp(path: &Path) -> PathBuf {
    let mut n = path
        .file_name()
        .map(|n| n.to_os_string())
        .unwrap_or_default();
    n.push(format!(
        "{}{}",
        crate::output::TEMP_MARKER,
        std::process::id()
    ));
    // keep the extension last so that the backend picks the right encoder
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("png");
    n.push(format!(".{ext}"));
    path.with_file_name(n)
}

/// A failed SVG write as the I/O error it is (a full disk reads "No space left on device").
fn svg_error(path: &Path, e: DrawingAreaErrorKind<std::io::Error>) -> PlotError {
    match e {
        DrawingAreaErrorKind::BackendError(DrawingErrorKind::DrawingError(io)) => {
            PlotError::io(path, io)
        }
        other => PlotError::draw(other),
    }
}

/// A failed PNG write as its I/O or encoder error (the backend's own text is its Debug form).
fn png_error(
    path: &Path,
    e: DrawingAreaErrorKind<plotters_bitmap::BitMapBackendError>,
) -> PlotError {
    use plotters_bitmap::BitMapBackendError as B;
    match e {
        DrawingAreaErrorKind::BackendError(DrawingErrorKind::DrawingError(B::IOError(io))) => {
            PlotError::io(path, io)
        }
        DrawingAreaErrorKind::BackendError(DrawingErrorKind::DrawingError(B::ImageError(im))) => {
            PlotError::io(path, im)
        }
        other => PlotError::draw(other),
    }
}

/// Draw the same figure to `<stem>.svg` and `<stem>.png`, each written atomically.
pub fn svg_and_png(
    stem: &Path,
    size: (u32, u32),
    draw: impl Fn(&DrawingArea<SVGBackend, Shift>) -> PlotResult,
    draw_png: impl Fn(&DrawingArea<BitMapBackend, Shift>) -> PlotResult,
) -> PlotResult {
    init_font();
    if let Some(dir) = stem.parent() {
        std::fs::create_dir_all(dir).map_err(|e| PlotError::io(dir, e))?;
    }
    let svg = stem.with_extension("svg");
    let png = stem.with_extension("png");
    let (ts, tp) = (tmp(&svg), tmp(&png));
    {
        let root = SVGBackend::new(&ts, size).into_drawing_area();
        root.fill(&WHITE).map_err(PlotError::draw)?;
        draw(&root)?;
        root.present().map_err(|e| svg_error(&svg, e))?;
    }
    {
        let root = BitMapBackend::new(&tp, size).into_drawing_area();
        root.fill(&WHITE).map_err(PlotError::draw)?;
        draw_png(&root)?;
        root.present().map_err(|e| png_error(&png, e))?;
    }
    std::fs::rename(&ts, &svg).map_err(|e| PlotError::io(&svg, e))?;
    std::fs::rename(&tp, &png).map_err(|e| PlotError::io(&png, e))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A plot that cannot be written says where and keeps the I/O error as its source (not
    /// its text): here the output folder's parent is a regular file.
    #[test]
    fn regression_plot_io_errors_keep_their_source() {
        let file = std::env::temp_dir().join(format!("aerocap-plot-io-{}", std::process::id()));
        std::fs::write(&file, "not a folder").unwrap();
        let stem = file.join("sub").join("chart");
        let err = svg_and_png(&stem, (10, 10), |_| Ok(()), |_| Ok(())).unwrap_err();
        let _ = std::fs::remove_file(&file);
        assert!(err.to_string().starts_with("plot "), "{err}");
        let source = std::error::Error::source(&err).expect("an I/O source");
        let io = source
            .downcast_ref::<std::io::Error>()
            .expect("the source is the std::io::Error");
        assert_eq!(io.kind(), std::io::ErrorKind::NotADirectory, "{io:?}");
    }

    /// Issue 24 ("clean tick labels"): the labels plotters printed as "400.0".
    #[test]
    fn regression_tick_labels_read_as_written() {
        let cases = [
            (400.0, "400"),
            (0.25, "0.25"),
            (-12.5, "-12.5"),
            (0.1 + 0.2, "0.3"),
            (-0.0, "0"),
            (0.0, "0"),
            (430000.0, "430000"),
            (2.5e-5, "2.5e-5"),
        ];
        for (v, want) in cases {
            assert_eq!(tick_label(&v), want, "{v}");
        }
    }

    /// Issue 23, finding 9: a full disk while plotting reads as the I/O error with the file,
    /// not the bitmap backend's Debug text (`IOError(Os { code: 28, ... })`).
    #[test]
    fn regression_a_failed_image_write_is_its_io_error() {
        let full = || std::io::Error::from_raw_os_error(28);
        let png = png_error(
            Path::new("dir/dv_cdf.png"),
            DrawingAreaErrorKind::BackendError(DrawingErrorKind::DrawingError(
                plotters_bitmap::BitMapBackendError::IOError(full()),
            )),
        )
        .to_string();
        let svg = svg_error(
            Path::new("dir/dv_cdf.svg"),
            DrawingAreaErrorKind::BackendError(DrawingErrorKind::DrawingError(full())),
        )
        .to_string();
        for (text, file) in [(png, "dir/dv_cdf.png"), (svg, "dir/dv_cdf.svg")] {
            assert!(
                text.contains(file) && text.contains(&full().to_string()),
                "{text}"
            );
            assert!(
                !text.contains("Os {") && !text.contains("IOError"),
                "{text}"
            );
        }
    }
}
