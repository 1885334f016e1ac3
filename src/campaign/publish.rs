//! Publishing a campaign's dataset: record batches in case-id order go to `cases.parquet`
//! (written under a temporary name, renamed when complete), their case ids are checked to be
//! exactly the expected ones (unique and complete), and the statistics and plot data are
//! accumulated on the way, in bounded memory.

use super::error::CampaignError;
use super::plot_data::PlotData;
use super::stats::{McStats, StatRow, StatsAccumulator};
use crate::output::{temporary_path, writer_properties};
use crate::plots::{line_plot, scatter_plot, Series};
use arrow::array::{Array, BooleanArray, Float64Array, StringArray, UInt64Array};
use arrow::datatypes::SchemaRef;
use arrow::record_batch::RecordBatch;
use parquet::arrow::ArrowWriter;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Plot sizes: vertices of the CDF, points of the scatter, bins of the histogram.
const PLOT_CDF_POINTS: usize = 2000;
const PLOT_SCATTER_POINTS: u64 = 20_000;
const HIST_BINS: usize = 60;

/// The columns the statistics and plots read (each defined in `crate::schema`; tested).
pub const READ_COLUMNS: [&str; 10] = [
    OUTCOME,
    FAILURE_SIGNATURE,
    CAPTURED,
    APOAPSIS,
    DV,
    G_LOAD,
    HEAT_FLUX,
    HEAT_LOAD,
    FPA_DRAWN,
    crate::schema::CASE_ID,
];
const OUTCOME: &str = "outcome";
const FAILURE_SIGNATURE: &str = "failure_signature";
const CAPTURED: &str = "captured";
const APOAPSIS: &str = "apoapsis_altitude_km";
const DV: &str = "dv_total_m_s";
const G_LOAD: &str = "peak_g_load";
const HEAT_FLUX: &str = "peak_heat_flux_w_cm2";
const HEAT_LOAD: &str = "heat_load_kj_cm2";
/// The entry angle: drawn (Monte Carlo), or a case table's scenario key.
const FPA_DRAWN: &str = "flight_path_angle_deg";
const FPA_TABLE: &str = "entry.flight_path_angle_deg";

/// The caption of a scenario's campaign plots: law, planet, vehicle, target.
pub use crate::plots::scenario_caption as plot_caption;

/// Writes one dataset file from batches in case-id order.
pub struct Publisher {
    path: PathBuf,
    tmp: PathBuf,
    writer: Option<ArrowWriter<std::fs::File>>,
    metadata: Vec<(String, String)>,
    /// Held batches instead of a file (`in_memory`).
    memory: Option<Vec<RecordBatch>>,
    expected: Box<dyn Fn(u64) -> u64 + Send>,
    total: u64,
    seen: u64,
    target_apoapsis_km: f64,
    stats: Option<StatsAccumulator>,
    plots: Option<PlotData>,
}

