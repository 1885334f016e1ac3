//! Why a study stopped.

use thiserror::Error;

#[derive(Debug, Error)]
pub enum StudyError {
    #[error("scenario: {0}")]
    Scenario(String),
    #[error(transparent)]
    Plot(#[from] crate::plots::PlotError),
    #[error(transparent)]
    Campaign(#[from] crate::campaign::CampaignError),
    #[error("{0}")]
    Data(String),
    #[error("{path}: {message}")]
    Io { path: String, message: String },
}

impl StudyError {
    pub fn io(path: &std::path::Path, e: impl std::fmt::Display) -> StudyError {
        StudyError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        }
    }
}

impl From<crate::scenario::ScenarioError> for StudyError {
    fn from(e: crate::scenario::ScenarioError) -> Self {
        StudyError::Scenario(e.to_string())
    }
}

impl From<crate::output::OutputError> for StudyError {
    fn from(e: crate::output::OutputError) -> Self {
        StudyError::Data(e.to_string())
    }
}

impl From<crate::setup::SetupError> for StudyError {
    fn from(e: crate::setup::SetupError) -> Self {
        StudyError::Scenario(e.to_string())
    }
}
