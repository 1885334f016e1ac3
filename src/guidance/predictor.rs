//! The shared SIMD predictor (thesis 3.3.10-3.3.11, figures 3.11-3.12; Lu et al. 2015's
//! numerical predictor): fly a lane's current state forward along a bank profile with the
//! guidance's own model (nominal atmosphere x the estimated density factor, estimated L/D,
//! nominal ballistic coefficient), RK4 with the truth's kernels, until
//! - atmospheric exit (climbing above the interface): the orbit is carried to its first
//!   apoapsis by the run's coast ([`aerocap_kernels::coast`] under the zonal field, or the
//!   exit state's two-body orbit); apoapsis +inf if hyperbolic;
//! - capture, apoapsis -inf: descending through the law's floor altitude (0: the surface;
//!   a few km above it on Mars, where no descending prediction comes back out), or inertial
//!   energy below -mu / r_interface (the vehicle can never climb back to the interface: drag
//!   only removes energy), or the prediction outlasting `max_time_s`.
//!
//! The bank follows the profile through the actuator model ([`aerocap_kernels::actuator`]),
//! so a prediction carries the rate-limited reversal its law is about to command. A step that
//! would cross a profile switch is shortened to end on it, so the apoapsis is a continuous
//! function of the switch time.
//!
//! [`serve`] packs requests from any number of lanes into full SIMD vectors: a vector slot
//! that finishes is refilled at once from the queue (or with the follow-up its lane asks for).
//! A prediction's result depends on its own inputs only, whatever it shares a vector with.

use crate::guidance::derived::{resolve, Derived};
use crate::scenario::rules::{check_table, Rule};
use crate::scenario::{from_table, CoastKind, ScenarioError};
use aerocap_kernels::actuator::{slew, BankLimits, BankState, Via};
use aerocap_kernels::fastmath;
use aerocap_kernels::AtmosphereModel;
use aerocap_kernels::{
    coast, rk4, rk45, DensityModel, Dynamics, F64v, LaneParams, Planet, State, LANES, V3,
};
use serde::Deserialize;
use std::collections::VecDeque;

/// Integration settings of a law's predictor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PredictorSettings {
    /// Fixed RK4 step, or the first step of an adaptive prediction, s.
    pub step_s: f64,
    pub max_time_s: f64,
    /// Step cap while the actuator moves, s (the bank is held at its mid-step value, so a
    /// reversal needs the truth's resolution).
    pub actuator_step_s: f64,
    /// A prediction descending through this altitude ends as a crash, km.
    pub floor_altitude_km: f64,
    /// Adaptive Dormand-Prince 5(4) when set (else fixed-step RK4).
    pub adaptive: Option<Adaptive>,
    /// Fixed step only: the step by altitude (see [`StepTiers`]).
    pub tiers: StepTiers,
    /// After exit: the run's coast (`sim.coast`), set by the engine, not by a law.
    pub coast: CoastKind,
    /// RK4 steps of the zonal coast to apoapsis (the run's, set by the engine: setup picks
    /// them for the target orbit, `crate::setup::coast`).
    pub coast_steps: usize,
}

/// Error control of the adaptive predictor: a step is accepted when its estimated local
/// error is within both tolerances (largest component).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Adaptive {
    pub position_tolerance_km: f64,
    pub velocity_tolerance_km_s: f64,
    pub max_step_s: f64,
}

/// A law's `predictor` sub-table (`[guidance.<law>.predictor]`), as written.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PredictorTable {
    /// Fixed RK4 step where the air is thickest, or the first adaptive step, s ("auto": the
    /// law's rule).
    pub step_s: crate::guidance::derived::Auto,
    /// A prediction still inside after this counts as capture, s ("auto": the law's rule).
    pub max_time_s: crate::guidance::derived::Auto,
    pub actuator_step_s: crate::guidance::derived::Auto,
    /// A prediction descending through this altitude ends as a crash (0: the surface), km.
    pub floor_altitude_km: f64,
    /// 0: fixed-step RK4 at `step_s`; > 0: adaptive Dormand-Prince 5(4) with this velocity
    /// error per step (km/s) and 1000 s times it as the position error (km).
    pub tolerance_km_s: f64,
    pub max_step_s: f64,
    pub thin_density_kg_m3: crate::guidance::derived::Auto,
    pub thin_step_s: crate::guidance::derived::Auto,
    /// p of the density-scaled step between them (0: `step_s` below the thin density,
    /// `thin_step_s` above; see [`StepTiers`]).
    pub density_step_exponent: f64,
}

