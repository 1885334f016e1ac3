//! The law of a scenario with its "auto" keys derived: facts about the nominal entry of the
//! scenario and of the thesis reference (by flights of the engine), the law's similarity
//! rules, then the plan bank found on the nominal flight ([`super::reserve`]).

use super::{case_from_scenario, open_loop_config, reserve, SetupError};
use crate::engine::{run_batch, BankProgram, RunConfig};
use crate::frames::entry_state;
use crate::guidance::derived::{Derived, AUTO};
use crate::guidance::law::GuidanceLaw;
use crate::guidance::registry::{self, LawContext, LawEntry};
use crate::guidance::similarity::{DeriveInputs, NominalFacts, Side};
use crate::scenario::{Scenario, ScenarioError};
use glam::DVec3;
use std::collections::BTreeMap;
use std::sync::{Arc, Mutex};

/// Whether `key` of the law table is written "auto"
/// (a dotted key reads a sub-table: `predictor.max_time_s`).
pub(crate) fn is_auto(table: &toml::Table, key: &str) -> bool {
    let mut t = table;
    let mut parts = key.split('.').peekable();
    while let Some(k) = parts.next() {
        match (t.get(k), parts.peek()) {
            (Some(toml::Value::Table(sub)), Some(_)) => t = sub,
            (Some(v), None) => return v.as_str() == Some(AUTO),
            _ => return false,
        }
    }
    false
}

/// Build the law `entry` from `table` with the values `derived` (None: fallbacks).
pub(crate) fn build(
    entry: &LawEntry,
    s: &Scenario,
    cfg: &RunConfig,
    table: &toml::Table,
    derived: Option<&Derived>,
) -> Result<Arc<dyn GuidanceLaw>, SetupError> {
    let ctx = LawContext {
        scenario: s,
        atmosphere: Some(&cfg.atmosphere),
        active: true,
        derived,
    };
    Ok((entry.build)(table, &ctx)?)
}

/// The nominal entry's facts: entry speeds, and the lowest altitude of the entry flown open
/// loop at the bank `lift_up_bank_rad` (None when that flight does not climb back out).
fn facts(s: &Scenario, cfg: &RunConfig, lift_up_bank_rad: f64) -> NominalFacts {
    let e = entry_state(&cfg.planet, &s.entry);
    let omega = DVec3::new(0.0, 0.0, cfg.planet.omega_rad_s);
    let mut case = case_from_scenario(s, cfg, false);
    case.bank = BankProgram::Constant {
        bank_rad: lift_up_bank_rad,
    };
    let open = RunConfig {
        guidance: None,
        ..cfg.clone()
    };
    let out = run_batch(&open, &[case]).remove(0).summary;
    NominalFacts {
        entry_relative_speed_km_s: (e.v_km_s - omega.cross(e.r_km)).length(),
        entry_inertial_speed_km_s: e.v_km_s.length(),
        pull_up_altitude_km: out.exit_time_s.map(|_| out.min_altitude_km),
        lift_up_pass_s: out.exit_time_s,
    }
}

/// Every "auto" key of the law `entry`'s `table`, derived for `s`.
fn derive_all(
    entry: &LawEntry,
    s: &Scenario,
    cfg: &RunConfig,
    table: &toml::Table,
) -> Result<Derived, SetupError> {
    // The law's lift-up limit (the same for every value of its "auto" keys).
    let lift_up = build(entry, s, cfg, table, None)?.bank_limits_rad().0;
    let reference = Scenario::default_thesis();
    let ref_cfg = open_loop_config(&reference)?;
    let inputs = DeriveInputs {
        flown: Side {
            scenario: s,
            atmosphere: &cfg.atmosphere,
            facts: facts(s, cfg, lift_up),
        },
        reference: Side {
            scenario: &reference,
            atmosphere: &ref_cfg.atmosphere,
            facts: facts(&reference, &ref_cfg, lift_up),
        },
    };
    let mut derived = (entry.derive)(&inputs);
    derived.values.retain(|k, _| is_auto(table, k));
    if let Some(spec) = entry.reserve.filter(|r| is_auto(table, r.key)) {
        // The structure without the plan (the alternative) was derived already: no search.
        if let Some((key, alt)) = spec.alternative.filter(|(k, a)| derived.get(k) == Some(*a)) {
            let far = match spec.side {
                crate::guidance::registry::ReserveSide::LiftDown => spec.range_deg.0,
                crate::guidance::registry::ReserveSide::LiftUp => spec.range_deg.1,
            };
            derived.insert(spec.key, far, format!("not flown: {key} = {alt}"));
            return Ok(derived);
        }
        let (value, rule, verdict) = reserve::search(entry, s, cfg, table, &derived, &spec)?;
        derived.insert(spec.key, value, rule);
        if let Some((key, alt)) = spec.alternative.filter(|(k, _)| is_auto(table, k)) {
            if !verdict.passes() {
                let mut other = derived.clone();
                other.insert(key, alt, "");
                let v = reserve::check(entry, s, cfg, table, &other, &spec, value)?;
                if v.matched * verdict.cases > verdict.matched * v.cases {
                    derived.insert(
                        key,
                        alt,
                        format!(
                            "{alt}: with it {} of {} stress cases match, against {} of {} with {} = {} (src/setup/reserve.rs)",
                            v.matched,
                            v.cases,
                            verdict.matched,
                            verdict.cases,
                            key,
                            derived.get(key).unwrap_or(f64::NAN)
                        ),
                    );
                }
            }
        }
    }
    Ok(derived)
}

/// Derivations already made in this process, by scenario (a derivation flies the nominal
/// case a dozen times; campaigns, reports and metadata ask for the same scenario's again).
static CACHE: Mutex<BTreeMap<String, Derived>> = Mutex::new(BTreeMap::new());
/// Distinct scenarios kept (a case table may fly many; the cache starts over beyond this).
const CACHE_SCENARIOS: usize = 256;

/// The law of `s` (a closed-loop mode) and the values derived for its "auto" keys.
pub(crate) fn law(
    s: &Scenario,
    cfg: &RunConfig,
) -> Result<(Arc<dyn GuidanceLaw>, Derived), SetupError> {
    let entry = find(s)?;
    let empty = toml::Table::new();
    let table = s.guidance.law_table(entry.name).unwrap_or(&empty);
    let key = s.to_toml();
    let cached = CACHE.lock().ok().and_then(|c| c.get(&key).cloned());
    let derived = match cached {
        Some(d) => d,
        None => {
            let d = derive_all(entry, s, cfg, table)?;
            if let Ok(mut c) = CACHE.lock() {
                if c.len() >= CACHE_SCENARIOS {
                    c.clear();
                }
                c.insert(key, d.clone());
            }
            d
        }
    };
    Ok((build(entry, s, cfg, table, Some(&derived))?, derived))
}

fn find(s: &Scenario) -> Result<&'static LawEntry, SetupError> {
    Ok(registry::find(&s.guidance.mode).ok_or_else(|| {
        ScenarioError::range(
            "guidance.mode",
            format!("\"{}\"", s.guidance.mode),
            &registry::names(),
        )
    })?)
}
