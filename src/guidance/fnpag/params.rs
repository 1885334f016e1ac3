//! FNPAG's constants: the scenario table `[guidance.fnpag]` (defaults and sources in
//! data/guidance/fnpag.toml), checked key by key, converted to radians and step counts.

use crate::guidance::common::keys::{check_bank_limits, parse_law_table, EstimatorKeys};
use crate::guidance::common::EstimatorGains;
use crate::guidance::derived::{resolve, Auto};
use crate::guidance::entry::LawContext;
use crate::guidance::predictor::{PredictorSettings, PredictorTable};
use crate::scenario::rules::{check_multiple, Rule};
use crate::scenario::{Scenario, ScenarioError};
use serde::Deserialize;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LateralMode {
    Corridor,
    Predictive,
}

/// The values of the keys written "auto" for the thesis vehicle's thesis-band case (what a
/// scenario only checked, not flown, carries; data/guidance/fnpag.toml).
pub mod reference {
    use crate::guidance::predictor::PredictorFallbacks;
    /// The phase-2 plan bank that flies the thesis vehicle (L/D 1.5) under the default
    /// dispersions (data file), deg.
    pub const SIGMA_D_DEG: f64 = 100.0;
    /// The first implementation's 2 km against the thesis's +-50 km band (data file).
    pub const MISS_TOLERANCE_KM: f64 = 2.0;
    /// Thesis 4.2 / 4.5.
    pub const LATERAL_MARGIN: f64 = 0.1;
    /// Prediction horizon for the thesis vehicle's skims (data file), s.
    pub const PREDICTOR_MAX_TIME_S: f64 = 3000.0;
    /// The adaptive predictor's first step and its (unused) fixed-step tiers for the thesis
    /// vehicle (data file).
    pub const PREDICTOR: PredictorFallbacks = PredictorFallbacks {
        max_time_s: PREDICTOR_MAX_TIME_S,
        step_s: 4.0,
        actuator_step_s: 0.5,
        thin_density_kg_m3: 0.0,
        thin_step_s: 12.0,
    };
}

/// The table as written (user units).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct Table {
    guidance_period_s: f64,
    corrector_period_s: f64,
    max_corrector_period_s: f64,
    switch_solve_fraction: f64,
    estimation_min_g_load: f64,
    guidance_min_g_load: f64,
    density_filter_gain: Auto,
    lift_to_drag_filter_gain: f64,
    density_gradient_sigma_per_km: Auto,
    density_noise_sigma: Auto,
    density_noise_length_km: Auto,
    sigma0_deg: f64,
    sigma_d_deg: Auto,
    targeting_mode: u32,
    switch_bracket_fraction: [f64; 2],
    switch_time_tolerance_s: f64,
    miss_tolerance_km: Auto,
    relative_miss_tolerance: f64,
    max_predictions_per_cycle: u32,
    mode2_probe_km: f64,
    mode2_max_step_probes: f64,
    bank_min_deg: f64,
    bank_max_deg: f64,
    lateral_mode: LateralMode,
    lateral_margin: Auto,
    lateral_inclination_tolerance_deg: f64,
    predictive_lateral_period_s: f64,
    predictor: PredictorTable,
}