/// The fixed step's rule with its "auto" keys resolved (see [`StepTiers`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepRule {
    pub step_s: f64,
    pub thin_density_kg_m3: f64,
    pub thin_step_s: f64,
    pub density_step_exponent: f64,
}

/// The values a law's predictor keys written "auto" take without a derivation (its tuned
/// reference values), by key.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PredictorFallbacks {
    pub max_time_s: f64,
    pub step_s: f64,
    pub actuator_step_s: f64,
    pub thin_density_kg_m3: f64,
    pub thin_step_s: f64,
}

/// One range per key of the predictor sub-table.
pub const PREDICTOR_RULES: &[Rule] = &[
    Rule::closed("step_s", 1e-3, 60.0, "s"),
    Rule::positive("max_time_s", "s"),
    Rule::closed("actuator_step_s", 1e-3, 60.0, "s"),
    Rule::closed("floor_altitude_km", 0.0, 1.0e4, "km (0 = the surface)"),
    Rule::closed("tolerance_km_s", 0.0, 1e-3, "km/s (0 = fixed step)"),
    Rule::closed("max_step_s", 1e-3, 600.0, "s"),
    Rule::closed("thin_density_kg_m3", 0.0, 1.0, "kg/m^3 (0 = off)"),
    Rule::closed("thin_step_s", 1e-3, 600.0, "s"),
    Rule::closed("density_step_exponent", 0.0, 1.0, "- (0 = two steps)"),
];

/// Position tolerance per unit velocity tolerance, s: an error of 1 mm/s for 1000 s.
pub const POSITION_PER_VELOCITY_TOLERANCE_S: f64 = 1000.0;

impl PredictorTable {
    /// Parse and check the sub-table `predictor` of the law table `law_prefix`.
    pub fn parse(law_prefix: &str, law_table: &toml::Table) -> Result<Self, ScenarioError> {
        let prefix = format!("{law_prefix}.predictor");
        let table = match law_table.get("predictor") {
            Some(toml::Value::Table(t)) => t.clone(),
            Some(v) => {
                return Err(ScenarioError::Type {
                    field: prefix,
                    message: format!("expected a table, found {}", v.type_str()),
                })
            }
            None => {
                return Err(ScenarioError::range(
                    &prefix,
                    "missing",
                    "a [predictor] table",
                ))
            }
        };
        check_table(&prefix, &table, PREDICTOR_RULES)?;
        from_table(&prefix, table)
    }

    /// The floor must lie below the atmospheric interface, where every pass starts.
    pub fn check_floor(
        &self,
        law_prefix: &str,
        interface_altitude_km: f64,
    ) -> Result<(), ScenarioError> {
        if self.floor_altitude_km < interface_altitude_km {
            return Ok(());
        }
        Err(ScenarioError::range(
            &format!("{law_prefix}.predictor.floor_altitude_km"),
            self.floor_altitude_km,
            &format!("[0, {interface_altitude_km}) km (below atmosphere.interface_altitude_km)"),
        ))
    }

    /// The fixed step's rule, "auto" keys from `derived` (`fallback` without one).
    pub fn step_rule(&self, derived: Option<&Derived>, fallback: &PredictorFallbacks) -> StepRule {
        StepRule {
            step_s: resolve(self.step_s, "predictor.step_s", derived, fallback.step_s),
            thin_density_kg_m3: resolve(
                self.thin_density_kg_m3,
                "predictor.thin_density_kg_m3",
                derived,
                fallback.thin_density_kg_m3,
            ),
            thin_step_s: resolve(
                self.thin_step_s,
                "predictor.thin_step_s",
                derived,
                fallback.thin_step_s,
            ),
            density_step_exponent: self.density_step_exponent,
        }
    }

    /// The settings, the fixed step's tiers placed on the nominal `atmosphere` (None: no
    /// tiers, `step_s` everywhere), "auto" keys from `derived` (`fallback` without one).
    pub fn settings(
        &self,
        atmosphere: Option<&AtmosphereModel>,
        derived: Option<&Derived>,
        fallback: &PredictorFallbacks,
    ) -> PredictorSettings {
        let rule = self.step_rule(derived, fallback);
        let tiers = match atmosphere {
            Some(a) if self.tolerance_km_s == 0.0 => StepTiers::new(&rule, a),
            _ => StepTiers::NONE,
        };
        PredictorSettings {
            step_s: rule.step_s,
            max_time_s: resolve(
                self.max_time_s,
                "predictor.max_time_s",
                derived,
                fallback.max_time_s,
            ),
            actuator_step_s: resolve(
                self.actuator_step_s,
                "predictor.actuator_step_s",
                derived,
                fallback.actuator_step_s,
            ),
            floor_altitude_km: self.floor_altitude_km,
            adaptive: (self.tolerance_km_s > 0.0).then_some(Adaptive {
                velocity_tolerance_km_s: self.tolerance_km_s,
                position_tolerance_km: self.tolerance_km_s * POSITION_PER_VELOCITY_TOLERANCE_S,
                max_step_s: self.max_step_s,
            }),
            tiers,
            coast: CoastKind::Zonal,
            coast_steps: coast::PREDICTOR_COAST_STEPS,
        }
    }
}

