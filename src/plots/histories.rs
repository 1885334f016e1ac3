//! `simulate --out DIR --plots`: the time histories of one flight, from its
//! trajectory.parquet: altitude, speed, bank, g-load, heat flux and lateral speed against
//! time, each title naming what flew (law, planet, vehicle, target).

use super::{line_plot, PlotError, Series};
use crate::output::read_f64;
use std::path::{Path, PathBuf};

/// One history plot: file stem, title, y label, and the trajectory columns it draws (column,
/// legend label).
struct History {
    stem: &'static str,
    title: &'static str,
    y_label: &'static str,
    columns: &'static [(&'static str, &'static str)],
}

const HISTORIES: [History; 6] = [
    History {
        stem: "altitude",
        title: "Altitude",
        y_label: "altitude [km]",
        columns: &[("altitude_km", "")],
    },
    History {
        stem: "speed",
        title: "Speed",
        y_label: "speed [km/s]",
        columns: &[
            ("speed_relative_km_s", "relative"),
            ("speed_inertial_km_s", "inertial"),
        ],
    },
    History {
        stem: "bank",
        title: "Bank angle",
        y_label: "bank [deg]",
        columns: &[("bank_deg", "flown"), ("commanded_bank_deg", "commanded")],
    },
    History {
        stem: "g_load",
        title: "Sensed load",
        y_label: "load [g]",
        columns: &[("g_load", "")],
    },
    History {
        stem: "heat_flux",
        title: "Stagnation-point heat flux",
        y_label: "heat flux [W/cm^2]",
        columns: &[("heat_flux_w_cm2", "")],
    },
    History {
        stem: "lateral_speed",
        title: "Lateral speed (out of the target plane)",
        y_label: "lateral speed [km/s]",
        columns: &[("lateral_speed_km_s", "")],
    },
];

/// Draw every history of the trajectory file `trajectory` into `dir` (SVG and PNG each);
/// `caption` names what flew. Returns the stems written.
pub fn history_plots(
    dir: &Path,
    trajectory: &Path,
    caption: &str,
) -> Result<Vec<PathBuf>, PlotError> {
    // Every column the plots draw, read in one pass over the file (time first).
    let names: Vec<&str> = std::iter::once("time_s")
        .chain(
            HISTORIES
                .iter()
                .flat_map(|h| h.columns.iter().map(|(c, _)| *c)),
        )
        .collect();
    let mut values = read_f64(trajectory, &names)?.into_iter();
    let time = values.next().unwrap_or_default();
    let mut written = vec![];
    for h in &HISTORIES {
        let series: Vec<Series> = h
            .columns
            .iter()
            .zip(values.by_ref())
            .map(|((_, label), v)| Series {
                label: label.to_string(),
                points: time
                    .iter()
                    .zip(v)
                    .filter_map(|(t, y)| Some(((*t)?, y?)))
                    .filter(|(t, y)| t.is_finite() && y.is_finite())
                    .collect(),
            })
            .collect();
        let stem = dir.join(h.stem);
        let title = format!("{}: {caption}", h.title);
        line_plot(&stem, &title, "time since entry [s]", h.y_label, &series)?;
        written.push(stem);
    }
    Ok(written)
}
