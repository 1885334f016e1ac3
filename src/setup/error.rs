use crate::scenario::ScenarioError;
use aerocap_kernels::AtmosphereError;
use thiserror::Error;

/// Why a validated scenario could not be turned into a run.
#[derive(Debug, Error)]
pub enum SetupError {
    #[error("{0}")]
    Atmosphere(#[from] AtmosphereError),
    #[error("atmosphere.table_file = {path}: {message}")]
    Table { path: String, message: String },
    #[error("atmosphere.wind_table_file = {path}: {message}")]
    Wind { path: String, message: String },
    #[error("data/atmosphere/cospar_thesis.toml: {0}")]
    CosparData(String),
    #[error("{0}")]
    Guidance(#[from] ScenarioError),
    #[error("dispersions.density_profile_sigma = {sigma} needs an atmosphere table with the density_low_kg_m3 and density_high_kg_m3 envelope columns (the selected atmosphere has none; set it to 0)")]
    NoEnvelope { sigma: f64 },
}
