use super::{user_keys::LawsFlown, validate::validate, Scenario, ScenarioError};
use crate::files::read_text_capped;
use serde::de::DeserializeOwned;
use std::path::Path;

/// The embedded thesis baseline.
pub const DEFAULT_SCENARIO_TOML: &str = include_str!("../../data/scenarios/default.toml");

/// Largest scenario file read: 64 MiB (a 10^6-point bank schedule is about 40 MB of TOML).
pub const MAX_SCENARIO_FILE_BYTES: u64 = 64 << 20;

/// Read an optional scenario file, merge it over the defaults and apply `--set` overrides.
pub fn load(path: Option<&Path>, sets: &[String]) -> Result<Scenario, ScenarioError> {
    load_flying(path, sets, LawsFlown::Mode)
}

/// [`load`] for the laws `flown`.
pub fn load_flying(
    path: Option<&Path>,
    sets: &[String],
    flown: LawsFlown<'_>,
) -> Result<Scenario, ScenarioError> {
    let user =
        match path {
            Some(p) => Some(read_text_capped(p, MAX_SCENARIO_FILE_BYTES).map_err(|e| {
                ScenarioError::Io {
                    path: p.display().to_string(),
                    message: e.to_string(),
                }
            })?),
            None => None,
        };
    parse_flying(user.as_deref(), sets, flown)
}

fn parse_table(text: &str) -> Result<toml::Table, ScenarioError> {
    text.parse::<toml::Table>()
        .map_err(|e| ScenarioError::Syntax {
            message: e.to_string().trim().replace('\n', " "),
        })
}

/// The embedded default with every registered law's defaults as `[guidance.<law>]`.
fn defaults() -> Result<toml::Table, ScenarioError> {
    let mut base = parse_table(DEFAULT_SCENARIO_TOML)?;
    if let Some(toml::Value::Table(g)) = base.get_mut("guidance") {
        for (name, text) in crate::data_files::LAW_DEFAULTS {
            let t = parse_table(text)?;
            g.insert(name.to_string(), toml::Value::Table(t));
        }
    }
    Ok(base)
}

/// Merge `src` into `dst`: tables merge key by key (at any depth), anything else replaces.
/// A table in the user file where the default has a value (or the reverse) is a type error.
fn merge(dst: &mut toml::Table, src: toml::Table, path: &str) -> Result<(), ScenarioError> {
    for (k, v) in src {
        let field = if path.is_empty() {
            k.clone()
        } else {
            format!("{path}.{k}")
        };
        match (dst.get_mut(&k), v) {
            (Some(toml::Value::Table(d)), toml::Value::Table(s)) => merge(d, s, &field)?,
            (Some(toml::Value::Table(_)), v) => {
                return Err(ScenarioError::Type {
                    field,
                    message: format!("expected a table [{k}], found {}", v.type_str()),
                })
            }
            (None, _) if path.is_empty() => return Err(unknown_key(&k, dst)),
            (_, v) => {
                dst.insert(k, v);
            }
        }
    }
    Ok(())
}

/// The planets as data: `planet.name` -> its file (planet, atmosphere, heating tables), one
/// entry per file of data/planets/.
pub use crate::data_files::PLANETS;

/// `planet.name` as the user file or the last `--set planet.name=` gives it.
fn planet_name(user: Option<&toml::Table>, sets: &[String]) -> Option<String> {
    let from_sets = sets.iter().rev().find_map(|a| {
        let (k, v) = a.split_once('=')?;
        (k.trim() == "planet.name").then(|| v.trim().trim_matches('"').to_string())
    });
    from_sets
        .or_else(|| {
            user?
                .get("planet")?
                .get("name")?
                .as_str()
                .map(str::to_string)
        })
        .map(|n| n.to_ascii_lowercase())
}

/// The planet file of `name`, or an error listing the known planets.
fn planet_layer(name: &str) -> Result<toml::Table, ScenarioError> {
    match PLANETS.iter().find(|(n, _)| *n == name) {
        Some((_, text)) => parse_table(text),
        None => Err(ScenarioError::range(
            "planet.name",
            format!("\"{name}\""),
            &PLANETS
                .iter()
                .map(|(n, _)| format!("\"{n}\""))
                .collect::<Vec<_>>()
                .join(" | "),
        )),
    }
}

/// Defaults <- planet file (`planet.name`) <- user TOML text <- overrides, then type and
/// range checks; the scenario flies the law `guidance.mode` names.
pub fn parse_with_overrides(
    user_toml: Option<&str>,
    sets: &[String],
) -> Result<Scenario, ScenarioError> {
    parse_flying(user_toml, sets, LawsFlown::Mode)
}

