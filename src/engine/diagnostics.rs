//! Per-case guidance diagnostics: what a user needs to see why a case missed. Accumulated at
//! every command pass (the law's command, its estimates against the truth the lane flies) and
//! at every integration step (the truth density perturbation), whatever the law.

use crate::guidance::law::Telemetry;

/// A command within this of a bank limit sits at the limit, rad.
const AT_LIMIT_TOLERANCE_RAD: f64 = 1e-6;
/// Saturation counts while the dynamic pressure is at least this fraction of its peak so far
/// (choice: below it the bank has little effect left; the climb out of a pass spends minutes
/// near vacuum, where a law may rest at a limit without harm).
pub const SATURATION_MIN_PEAK_Q_FRACTION: f64 = 0.1;

/// What the passes of one closed-loop case saw.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct GuidanceDiagnostics {
    /// The first pass that commanded a bank.
    pub guidance_start_time_s: Option<f64>,
    /// Seconds the commanded bank magnitude sat at the law's lower (lift-up) and upper
    /// (lift-down) bank limit while the dynamic pressure was at least
    /// [`SATURATION_MIN_PEAK_Q_FRACTION`] of its peak so far.
    pub saturated_lift_up_s: f64,
    pub saturated_lift_down_s: f64,
    /// Estimate / truth - 1 at the pass of the largest dynamic pressure, and at the last pass.
    pub peak_q_pa: f64,
    pub density_factor_error_peak_q: Option<f64>,
    pub lift_to_drag_error_peak_q: Option<f64>,
    pub density_factor_error_last: Option<f64>,
    pub lift_to_drag_error_last: Option<f64>,
    pub last_predicted_apoapsis_km: Option<f64>,
}

/// The truth at a pass, as the estimator should see it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PassTruth {
    pub t_s: f64,
    /// Truth density / nominal model density x nominal beta / truth beta: the drag factor a
    /// perfect estimator reports (it measures density through the nominal beta).
    pub drag_factor: f64,
    pub lift_to_drag: f64,
    pub dynamic_pressure_pa: f64,
    /// Seconds this pass's command holds (the law's pass period).
    pub period_s: f64,
}

impl GuidanceDiagnostics {
    pub fn new() -> Self {
        GuidanceDiagnostics {
            guidance_start_time_s: None,
            saturated_lift_up_s: 0.0,
            saturated_lift_down_s: 0.0,
            peak_q_pa: f64::NEG_INFINITY,
            density_factor_error_peak_q: None,
            lift_to_drag_error_peak_q: None,
            density_factor_error_last: None,
            lift_to_drag_error_last: None,
            last_predicted_apoapsis_km: None,
        }
    }

    /// Fold in one pass: the command issued (None: none this pass), the law's bank limits
    /// (rad) and its telemetry after the pass.
    pub fn pass(
        &mut self,
        truth: &PassTruth,
        command_rad: Option<f64>,
        limits_rad: (f64, f64),
        tel: &Telemetry,
    ) {
        if tel.predicted_apoapsis_km.is_finite() {
            self.last_predicted_apoapsis_km = Some(tel.predicted_apoapsis_km);
        }
        let Some(cmd) = command_rad else { return };
        self.guidance_start_time_s.get_or_insert(truth.t_s);
        let m = cmd.abs();
        let acts = truth.dynamic_pressure_pa
            >= SATURATION_MIN_PEAK_Q_FRACTION * self.peak_q_pa.max(truth.dynamic_pressure_pa);
        if acts && m <= limits_rad.0 + AT_LIMIT_TOLERANCE_RAD {
            self.saturated_lift_up_s += truth.period_s;
        }
        if acts && m >= limits_rad.1 - AT_LIMIT_TOLERANCE_RAD {
            self.saturated_lift_down_s += truth.period_s;
        }
        let rel =
            |est: f64, truth: f64| (truth > 0.0 && est.is_finite()).then(|| est / truth - 1.0);
        let rho = rel(tel.density_bias, truth.drag_factor);
        let ld = rel(tel.lift_to_drag, truth.lift_to_drag);
        self.density_factor_error_last = rho;
        self.lift_to_drag_error_last = ld;
        if truth.dynamic_pressure_pa > self.peak_q_pa {
            self.peak_q_pa = truth.dynamic_pressure_pa;
            self.density_factor_error_peak_q = rho;
            self.lift_to_drag_error_peak_q = ld;
        }
    }
}

