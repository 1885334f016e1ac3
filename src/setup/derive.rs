//! The law of a scenario with its "auto" keys derived: facts about the nominal entry of the
//! scenario and of the thesis reference (by flights of the engine), the law's similarity
//! rules, then the plan bank found on the nominal flight ([`super::reserve`]).

use super::{case_from_scenario, open_loop_config, reserve, SetupError};
use crate::engine::{
    run_batch, BankProgram, RowSink, RunConfig, SinkError, SinkHandle, TrajectoryRow, G0_M_S2,
};
use crate::frames::entry_state;
use crate::guidance::derived::{Derived, AUTO};
use crate::guidance::law::GuidanceLaw;
use crate::guidance::registry::{self, LawContext, LawEntry};
use crate::guidance::similarity::{DeriveInputs, EstimatorCadence, NominalFacts, Side};

use crate::orbit::Elements;
use crate::scenario::{Scenario, ScenarioError, ACTUATOR_STEP_KEY};
use glam::DVec3;
use std::collections::BTreeMap;
use std::sync::{Arc, Mutex};

/// A law table without `guidance_min_g_load` (every shipped law has one): the laws' data
/// files' 0.1 g.
const GUIDANCE_MIN_G_LOAD_FALLBACK: f64 = 0.1;
/// ... without its guidance pass period: the laws' data files' 1 Hz, s.
const ESTIMATOR_PERIOD_FALLBACK_S: f64 = 1.0;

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

/// The drag speed loss of a flight after its load last fell below `g_threshold` (streamed:
/// memory does not grow with the flight).
struct TailSink {
    g_threshold: f64,
    tail_km_s: f64,
    last_t_s: f64,
    last: Option<TrajectoryRow>,
}

impl RowSink for TailSink {
    fn write(&mut self, rows: &[TrajectoryRow]) -> Result<(), SinkError> {
        for r in rows {
            if r.g_load >= self.g_threshold {
                self.tail_km_s = 0.0;
            } else if let Some(p) = &self.last {
                // Drag = load g0 / sqrt(1 + (L/D)^2); the lift adds no speed loss.
                self.tail_km_s += p.g_load * G0_M_S2 * 1e-3 * (r.time_s - self.last_t_s);
            }
            self.last_t_s = r.time_s;
            self.last = Some(r.clone());
        }
        Ok(())
    }
}

/// The nominal entry's facts: entry speeds, and the entry flown open loop at the bank
/// `lift_up_bank_rad`: its lowest altitude, pass time, and the apoapsis its drag moves after
/// its load last fell below `g_threshold` (each None when that flight does not climb back out).
fn facts(s: &Scenario, cfg: &RunConfig, lift_up_bank_rad: f64, g_threshold: f64) -> NominalFacts {
    let e = entry_state(&cfg.planet, &s.entry);
    let omega = DVec3::new(0.0, 0.0, cfg.planet.omega_rad_s);
    let sink = Arc::new(Mutex::new(TailSink {
        g_threshold,
        tail_km_s: 0.0,
        last_t_s: 0.0,
        last: None,
    }));
    let mut case = case_from_scenario(s, cfg, true);
    case.bank = BankProgram::Constant {
        bank_rad: lift_up_bank_rad,
    };
    case.trajectory_sink = Some(SinkHandle(sink.clone()));
    let open = RunConfig {
        guidance: None,
        ..cfg.clone()
    };
    let out = run_batch(&open, &[case]).remove(0).summary;
    // The speed the drag took after the threshold, as apoapsis: d(ra) / dv of the target
    // orbit at the interface (the test exit state of `super::coast`) x that loss.
    let tail = sink.lock().ok().and_then(|t| {
        let (r, v) = super::coast::exit_state(s, cfg)?;
        let (pos, vel) = (DVec3::from(r.lane(0)), DVec3::from(v.lane(0)));
        let mu = cfg.planet.mu_km3_s2;
        let ra = |k: f64| Elements::from_rv(mu, pos, vel * k).apoapsis_radius_km;
        let dv = 1e-6 * vel.length();
        let slope = (ra(1.0 + 1e-6)? - ra(1.0 - 1e-6)?) / (2.0 * dv);
        Some(slope * t.tail_km_s)
    });
    NominalFacts {
        entry_relative_speed_km_s: (e.v_km_s - omega.cross(e.r_km)).length(),
        entry_inertial_speed_km_s: e.v_km_s.length(),
        pull_up_altitude_km: out.exit_time_s.map(|_| out.min_altitude_km),
        lift_up_pass_s: out.exit_time_s,
        tail_apoapsis_km: out.exit_time_s.and(tail),
    }
}

