use super::{validate::validate, Scenario, ScenarioError};
use std::path::Path;

/// The embedded thesis baseline.
pub const DEFAULT_SCENARIO_TOML: &str = include_str!("../../data/scenarios/default.toml");
/// PredGuid constants with their sources, merged into `[guidance]`.
pub const PREDGUID_TOML: &str = include_str!("../../data/predguid.toml");

/// Read an optional scenario file, merge it over the defaults and apply `--set` overrides.
pub fn load(path: Option<&Path>, sets: &[String]) -> Result<Scenario, ScenarioError> {
    let user = match path {
        Some(p) => Some(std::fs::read_to_string(p).map_err(|e| ScenarioError::Io {
            path: p.display().to_string(),
            message: e.to_string(),
        })?),
        None => None,
    };
    parse_with_overrides(user.as_deref(), sets)
}

fn parse_table(text: &str) -> Result<toml::Table, ScenarioError> {
    text.parse::<toml::Table>()
        .map_err(|e| ScenarioError::Syntax {
            message: e.to_string().trim().replace('\n', " "),
        })
}

/// Defaults <- user TOML text <- overrides, then type and range checks.
pub fn parse_with_overrides(
    user_toml: Option<&str>,
    sets: &[String],
) -> Result<Scenario, ScenarioError> {
    let mut base = parse_table(DEFAULT_SCENARIO_TOML)?;
    let predguid = parse_table(PREDGUID_TOML)?;
    if let Some(toml::Value::Table(g)) = base.get_mut("guidance") {
        for (k, v) in predguid {
            g.entry(k).or_insert(v);
        }
    }
    if let Some(text) = user_toml {
        let user = parse_table(text)?;
        for (section, value) in user {
            match (base.get_mut(&section), value) {
                (Some(toml::Value::Table(dst)), toml::Value::Table(src)) => {
                    for (k, v) in src {
                        dst.insert(k, v);
                    }
                }
                (Some(_), v) => {
                    return Err(ScenarioError::Type {
                        field: section,
                        message: format!("expected a table [section], found {}", v.type_str()),
                    })
                }
                (None, _) => return Err(unknown_section(&section, &base)),
            }
        }
    }
    for arg in sets {
        apply_override(&mut base, arg)?;
    }
    let scenario: Scenario = deserialize(base)?;
    validate(&scenario)?;
    Ok(scenario)
}

fn unknown_section(section: &str, base: &toml::Table) -> ScenarioError {
    ScenarioError::UnknownKey {
        field: section.to_string(),
        allowed: base.keys().cloned().collect::<Vec<_>>().join(", "),
    }
}

/// Apply one `section.key=value`. The value is read as a TOML value (number, bool, array,
/// quoted string, `nan`); anything that is not valid TOML is taken as a bare string.
pub fn apply_override(table: &mut toml::Table, arg: &str) -> Result<(), ScenarioError> {
    let bad = |reason: &str| ScenarioError::BadOverride {
        arg: arg.to_string(),
        reason: reason.to_string(),
    };
    let (key, raw) = arg
        .split_once('=')
        .ok_or_else(|| bad("expected section.key=value"))?;
    let key = key.trim();
    let raw = raw.trim();
    let (section, field) = key
        .split_once('.')
        .ok_or_else(|| bad("the key must be section.key, e.g. entry.altitude_km"))?;
    if field.contains('.') || section.is_empty() || field.is_empty() {
        return Err(bad("the key must be section.key, e.g. entry.altitude_km"));
    }
    if raw.is_empty() {
        return Err(bad("empty value"));
    }
    let value = match format!("v = {raw}").parse::<toml::Table>() {
        Ok(mut t) => t
            .remove("v")
            .unwrap_or(toml::Value::String(raw.to_string())),
        Err(_) => toml::Value::String(raw.to_string()),
    };
    let all = table.clone();
    match table.get_mut(section) {
        Some(toml::Value::Table(t)) => {
            t.insert(field.to_string(), value);
            Ok(())
        }
        _ => Err(unknown_section(section, &all)),
    }
}

fn deserialize(table: toml::Table) -> Result<Scenario, ScenarioError> {
    let value = toml::Value::Table(table);
    serde_path_to_error::deserialize::<_, Scenario>(value).map_err(|e| {
        let path = e.path().to_string();
        let msg = e
            .inner()
            .to_string()
            .lines()
            .next()
            .unwrap_or("")
            .trim()
            .to_string();
        if let Some(rest) = msg.strip_prefix("unknown field `") {
            let (name, allowed) = rest.split_once('`').unwrap_or((rest, ""));
            let allowed = allowed
                .trim_start_matches(", expected ")
                .trim_start_matches("one of ")
                .replace('`', "");
            let field = if path.is_empty() || path == "." {
                name.to_string()
            } else if path.ends_with(name) {
                path
            } else {
                format!("{path}.{name}")
            };
            ScenarioError::UnknownKey { field, allowed }
        } else {
            ScenarioError::Type {
                field: path,
                message: msg,
            }
        }
    })
}