/// Most tiers of a density-scaled fixed step.
pub const MAX_STEP_TIERS: usize = 8;
/// Smallest ratio of one tier's step to the one below (fewer, coarser tiers beyond that).
const MIN_TIER_RATIO: f64 = 1.189_207_115_002_721; // 2^(1/4)

/// The fixed step of a prediction by altitude: RK4's local error grows as h^5 times the drag
/// (proportional to the density), so the step can grow as the density falls, to
/// h(rho) = thin_step_s (thin_density / rho)^p, held within [step_s, thin_step_s]. The rule
/// is applied in tiers: tier k flies h_k from the altitude where the nominal model's density
/// falls to the density at which the rule reaches h_k (a lane in a tier flies no longer a
/// step than the rule at its density), steps growing by at least 2^(1/4) per tier. p = 0:
/// one tier, `thin_step_s` above the thin density. Altitude profile of the nominal model
/// (the estimated density factor moves the rule by its p-th root: ignored).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepTiers {
    /// Floor altitude of each tier, increasing, km.
    pub floor_altitude_km: [f64; MAX_STEP_TIERS],
    pub step_s: [f64; MAX_STEP_TIERS],
    pub len: usize,
}

impl StepTiers {
    pub const NONE: StepTiers = StepTiers {
        floor_altitude_km: [f64::INFINITY; MAX_STEP_TIERS],
        step_s: [0.0; MAX_STEP_TIERS],
        len: 0,
    };

    pub fn new<A: DensityModel>(t: &StepRule, atmosphere: &A) -> StepTiers {
        let mut tiers = StepTiers::NONE;
        if t.thin_density_kg_m3 <= 0.0 || t.thin_step_s <= t.step_s {
            return tiers;
        }
        let p = t.density_step_exponent;
        let mut steps = vec![t.thin_step_s];
        if p > 0.0 {
            let span = t.thin_step_s / t.step_s;
            let n = (span.ln() / MIN_TIER_RATIO.ln())
                .floor()
                .clamp(1.0, MAX_STEP_TIERS as f64) as i32;
            let ratio = span.powf(1.0 / n as f64);
            steps = (1..=n).map(|k| t.step_s * ratio.powi(k)).collect();
            steps[n as usize - 1] = t.thin_step_s;
        }
        for h in steps {
            // Density at which the rule reaches h (p = 0: the thin density).
            let rho = if p > 0.0 {
                t.thin_density_kg_m3 * (t.thin_step_s / h).powf(1.0 / p)
            } else {
                t.thin_density_kg_m3
            };
            if let Some(alt) = altitude_below_density_km(atmosphere, rho) {
                tiers.floor_altitude_km[tiers.len] = alt;
                tiers.step_s[tiers.len] = h;
                tiers.len += 1;
            }
        }
        tiers
    }

    /// Each lane's step at altitude `altitude_km` (`base_s` below every tier).
    #[inline(always)]
    pub fn step_s(&self, altitude_km: F64v, base_s: f64) -> F64v {
        let mut h = F64v::splat(base_s);
        for k in 0..self.len {
            let above = altitude_km.simd_ge(F64v::splat(self.floor_altitude_km[k]));
            h = above.select(F64v::splat(self.step_s[k]), h);
        }
        h
    }
}

