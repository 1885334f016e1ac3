use crate::scenario::ScenarioError;
use crate::store::StoreError;
use thiserror::Error;

/// Why a campaign (Monte Carlo, case table, merge, compare) stopped. Input errors name the
/// flag, field or file; every variant is one line.
#[derive(Debug, Error)]
pub enum CampaignError {
    #[error("{0}")]
    Input(String),
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    #[error(transparent)]
    Store(#[from] StoreError),
    #[error("{path}: {message}")]
    Io { path: String, message: String },
    #[error("{0}")]
    Data(String),
    #[error(transparent)]
    Plot(#[from] crate::plots::PlotError),
}

impl CampaignError {
    pub fn io(path: &std::path::Path, e: impl std::fmt::Display) -> CampaignError {
        CampaignError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        }
    }
}

impl From<crate::output::OutputError> for CampaignError {
    fn from(e: crate::output::OutputError) -> Self {
        CampaignError::Data(e.to_string())
    }
}

impl From<crate::setup::SetupError> for CampaignError {
    fn from(e: crate::setup::SetupError) -> Self {
        CampaignError::Input(e.to_string())
    }
}
