//! PredGuid's constants: the scenario table `[guidance.predguid]` (defaults and sources in
//! data/guidance/predguid.toml), checked key by key, converted to radians and step counts.

use crate::guidance::common::EstimatorGains;
use crate::guidance::law::lcm;
use crate::guidance::predictor::{PredictorSettings, PredictorTable};
use crate::guidance::registry::LawContext;
use crate::scenario::rules::{check_multiple, check_table, Rule};
use crate::scenario::{from_table, Scenario, ScenarioError};
use serde::Deserialize;

/// The table as written (user units).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct Table {
    command_period_s: f64,
    desired_bank_period_s: f64,
    phase_check_period_s: f64,
    initial_bank_deg: f64,
    bank_min_deg: f64,
    bank_max_deg: f64,
    estimation_min_g_load: f64,
    guidance_min_g_load: f64,
    density_filter_gain: f64,
    lift_to_drag_filter_gain: f64,
    cruise_altitude_km: f64,
    energy_natural_frequency_rad_s: f64,
    energy_damping_ratio: f64,
    energy_max_altitude_error_km: f64,
    phase_check_bank_deg: f64,
    phase_check_tolerance_km: f64,
    phase_check_lookahead_periods: f64,
    miss_tolerance_km_per_km_s: f64,
    bank_tolerance_deg: f64,
    max_corrector_iterations: u32,
    smart_guess_step_deg: f64,
    capture_march_cos_step: f64,
    predictor: PredictorTable,
    lateral_margin: f64,
}

/// One range per key (cross-field conditions in [`PredGuidParams::from_table`]).
pub const RULES: &[Rule] = &[
    Rule::positive("command_period_s", "s"),
    Rule::positive("desired_bank_period_s", "s"),
    Rule::positive("phase_check_period_s", "s"),
    Rule::closed("initial_bank_deg", 0.0, 180.0, "deg"),
    Rule::closed("bank_min_deg", 0.0, 180.0, "deg"),
    Rule::closed("bank_max_deg", 0.0, 180.0, "deg"),
    Rule::closed("estimation_min_g_load", 0.0, 100.0, "g"),
    Rule::closed("guidance_min_g_load", 0.0, 100.0, "g"),
    Rule::closed("density_filter_gain", 0.0, 1.0, ""),
    Rule::closed("lift_to_drag_filter_gain", 0.0, 1.0, ""),
    Rule::positive("cruise_altitude_km", "km"),
    Rule::positive("energy_natural_frequency_rad_s", "rad/s"),
    Rule::positive("energy_damping_ratio", ""),
    Rule::positive("energy_max_altitude_error_km", "km"),
    Rule::closed("phase_check_bank_deg", 0.0, 180.0, "deg"),
    Rule::positive("phase_check_tolerance_km", "km"),
    Rule::closed(
        "phase_check_lookahead_periods",
        0.0,
        100.0,
        "phase-check periods",
    ),
    Rule::positive("miss_tolerance_km_per_km_s", "km per km/s"),
    Rule::positive("bank_tolerance_deg", "deg"),
    Rule::closed("max_corrector_iterations", 1.0, 100.0, ""),
    Rule::closed("smart_guess_step_deg", 0.0, 90.0, "deg"),
    Rule::closed("capture_march_cos_step", 1e-6, 2.0, ""),
    Rule::closed("lateral_margin", 0.0, 1.0, ""),
];

#[derive(Debug, Clone, PartialEq)]
pub struct PredGuidParams {
    pub command_period_s: f64,
    /// Integration steps per command pass.
    pub command_every_steps: u64,
    /// Command passes per desired-bank update and per phase check.
    pub desired_every_passes: u64,
    pub phase_check_every_passes: u64,
    pub initial_bank_rad: f64,
    pub bank_min_rad: f64,
    pub bank_max_rad: f64,
    pub estimator: EstimatorGains,
    pub guidance_min_g_load: f64,
    pub cruise_altitude_km: f64,
    pub energy_natural_frequency_rad_s: f64,
    pub energy_damping_ratio: f64,
    pub energy_max_altitude_error_km: f64,
    pub phase_check_bank_rad: f64,
    pub phase_check_tolerance_km: f64,
    pub phase_check_lookahead_periods: f64,
    pub miss_tolerance_km_per_km_s: f64,
    pub bank_tolerance_rad: f64,
    pub max_corrector_iterations: u32,
    pub smart_guess_step_rad: f64,
    pub capture_march_cos_step: f64,
    pub predictor: PredictorSettings,
    pub lateral_margin: f64,
    /// The vehicle's bank actuator is rate or acceleration limited (reversals take time).
    pub actuator_limited: bool,
    pub target_apoapsis_altitude_km: f64,
    pub mu_km3_s2: f64,
    pub radius_km: f64,
}

