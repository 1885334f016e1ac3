//! A scenario checked in full: the scenario layer's checks ([`crate::scenario`]) and every
//! closed-loop law's table parsed and checked by its law (from the registry), whichever law
//! flies. Every command and the Python binding load scenarios through these.

use crate::guidance::registry::{self, LawContext};
use crate::scenario::{self, LawsFlown, Scenario, ScenarioError};
use std::path::Path;

/// Every law table of `s` checked by its law (the law `guidance.mode` names with the
/// conditions that tie it to the run: `active`).
pub fn check_law_tables(s: &Scenario) -> Result<(), ScenarioError> {
    for (name, value) in &s.guidance.laws {
        let (Some(law), Some(table)) = (registry::find(name), value.as_table()) else {
            // The scenario layer refused any other key and any non-table value.
            continue;
        };
        let ctx = LawContext {
            scenario: s,
            atmosphere: None,
            active: s.guidance.mode.law() == Some(name.as_ref()),
            derived: None,
        };
        (law.build)(table, &ctx)?;
    }
    Ok(())
}

/// [`scenario::validate`], then the law tables.
pub fn validate(s: &Scenario) -> Result<(), ScenarioError> {
    scenario::validate(s)?;
    check_law_tables(s)
}

/// [`scenario::load`] (defaults <- planet <- file <- `--set`), checked in full.
pub fn load(path: Option<&Path>, sets: &[String]) -> Result<Scenario, ScenarioError> {
    load_flying(path, sets, LawsFlown::Mode)
}

/// [`load`] for the laws `flown` ([`LawsFlown`]).
pub fn load_flying(
    path: Option<&Path>,
    sets: &[String],
    flown: LawsFlown<'_>,
) -> Result<Scenario, ScenarioError> {
    let s = scenario::load_flying(path, sets, flown)?;
    check_law_tables(&s)?;
    Ok(s)
}

/// [`scenario::parse_with_overrides`] (TOML text instead of a file), checked in full.
pub fn parse_with_overrides(
    text: Option<&str>,
    sets: &[String],
) -> Result<Scenario, ScenarioError> {
    parse_flying(text, sets, LawsFlown::Mode)
}

/// [`parse_with_overrides`] for the laws `flown`.
pub fn parse_flying(
    text: Option<&str>,
    sets: &[String],
    flown: LawsFlown<'_>,
) -> Result<Scenario, ScenarioError> {
    let s = scenario::parse_flying(text, sets, flown)?;
    check_law_tables(&s)?;
    Ok(s)
}

/// [`scenario::scenario_from_table`] (a merged table), checked in full.
pub fn scenario_from_table(table: toml::Table) -> Result<Scenario, ScenarioError> {
    let s = scenario::scenario_from_table(table)?;
    check_law_tables(&s)?;
    Ok(s)
}

#[cfg(test)]
mod tests {
    /// The registry's laws are exactly the law files of data/guidance/ (the scenario layer
    /// knows the laws by those files).
    #[test]
    fn registry_matches_the_law_data_files() {
        let mut files: Vec<&str> = crate::data_files::LAW_DEFAULTS
            .iter()
            .map(|(n, _)| *n)
            .collect();
        let mut laws: Vec<&str> = crate::guidance::registry::LAWS
            .iter()
            .map(|l| l.name)
            .collect();
        files.sort();
        laws.sort();
        assert_eq!(files, laws);
    }
}
