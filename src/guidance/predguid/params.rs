//! Run-time PredGuid constants (from the scenario's `[guidance]`, defaults in
//! data/predguid.toml), converted to radians and step counts.

use crate::scenario::Scenario;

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
    pub max_bank_rate_rad_s: f64,
    pub estimation_min_g_load: f64,
    pub guidance_min_g_load: f64,
    pub density_filter_gain: f64,
    pub lift_to_drag_filter_gain: f64,
    pub cruise_altitude_km: f64,
    pub energy_natural_frequency_rad_s: f64,
    pub energy_damping_ratio: f64,
    pub energy_max_altitude_error_km: f64,
    pub phase_check_bank_rad: f64,
    pub phase_check_tolerance_km: f64,
    pub miss_tolerance_km_per_km_s: f64,
    pub bank_tolerance_rad: f64,
    pub max_corrector_iterations: u32,
    pub smart_guess_step_rad: f64,
    pub capture_march_cos_step: f64,
    pub predictor_step_s: f64,
    pub predictor_max_time_s: f64,
    pub lateral_margin: f64,
    pub target_apoapsis_altitude_km: f64,
    pub mu_km3_s2: f64,
    pub radius_km: f64,
}

impl PredGuidParams {
    /// From a validated scenario (periods are whole multiples of the step there).
    pub fn from_scenario(s: &Scenario) -> PredGuidParams {
        let g = &s.guidance;
        let every = |period: f64, unit: f64| ((period / unit).round() as u64).max(1);
        PredGuidParams {
            command_period_s: g.command_period_s,
            command_every_steps: every(g.command_period_s, s.sim.step_s),
            desired_every_passes: every(g.desired_bank_period_s, g.command_period_s),
            phase_check_every_passes: every(g.phase_check_period_s, g.command_period_s),
            initial_bank_rad: g.initial_bank_deg.to_radians(),
            bank_min_rad: g.bank_min_deg.to_radians(),
            bank_max_rad: g.bank_max_deg.to_radians(),
            max_bank_rate_rad_s: g.max_bank_rate_deg_s.to_radians(),
            estimation_min_g_load: g.estimation_min_g_load,
            guidance_min_g_load: g.guidance_min_g_load,
            density_filter_gain: g.density_filter_gain,
            lift_to_drag_filter_gain: g.lift_to_drag_filter_gain,
            cruise_altitude_km: g.cruise_altitude_km,
            energy_natural_frequency_rad_s: g.energy_natural_frequency_rad_s,
            energy_damping_ratio: g.energy_damping_ratio,
            energy_max_altitude_error_km: g.energy_max_altitude_error_km,
            phase_check_bank_rad: g.phase_check_bank_deg.to_radians(),
            phase_check_tolerance_km: g.phase_check_tolerance_km,
            miss_tolerance_km_per_km_s: g.miss_tolerance_km_per_km_s,
            bank_tolerance_rad: g.bank_tolerance_deg.to_radians(),
            max_corrector_iterations: g.max_corrector_iterations,
            smart_guess_step_rad: g.smart_guess_step_deg.to_radians(),
            capture_march_cos_step: g.capture_march_cos_step,
            predictor_step_s: g.predictor_step_s,
            predictor_max_time_s: g.predictor_max_time_s,
            lateral_margin: g.lateral_margin,
            target_apoapsis_altitude_km: s.target.apoapsis_altitude_km,
            mu_km3_s2: s.planet.mu_km3_s2,
            radius_km: s.planet.radius_km,
        }
    }

    /// Integration steps between lane refills, so that every lane of a group reaches its
    /// guidance instants (and predictions) in the same group step.
    pub fn refill_alignment_steps(&self) -> u64 {
        fn gcd(a: u64, b: u64) -> u64 {
            if b == 0 {
                a
            } else {
                gcd(b, a % b)
            }
        }
        let (a, b) = (self.phase_check_every_passes, self.desired_every_passes);
        self.command_every_steps * (a / gcd(a, b) * b)
    }
}