/// One range per key (cross-field conditions in [`FnpagParams::from_table`]).
pub const RULES: &[Rule] = &[
    Rule::positive("guidance_period_s", "s"),
    Rule::positive("corrector_period_s", "s"),
    Rule::positive("max_corrector_period_s", "s"),
    Rule::closed(
        "switch_solve_fraction",
        0.0,
        1.0,
        "of the time left to the switch",
    ),
    Rule::closed("estimation_min_g_load", 0.0, 100.0, "g"),
    Rule::closed("guidance_min_g_load", 0.0, 100.0, "g"),
    Rule::closed("density_filter_gain", 0.0, 1.0, ""),
    Rule::closed("lift_to_drag_filter_gain", 0.0, 1.0, ""),
    Rule::closed("density_gradient_sigma_per_km", 0.0, 1.0, "1/km").because("0 = no gradient"),
    Rule::closed("density_noise_sigma", 0.0, 1.0, ""),
    Rule::positive("density_noise_length_km", "km"),
    Rule::closed("sigma0_deg", 0.0, 180.0, "deg"),
    Rule::closed("sigma_d_deg", 0.0, 180.0, "deg"),
    Rule::closed("targeting_mode", 1.0, 2.0, "(1 or 2)"),
    Rule::closed("switch_bracket_fraction", 0.0, 1.0, "of the predicted pass"),
    Rule::positive("switch_time_tolerance_s", "s"),
    Rule::positive("miss_tolerance_km", "km"),
    Rule::closed(
        "relative_miss_tolerance",
        0.0,
        1.0,
        "of the cycle's first miss",
    ),
    Rule::closed("max_predictions_per_cycle", 1.0, 50.0, ""),
    Rule::closed("mode2_probe_km", 0.1, 1000.0, "km"),
    Rule::closed("mode2_max_step_probes", 0.0, 10.0, "probe widths"),
    Rule::closed("bank_min_deg", 0.0, 180.0, "deg"),
    Rule::closed("bank_max_deg", 0.0, 180.0, "deg"),
    Rule::closed("lateral_margin", 0.0, 1.0, ""),
    Rule::positive("lateral_inclination_tolerance_deg", "deg"),
    Rule::positive("predictive_lateral_period_s", "s"),
];

#[derive(Debug, Clone, PartialEq)]
pub struct FnpagParams {
    pub guidance_period_s: f64,
    /// The predictor-corrector re-solves at most this often; the cycles between hold the
    /// last solution (estimation, lateral logic and the phase switch still run each cycle).
    pub corrector_period_s: f64,
    /// The period may double up to this while each solve's first prediction meets the
    /// tolerance.
    pub max_corrector_period_s: f64,
    /// Phase 1 re-solves after this fraction of the time left to the switch.
    pub switch_solve_fraction: f64,
    /// Integration steps per guidance cycle.
    pub every_steps: u64,
    pub estimator: EstimatorGains,
    pub guidance_min_g_load: f64,
    pub sigma0_rad: f64,
    /// Phase 1's second bank (the plan; phase 2 re-solves it), rad.
    pub sigma_d_rad: f64,
    pub minimum_dv: bool,
    pub switch_bracket_fraction: [f64; 2],
    pub switch_time_tolerance_s: f64,
    pub miss_tolerance_km: f64,
    pub relative_miss_tolerance: f64,
    pub max_predictions_per_cycle: u32,
    pub mode2_probe_km: f64,
    pub mode2_max_step_probes: f64,
    pub bank_min_rad: f64,
    pub bank_max_rad: f64,
    pub lateral_mode: LateralMode,
    pub lateral_margin: f64,
    pub lateral_inclination_tolerance_rad: f64,
    /// Predictive lateral mode: the corrector re-solves at least this often.
    pub predictive_lateral_period_s: f64,
    pub predictor: PredictorSettings,
    pub target_apoapsis_altitude_km: f64,
    pub target_periapsis_altitude_km: f64,
    pub mu_km3_s2: f64,
    pub radius_km: f64,
    pub interface_altitude_km: f64,
}

const PREFIX: &str = "guidance.fnpag";

impl FnpagParams {
    /// From a validated scenario's `[guidance.fnpag]` (tests, benches, studies).
    pub fn from_scenario(s: &Scenario) -> Result<Self, ScenarioError> {
        let table = s.guidance.law_table("fnpag").cloned().unwrap_or_default();
        let ctx = LawContext {
            scenario: s,
            atmosphere: None,
            active: true,
            derived: None,
        };
        Self::from_table(&table, &ctx)
    }

