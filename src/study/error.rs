//! Why a study stopped.

use thiserror::Error;

#[derive(Debug, Error)]
pub enum StudyError {
    #[error("scenario: {0}")]
    Scenario(#[from] crate::scenario::ScenarioError),
    #[error("scenario: {0}")]
    Setup(#[from] crate::setup::SetupError),
    /// The study cannot fly this scenario (the field and why).
    #[error("scenario: {field} = {value}: {message}")]
    Unsupported {
        field: &'static str,
        value: String,
        message: String,
    },
    /// The study's own scenario variants did not pass through TOML (a bug, not input).
    #[error("scenario: {0}")]
    TomlRead(#[from] toml::de::Error),
    #[error("scenario: {0}")]
    TomlWrite(#[from] toml::ser::Error),
    #[error(transparent)]
    Plot(#[from] crate::plots::PlotError),
    #[error(transparent)]
    Campaign(#[from] crate::campaign::CampaignError),
    #[error("{0}")]
    Output(#[from] crate::output::OutputError),
    /// A flight the study reads recorded no trajectory (a bug, not input).
    #[error("no trajectory")]
    NoTrajectory,
    #[error("{path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
}

impl StudyError {
    pub fn io(path: &std::path::Path, source: std::io::Error) -> StudyError {
        StudyError::Io {
            path: path.display().to_string(),
            source,
        }
    }
}
