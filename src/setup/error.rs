use crate::scenario::ScenarioError;
use aerocap_kernels::{AtmosphereError, CsvError};
use thiserror::Error;

/// Why a density or wind table file gave no table.
#[derive(Debug, Error)]
pub enum TableFileError {
    #[error("{0}")]
    Read(#[from] std::io::Error),
    #[error("no built-in table {name:?} (built in: {known})")]
    UnknownBuiltin { name: String, known: String },
    #[error("{0}")]
    Csv(#[from] CsvError),
}

/// Why a validated scenario could not be turned into a run.
#[derive(Debug, Error)]
pub enum SetupError {
    #[error("{0}")]
    Atmosphere(#[from] AtmosphereError),
    #[error("atmosphere.table_file = {path}: {source}")]
    Table {
        path: String,
        source: TableFileError,
    },
    #[error("atmosphere.wind_table_file = {path}: {source}")]
    Wind {
        path: String,
        source: TableFileError,
    },
    #[error("data/atmosphere/cospar_thesis.toml: {0}")]
    CosparData(#[source] toml::de::Error),
    #[error("{0}")]
    Guidance(#[from] ScenarioError),
    #[error("dispersions.density_profile_sigma = {sigma} needs an atmosphere table with the density_low_kg_m3 and density_high_kg_m3 envelope columns (the selected atmosphere has none; set it to 0)")]
    NoEnvelope { sigma: f64 },
}

impl SetupError {
    /// The scenario key the error is about, when it names one.
    pub fn field(&self) -> Option<String> {
        match self {
            SetupError::Table { .. } => Some("atmosphere.table_file".into()),
            SetupError::Wind { .. } => Some("atmosphere.wind_table_file".into()),
            SetupError::NoEnvelope { .. } => Some("dispersions.density_profile_sigma".into()),
            SetupError::Guidance(e) => Some(e.field().to_string()).filter(|f| !f.is_empty()),
            _ => None,
        }
    }

    /// The value the error is about, when it has one.
    pub fn value(&self) -> Option<String> {
        match self {
            SetupError::Table { path, .. } | SetupError::Wind { path, .. } => Some(path.clone()),
            SetupError::NoEnvelope { sigma } => Some(sigma.to_string()),
            SetupError::Guidance(e) => e.value().map(str::to_string),
            _ => None,
        }
    }

    /// Whether the scenario is at fault (a table file, a key), not the shipped data.
    pub fn is_input(&self) -> bool {
        !matches!(self, SetupError::CosparData(_))
    }
}