/// Altitude above which the nominal model's density stays below `rho_kg_m3`, km (bisection
/// to 1 m; density falls with altitude): None when never reached below the interface.
fn altitude_below_density_km<A: DensityModel>(atmosphere: &A, rho_kg_m3: f64) -> Option<f64> {
    let top = atmosphere.interface_altitude_km();
    let rho = |h: f64| atmosphere.density_scalar_kg_m3(h);
    if rho(top) >= rho_kg_m3 {
        return None;
    }
    let (mut lo, mut hi) = (0.0, top);
    while hi - lo > 1e-3 {
        let mid = 0.5 * (lo + hi);
        if rho(mid) < rho_kg_m3 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Some(hi)
}

/// Step-size control: the standard safety factor and growth limits (Hairer, Norsett &
/// Wanner, Solving ODEs I, II.4).
const SAFETY: f64 = 0.9;
const GROW_MAX: f64 = 4.0;
const SHRINK_MIN: f64 = 0.2;
/// Smallest adaptive step, s: a step this short is accepted whatever its error.
const MIN_STEP_S: f64 = 1e-3;

/// The vehicle and atmosphere a prediction flies (the guidance's model, not the truth).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VehicleModel {
    /// Nominal model density x this factor...
    pub density_scale: f64,
    /// ... x exp(this x altitude), 1/km (0: the factor is the same at every altitude).
    pub density_gradient_per_km: f64,
    pub lift_to_drag: f64,
    pub ballistic_coefficient_kg_m2: f64,
}

/// A bank profile: `first_rad` until `switch_after_s` after the prediction starts, then
/// `second_rad` (constant: `switch_after_s` = inf). Signed banks, rad.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BankProfile {
    pub first_rad: f64,
    pub switch_after_s: f64,
    pub second_rad: f64,
    /// The way the actuator moves to each bank of the profile.
    pub via: Via,
}

impl BankProfile {
    pub fn constant(bank_rad: f64) -> BankProfile {
        BankProfile {
            first_rad: bank_rad,
            switch_after_s: f64::INFINITY,
            second_rad: bank_rad,
            via: Via::Shorter,
        }
    }
    pub fn two_phase(first_rad: f64, switch_after_s: f64, second_rad: f64) -> BankProfile {
        BankProfile {
            first_rad,
            switch_after_s,
            second_rad,
            via: Via::Shorter,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PredictionRequest {
    pub profile: BankProfile,
    pub model: VehicleModel,
}

/// Where a prediction starts: the lane's state and its actuator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Job {
    /// Time since entry at the start (time-dependent atmospheres).
    pub t_s: f64,
    pub r_km: [f64; 3],
    pub v_km_s: [f64; 3],
    pub bank_rad: f64,
    pub bank_rate_rad_s: f64,
    pub request: PredictionRequest,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PredictedEnd {
    Exited,
    Crashed,
    /// Energy below the interface's escape-to-interface level: can never exit.
    Trapped,
    TimeLimit,
}

/// What a prediction found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Prediction {
    pub end: PredictedEnd,
    /// Altitude of the first apoapsis after exit, km: +inf hyperbolic, -inf when it never
    /// exits.
    pub apoapsis_altitude_km: f64,
    /// Periapsis altitude of the orbit at that apoapsis (at exit if hyperbolic), km (NaN
    /// when it never exits).
    pub periapsis_altitude_km: f64,
    /// Unit angular momentum there (zero when it never exits).
    pub orbit_normal: [f64; 3],
    /// Time from the prediction's start to its end, s.
    pub duration_s: f64,
    pub steps: u64,
}

/// Vector-step counters.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PredictorCounters {
    /// Vector RK4 steps (each advances every slot).
    pub group_steps: u64,
    /// Sum over slots of the steps taken while predicting.
    pub lane_steps: u64,
}

/// SoA state of one vector of predictions.
struct Lanes {
    y: State,
    p: LaneParams,
    t: F64v,
    /// Next adaptive step, s.
    h: F64v,
    /// Adaptive only: the derivative at `y` with the bank (`k_cos`, `k_sin`) of the last
    /// attempt, valid in the lanes of `k_valid` (first same as last: an accepted step's
    /// seventh stage is the next step's first; a rejected one keeps its first).
    k: State,
    k_cos: F64v,
    k_sin: F64v,
    k_valid: F64v,
    act: BankState,
    first: F64v,
    second: F64v,
    switch: F64v,
    via: F64v,
    /// Scalar cos / sin of the profile's banks (ideal actuator: the bits of the truth's).
    first_cs: (F64v, F64v),
    second_cs: (F64v, F64v),
}

#[inline]
fn put(v: &mut F64v, lane: usize, x: f64) {
    v.as_mut_array()[lane] = x;
}

fn mask_of(flags: [bool; LANES]) -> F64v {
    let ones = f64::from_bits(u64::MAX);
    F64v::new(flags.map(|f| if f { ones } else { 0.0 }))
}

impl Lanes {
    fn idle() -> Lanes {
        let z = F64v::ZERO;
        Lanes {
            // A benign parked state (far outside the atmosphere) keeps idle slots finite.
            y: State {
                r: V3::splat([1.0e5, 0.0, 0.0]),
                v: V3::splat([0.0, 1.0, 0.0]),
                heat_load_j_cm2: z,
                time_s: z,
            },
            p: LaneParams {
                inv_beta_m2_kg: F64v::splat(1e-3),
                lift_to_drag: z,
                cos_bank: F64v::ONE,
                sin_bank: z,
                density_scale: z,
                density_gradient_per_km: F64v::ZERO,
                heat_coeff: z,
                // The guidance does not know the wind: predictions fly still air.
                wind_scale: z,
            },
            t: z,
            h: F64v::ONE,
            k: State {
                r: V3::splat([0.0; 3]),
                v: V3::splat([0.0; 3]),
                heat_load_j_cm2: z,
                time_s: z,
            },
            k_cos: z,
            k_sin: z,
            k_valid: z,
            act: BankState {
                bank_rad: z,
                rate_rad_s: z,
            },
            first: z,
            second: z,
            switch: F64v::splat(f64::INFINITY),
            via: z,
            first_cs: (F64v::ONE, z),
            second_cs: (F64v::ONE, z),
        }
    }

