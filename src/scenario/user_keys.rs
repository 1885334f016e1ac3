//! Keys the user set (the scenario file and `--set`), as opposed to those that came from the
//! embedded default or the planet file: a key that cannot take effect, or an implausible
//! value, is an error when the user wrote it and nothing when a default did.

use super::{AtmosphereKind, EntryFrame, Scenario, ScenarioError};
use std::collections::BTreeSet;

/// The shallowest entry angle a user may write, deg: below 1 deg the vehicle grazes the
/// interface (the shipped references enter at -4.7 deg or steeper), and an angle in (-1, 0)
/// is what an angle written in radians looks like (-0.19 rad = -10.9 deg).
pub const SHALLOWEST_ENTRY_FPA_DEG: f64 = -1.0;

/// The dotted keys of the user's layers.
#[derive(Debug, Clone, Default)]
pub struct UserKeys(BTreeSet<String>);

fn flatten(prefix: &str, t: &toml::Table, out: &mut BTreeSet<String>) {
    for (k, v) in t {
        let key = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        match v {
            toml::Value::Table(inner) => flatten(&key, inner, out),
            _ => {
                out.insert(key);
            }
        }
    }
}

impl UserKeys {
    pub fn of(user: Option<&toml::Table>, sets: &[String]) -> UserKeys {
        let mut keys = BTreeSet::new();
        if let Some(u) = user {
            flatten("", u, &mut keys);
        }
        for a in sets {
            if let Some((k, _)) = a.split_once('=') {
                keys.insert(k.trim().to_string());
            }
        }
        UserKeys(keys)
    }

    pub fn has(&self, key: &str) -> bool {
        self.0.contains(key)
    }

    /// The user's keys against the scenario they make. `layered` is the default and planet
    /// layers: a key the user wrote with their value (a serialized scenario read back, as a
    /// manifest's or the study's) is not the user's choice.
    pub fn check(&self, s: &Scenario, layered: &toml::Table) -> Result<(), ScenarioError> {
        let frame = match s.entry.frame {
            EntryFrame::Inertial => "inertial",
            EntryFrame::Relative => "relative",
            EntryFrame::Thesis => "thesis",
        };
        let (flown, other) = match s.entry.frame {
            EntryFrame::Relative => ("entry.relative_speed_km_s", "entry.inertial_speed_km_s"),
            _ => ("entry.inertial_speed_km_s", "entry.relative_speed_km_s"),
        };
        let layer_value = |key: &str| {
            let (section, name) = key.split_once('.')?;
            layered.get(section)?.get(name)?.as_float()
        };
        let speed = |key: &str| match key {
            "entry.relative_speed_km_s" => s.entry.relative_speed_km_s,
            _ => s.entry.inertial_speed_km_s,
        };
        if self.has(other) && speed(other) != layer_value(other) {
            return Err(ScenarioError::Type {
                field: other.to_string(),
                message: format!(
                    "has no effect with entry.frame = \"{frame}\", which flies {flown}; set {flown}, or the entry.frame that reads {other}"
                ),
            });
        }
        let fpa = s.entry.flight_path_angle_deg;
        let entry = s.atmosphere.enabled && self.has("entry.flight_path_angle_deg");
        if entry && fpa > SHALLOWEST_ENTRY_FPA_DEG && fpa < 0.0 {
            return Err(ScenarioError::range(
                "entry.flight_path_angle_deg",
                fpa,
                &format!(
                    "below {SHALLOWEST_ENTRY_FPA_DEG} deg (an entry descends through the interface; {fpa} looks like radians: {:.1} deg)",
                    fpa.to_degrees()
                ),
            ));
        }
        let table = &s.atmosphere.table_file;
        if self.has("atmosphere.table_file")
            && !table.is_empty()
            && s.atmosphere.model != AtmosphereKind::Table
            && layer_str(layered, "atmosphere", "table_file") != Some(table.as_str())
        {
            return Err(ScenarioError::Type {
                field: "atmosphere.table_file".into(),
                message: format!(
                    "\"{table}\" has no effect with atmosphere.model = \"cospar\"; set atmosphere.model = \"table\" to fly it"
                ),
            });
        }
        Ok(())
    }
}

/// The text value of `section.name` in the default and planet layers.
fn layer_str<'a>(layered: &'a toml::Table, section: &str, name: &str) -> Option<&'a str> {
    layered.get(section)?.get(name)?.as_str()
}
