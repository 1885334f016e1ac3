//! `aerocap tune`: a search over a law's constants on a Monte Carlo of the scenario's own
//! dispersions. Coordinate search from the derived values (`crate::setup`): for each
//! tunable key of the law ([`crate::guidance::registry::LawEntry::tunable`]) in turn, every
//! candidate value flies the same tuning draws (seed `seed`), and the best is kept:
//! target-match rate first, then delta-V p99 (lower), then the value nearest the current
//! one; [`PASSES`] passes over the keys. The winner and the derived values then fly fresh
//! draws (seed `seed` + [`EVALUATION_SEED_OFFSET`]: case = f(seed, case_id), so the two
//! sets share no draw).

pub mod output;

use crate::campaign::{McStats, MemoryCampaign, Shard};
use crate::guidance::registry::{self, Tunable};
use crate::scenario::{apply_override, Scenario, ScenarioError};
use std::collections::BTreeMap;

/// Passes over the keys.
pub const PASSES: usize = 2;
/// The evaluation draws' seed, from the tuning seed.
pub const EVALUATION_SEED_OFFSET: u64 = 1_000_003;
/// Cases per part of each in-memory campaign.
const BATCH_CASES: u64 = 4096;

#[derive(Debug, thiserror::Error)]
pub enum TuneError {
    #[error("{0}")]
    Scenario(#[from] ScenarioError),
    #[error("{0}")]
    Campaign(#[from] crate::campaign::CampaignError),
    #[error("guidance.mode = \"{mode}\": tune needs a closed-loop law ({laws})")]
    OpenLoop { mode: String, laws: String },
    #[error("--cases = {0}: allowed range 1 or more")]
    NoCases(u64),
}

/// One Monte Carlo of the search.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Trial {
    pub pass: usize,
    pub key: String,
    /// Every tuned key's value in this trial.
    pub values: BTreeMap<String, f64>,
    pub target_match_rate: f64,
    pub dv_p99_m_s: Option<f64>,
}

/// What a search found.
#[derive(Debug, Clone, serde::Serialize)]
pub struct TuneResult {
    pub law: String,
    pub cases: u64,
    pub seed: u64,
    pub evaluation_seed: u64,
    /// The tuned values, and the derived ones the search started from.
    pub tuned: BTreeMap<String, f64>,
    pub derived: BTreeMap<String, f64>,
    pub trials: Vec<Trial>,
    /// Fresh draws: the derived constants and the tuned ones.
    pub evaluation_derived: McStats,
    pub evaluation_tuned: McStats,
}

/// The scenario with the law's keys set to `values`.
fn with_values(
    s: &Scenario,
    law: &str,
    values: &BTreeMap<String, f64>,
    tunable: &[Tunable],
) -> Result<Scenario, ScenarioError> {
    let mut t = toml::Table::try_from(s).map_err(|e| ScenarioError::Type {
        field: "scenario".into(),
        message: e.to_string(),
    })?;
    for (k, v) in values {
        let text = tunable
            .iter()
            .find(|x| x.key == k)
            .and_then(|x| x.words)
            .map_or(format!("{v}"), |w| format!("\"{}\"", w(*v)));
        apply_override(&mut t, &format!("guidance.{law}.{k}={text}"))?;
    }
    let out: Scenario = crate::scenario::from_table("", t)?;
    crate::setup::validate(&out)?;
    Ok(out)
}

/// A Monte Carlo of `cases` on seed `seed`, in memory.
fn fly(s: &Scenario, cases: u64, seed: u64) -> Result<McStats, TuneError> {
    let mut c = MemoryCampaign::montecarlo(s, cases, seed, Shard::WHOLE, BATCH_CASES, "tune")?;
    while c.step()? {}
    Ok(c.finish()?.1)
}

/// Ordering of two trials' outcomes: higher match rate, then lower delta-V p99.
fn better(a: &McStats, b: &McStats) -> bool {
    if a.target_matches != b.target_matches {
        return a.target_matches > b.target_matches;
    }
    let p = |s: &McStats| s.dv_total_m_s.p99.unwrap_or(f64::INFINITY);
    p(a) < p(b)
}

/// The starting values: what setup derived (or the explicit value) for every tunable key.
fn start_values(
    s: &Scenario,
    law: &str,
    tunable: &[Tunable],
) -> Result<BTreeMap<String, f64>, TuneError> {
    let derived = crate::setup::derived_constants(s).map_err(|e| {
        TuneError::Scenario(ScenarioError::Type {
            field: "scenario".into(),
            message: e.to_string(),
        })
    })?;
    let table = s.guidance.law_table(law);
    let mut out = BTreeMap::new();
    for t in tunable {
        let explicit = table
            .and_then(|tb| tb.get(t.key))
            .and_then(|v| v.as_float().or_else(|| v.as_integer().map(|i| i as f64)));
        let v = explicit
            .or_else(|| derived.as_ref().and_then(|d| d.get(t.key)))
            .unwrap_or(t.candidates[0]);
        out.insert(t.key.to_string(), v);
    }
    Ok(out)
}

/// The search on scenario `s` (its closed-loop law), `cases` per trial.
pub fn tune(
    s: &Scenario,
    cases: u64,
    seed: u64,
    mut progress: impl FnMut(&Trial),
) -> Result<TuneResult, TuneError> {
    if cases == 0 {
        return Err(TuneError::NoCases(cases));
    }
    let law = s.guidance.mode.to_string();
    let entry = registry::find(&law).ok_or_else(|| TuneError::OpenLoop {
        mode: law.clone(),
        laws: registry::names(),
    })?;
    let tunable = entry.tunable;
    let derived = start_values(s, &law, tunable)?;
    let mut best_values = derived.clone();
    let mut best = fly(&with_values(s, &law, &best_values, tunable)?, cases, seed)?;
    let mut trials = vec![];
    for pass in 0..PASSES {
        for t in tunable {
            let current = best_values[t.key];
            for &c in t.candidates {
                if c == current {
                    continue;
                }
                let mut v = best_values.clone();
                v.insert(t.key.to_string(), c);
                let st = fly(&with_values(s, &law, &v, tunable)?, cases, seed)?;
                let trial = Trial {
                    pass,
                    key: t.key.to_string(),
                    values: v.clone(),
                    target_match_rate: st.target_match_rate,
                    dv_p99_m_s: st.dv_total_m_s.p99,
                };
                progress(&trial);
                trials.push(trial);
                if better(&st, &best) {
                    best = st;
                    best_values = v;
                }
            }
        }
    }
    let evaluation_seed = seed.wrapping_add(EVALUATION_SEED_OFFSET);
    let evaluation_derived = fly(
        &with_values(s, &law, &derived, tunable)?,
        cases,
        evaluation_seed,
    )?;
    let evaluation_tuned = fly(
        &with_values(s, &law, &best_values, tunable)?,
        cases,
        evaluation_seed,
    )?;
    Ok(TuneResult {
        law,
        cases,
        seed,
        evaluation_seed,
        tuned: best_values,
        derived,
        trials,
        evaluation_derived,
        evaluation_tuned,
    })
}
