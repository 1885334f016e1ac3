use crate::scenario::ScenarioError;
use crate::store::StoreError;
use thiserror::Error;

/// Why a campaign (Monte Carlo, case table, merge, compare) stopped. Input errors name the
/// flag, field or file; every variant is one line.
#[derive(Debug, Error)]
pub enum CampaignError {
    /// Bad input, named by its flag, key, column or file (`field`).
    #[error("{message}")]
    Input { field: String, message: String },
    /// A case-table row that is not a valid scenario (or cannot be set up).
    #[error("case table row {row}: {source}")]
    Row {
        row: usize,
        #[source]
        source: Box<CampaignError>,
    },
    #[error(transparent)]
    Setup(#[from] crate::setup::SetupError),
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    #[error(transparent)]
    Store(#[from] StoreError),
    /// A file of the campaign could not be read or written (the cause kept).
    #[error("{path}: {source}")]
    Io {
        path: String,
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    #[error("{0}")]
    Data(String),
    #[error("{0}")]
    Arrow(#[from] arrow::error::ArrowError),
    #[error(transparent)]
    Output(#[from] crate::output::OutputError),
    #[error("{0}")]
    Json(#[from] serde_json::Error),
    #[error(transparent)]
    Plot(#[from] crate::plots::PlotError),
}

impl CampaignError {
    /// Bad input about `field` (a flag without its dashes, a scenario key, a column, a file).
    pub fn input(field: impl AsRef<str>, message: impl Into<String>) -> CampaignError {
        CampaignError::Input {
            field: field.as_ref().to_string(),
            message: message.into(),
        }
    }

    /// Case-table row `row` failed with `e`.
    pub fn row(row: usize, e: impl Into<CampaignError>) -> CampaignError {
        CampaignError::Row {
            row,
            source: Box::new(e.into()),
        }
    }

    /// The input the error is about (a scenario key, a flag, a column, a file), when it
    /// names one.
    pub fn field(&self) -> Option<String> {
        match self {
            CampaignError::Input { field, .. } => Some(field.clone()),
            CampaignError::Scenario(e) => Some(e.field().to_string()).filter(|f| !f.is_empty()),
            CampaignError::Setup(e) => e.field(),
            CampaignError::Row { source, .. } => source.field(),
            CampaignError::Io { path, .. } => Some(path.clone()),
            _ => None,
        }
    }

    /// The value the error is about, when it has one.
    pub fn value(&self) -> Option<String> {
        match self {
            CampaignError::Scenario(e) => e.value().map(str::to_string),
            CampaignError::Setup(e) => e.value(),
            CampaignError::Row { source, .. } => source.value(),
            _ => None,
        }
    }

    /// Whether the input is at fault (a bad flag, key, table or file) rather than the
    /// machine (I/O, data, a plot).
    pub fn is_input(&self) -> bool {
        match self {
            CampaignError::Input { .. } | CampaignError::Scenario(_) => true,
            CampaignError::Setup(e) => e.is_input(),
            CampaignError::Row { source, .. } => source.is_input(),
            _ => false,
        }
    }

    pub fn io(
        path: &std::path::Path,
        e: impl Into<Box<dyn std::error::Error + Send + Sync>>,
    ) -> CampaignError {
        CampaignError::Io {
            path: path.display().to_string(),
            source: e.into(),
        }
    }
}
