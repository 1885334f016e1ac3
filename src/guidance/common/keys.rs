//! The keys every law's table has, parsed once: the table's own checks with its predictor
//! sub-table, the bank limits and the estimator's gains.

use super::estimator::EstimatorGains;
use crate::guidance::derived::{resolve, Auto, Derived};
use crate::guidance::predictor::PredictorTable;
use crate::scenario::rules::{check_table, Rule};
use crate::scenario::{from_table, ScenarioError};
use serde::de::DeserializeOwned;

/// The estimator's "auto" keys without a derivation (a scenario only checked, not flown):
/// the density factor's filter gain, what its rule gives without navigation noise
/// (`crate::guidance::similarity::density_filter_gain`: the measurement is exact, the
/// filter takes it whole).
pub const DENSITY_FILTER_GAIN_FALLBACK: f64 = 1.0;
/// ... no altitude gradient fitted, 1/km.
pub const DENSITY_GRADIENT_SIGMA_FALLBACK_PER_KM: f64 = 0.0;
/// ... the noise the fit weighs by: the default scenario's Gauss-Markov sigma
/// (`dispersions.density_gm_sigma`, data/scenarios/default.toml), what its rule derives there.
pub const DENSITY_NOISE_SIGMA_FALLBACK: f64 = 0.05;
/// ... and its correlation length along the path (`density_gm_correlation_length_km`), km.
pub const DENSITY_NOISE_LENGTH_FALLBACK_KM: f64 = 500.0;

/// Check `table` (the law `prefix`'s) key by key, its `predictor` sub-table too, and parse it.
pub fn parse_law_table<T: DeserializeOwned>(
    prefix: &str,
    table: &toml::Table,
    rules: &[Rule],
) -> Result<T, ScenarioError> {
    check_table(prefix, table, rules)?;
    PredictorTable::parse(prefix, table)?;
    from_table(prefix, table.clone())
}

/// `bank_max_deg` must not fall below `bank_min_deg`.
pub fn check_bank_limits(prefix: &str, min_deg: f64, max_deg: f64) -> Result<(), ScenarioError> {
    if max_deg >= min_deg {
        return Ok(());
    }
    Err(ScenarioError::range(
        &format!("{prefix}.bank_max_deg"),
        max_deg,
        &format!("[{min_deg}, 180] deg (>= {prefix}.bank_min_deg)"),
    ))
}

/// The estimator keys of a law's table, as written.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EstimatorKeys {
    pub estimation_min_g_load: f64,
    pub density_filter_gain: Auto,
    pub lift_to_drag_filter_gain: f64,
    pub density_gradient_sigma_per_km: Auto,
    pub density_noise_sigma: Auto,
    pub density_noise_length_km: Auto,
}

impl EstimatorKeys {
    /// The gains, "auto" keys from `derived` (the fallbacks above without one).
    pub fn gains(&self, derived: Option<&Derived>, planet_radius_km: f64) -> EstimatorGains {
        EstimatorGains {
            min_g_load: self.estimation_min_g_load,
            density_gain: resolve(
                self.density_filter_gain,
                "density_filter_gain",
                derived,
                DENSITY_FILTER_GAIN_FALLBACK,
            ),
            lift_to_drag_gain: self.lift_to_drag_filter_gain,
            density_gradient_sigma_per_km: resolve(
                self.density_gradient_sigma_per_km,
                "density_gradient_sigma_per_km",
                derived,
                DENSITY_GRADIENT_SIGMA_FALLBACK_PER_KM,
            ),
            density_noise_sigma: resolve(
                self.density_noise_sigma,
                "density_noise_sigma",
                derived,
                DENSITY_NOISE_SIGMA_FALLBACK,
            ),
            density_noise_length_km: resolve(
                self.density_noise_length_km,
                "density_noise_length_km",
                derived,
                DENSITY_NOISE_LENGTH_FALLBACK_KM,
            ),
            planet_radius_km,
        }
    }
}