/// [`parse_with_overrides`] for the laws `flown` (a key of another law's table the user set
/// is an error).
pub fn parse_flying(
    user_toml: Option<&str>,
    sets: &[String],
    flown: LawsFlown<'_>,
) -> Result<Scenario, ScenarioError> {
    let mut base = defaults()?;
    let user = user_toml.map(parse_table).transpose()?;
    let planet = planet_name(user.as_ref(), sets);
    if let Some(name) = &planet {
        merge(&mut base, planet_layer(name)?, "")?;
    }
    let user_keys = super::user_keys::UserKeys::of(user.as_ref(), sets);
    // What the defaults and the planet file say, before the user's layers.
    let layered = base.clone();
    if let Some(u) = user {
        super::arrival::replace_below(&mut base, &u);
        merge(&mut base, u, "")?;
    }
    for arg in sets {
        apply_override(&mut base, arg)?;
    }
    if let (Some(name), Some(toml::Value::Table(p))) = (&planet, base.get_mut("planet")) {
        // Names are case-insensitive ("Mars" flies mars).
        p.insert("name".into(), toml::Value::String(name.clone()));
    }
    let scenario = scenario_from_table(base)?;
    user_keys.check(&scenario, &layered, flown)?;
    validate(&scenario)?;
    Ok(scenario)
}

/// The scenario of a merged table, its arrival speed resolved (`super::arrival`); not yet
/// range-checked.
pub fn scenario_from_table(table: toml::Table) -> Result<Scenario, ScenarioError> {
    let mut s: Scenario = from_table("", table)?;
    super::arrival::resolve(&mut s.entry, &s.planet)?;
    Ok(s)
}

fn unknown_key(key: &str, table: &toml::Table) -> ScenarioError {
    ScenarioError::UnknownKey {
        field: key.to_string(),
        allowed: table.keys().cloned().collect::<Vec<_>>().join(", "),
    }
}

/// Apply one `section.key=value` (or `section.table.key=value`, e.g.
/// `guidance.predguid.cruise_altitude_km=30`). The value is read as a TOML value (number,
/// bool, array, quoted string, `nan`); anything that is not valid TOML is taken as a bare
/// string. Every table on the path must exist; the last key is checked by deserialisation.
pub fn apply_override(table: &mut toml::Table, arg: &str) -> Result<(), ScenarioError> {
    let bad = |reason: &str| ScenarioError::BadOverride {
        arg: arg.to_string(),
        reason: reason.to_string(),
    };
    let (key, raw) = arg
        .split_once('=')
        .ok_or_else(|| bad("expected section.key=value"))?;
    let (key, raw) = (key.trim(), raw.trim());
    let parts: Vec<&str> = key.split('.').collect();
    if parts.len() < 2 || parts.iter().any(|p| p.is_empty()) {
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
    let (last, path) = parts.split_last().expect("two or more parts");
    if let (["entry"], Some(toml::Value::Table(entry))) = (path, table.get_mut("entry")) {
        super::arrival::replace_keys(entry, std::iter::once(*last));
    }
    let mut t = table;
    for (i, p) in path.iter().enumerate() {
        let here = parts[..=i].join(".");
        let all = t.clone();
        t = match t.get_mut(*p) {
            Some(toml::Value::Table(next)) => next,
            Some(_) => {
                return Err(ScenarioError::Type {
                    field: here,
                    message: "is a value, not a table".into(),
                })
            }
            None if i == 0 => return Err(unknown_key(p, &all)),
            None => {
                return Err(ScenarioError::UnknownKey {
                    field: here,
                    allowed: all.keys().cloned().collect::<Vec<_>>().join(", "),
                })
            }
        };
    }
    t.insert(last.to_string(), value);
    Ok(())
}

/// Deserialise `table` as `T`; errors name the field as `prefix.path` (`prefix` = the
/// table's dotted path, empty for the whole scenario).
pub fn from_table<T: DeserializeOwned>(
    prefix: &str,
    table: toml::Table,
) -> Result<T, ScenarioError> {
    let join = |p: &str| match (prefix.is_empty(), p.is_empty() || p == ".") {
        (true, _) => p.to_string(),
        (false, true) => prefix.to_string(),
        (false, false) => format!("{prefix}.{p}"),
    };
    let value = toml::Value::Table(table);
    serde_path_to_error::deserialize::<_, T>(value).map_err(|e| {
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
                join(name)
            } else if path.ends_with(name) {
                join(&path)
            } else {
                join(&format!("{path}.{name}"))
            };
            ScenarioError::UnknownKey { field, allowed }
        } else {
            ScenarioError::Type {
                field: join(&path),
                message: msg,
            }
        }
    })
}
