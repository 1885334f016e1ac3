use thiserror::Error;

/// Why a scenario was rejected. Every variant names the field (dotted TOML path).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ScenarioError {
    #[error("{path}: cannot read scenario file: {message}")]
    Io { path: String, message: String },
    #[error("scenario is not valid TOML: {message}")]
    Syntax { message: String },
    #[error("{field}: unknown key (allowed: {allowed})")]
    UnknownKey { field: String, allowed: String },
    #[error("{field}: {message}")]
    Type { field: String, message: String },
    #[error("{field} = {value}: allowed range {allowed}")]
    OutOfRange {
        field: String,
        value: String,
        allowed: String,
    },
    #[error("--set {arg}: {reason}")]
    BadOverride { arg: String, reason: String },
}

impl ScenarioError {
    pub fn range(field: &str, value: impl std::fmt::Display, allowed: &str) -> Self {
        ScenarioError::OutOfRange {
            field: field.to_string(),
            value: value.to_string(),
            allowed: allowed.to_string(),
        }
    }
    /// The offending value as written, where the error has one.
    pub fn value(&self) -> Option<&str> {
        match self {
            ScenarioError::OutOfRange { value, .. } => Some(value),
            _ => None,
        }
    }
    /// The field this error is about (empty for syntax errors).
    pub fn field(&self) -> &str {
        match self {
            ScenarioError::UnknownKey { field, .. }
            | ScenarioError::Type { field, .. }
            | ScenarioError::OutOfRange { field, .. } => field,
            ScenarioError::BadOverride { arg, .. } => arg,
            ScenarioError::Io { path, .. } => path,
            ScenarioError::Syntax { .. } => "",
        }
    }
}