/// The truth density perturbation a case flew (Gauss-Markov fraction delta), per step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct PerturbationDiagnostics {
    sum: f64,
    weight: f64,
    steps: u64,
    peak_q_pa: f64,
    at_peak_q: f64,
}

impl PerturbationDiagnostics {
    /// One step flown with perturbation `delta` at dynamic pressure `q_pa`, weighted by
    /// `weight` (its duration; 1 for every fixed step).
    pub fn step(&mut self, delta: f64, q_pa: f64, weight: f64) {
        self.sum += delta * weight;
        self.weight += weight;
        self.steps += 1;
        if self.steps == 1 || q_pa > self.peak_q_pa {
            self.peak_q_pa = q_pa;
            self.at_peak_q = delta;
        }
    }
    /// (mean over the steps by weight, value at the step of peak dynamic pressure).
    pub fn summary(&self) -> Option<(f64, f64)> {
        (self.steps > 0).then(|| (self.sum / self.weight, self.at_peak_q))
    }
}

/// Per-case diagnostics for the summary (None where they do not apply).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct CaseDiagnostics {
    pub guidance_start_time_s: Option<f64>,
    pub saturated_lift_up_s: Option<f64>,
    pub saturated_lift_down_s: Option<f64>,
    pub density_factor_error_peak_q: Option<f64>,
    pub lift_to_drag_error_peak_q: Option<f64>,
    pub density_factor_error_exit: Option<f64>,
    pub lift_to_drag_error_exit: Option<f64>,
    pub last_predicted_apoapsis_km: Option<f64>,
    pub density_perturbation_mean: Option<f64>,
    pub density_perturbation_at_peak_q: Option<f64>,
}

impl CaseDiagnostics {
    pub(crate) fn new(
        g: Option<&GuidanceDiagnostics>,
        p: Option<&PerturbationDiagnostics>,
    ) -> Self {
        let pert = p.and_then(PerturbationDiagnostics::summary);
        CaseDiagnostics {
            guidance_start_time_s: g.and_then(|g| g.guidance_start_time_s),
            saturated_lift_up_s: g.map(|g| g.saturated_lift_up_s),
            saturated_lift_down_s: g.map(|g| g.saturated_lift_down_s),
            density_factor_error_peak_q: g.and_then(|g| g.density_factor_error_peak_q),
            lift_to_drag_error_peak_q: g.and_then(|g| g.lift_to_drag_error_peak_q),
            density_factor_error_exit: g.and_then(|g| g.density_factor_error_last),
            lift_to_drag_error_exit: g.and_then(|g| g.lift_to_drag_error_last),
            last_predicted_apoapsis_km: g.and_then(|g| g.last_predicted_apoapsis_km),
            density_perturbation_mean: pert.map(|p| p.0),
            density_perturbation_at_peak_q: pert.map(|p| p.1),
        }
    }
}

/// Why a case is not a target match: its outcome class refined by the diagnostics.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FailureSignature {
    /// Apoapsis above the band while the law sat at its lift-down bank limit: it ran out of
    /// authority to dissipate energy.
    OvershootAtLiftDownLimit,
    /// Apoapsis above the band with authority left (the law's predictions were wrong).
    Overshoot,
    /// Apoapsis below the band while the law sat at its lift-up limit.
    UndershootAtLiftUpLimit,
    Undershoot,
    /// Left on a hyperbola.
    Hyperbolic,
    Crash,
    TimeLimit,
    GLoadLimit,
    HeatFluxLimit,
    HeatLoadLimit,
    NumericalFailure,
}