    fn load(&mut self, lane: usize, j: &Job, step_s: f64) {
        let [x, y, z] = j.r_km;
        let [vx, vy, vz] = j.v_km_s;
        put(&mut self.y.r.x, lane, x);
        put(&mut self.y.r.y, lane, y);
        put(&mut self.y.r.z, lane, z);
        put(&mut self.y.v.x, lane, vx);
        put(&mut self.y.v.y, lane, vy);
        put(&mut self.y.v.z, lane, vz);
        put(&mut self.y.heat_load_j_cm2, lane, 0.0);
        put(&mut self.y.time_s, lane, j.t_s);
        let m = &j.request.model;
        put(
            &mut self.p.inv_beta_m2_kg,
            lane,
            1.0 / m.ballistic_coefficient_kg_m2,
        );
        put(&mut self.p.lift_to_drag, lane, m.lift_to_drag);
        put(&mut self.p.density_scale, lane, m.density_scale);
        put(
            &mut self.p.density_gradient_per_km,
            lane,
            m.density_gradient_per_km,
        );
        put(&mut self.t, lane, 0.0);
        put(&mut self.h, lane, step_s);
        put(&mut self.k_valid, lane, 0.0);
        put(&mut self.act.bank_rad, lane, j.bank_rad);
        put(&mut self.act.rate_rad_s, lane, j.bank_rate_rad_s);
        let pr = &j.request.profile;
        put(&mut self.first, lane, pr.first_rad);
        put(&mut self.second, lane, pr.second_rad);
        put(&mut self.switch, lane, pr.switch_after_s);
        put(&mut self.via, lane, pr.via.code());
        let (s1, c1) = pr.first_rad.sin_cos();
        // A constant profile (most requests) needs one sine and cosine.
        let (s2, c2) = if pr.second_rad.to_bits() == pr.first_rad.to_bits() {
            (s1, c1)
        } else {
            pr.second_rad.sin_cos()
        };
        put(&mut self.first_cs.0, lane, c1);
        put(&mut self.first_cs.1, lane, s1);
        put(&mut self.second_cs.0, lane, c2);
        put(&mut self.second_cs.1, lane, s2);
    }
}

/// An exited prediction waiting for its coast (zonal coasts fly in full vectors).
struct Coasting<T> {
    token: T,
    r: [f64; 3],
    v: [f64; 3],
    duration_s: f64,
    steps: u64,
}

/// Fly every queued job, and every follow-up that `deliver` returns for the same token,
/// `lanes` (1..=4) at a time. `deliver(token, prediction)` is called once per job.
#[allow(clippy::too_many_arguments)]
pub fn serve<A: DensityModel, T: Copy>(
    dy: &Dynamics<'_, A>,
    settings: &PredictorSettings,
    limits: BankLimits,
    lanes: usize,
    queue: &mut VecDeque<(T, Job)>,
    mut deliver: impl FnMut(T, Prediction) -> Option<Job>,
    counters: &mut PredictorCounters,
) {
    let k = lanes.clamp(1, LANES);
    // A prediction never reads its heat load.
    let dy = &Dynamics {
        heating: aerocap_kernels::HeatingModel::Off,
        ..*dy
    };
    let mu = F64v::splat(dy.planet.mu_km3_s2);
    let radius = F64v::splat(dy.planet.radius_km);
    let r_iface = dy.planet.radius_km + dy.atmosphere.interface_altitude_km();
    let e_floor = F64v::splat(-dy.planet.mu_km3_s2 / r_iface);
    let iface2 = F64v::splat(r_iface * r_iface);
    let radius2 = F64v::splat(dy.planet.radius_km * dy.planet.radius_km);
    let r_floor = dy.planet.radius_km + settings.floor_altitude_km;
    let floor2 = F64v::splat(r_floor * r_floor);
    let mu2 = F64v::splat(dy.planet.mu_km3_s2 * dy.planet.mu_km3_s2);
    let t_max = F64v::splat(settings.max_time_s);
    let zonal = settings.coast == CoastKind::Zonal;
    let mut v = Lanes::idle();
    let mut token: [Option<T>; LANES] = [None; LANES];
    let mut steps = [0u64; LANES];
    let mut coasting: Vec<Coasting<T>> = Vec::with_capacity(LANES);
    loop {
        for lane in 0..k {
            if token[lane].is_none() {
                if let Some((tk, job)) = queue.pop_front() {
                    v.load(lane, &job, settings.step_s);
                    token[lane] = Some(tk);
                    steps[lane] = 0;
                }
            }
        }
        let active_flags: [bool; LANES] = std::array::from_fn(|i| token[i].is_some());
        if !active_flags.iter().any(|&a| a) {
            if coasting.is_empty() {
                return;
            }
            coast_batch(
                &dy.planet,
                settings.coast_steps,
                k,
                &mut coasting,
                mu,
                radius,
                &mut deliver,
                queue,
            );
            continue;
        }
        let active = mask_of(active_flags);
        let adv = advance(dy, settings, limits, &mut v, active, radius);
        counters.group_steps += 1;

        let (y1, t1, accepted) = (adv.y, adv.t, active & adv.accepted);
        // The end tests on squares (no square root or division per step): r >= r_i as
        // r^2 >= r_i^2; E = v^2/2 - mu/r < E_floor (< 0) as mu^2 > (v^2/2 - E_floor)^2 r^2.
        let r2 = y1.r.norm2();
        let v2 = y1.v.norm2();
        let rdot = y1.r.dot(y1.v);
        let excess = F64v::HALF.mul_add(v2, -e_floor);
        let exited = accepted & r2.simd_ge(iface2) & rdot.simd_gt(F64v::ZERO);
        let crashed =
            accepted & (r2.simd_le(radius2) | (r2.simd_le(floor2) & rdot.simd_le(F64v::ZERO)));
        let trapped = accepted & (excess * excess * r2).simd_lt(mu2);
        let timed = accepted & t1.simd_ge(t_max);
        v.y = State::select(accepted, &y1, &v.y);
        v.t = accepted.select(t1, v.t);
        let done = exited | crashed | trapped | timed;
        let bits = active.to_bitmask();
        for (lane, s) in steps.iter_mut().enumerate() {
            if bits & (1 << lane) != 0 {
                *s += 1;
            }
        }
        counters.lane_steps += bits.count_ones() as u64;
        if !done.any() {
            continue;
        }
        let orbit = exit_orbit(y1.r, y1.v, mu, radius);
        let (ex, cr, tr) = (
            exited.to_bitmask(),
            crashed.to_bitmask(),
            trapped.to_bitmask(),
        );
        for lane in 0..k {
            let bit = 1 << lane;
            if done.to_bitmask() & bit == 0 {
                continue;
            }
            let tk = token[lane].take().expect("finished slot has a token");
            let duration_s = v.t.to_array()[lane];
            if ex & bit != 0 && zonal {
                // The slot is free at once; the result waits for a full vector of coasts.
                coasting.push(Coasting {
                    token: tk,
                    r: y1.r.lane(lane),
                    v: y1.v.lane(lane),
                    duration_s,
                    steps: steps[lane],
                });
                continue;
            }
            let end = if ex & bit != 0 {
                PredictedEnd::Exited
            } else if cr & bit != 0 {
                PredictedEnd::Crashed
            } else if tr & bit != 0 {
                PredictedEnd::Trapped
            } else {
                PredictedEnd::TimeLimit
            };
            let pred = if end == PredictedEnd::Exited {
                Prediction {
                    end,
                    apoapsis_altitude_km: orbit.0.to_array()[lane],
                    periapsis_altitude_km: orbit.1.to_array()[lane],
                    orbit_normal: orbit.2.lane(lane),
                    duration_s,
                    steps: steps[lane],
                }
            } else {
                Prediction {
                    end,
                    apoapsis_altitude_km: f64::NEG_INFINITY,
                    periapsis_altitude_km: f64::NAN,
                    orbit_normal: [0.0; 3],
                    duration_s,
                    steps: steps[lane],
                }
            };
            if let Some(next) = deliver(tk, pred) {
                v.load(lane, &next, settings.step_s);
                token[lane] = Some(tk);
                steps[lane] = 0;
            }
        }
        if coasting.len() >= k {
            coast_batch(
                &dy.planet,
                settings.coast_steps,
                k,
                &mut coasting,
                mu,
                radius,
                &mut deliver,
                queue,
            );
        }
    }
}

/// Coast the waiting exits (up to `k`, one vector), deliver their predictions and queue
/// the follow-ups. A coast depends only on its own exit state, whatever shares the vector.
#[allow(clippy::too_many_arguments)]
fn coast_batch<T: Copy>(
    p: &Planet,
    steps: usize,
    k: usize,
    coasting: &mut Vec<Coasting<T>>,
    mu: F64v,
    radius: F64v,
    deliver: &mut impl FnMut(T, Prediction) -> Option<Job>,
    queue: &mut VecDeque<(T, Job)>,
) {
    let n = coasting.len().min(k);
    // Idle slots coast a benign far orbit; their result is not read.
    let col = |f: fn(&Coasting<T>) -> [f64; 3], idle: [f64; 3]| {
        let c: [[f64; 3]; LANES] =
            std::array::from_fn(|i| if i < n { f(&coasting[i]) } else { idle });
        V3::new(
            F64v::new(c.map(|x| x[0])),
            F64v::new(c.map(|x| x[1])),
            F64v::new(c.map(|x| x[2])),
        )
    };
    let r = col(|c| c.r, [1.0e5, 0.0, 0.0]);
    let v = col(|c| c.v, [0.0, 0.6, 0.0]);
    let apo = coast::to_apoapsis(p, r, v, steps);
    let (_, rp, normal) = exit_orbit(apo.r, apo.v, mu, radius);
    let alt = apo.radius_km - radius;
    for (i, c) in coasting.drain(..n).enumerate() {
        let pred = Prediction {
            end: PredictedEnd::Exited,
            apoapsis_altitude_km: alt.to_array()[i],
            periapsis_altitude_km: rp.to_array()[i],
            orbit_normal: normal.lane(i),
            duration_s: c.duration_s,
            steps: c.steps,
        };
        if let Some(next) = deliver(c.token, pred) {
            queue.push_back((c.token, next));
        }
    }
}

/// One attempted step of every slot.
struct Advanced {
    y: State,
    t: F64v,
    /// Lanes whose step is accepted (always all, fixed step).
    accepted: F64v,
}

/// The bank each slot flies over its step (profile, actuator) and one step: fixed RK4, or a
/// Dormand-Prince 5(4) attempt that may be rejected (then the slot's state and actuator stay,
/// and its next step is shorter).
fn advance<A: DensityModel>(
    dy: &Dynamics<'_, A>,
    settings: &PredictorSettings,
    limits: BankLimits,
    v: &mut Lanes,
    active: F64v,
    radius_km: F64v,
) -> Advanced {
    let ideal = limits.is_ideal();
    let mut h = match settings.adaptive {
        None => settings
            .tiers
            .step_s(v.y.r.norm() - radius_km, settings.step_s),
        Some(a) => v.h.min(F64v::splat(a.max_step_s)),
    };
    let before = v.t.simd_lt(v.switch);
    let target = before.select(v.first, v.second);
    if !ideal {
        let moving = (v.act.bank_rad - target).abs().simd_gt(F64v::splat(1e-9))
            | v.act.rate_rad_s.simd_ne(F64v::ZERO);
        h = moving.select(h.min(F64v::splat(settings.actuator_step_s)), h);
    }
    // A step that would cross the profile switch ends on it.
    let to_switch = v.switch - v.t;
    let cut = to_switch.simd_gt(F64v::ZERO) & to_switch.simd_lt(h);
    let h = cut.select(to_switch, h);
    let mut act1 = v.act;
    if ideal {
        v.p.cos_bank = before.select(v.first_cs.0, v.second_cs.0);
        v.p.sin_bank = before.select(v.first_cs.1, v.second_cs.1);
    } else {
        let (act, mid) = slew(v.act, target, v.via, h, limits);
        act1 = act;
        let (s, c) = mid.sin_cos();
        v.p.cos_bank = c;
        v.p.sin_bank = s;
    }
    let t1 = cut.select(v.switch, v.t + h);
    let (y1, accepted) = match settings.adaptive {
        None => (
            rk4::step(dy, &v.y, &v.p, h),
            F64v::splat(f64::from_bits(u64::MAX)),
        ),
        Some(a) => {
            // The stored first stage where it is the derivative this step would compute
            // (same state, same bank bits): the same result, one evaluation fewer.
            let reuse = v.k_valid & v.p.cos_bank.simd_eq(v.k_cos) & v.p.sin_bank.simd_eq(v.k_sin);
            let k1 = if (active & !reuse).any() {
                State::select(reuse, &v.k, &dy.derivative(&v.y, &v.p))
            } else {
                v.k
            };
            let (y5, er, ev, k7) = rk45::step(dy, &v.y, &k1, &v.p, h);
            let err = (er / F64v::splat(a.position_tolerance_km))
                .max(ev / F64v::splat(a.velocity_tolerance_km_s));
            let ok = err.simd_le(F64v::ONE) | h.simd_le(F64v::splat(MIN_STEP_S));
            // h_next = h * clamp(0.9 err^(-1/5), 0.2, 4); a finite guard for err = 0. The
            // root within 1e-5 by Newton steps (a general power was 3 % of the FNPAG Monte
            // Carlo's instructions): the same step sequence in practice (2,467 predictor steps
            // per case either way), bit for bit the same each run.
            let fac = (F64v::splat(SAFETY) * fastmath::inv_fifth_root(err.max(F64v::splat(1e-12))))
                .max(F64v::splat(SHRINK_MIN))
                .min(F64v::splat(GROW_MAX));
            let next = (h * fac).max(F64v::splat(MIN_STEP_S));
            // After an accepted cut step the next one starts from the step size the control
            // wanted before the cut.
            let grown = (cut & ok).select(v.h.max(next), next);
            v.h = active.select(grown, v.h);
            v.k = State::select(ok, &k7, &k1);
            v.k_cos = v.p.cos_bank;
            v.k_sin = v.p.sin_bank;
            v.k_valid = active;
            (y5, ok)
        }
    };
    v.act = BankState {
        bank_rad: (accepted & active).select(act1.bank_rad, v.act.bank_rad),
        rate_rad_s: (accepted & active).select(act1.rate_rad_s, v.act.rate_rad_s),
    };
    Advanced {
        y: y1,
        t: t1,
        accepted,
    }
}

/// Two-body apoapsis and periapsis altitudes and the unit orbit normal of the states (r, v):
/// a = -mu / 2E, e^2 = 1 - h^2 / (mu a), ra = a (1 + e); hyperbolic: ra = +inf.
fn exit_orbit(r: V3, v: V3, mu: F64v, radius: F64v) -> (F64v, F64v, V3) {
    let energy = F64v::HALF * v.norm2() - mu / r.norm();
    let hv = r.cross(v);
    let hh = hv.norm2();
    let a = -mu / (F64v::splat(2.0) * energy);
    let e = (F64v::ONE - hh / (mu * a)).max(F64v::ZERO).sqrt();
    let ra = a * (F64v::ONE + e) - radius;
    let hyperbolic = energy.simd_ge(F64v::ZERO);
    let ra = hyperbolic.select(F64v::splat(f64::INFINITY), ra);
    // rp = h^2 / (mu (1 + e)) holds for every conic.
    let rp = hh / (mu * (F64v::ONE + e)) - radius;
    let n = hv.scale(F64v::ONE / hh.sqrt().max(F64v::splat(1e-300)));
    (ra, rp, n)
}

/// Fly `jobs` (in vectors of `lanes`); results in input order.
pub fn predict_all<A: DensityModel>(
    dy: &Dynamics<'_, A>,
    settings: &PredictorSettings,
    limits: BankLimits,
    lanes: usize,
    jobs: &[Job],
) -> (Vec<Prediction>, PredictorCounters) {
    let mut queue: VecDeque<(usize, Job)> = jobs.iter().copied().enumerate().collect();
    let mut out: Vec<Option<Prediction>> = vec![None; jobs.len()];
    let mut counters = PredictorCounters::default();
    serve(
        dy,
        settings,
        limits,
        lanes,
        &mut queue,
        |i, p| {
            out[i] = Some(p);
            None
        },
        &mut counters,
    );
    let out = out
        .into_iter()
        .map(|p| p.expect("every job was flown"))
        .collect();
    (out, counters)
}
