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
    #[error("{field}: {}", cut_long(.message))]
    Type { field: String, message: String },
    #[error("{field} = {}: allowed range {allowed}", cut_long(.value))]
    OutOfRange {
        field: String,
        value: String,
        allowed: String,
    },
    #[error("--set {}: {}", cut_long(.arg), cut_long(.reason))]
    BadOverride { arg: String, reason: String },
}

/// Longest run of non-space characters a message shows whole.
const MESSAGE_WORD_MAX_CHARS: usize = 64;
/// What a cut word keeps.
const MESSAGE_WORD_KEPT_CHARS: usize = 40;

/// A message with each overlong word (a 300-digit value, a pasted blob) cut to its start and
/// its length: the message stays one readable line; the error's fields keep the whole value.
pub fn cut_long(text: &str) -> String {
    text.split(' ')
        .map(|w| {
            let n = w.chars().count();
            if n <= MESSAGE_WORD_MAX_CHARS {
                return w.to_string();
            }
            let kept: String = w.chars().take(MESSAGE_WORD_KEPT_CHARS).collect();
            format!("{kept}... ({n} characters)")
        })
        .collect::<Vec<_>>()
        .join(" ")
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
