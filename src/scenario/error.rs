use thiserror::Error;

/// Why a scenario was rejected. Every variant names the field (dotted TOML path).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ScenarioError {
    #[error("{path}: cannot read scenario file: {message}")]
    Io { path: String, message: String },
    #[error("scenario is not valid TOML: {message}")]
    Syntax { message: String },
    #[error("{field}: unknown key{} (allowed: {allowed})", did_you_mean(last_segment(.field), .allowed.split(", ")))]
    UnknownKey { field: String, allowed: String },
    #[error("{field}: {}", cut_long(.message))]
    Type { field: String, message: String },
    #[error("{field} = {}: allowed range {allowed}{}", cut_long(.value), did_you_mean(.value.trim_matches('"'), choices(.allowed)))]
    OutOfRange {
        field: String,
        value: String,
        allowed: String,
    },
    #[error("--set {}: {}", cut_long(.arg), cut_long(.reason))]
    BadOverride { arg: String, reason: String },
}

fn last_segment(field: &str) -> &str {
    field.rsplit('.').next().unwrap_or(field)
}

/// The values of an enumeration's allowed text (`one of a, b, c` or `"a" | "b"`); none for a
/// numeric range.
fn choices(allowed: &str) -> Vec<&str> {
    let list = match allowed.strip_prefix("one of ") {
        Some(rest) => rest.split(", ").collect::<Vec<_>>(),
        None if allowed.contains(" | ") => allowed.split(" | ").collect(),
        None => return vec![],
    };
    list.into_iter()
        .map(|c| c.trim().trim_matches('"'))
        .collect()
}

/// Edit distance (insertions, deletions, substitutions), case-insensitive.
fn edit_distance(a: &str, b: &str) -> usize {
    let (a, b): (Vec<char>, Vec<char>) = (
        a.to_lowercase().chars().collect(),
        b.to_lowercase().chars().collect(),
    );
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.iter().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let here = row[j + 1];
            row[j + 1] = (prev + usize::from(ca != cb)).min(row[j] + 1).min(here + 1);
            prev = here;
        }
    }
    row[b.len()]
}

/// `; did you mean "x"?` for the closest candidate within a third of the word's length (at
/// least 2 edits), else nothing.
pub fn did_you_mean<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> String {
    let limit = (word.chars().count() / 3).max(2);
    candidates
        .into_iter()
        .filter(|c| !c.is_empty() && *c != word)
        .map(|c| (edit_distance(word, c), c))
        .filter(|(d, _)| *d <= limit)
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| format!("; did you mean \"{c}\"?"))
        .unwrap_or_default()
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
    /// The offending value as written, where the error has one (a range error's, an
    /// override's right-hand side).
    pub fn value(&self) -> Option<&str> {
        match self {
            ScenarioError::OutOfRange { value, .. } => Some(value),
            ScenarioError::BadOverride { arg, .. } => arg.split_once('=').map(|(_, v)| v.trim()),
            _ => None,
        }
    }
    /// The field this error is about (empty for syntax errors).
    pub fn field(&self) -> &str {
        match self {
            ScenarioError::UnknownKey { field, .. }
            | ScenarioError::Type { field, .. }
            | ScenarioError::OutOfRange { field, .. } => field,
            ScenarioError::BadOverride { arg, .. } => {
                arg.split_once('=').map_or(arg.as_str(), |(k, _)| k.trim())
            }
            ScenarioError::Io { path, .. } => path,
            ScenarioError::Syntax { .. } => "",
        }
    }
}