fn col<'a, T: 'static>(b: &'a RecordBatch, name: &str) -> Result<&'a T, CampaignError> {
    b.column_by_name(name)
        .and_then(|c| c.as_any().downcast_ref::<T>())
        .ok_or_else(|| CampaignError::Data(format!("cases: missing or mistyped column {name}")))
}

impl Publisher {
    /// A cases dataset of `total` rows whose row j must carry case id `expected(j)`; with
    /// statistics and plot data unless `plain` (histories).
    pub fn new(
        path: &Path,
        metadata: Vec<(String, String)>,
        total: u64,
        expected: Box<dyn Fn(u64) -> u64 + Send>,
        target: (f64, f64),
        plain: bool,
    ) -> Publisher {
        let (target_apoapsis_km, tolerance_km) = target;
        Publisher {
            path: path.to_path_buf(),
            tmp: temporary_path(path),
            writer: None,
            metadata,
            memory: None,
            expected,
            total,
            seen: 0,
            target_apoapsis_km,
            stats: (!plain).then(StatsAccumulator::default),
            plots: (!plain).then(|| PlotData {
                lo: target_apoapsis_km - 4.0 * tolerance_km,
                hi: target_apoapsis_km + 4.0 * tolerance_km,
                counts: vec![0; HIST_BINS],
                captured_apoapses: 0,
                stride: (total / PLOT_SCATTER_POINTS).max(1),
                scatter: BTreeMap::new(),
                off_plot: 0,
                band: (
                    target_apoapsis_km - tolerance_km,
                    target_apoapsis_km + tolerance_km,
                ),
                caption: String::new(),
            }),
        }
    }

    /// The plots' titles name `caption` (law, planet, vehicle: [`plot_caption`]).
    pub fn with_caption(mut self, caption: String) -> Publisher {
        if let Some(p) = self.plots.as_mut() {
            p.caption = caption;
        }
        self
    }

    /// A cases dataset kept as record batches (the Python package): the same checks,
    /// schema metadata and statistics, no file.
    pub fn in_memory(
        metadata: Vec<(String, String)>,
        total: u64,
        expected: Box<dyn Fn(u64) -> u64 + Send>,
        target: (f64, f64),
    ) -> Publisher {
        let mut p = Publisher::new(Path::new(""), metadata, total, expected, target, false);
        p.memory = Some(vec![]);
        p
    }

    /// The batches pushed so far (`in_memory`), and the statistics once complete.
    pub fn finish_in_memory(mut self) -> Result<(Vec<RecordBatch>, McStats), CampaignError> {
        if self.seen != self.total {
            return Err(CampaignError::Data(format!(
                "{} rows for {} cases (ids must be complete)",
                self.seen, self.total
            )));
        }
        let batches = self.memory.take().unwrap_or_default();
        let stats = self.stats.take().expect("a cases dataset has statistics");
        Ok((batches, stats.finish()))
    }

    fn schema(&self, b: &RecordBatch) -> SchemaRef {
        let map: std::collections::HashMap<String, String> =
            self.metadata.iter().cloned().collect();
        Arc::new(b.schema().as_ref().clone().with_metadata(map))
    }

    /// Append a batch (its schema gains the dataset's metadata).
    pub fn push(&mut self, b: &RecordBatch) -> Result<(), CampaignError> {
        if self.stats.is_some() {
            self.check_ids(b)?;
            self.accumulate(b)?;
        }
        self.seen += b.num_rows() as u64;
        let schema = self.schema(b);
        let b = b.clone().with_schema(schema.clone())?;
        if let Some(m) = self.memory.as_mut() {
            m.push(b);
            return Ok(());
        }
        if self.writer.is_none() {
            let f =
                std::fs::File::create(&self.tmp).map_err(|e| CampaignError::io(&self.tmp, e))?;
            self.writer = Some(
                ArrowWriter::try_new(f, schema, Some(writer_properties(&self.metadata)))
                    .map_err(|e| CampaignError::io(&self.tmp, e))?,
            );
        }
        let w = self.writer.as_mut().expect("writer just created");
        w.write(&b).map_err(|e| CampaignError::io(&self.tmp, e))?;
        // One row group per pushed batch (per part).
        w.flush().map_err(|e| CampaignError::io(&self.tmp, e))
    }

    fn check_ids(&self, b: &RecordBatch) -> Result<(), CampaignError> {
        let ids = col::<UInt64Array>(b, crate::schema::CASE_ID)?;
        for i in 0..b.num_rows() {
            let j = self.seen + i as u64;
            if j >= self.total {
                return Err(CampaignError::Data(format!(
                    "{}: more rows than the campaign's {} cases",
                    self.path.display(),
                    self.total
                )));
            }
            let want = (self.expected)(j);
            if ids.value(i) != want {
                return Err(CampaignError::Data(format!(
                    "{}: row {j} has case id {}, expected {want} (ids must be unique, complete and in order)",
                    self.path.display(),
                    ids.value(i)
                )));
            }
        }
        Ok(())
    }

    fn accumulate(&mut self, b: &RecordBatch) -> Result<(), CampaignError> {
        let outcome = col::<StringArray>(b, OUTCOME)?;
        let signature = col::<StringArray>(b, FAILURE_SIGNATURE)?;
        let captured = col::<BooleanArray>(b, CAPTURED)?;
        let f = |n: &str| col::<Float64Array>(b, n);
        let (apo, dv, g, q, heat) = (
            f(APOAPSIS)?,
            f(DV)?,
            f(G_LOAD)?,
            f(HEAT_FLUX)?,
            f(HEAT_LOAD)?,
        );
        // The entry angle: drawn (Monte Carlo), a case table's column, or (a table that keeps
        // the scenario's angle) none, and then no scatter.
        let fpa = [FPA_DRAWN, FPA_TABLE]
            .into_iter()
            .find_map(|n| b.column_by_name(n))
            .and_then(|c| c.as_any().downcast_ref::<Float64Array>());
        let opt = |a: &Float64Array, i: usize| (!a.is_null(i)).then(|| a.value(i));
        let stats = self.stats.as_mut().expect("stats");
        let plots = self.plots.as_mut().expect("plots");
        for i in 0..b.num_rows() {
            let row = StatRow {
                outcome: outcome.value(i),
                captured: captured.value(i),
                apoapsis_altitude_km: opt(apo, i),
                dv_total_m_s: opt(dv, i),
                peak_g_load: g.value(i),
                peak_heat_flux_w_cm2: q.value(i),
                heat_load_kj_cm2: heat.value(i),
                failure_signature: signature.value(i),
            };
            stats.push(&row, self.target_apoapsis_km);
            if let (true, Some(a)) = (row.captured, row.apoapsis_altitude_km) {
                plots.captured_apoapses += 1;
                if a >= plots.lo && a < plots.hi {
                    let w = (plots.hi - plots.lo) / HIST_BINS as f64;
                    let k = (((a - plots.lo) / w) as usize).min(HIST_BINS - 1);
                    plots.counts[k] += 1;
                }
            }
            let j = self.seen + i as u64;
            let a = row
                .apoapsis_altitude_km
                .filter(|a| a.is_finite() && *a < plots.hi * 4.0);
            if let (true, Some(fpa)) = (j.is_multiple_of(plots.stride), fpa) {
                match a {
                    Some(a) if !fpa.is_null(i) => {
                        let points = plots.scatter.entry(row.outcome.to_string()).or_default();
                        points.push((fpa.value(i), a));
                    }
                    _ => plots.off_plot += 1,
                }
            }
        }
        Ok(())
    }

    /// Close, sync and rename; returns the statistics (cases datasets).
    pub fn finish(mut self, plot_dir: Option<&Path>) -> Result<Option<McStats>, CampaignError> {
        if self.stats.is_some() && self.seen != self.total {
            return Err(CampaignError::Data(format!(
                "{}: {} rows for {} cases (ids must be complete)",
                self.path.display(),
                self.seen,
                self.total
            )));
        }
        let Some(w) = self.writer.take() else {
            return Ok(self.stats.take().map(|s| s.finish()));
        };
        let f = w
            .into_inner()
            .map_err(|e| CampaignError::io(&self.tmp, e))?;
        f.sync_all().map_err(|e| CampaignError::io(&self.tmp, e))?;
        std::fs::rename(&self.tmp, &self.path).map_err(|e| CampaignError::io(&self.path, e))?;
        let Some(stats) = self.stats.take() else {
            return Ok(None);
        };
        if let (Some(dir), Some(p)) = (plot_dir, self.plots.take()) {
            draw_plots(dir, &stats, &p)?;
            let stats = stats.finish();
            super::report::write_report(dir, &stats, &p, &self.metadata)?;
            return Ok(Some(stats));
        }
        Ok(Some(stats.finish()))
    }
}

impl Drop for Publisher {
    fn drop(&mut self) {
        // An abandoned dataset leaves no temporary behind.
        if self.writer.take().is_some() {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

/// Delta-V CDF, apoapsis histogram, entry angle vs apoapsis scatter coloured by outcome.
fn draw_plots(dir: &Path, stats: &StatsAccumulator, p: &PlotData) -> Result<(), CampaignError> {
    let e = CampaignError::Plot;
    let title = |what: &str| match p.caption.is_empty() {
        true => what.to_string(),
        false => format!("{what}: {}", p.caption),
    };
    line_plot(
        &dir.join("dv_cdf"),
        &title("Delta-V (captured)"),
        "delta-V [m/s]",
        "cumulative fraction",
        &[Series {
            label: String::new(),
            points: stats.dv_total_m_s.cdf_points(PLOT_CDF_POINTS),
        }],
    )
    .map_err(e)?;
    let w = (p.hi - p.lo) / HIST_BINS as f64;
    let mut stairs = vec![];
    for (i, &k) in p.counts.iter().enumerate() {
        stairs.push((p.lo + i as f64 * w, k as f64));
        stairs.push((p.lo + (i + 1) as f64 * w, k as f64));
    }
    let top = p.counts.iter().copied().max().unwrap_or(0) as f64;
    let edge = |label: String, x: f64| Series {
        label,
        points: vec![(x, 0.0), (x, top)],
    };
    line_plot(
        &dir.join("apoapsis_hist"),
        &title("Apoapsis (captured)"),
        "apoapsis altitude [km]",
        "cases per bin",
        &[
            Series {
                label: format!(
                    "{} of {} captured cases in range",
                    p.counts.iter().sum::<usize>(),
                    p.captured_apoapses
                ),
                points: stairs,
            },
            edge(
                format!("target band {:.0} .. {:.0} km", p.band.0, p.band.1),
                p.band.0,
            ),
            edge(String::new(), p.band.1),
        ],
    )
    .map_err(e)?;
    if p.scatter.is_empty() {
        return Ok(());
    }
    let mut series: Vec<Series> = p
        .scatter
        .iter()
        .map(|(k, v)| Series {
            label: format!("{k} ({})", v.len()),
            points: v.clone(),
        })
        .collect();
    series.push(Series {
        label: format!("not shown: {} (no apoapsis, or off scale)", p.off_plot),
        points: vec![],
    });
    scatter_plot(
        &dir.join("fpa_vs_apoapsis"),
        &title("Entry angle vs apoapsis"),
        "entry flight-path angle [deg]",
        "apoapsis altitude [km]",
        &series,
    )
    .map_err(e)
}
