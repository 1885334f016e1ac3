//! Aerodynamic property estimation (thesis 3.3.3, figure 3.4), shared by every law: from the
//! sensed aerodynamic acceleration, the measured density (with the nominal ballistic
//! coefficient) over the nominal model density gives the density factor; the lift over drag
//! components give L/D. Both pass through first-order filters x += k (measurement - x).
//!
//! Where the scenario's atmosphere has an uncertain shape (an envelope of profiles), the
//! density factor also changes with altitude, and the climb out of the pass flies through
//! altitudes where the factor measured now is wrong. The estimator then fits the gradient b of
//! ln(factor) with altitude to every measurement of the pass (a path-weighted regression, one
//! independent sample per correlation length of the density noise, with the envelope's
//! gradient uncertainty as the prior on b: posterior mean b = (n cov / s^2) / (n var / s^2 +
//! 1 / sigma_b^2)), and the predictions fly the factor measured now times exp(b (h - h_now)).

use crate::guidance::law::Nav;
use crate::guidance::predictor::VehicleModel;
use aerocap_kernels::G0_M_S2;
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
    /// Prior sigma of the density factor's altitude gradient d ln(factor) / dh, 1/km (0: no
    /// gradient is fitted).
    pub density_gradient_sigma_per_km: f64,
    /// The density noise the fit weighs samples by: sigma of ln(factor) and its correlation
    /// length along the path, km.
    pub density_noise_sigma: f64,
    pub density_noise_length_km: f64,
    /// The planet radius (altitudes of the fit), km.
    pub planet_radius_km: f64,
}

/// Path-weighted sums of the regression of ln(factor) on altitude.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct GradientFit {
    n: f64,
    h: f64,
    y: f64,
    hh: f64,
    hy: f64,
}

/// The running estimates of one lane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimator {
    pub density_bias: f64,
    pub lift_to_drag: f64,
    pub nominal_beta_kg_m2: f64,
    /// Altitude and time of the last measurement, km and s.
    altitude_km: f64,
    last_t_s: Option<f64>,
    fit: GradientFit,
    /// The fitted gradient, 1/km (0 until fitted).
    pub density_gradient_per_km: f64,
}

impl Estimator {
    pub fn new(nominal_beta_kg_m2: f64, nominal_lift_to_drag: f64) -> Estimator {
        Estimator {
            density_bias: 1.0,
            lift_to_drag: nominal_lift_to_drag,
            nominal_beta_kg_m2,
            altitude_km: f64::NAN,
            last_t_s: None,
            fit: GradientFit::default(),
            density_gradient_per_km: 0.0,
        }
    }

    /// Fold one measured factor into the gradient fit and update the gradient.
    fn fit_gradient(&mut self, nav: &Nav, ratio: f64, k: &EstimatorGains) {
        let h = nav.r.length() - k.planet_radius_km;
        let ds = self
            .last_t_s
            .map_or(0.0, |t0| (nav.t_s - t0) * nav.v_rel.length());
        self.last_t_s = Some(nav.t_s);
        self.altitude_km = h;
        if k.density_gradient_sigma_per_km <= 0.0 || ratio.is_nan() || ratio <= 0.0 || ds <= 0.0 {
            return;
        }
        let w = ds / k.density_noise_length_km.max(1e-9);
        let y = ratio.ln();
        let f = &mut self.fit;
        f.n += w;
        f.h += w * h;
        f.y += w * y;
        f.hh += w * h * h;
        f.hy += w * h * y;
        let hbar = f.h / f.n;
        let var = (f.hh / f.n - hbar * hbar).max(0.0);
        let cov = f.hy / f.n - hbar * f.y / f.n;
        let s2 = k.density_noise_sigma.max(1e-6).powi(2);
        let prior = 1.0 / k.density_gradient_sigma_per_km.powi(2);
        self.density_gradient_per_km = (f.n * cov / s2) / (f.n * var / s2 + prior);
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
                self.fit_gradient(nav, ratio, k);
            }
            self.lift_to_drag = filter(
                self.lift_to_drag,
                sensed.lift_km_s2 / sensed.drag_km_s2,
                k.lift_to_drag_gain,
            );
        }
        sensed
    }

    /// The model the predictor flies: nominal atmosphere x estimated factor (x exp(b (h -
    /// h_now)) with a fitted gradient b), estimated L/D, nominal ballistic coefficient.
    pub fn model(&self) -> VehicleModel {
        let b = self.density_gradient_per_km;
        let (scale, gradient) = if b != 0.0 && self.altitude_km.is_finite() {
            (self.density_bias * (-b * self.altitude_km).exp(), b)
        } else {
            (self.density_bias, 0.0)
        };
        VehicleModel {
            density_scale: scale,
            density_gradient_per_km: gradient,
            lift_to_drag: self.lift_to_drag,
            ballistic_coefficient_kg_m2: self.nominal_beta_kg_m2,
        }
    }
}