    /// Parse and check `[guidance.fnpag]`.
    pub fn from_table(table: &toml::Table, ctx: &LawContext) -> Result<Self, ScenarioError> {
        let g: Table = parse_law_table(PREFIX, table, RULES)?;
        let s = ctx.scenario;
        let f = |k: &str| format!("{PREFIX}.{k}");
        let d = ctx.derived;
        g.predictor
            .check_floor(PREFIX, s.atmosphere.interface_altitude_km)?;
        check_bank_limits(PREFIX, g.bank_min_deg, g.bank_max_deg)?;
        let [a, b] = g.switch_bracket_fraction;
        if b <= a {
            return Err(ScenarioError::range(
                &f("switch_bracket_fraction"),
                format!("[{a}, {b}]"),
                "two fractions in [0, 1], increasing",
            ));
        }
        if ctx.active {
            check_multiple(
                &f("guidance_period_s"),
                g.guidance_period_s,
                s.sim.step_s,
                "sim.step_s",
            )?;
            check_multiple(
                &f("corrector_period_s"),
                g.corrector_period_s,
                g.guidance_period_s,
                &f("guidance_period_s"),
            )?;
        }
        Ok(FnpagParams {
            guidance_period_s: g.guidance_period_s,
            corrector_period_s: g.corrector_period_s,
            max_corrector_period_s: g.max_corrector_period_s.max(g.corrector_period_s),
            switch_solve_fraction: g.switch_solve_fraction,
            every_steps: ((g.guidance_period_s / s.sim.step_s).round() as u64).max(1),
            estimator: EstimatorKeys {
                estimation_min_g_load: g.estimation_min_g_load,
                density_filter_gain: g.density_filter_gain,
                lift_to_drag_filter_gain: g.lift_to_drag_filter_gain,
                density_gradient_sigma_per_km: g.density_gradient_sigma_per_km,
                density_noise_sigma: g.density_noise_sigma,
                density_noise_length_km: g.density_noise_length_km,
            }
            .gains(d, s.planet.radius_km),
            guidance_min_g_load: g.guidance_min_g_load,
            sigma0_rad: g.sigma0_deg.to_radians(),
            sigma_d_rad: resolve(g.sigma_d_deg, "sigma_d_deg", d, reference::SIGMA_D_DEG)
                .to_radians(),
            minimum_dv: g.targeting_mode == 2,
            switch_bracket_fraction: g.switch_bracket_fraction,
            switch_time_tolerance_s: g.switch_time_tolerance_s,
            miss_tolerance_km: resolve(
                g.miss_tolerance_km,
                "miss_tolerance_km",
                d,
                reference::MISS_TOLERANCE_KM,
            ),
            relative_miss_tolerance: g.relative_miss_tolerance,
            max_predictions_per_cycle: g.max_predictions_per_cycle,
            mode2_probe_km: g.mode2_probe_km,
            mode2_max_step_probes: g.mode2_max_step_probes,
            bank_min_rad: g.bank_min_deg.to_radians(),
            bank_max_rad: g.bank_max_deg.to_radians(),
            lateral_mode: g.lateral_mode,
            lateral_margin: resolve(
                g.lateral_margin,
                "lateral_margin",
                d,
                reference::LATERAL_MARGIN,
            ),
            lateral_inclination_tolerance_rad: g.lateral_inclination_tolerance_deg.to_radians(),
            predictive_lateral_period_s: g.predictive_lateral_period_s,
            predictor: g
                .predictor
                .settings(ctx.atmosphere, d, &reference::PREDICTOR),
            target_apoapsis_altitude_km: s.target.apoapsis_altitude_km,
            target_periapsis_altitude_km: s.target.periapsis_altitude_km,
            mu_km3_s2: s.planet.mu_km3_s2,
            radius_km: s.planet.radius_km,
            interface_altitude_km: s.atmosphere.interface_altitude_km,
        })
    }
}
