//! What a law registers (its entry: name, defaults, constructor, rules, reserve, tunables)
//! and what it may read when it is built. The laws implement these; [`super::registry`]
//! lists them.

use super::derived::Derived;
use super::law::GuidanceLaw;
use super::similarity::DeriveInputs;
use crate::scenario::{Scenario, ScenarioError};
use aerocap_kernels::AtmosphereModel;
use std::sync::Arc;

/// What a law may read when it is built.
pub struct LawContext<'a> {
    pub scenario: &'a Scenario,
    /// The nominal atmosphere (for constants derived from the vehicle and entry); `None`
    /// while only checking a scenario, before its model is loaded.
    pub atmosphere: Option<&'a AtmosphereModel>,
    /// This law flies the run: the conditions that tie its constants to the rest of the
    /// scenario (periods vs `sim.step_s`) apply. Every key's own range applies always.
    pub active: bool,
    /// The values setup derived for the law's "auto" keys (None while only checking).
    pub derived: Option<&'a Derived>,
}

/// A law's constructor: parse and check its table, build the run-time law.
pub type BuildLaw = fn(&toml::Table, &LawContext) -> Result<Arc<dyn GuidanceLaw>, ScenarioError>;

/// A law's rules for its "auto" keys: the values from the scenario flown and the thesis
/// reference (`super::similarity`).
pub type DeriveLaw = fn(&DeriveInputs) -> Derived;

/// Which side of the bank range a plan bank keeps in reserve.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReserveSide {
    /// Lift-down authority: the plan's last bank stays short of the lift-down limit.
    LiftDown,
    /// Lift-up authority.
    LiftUp,
}

/// A plan bank that setup finds by flying the nominal case (`crate::setup`): the key, the
/// side whose authority it keeps in reserve, and the range it is searched over.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReserveSpec {
    pub key: &'static str,
    pub side: ReserveSide,
    pub range_deg: (f64, f64),
    /// Another structure of the law to try when no plan bank passes every stress case: this
    /// key at this value (PredGuid: no cruise), kept when it passes more of them.
    pub alternative: Option<(&'static str, f64)>,
}

/// A constant `aerocap tune` searches, over these candidate values.
#[derive(Debug, Clone, Copy)]
pub struct Tunable {
    pub key: &'static str,
    pub candidates: &'static [f64],
    /// For a key that takes words: the word of a candidate value.
    pub words: Option<fn(f64) -> &'static str>,
}

/// One registered law.
pub struct LawEntry {
    /// `guidance.mode` value and the name of its table `[guidance.<name>]`.
    pub name: &'static str,
    /// The embedded defaults with their sources (`data/guidance/<name>.toml`).
    pub defaults_toml: &'static str,
    /// Parse and check the law's table (every key, used or not), then build the law.
    pub build: BuildLaw,
    /// The rules of the keys written "auto" that need no flight.
    pub derive: DeriveLaw,
    /// The plan bank setup searches for, when its key is "auto".
    pub reserve: Option<ReserveSpec>,
    /// What `aerocap tune` searches.
    pub tunable: &'static [Tunable],
    /// The key of the law's guidance pass period, s (its estimator measures once a pass).
    pub estimator_period_key: &'static str,
}