impl FailureSignature {
    pub fn as_str(self) -> &'static str {
        match self {
            FailureSignature::OvershootAtLiftDownLimit => "overshoot_at_lift_down_limit",
            FailureSignature::Overshoot => "overshoot",
            FailureSignature::UndershootAtLiftUpLimit => "undershoot_at_lift_up_limit",
            FailureSignature::Undershoot => "undershoot",
            FailureSignature::Hyperbolic => "hyperbolic",
            FailureSignature::Crash => "crash",
            FailureSignature::TimeLimit => "time_limit",
            FailureSignature::GLoadLimit => "g_load_limit",
            FailureSignature::HeatFluxLimit => "heat_flux_limit",
            FailureSignature::HeatLoadLimit => "heat_load_limit",
            FailureSignature::NumericalFailure => "numerical_failure",
        }
    }

    /// What each signature means, for reports.
    pub fn meaning(self) -> &'static str {
        match self {
            FailureSignature::OvershootAtLiftDownLimit => "apoapsis above the band with the bank at the law's lift-down limit (no authority left to dissipate energy)",
            FailureSignature::Overshoot => "apoapsis above the band with bank authority left (the predictions were wrong)",
            FailureSignature::UndershootAtLiftUpLimit => "apoapsis below the band with the bank at the law's lift-up limit (too much energy lost)",
            FailureSignature::Undershoot => "apoapsis below the band with bank authority left (the predictions were wrong)",
            FailureSignature::Hyperbolic => "left the planet on a hyperbola",
            FailureSignature::Crash => "reached the surface",
            FailureSignature::TimeLimit => "still in the atmosphere at sim.max_time_s",
            FailureSignature::GLoadLimit => "peak load at or above constraints.max_g_load",
            FailureSignature::HeatFluxLimit => "peak heat flux at or above constraints.max_heat_flux_w_cm2",
            FailureSignature::HeatLoadLimit => "heat load at or above constraints.max_heat_load_kj_cm2",
            FailureSignature::NumericalFailure => "the integration went non-finite",
        }
    }

    pub const ALL: [FailureSignature; 11] = [
        FailureSignature::OvershootAtLiftDownLimit,
        FailureSignature::Overshoot,
        FailureSignature::UndershootAtLiftUpLimit,
        FailureSignature::Undershoot,
        FailureSignature::Hyperbolic,
        FailureSignature::Crash,
        FailureSignature::TimeLimit,
        FailureSignature::GLoadLimit,
        FailureSignature::HeatFluxLimit,
        FailureSignature::HeatLoadLimit,
        FailureSignature::NumericalFailure,
    ];

    pub fn parse(s: &str) -> Option<FailureSignature> {
        Self::ALL.into_iter().find(|x| x.as_str() == s)
    }

    /// The signature of a classified case (None: a target match).
    pub fn of(s: &super::Summary, target_apoapsis_km: f64) -> Option<FailureSignature> {
        use super::Outcome as O;
        let d = &s.diagnostics;
        Some(match s.outcome {
            O::TargetMatch => return None,
            O::Crash => FailureSignature::Crash,
            O::TimeLimit => FailureSignature::TimeLimit,
            O::StructureFailure => FailureSignature::GLoadLimit,
            O::MaxHeatFlux => FailureSignature::HeatFluxLimit,
            O::Burnout => FailureSignature::HeatLoadLimit,
            O::Failed => FailureSignature::NumericalFailure,
            O::TargetMiss => match s.apoapsis_altitude_km {
                None => FailureSignature::Hyperbolic,
                Some(a) if a > target_apoapsis_km => {
                    if d.saturated_lift_down_s.is_some_and(|t| t > 0.0) {
                        FailureSignature::OvershootAtLiftDownLimit
                    } else {
                        FailureSignature::Overshoot
                    }
                }
                Some(_) => {
                    if d.saturated_lift_up_s.is_some_and(|t| t > 0.0) {
                        FailureSignature::UndershootAtLiftUpLimit
                    } else {
                        FailureSignature::Undershoot
                    }
                }
            },
        })
    }
}