const PREFIX: &str = "guidance.predguid";

impl PredGuidParams {
    /// From a validated scenario's `[guidance.predguid]` (tests, benches, studies).
    pub fn from_scenario(s: &Scenario) -> Result<Self, ScenarioError> {
        let table = s
            .guidance
            .law_table("predguid")
            .cloned()
            .unwrap_or_default();
        let ctx = LawContext {
            scenario: s,
            atmosphere: None,
            active: true,
        };
        Self::from_table(&table, &ctx)
    }

    /// Parse and check `[guidance.predguid]`.
    pub fn from_table(table: &toml::Table, ctx: &LawContext) -> Result<Self, ScenarioError> {
        check_table(PREFIX, table, RULES)?;
        PredictorTable::parse(PREFIX, table)?;
        let g: Table = from_table(PREFIX, table.clone())?;
        let s = ctx.scenario;
        let f = |k: &str| format!("{PREFIX}.{k}");
        g.predictor
            .check_floor(PREFIX, s.atmosphere.interface_altitude_km)?;
        if g.bank_max_deg < g.bank_min_deg {
            return Err(ScenarioError::range(
                &f("bank_max_deg"),
                g.bank_max_deg,
                &format!("[{}, 180] deg (>= {PREFIX}.bank_min_deg)", g.bank_min_deg),
            ));
        }
        if g.cruise_altitude_km >= s.atmosphere.interface_altitude_km {
            return Err(ScenarioError::range(
                &f("cruise_altitude_km"),
                g.cruise_altitude_km,
                &format!(
                    "(0, {}) km (below atmosphere.interface_altitude_km)",
                    s.atmosphere.interface_altitude_km
                ),
            ));
        }
        // Guidance instants fall on integration steps, and updates on command passes.
        if ctx.active {
            check_multiple(
                &f("command_period_s"),
                g.command_period_s,
                s.sim.step_s,
                "sim.step_s",
            )?;
        }
        for (k, v) in [
            ("desired_bank_period_s", g.desired_bank_period_s),
            ("phase_check_period_s", g.phase_check_period_s),
        ] {
            check_multiple(&f(k), v, g.command_period_s, &f("command_period_s"))?;
        }
        let every = |period: f64, unit: f64| ((period / unit).round() as u64).max(1);
        Ok(PredGuidParams {
            command_period_s: g.command_period_s,
            command_every_steps: every(g.command_period_s, s.sim.step_s),
            desired_every_passes: every(g.desired_bank_period_s, g.command_period_s),
            phase_check_every_passes: every(g.phase_check_period_s, g.command_period_s),
            initial_bank_rad: g.initial_bank_deg.to_radians(),
            bank_min_rad: g.bank_min_deg.to_radians(),
            bank_max_rad: g.bank_max_deg.to_radians(),
            estimator: EstimatorGains {
                min_g_load: g.estimation_min_g_load,
                density_gain: g.density_filter_gain,
                lift_to_drag_gain: g.lift_to_drag_filter_gain,
            },
            guidance_min_g_load: g.guidance_min_g_load,
            cruise_altitude_km: g.cruise_altitude_km,
            energy_natural_frequency_rad_s: g.energy_natural_frequency_rad_s,
            energy_damping_ratio: g.energy_damping_ratio,
            energy_max_altitude_error_km: g.energy_max_altitude_error_km,
            phase_check_bank_rad: g.phase_check_bank_deg.to_radians(),
            phase_check_tolerance_km: g.phase_check_tolerance_km,
            phase_check_lookahead_periods: g.phase_check_lookahead_periods,
            miss_tolerance_km_per_km_s: g.miss_tolerance_km_per_km_s,
            bank_tolerance_rad: g.bank_tolerance_deg.to_radians(),
            max_corrector_iterations: g.max_corrector_iterations,
            smart_guess_step_rad: g.smart_guess_step_deg.to_radians(),
            capture_march_cos_step: g.capture_march_cos_step,
            predictor: g.predictor.settings(ctx.atmosphere),
            lateral_margin: g.lateral_margin,
            actuator_limited: s.vehicle.max_bank_rate_deg_s > 0.0
                || s.vehicle.max_bank_accel_deg_s2 > 0.0,
            target_apoapsis_altitude_km: s.target.apoapsis_altitude_km,
            mu_km3_s2: s.planet.mu_km3_s2,
            radius_km: s.planet.radius_km,
        })
    }

    /// Integration steps between lane refills, so that every lane of a chunk reaches its
    /// guidance instants (and predictions) in the same step.
    pub fn refill_alignment_steps(&self) -> u64 {
        self.command_every_steps * lcm(self.phase_check_every_passes, self.desired_every_passes)
    }
}
