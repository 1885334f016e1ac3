//! Keys the user set (the scenario file and `--set`), as opposed to those that came from the
//! embedded default or the planet file: a key that cannot take effect, or an implausible
//! value, is an error when the user wrote it and nothing when a default did.

use super::{AtmosphereKind, EntryFrame, IntegratorKind, Scenario, ScenarioError};
use std::collections::BTreeSet;

/// The shallowest entry angle a user may write, deg: below 1 deg the vehicle grazes the
/// interface (the shipped references enter at -4.7 deg or steeper), and an angle in (-1, 0)
/// is what an angle written in radians looks like (-0.19 rad = -10.9 deg).
pub const SHALLOWEST_ENTRY_FPA_DEG: f64 = -1.0;

/// Which laws a scenario is loaded to fly: a key of another law's table `[guidance.<law>]`
/// cannot take effect and is an error when the user set it.
#[derive(Debug, Clone, Copy)]
pub enum LawsFlown<'a> {
    /// The law `guidance.mode` names (none for the open-loop modes): every command but
    /// `compare`.
    Mode,
    /// These modes (`compare --modes`), whatever `guidance.mode` says.
    Modes(&'a [String]),
    /// A scenario aerocap wrote (a manifest, a study's variant): no key is the user's.
    Recorded,
}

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
    pub fn check(
        &self,
        s: &Scenario,
        layered: &toml::Table,
        flown: LawsFlown<'_>,
    ) -> Result<(), ScenarioError> {
        self.check_law_keys(s, layered, flown)?;
        let frame = s.entry.frame.name();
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
        if s.sim.integrator == IntegratorKind::Rk4 {
            let adaptive = [
                ("sim.adaptive_tolerance_km_s", s.sim.adaptive_tolerance_km_s),
                ("sim.adaptive_max_step_s", s.sim.adaptive_max_step_s),
            ];
            for (key, value) in adaptive {
                if self.has(key) && Some(value) != layer_value(key) {
                    return Err(ScenarioError::Type {
                        field: key.to_string(),
                        message: "has no effect with sim.integrator = \"rk4\" (fixed steps of sim.step_s); set sim.integrator = \"adaptive\" to fly it".into(),
                    });
                }
            }
        }
        self.check_actuator_steps(s, layered)?;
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

impl UserKeys {
    /// A law predictor's `actuator_step_s` caps its steps while a slew is held at its
    /// mid-step bank: it has no effect with an ideal actuator (no slew), nor in an adaptive
    /// predictor with a rate limit alone (the slew flown exactly, `guidance/predictor/step.rs`).
    fn check_actuator_steps(
        &self,
        s: &Scenario,
        layered: &toml::Table,
    ) -> Result<(), ScenarioError> {
        for (law, table) in &s.guidance.laws {
            let key = format!("guidance.{law}.{ACTUATOR_STEP_KEY}");
            let rest: Vec<&str> = ACTUATOR_STEP_KEY.split('.').collect();
            let default = layered
                .get("guidance")
                .and_then(|g| g.get(law.as_str()))
                .and_then(|t| lookup(t, &rest));
            if !self.has(&key) || lookup(table, &rest) == default {
                continue;
            }
            let Some(why) = table.as_table().and_then(|t| actuator_step_unused(s, t)) else {
                continue;
            };
            return Err(ScenarioError::Type {
                field: key,
                message: format!("has no effect with {why}"),
            });
        }
        Ok(())
    }

    /// A key of `[guidance.<law>]` the user set to a value of their own while that law does
    /// not fly.
    fn check_law_keys(
        &self,
        s: &Scenario,
        layered: &toml::Table,
        flown: LawsFlown<'_>,
    ) -> Result<(), ScenarioError> {
        let mode_law: Vec<String> = s
            .guidance
            .mode
            .law()
            .map(str::to_string)
            .into_iter()
            .collect();
        let (flown, compare): (&[String], bool) = match flown {
            LawsFlown::Recorded => return Ok(()),
            LawsFlown::Mode => (&mode_law, false),
            LawsFlown::Modes(m) => (m, true),
        };
        for key in &self.0 {
            let Some(law) = law_table_of(s, key).filter(|l| !flown.iter().any(|m| m == l)) else {
                continue;
            };
            let table = &s.guidance.laws[law];
            // Below "guidance.<law>.": law_table_of found a third part.
            let rest: Vec<&str> = key.splitn(3, '.').nth(2).unwrap_or("").split('.').collect();
            let default = layered
                .get("guidance")
                .and_then(|g| g.get(law))
                .and_then(|t| lookup(t, &rest));
            if lookup(table, &rest) == default {
                continue;
            }
            let (flying, fix) = match (flown, compare) {
                (many, true) => (
                    format!("--modes {}", many.join(",")),
                    format!("add {law} to --modes"),
                ),
                ([], _) => (
                    format!(
                        "guidance.mode = \"{}\" (open loop)",
                        s.guidance.mode.as_str()
                    ),
                    format!("set guidance.mode = \"{law}\""),
                ),
                (many, _) => (
                    format!("guidance.mode = \"{}\"", many.join(",")),
                    format!("set guidance.mode = \"{law}\""),
                ),
            };
            return Err(ScenarioError::Type {
                field: key.clone(),
                message: format!(
                    "has no effect with {flying}: [guidance.{law}] is read only when {law} flies; {fix} to fly it"
                ),
            });
        }
        Ok(())
    }
}

/// The law whose table `[guidance.<law>]` the dotted `key` is in (a key below it).
pub fn law_table_of<'a>(s: &Scenario, key: &'a str) -> Option<&'a str> {
    let mut parts = key.splitn(3, '.');
    match (parts.next(), parts.next(), parts.next()) {
        (Some("guidance"), Some(law), Some(_)) if s.guidance.laws.contains_key(law) => Some(law),
        _ => None,
    }
}

/// A law table's key that caps the predictor's steps while the bank slews.
pub const ACTUATOR_STEP_KEY: &str = "predictor.actuator_step_s";

/// Why a law's `predictor.actuator_step_s` (its table `law_table`) has no effect on this
/// vehicle, or None where it caps the predictor's steps while the bank slews: an ideal
/// actuator never slews, and an adaptive predictor flies a rate-only slew exactly.
pub fn actuator_step_unused(s: &Scenario, law_table: &toml::Table) -> Option<&'static str> {
    let limits = s.vehicle.bank_limits();
    let adaptive = law_table
        .get("predictor")
        .and_then(|p| p.get("tolerance_km_s"))
        .and_then(|x| x.as_float().or(x.as_integer().map(|i| i as f64)))
        .is_some_and(|tol| tol > 0.0);
    if limits.is_ideal() {
        Some("an ideal actuator (vehicle.max_bank_rate_deg_s = 0 and vehicle.max_bank_accel_deg_s2 = 0: the bank never slews)")
    } else if limits.slew_flown_exactly(adaptive) {
        Some("an adaptive predictor and a rate limit alone (the slew is flown exactly within each step; the cap applies with vehicle.max_bank_accel_deg_s2 > 0)")
    } else {
        None
    }
}

/// The value at the dotted path `rest` below `t`.
fn lookup<'a>(t: &'a toml::Value, rest: &[&str]) -> Option<&'a toml::Value> {
    rest.iter().try_fold(t, |v, k| v.get(*k))
}

/// The text value of `section.name` in the default and planet layers.
fn layer_str<'a>(layered: &'a toml::Table, section: &str, name: &str) -> Option<&'a str> {
    layered.get(section)?.get(name)?.as_str()
}
