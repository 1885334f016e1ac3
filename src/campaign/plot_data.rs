//! What a campaign's plots and report read: the histogram and scatter data the publisher
//! accumulates case by case (`super::publish`), the report reads (`super::report`).

use std::collections::BTreeMap;

/// What the plots need, accumulated case by case.
pub(super) struct PlotData {
    pub(super) lo: f64,
    pub(super) hi: f64,
    pub(super) counts: Vec<usize>,
    pub(super) captured_apoapses: usize,
    pub(super) stride: u64,
    pub(super) scatter: BTreeMap<String, Vec<(f64, f64)>>,
    /// Sampled cases the scatter cannot show (no apoapsis: crash, hyperbolic; or off scale).
    pub(super) off_plot: usize,
    /// The band, target +- tolerance, km.
    pub(super) band: (f64, f64),
    /// What flew: law, planet, vehicle, target (every title names it).
    pub(super) caption: String,
}