/// Every "auto" key of the law `entry`'s `table`, derived for `s`.
fn derive_all(
    entry: &LawEntry,
    s: &Scenario,
    cfg: &RunConfig,
    table: &toml::Table,
) -> Result<Derived, SetupError> {
    // The law's lift-up limit (the same for every value of its "auto" keys) and the load
    // its guidance starts at.
    let lift_up = build(entry, s, cfg, table, None)?.bank_limits_rad().0;
    let number = |key: &str| {
        table
            .get(key)
            .and_then(|v| v.as_float().or_else(|| v.as_integer().map(|i| i as f64)))
    };
    let g_start = number("guidance_min_g_load").unwrap_or(GUIDANCE_MIN_G_LOAD_FALLBACK);
    let estimator = EstimatorCadence {
        period_s: number(entry.estimator_period_key).unwrap_or(ESTIMATOR_PERIOD_FALLBACK_S),
        guidance_min_g_load: g_start,
    };
    let reference = Scenario::default_thesis();
    let ref_cfg = RunConfig {
        max_time_s: cfg.max_time_s,
        ..open_loop_config(&reference)?
    };
    let inputs = DeriveInputs {
        flown: Side {
            scenario: s,
            atmosphere: &cfg.atmosphere,
            facts: facts(s, cfg, lift_up, g_start),
        },
        reference: Side {
            scenario: &reference,
            atmosphere: &ref_cfg.atmosphere,
            facts: facts(&reference, &ref_cfg, lift_up, g_start),
        },
        estimator,
    };
    let mut derived = (entry.derive)(&inputs);
    derived.values.retain(|k, _| is_auto(table, k));
    // A value the run cannot use is not a derived constant of it (set by hand it is an error).
    if crate::scenario::actuator_step_unused(s, table).is_some() {
        derived.values.remove(ACTUATOR_STEP_KEY);
    }
    if let Some(spec) = entry.reserve.filter(|r| is_auto(table, r.key)) {
        // The structure without the plan (the alternative) was derived already: no search.
        if let Some((key, alt)) = spec.alternative.filter(|(k, a)| derived.get(k) == Some(*a)) {
            let far = match spec.side {
                crate::guidance::registry::ReserveSide::LiftDown => spec.range_deg.0,
                crate::guidance::registry::ReserveSide::LiftUp => spec.range_deg.1,
            };
            derived.insert(spec.key, far, format!("not flown: {key} = {alt}"));
            // No plan to scan, but the same stress flights say what the derived law absorbs.
            let v = reserve::check(entry, s, cfg, table, &derived, &spec, far)?;
            let flown = format!("with {key} = {alt} (no plan bank), the stress flights of this scenario's dispersions");
            derived.caution = reserve::caution(&flown, &v);
            return Ok(derived);
        }
        let (value, rule, mut verdict) = reserve::search(entry, s, cfg, table, &derived, &spec)?;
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
                            "{alt}: with it {}, against {} with {} = {} (src/setup/reserve.rs)",
                            v.tally(),
                            verdict.tally(),
                            key,
                            derived.get(key).unwrap_or(f64::NAN)
                        ),
                    );
                    verdict = v;
                }
            }
        }
        derived.caution = reserve::plan_caution(&spec, value, &verdict);
    }
    Ok(derived)
}

/// Derivations already made in this process, by scenario (a derivation flies the nominal
/// case a dozen times; campaigns, reports and metadata ask for the same scenario's again).
static CACHE: Mutex<BTreeMap<String, Derived>> = Mutex::new(BTreeMap::new());
/// The derivation's flights last at least this long, s (every reference pass exits well
/// within it: Titan's, the longest, in about 2,500 s).
pub const DERIVATION_MAX_TIME_S: f64 = 20_000.0;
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
            // The derivation's flights see every pass to its exit, whatever the flight's own
            // cut (`sim.max_time_s`, `sim.stop_at_exit`) and integrator: the constants
            // describe the law, the same for either truth integrator.
            let flights = RunConfig {
                max_time_s: cfg.max_time_s.max(DERIVATION_MAX_TIME_S),
                stop_at_exit: true,
                integrator: crate::engine::TruthIntegrator::Rk4,
                ..cfg.clone()
            };
            let d = derive_all(entry, s, &flights, table)?;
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
    Ok(registry::find(s.guidance.mode.as_str()).ok_or_else(|| {
        ScenarioError::range(
            "guidance.mode",
            format!("\"{}\"", s.guidance.mode),
            &registry::names(),
        )
    })?)
}
