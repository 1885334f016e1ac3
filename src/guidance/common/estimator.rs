//! Aerodynamic property estimation (thesis 3.3.3, figure 3.4), shared by every law: from the
//! sensed aerodynamic acceleration, the measured density (with the nominal ballistic
//! coefficient) over the nominal model density gives the density factor; the lift over drag
//! components give L/D. Both pass through first-order filters x += k (measurement - x).
//!
//! The density factor a prediction flies is a forecast, not the factor measured now: the
//! atmosphere's density perturbation decorrelates over a path length L (its Gauss-Markov
//! model), so over the rest of the pass (path S) it relaxes from the value measured now
//! towards the pass's long-run factor (the path-weighted mean of every measurement so far).
//! For a first-order process the expected mean over S of a deviation d0 is
//! d0 (1 - e^-x) / x, x = S / L: the forecast is that mean. Without a correlation length
//! (no perturbation model) it is the factor measured now.

use crate::engine::G0_M_S2;
use crate::guidance::law::Nav;
use crate::guidance::predictor::VehicleModel;
use glam::DVec3;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sensed {
    /// Drag acceleration (along -v_rel), km/s^2.
    pub drag_km_s2: f64,
    /// Lift acceleration magnitude (perpendicular to v_rel), km/s^2.
    pub lift_km_s2: f64,
    /// Sensed load, g.
    pub g_load: f64,
}

/// Split a sensed aerodynamic acceleration into drag and lift.
pub fn split(a_aero_km_s2: DVec3, v_rel: DVec3) -> Sensed {
    let vhat = v_rel.normalize_or_zero();
    let drag = -a_aero_km_s2.dot(vhat);
    let lift = (a_aero_km_s2 + vhat * drag).length();
    Sensed {
        drag_km_s2: drag,
        lift_km_s2: lift,
        g_load: a_aero_km_s2.length() * 1e3 / G0_M_S2,
    }
}

/// Density implied by the sensed drag: rho = 2 beta D / V^2 (SI).
pub fn measured_density_kg_m3(
    drag_km_s2: f64,
    nominal_beta_kg_m2: f64,
    speed_rel_km_s: f64,
) -> f64 {
    let v = speed_rel_km_s * 1e3;
    2.0 * nominal_beta_kg_m2 * drag_km_s2 * 1e3 / (v * v)
}

/// One filter step.
pub fn filter(x: f64, measurement: f64, gain: f64) -> f64 {
    if measurement.is_finite() {
        x + gain * (measurement - x)
    } else {
        x
    }
}

/// Filter constants (each law's table carries its own).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EstimatorGains {
    /// Estimation starts once the sensed load reaches this, g.
    pub min_g_load: f64,
    pub density_gain: f64,
    pub lift_to_drag_gain: f64,
    /// Correlation length of the density perturbation the forecast assumes, km (0: none, the
    /// forecast is the factor measured now).
    pub density_correlation_length_km: f64,
}

/// The running estimates of one lane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimator {
    pub density_bias: f64,
    pub lift_to_drag: f64,
    pub nominal_beta_kg_m2: f64,
    /// Path-weighted sum of the measured factors and the path they cover, km.
    measured_sum: f64,
    measured_path_km: f64,
    /// Time of the last measurement, s.
    last_t_s: Option<f64>,
    /// The rest of the pass as the last exiting prediction flew it, km of path.
    remaining_path_km: f64,
    correlation_length_km: f64,
}

impl Estimator {
    pub fn new(nominal_beta_kg_m2: f64, nominal_lift_to_drag: f64) -> Estimator {
        Estimator {
            density_bias: 1.0,
            lift_to_drag: nominal_lift_to_drag,
            nominal_beta_kg_m2,
            measured_sum: 0.0,
            measured_path_km: 0.0,
            last_t_s: None,
            remaining_path_km: f64::INFINITY,
            correlation_length_km: 0.0,
        }
    }

    /// The long-run density factor: the path-weighted mean of the measurements so far (the
    /// filtered factor before the first).
    pub fn long_run_density_factor(&self) -> f64 {
        if self.measured_path_km > 0.0 {
            self.measured_sum / self.measured_path_km
        } else {
            self.density_bias
        }
    }

    /// The density factor the rest of the pass is forecast to fly (see the module doc).
    pub fn forecast_density_factor(&self) -> f64 {
        let l = self.correlation_length_km;
        if l <= 0.0 || !self.remaining_path_km.is_finite() {
            return self.density_bias;
        }
        let x = self.remaining_path_km / l;
        let keep = if x < 1e-9 { 1.0 } else { (1.0 - (-x).exp()) / x };
        let slow = self.long_run_density_factor();
        slow + (self.density_bias - slow) * keep
    }

    /// A prediction that exited after `duration_s` from speed `speed_rel_km_s`: the rest of
    /// the pass for the next forecasts.
    pub fn note_remaining(&mut self, duration_s: f64, speed_rel_km_s: f64) {
        if duration_s.is_finite() && duration_s > 0.0 {
            self.remaining_path_km = duration_s * speed_rel_km_s;
        }
    }

    /// Fold in one pass's measurement (when the load is measurable); returns what was sensed.
    pub fn update(&mut self, nav: &Nav, k: &EstimatorGains) -> Sensed {
        let sensed = split(nav.a_aero_km_s2, nav.v_rel);
        if sensed.g_load >= k.min_g_load && sensed.drag_km_s2 > 0.0 {
            let rho = measured_density_kg_m3(
                sensed.drag_km_s2,
                self.nominal_beta_kg_m2,
                nav.v_rel.length(),
            );
            if nav.model_density_kg_m3 > 0.0 {
                let ratio = rho / nav.model_density_kg_m3;
                self.density_bias = filter(self.density_bias, ratio, k.density_gain);
                let ds = self
                    .last_t_s
                    .map_or(0.0, |t0| (nav.t_s - t0) * nav.v_rel.length());
                if ratio.is_finite() && ds > 0.0 {
                    self.measured_sum += ratio * ds;
                    self.measured_path_km += ds;
                }
                self.last_t_s = Some(nav.t_s);
            }
            self.correlation_length_km = k.density_correlation_length_km;
            self.lift_to_drag = filter(
                self.lift_to_drag,
                sensed.lift_km_s2 / sensed.drag_km_s2,
                k.lift_to_drag_gain,
            );
        }
        sensed
    }

    /// The model the predictor flies: nominal atmosphere x estimated factor, estimated L/D,
    /// nominal ballistic coefficient.
    pub fn model(&self) -> VehicleModel {
        VehicleModel {
            density_scale: self.forecast_density_factor(),
            lift_to_drag: self.lift_to_drag,
            ballistic_coefficient_kg_m2: self.nominal_beta_kg_m2,
        }
    }
}
