//! What the rules of `"auto"` keys read: facts about the scenario flown and about the thesis
//! reference vehicle (the thesis's Mars case, for which the laws' constants were tuned),
//! computed the same way, so that a rule can scale a tuned constant by similarity. Setup
//! (`crate::setup`) fills both; the laws' `derive` functions only compute.

use crate::scenario::Scenario;
use aerocap_kernels::{AtmosphereModel, DensityModel, G0_M_S2};

/// Facts about one scenario's nominal entry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NominalFacts {
    /// Planet-relative and inertial speed at the entry interface, km/s.
    pub entry_relative_speed_km_s: f64,
    pub entry_inertial_speed_km_s: f64,
    /// Lowest altitude of the nominal entry flown open loop at the law's lift-up bank limit,
    /// km (None: that flight never climbs back out, the entry is below the corridor).
    pub pull_up_altitude_km: Option<f64>,
    /// Time from entry to exit of that flight, s (None: no exit).
    pub lift_up_pass_s: Option<f64>,
    /// How far that flight's drag after its load last fell below the law's guidance load
    /// moves the apoapsis, km (the steering a law gives up if it stops there; None: no exit).
    pub tail_apoapsis_km: Option<f64>,
}

/// One side of a similarity: a scenario, its nominal atmosphere and its facts.
#[derive(Clone, Copy)]
pub struct Side<'a> {
    pub scenario: &'a Scenario,
    pub atmosphere: &'a AtmosphereModel,
    pub facts: NominalFacts,
}

/// What a law's rules read: the scenario flown and the thesis reference.
#[derive(Clone, Copy)]
pub struct DeriveInputs<'a> {
    pub flown: Side<'a>,
    pub reference: Side<'a>,
    /// The flown law's estimator cadence and guidance start (its table as written).
    pub estimator: EstimatorCadence,
}

/// How often the law's estimator measures and from which load its estimate steers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EstimatorCadence {
    /// Seconds between the estimator's measurements (the law's guidance pass), s.
    pub period_s: f64,
    /// The sensed load from which the law commands, g.
    pub guidance_min_g_load: f64,
}

/// Altitudes are solved to this, km (rules round their results to it).
pub const ALTITUDE_RESOLUTION_KM: f64 = 1e-3;
/// Its inverse, per km (rounding divides by an integer count: exact for whole metres).
const PER_KM: f64 = 1e3;

impl Side<'_> {
    /// Local gravity at altitude `h_km`, m/s^2.
    pub fn gravity_m_s2(&self, h_km: f64) -> f64 {
        let p = &self.scenario.planet;
        let r = p.radius_km + h_km;
        p.mu_km3_s2 / (r * r) * 1e3
    }

    /// Drag acceleration of the nominal vehicle at altitude `h_km` and the entry's relative
    /// speed, m/s^2 (D = rho V^2 / (2 beta)).
    pub fn entry_drag_m_s2(&self, h_km: f64) -> f64 {
        let v = self.facts.entry_relative_speed_km_s * 1e3;
        let rho = self.atmosphere.density_scalar_kg_m3(h_km);
        rho * v * v / (2.0 * self.scenario.vehicle.ballistic_coefficient_kg_m2)
    }

    /// The fraction of the vehicle's lift (at the entry speed) that holding altitude `h_km`
    /// takes: (V^2 / r - g) / ((L/D) D). Above 1 the vehicle cannot hold that altitude at that
    /// speed even at full lift down.
    pub fn hold_lift_fraction(&self, h_km: f64) -> f64 {
        let r_m = (self.scenario.planet.radius_km + h_km) * 1e3;
        let v = self.facts.entry_relative_speed_km_s * 1e3;
        let excess = v * v / r_m - self.gravity_m_s2(h_km);
        excess / (self.scenario.vehicle.lift_to_drag * self.entry_drag_m_s2(h_km))
    }

    /// The orbit's dynamical time at the entry interface, sqrt(r^3 / mu), s: the time scale on
    /// which gravity turns the path where drag hardly acts.
    pub fn interface_dynamical_time_s(&self) -> f64 {
        let r = self.scenario.planet.radius_km + self.atmosphere.interface_altitude_km();
        (r * r * r / self.scenario.planet.mu_km3_s2).sqrt()
    }

    /// The nominal model's density scale height at `h_km`, km (central difference over
    /// +-0.5 km).
    pub fn scale_height_km(&self, h_km: f64) -> f64 {
        let d = 0.5;
        let lo = self.atmosphere.density_scalar_kg_m3((h_km - d).max(0.0));
        let hi = self.atmosphere.density_scalar_kg_m3(h_km + d);
        let dh = h_km + d - (h_km - d).max(0.0);
        dh / (lo / hi).ln()
    }

    /// The altitude where `hold_lift_fraction` equals `fraction` (it falls as the air
    /// thickens below), by bisection to [`ALTITUDE_RESOLUTION_KM`], rounded to it; None when
    /// no altitude below the interface gives it.
    pub fn altitude_of_hold_fraction(&self, fraction: f64) -> Option<f64> {
        let top = self.atmosphere.interface_altitude_km() - ALTITUDE_RESOLUTION_KM;
        let f = |h: f64| self.hold_lift_fraction(h);
        let (mut lo, mut hi) = (0.0, top);
        if !(f(lo) <= fraction && f(hi) >= fraction) {
            return None;
        }
        while hi - lo > 0.01 * ALTITUDE_RESOLUTION_KM {
            let mid = 0.5 * (lo + hi);
            if f(mid) < fraction {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Some(round_altitude(0.5 * (lo + hi)))
    }
}

/// An altitude rounded to [`ALTITUDE_RESOLUTION_KM`].
pub fn round_altitude(h_km: f64) -> f64 {
    (h_km * PER_KM).round() / PER_KM
}

/// A prediction horizon scaled from the thesis vehicle's: `reference_s` x the ratio of the
/// two passes flown at full lift up from their nominal entries (`reference_s` when this one
/// never exits). A prediction's horizon counts from its own start: it does not follow
/// `sim.max_time_s`, which only cuts the flight.
pub fn horizon_s(inp: &DeriveInputs, reference_s: f64) -> (f64, String) {
    match (inp.flown.facts.lift_up_pass_s, inp.reference.facts.lift_up_pass_s) {
        (Some(f), Some(r)) => (
            reference_s * f / r,
            format!(
                "the thesis vehicle's {reference_s} s x {:.4} (this pass at full lift up, {f:.0} s, over the thesis vehicle's, {r:.0} s)",
                f / r
            ),
        ),
        _ => (
            reference_s,
            format!("the thesis vehicle's {reference_s} s (the nominal entry at full lift up does not exit)"),
        ),
    }
}

/// Noise floor of the measured density factor when the scenario disperses no perturbation
/// (the first-order filter's lag on a changing factor), a choice.
pub const DENSITY_NOISE_FLOOR: f64 = 0.01;
/// Correlation length the fit assumes without a Gauss-Markov perturbation, km (a choice: one
/// independent sample per 100 km of path).
pub const DENSITY_NOISE_LENGTH_FLOOR_KM: f64 = 100.0;

/// The estimator's density-gradient fit (`crate::guidance::common::estimator`): its prior
/// from the envelope (3 sigma_w of the profile weight times the mean absolute gradient of the
/// envelope's log-ratios over the pass altitudes, from the pull-up to six scale heights
/// above it; 0 without an envelope: no fit), its noise from the Gauss-Markov set.
pub fn density_fit(f: &Side, cadence: &EstimatorCadence) -> Vec<(&'static str, f64, String)> {
    let s = f.scenario;
    let d = &s.dispersions;
    let atm = f.atmosphere;
    let sigma_w = d.density_profile_sigma;
    let mut grad = 0.0;
    if sigma_w > 0.0 && atm.has_envelope() {
        let h0 = f.facts.pull_up_altitude_km.unwrap_or(0.0);
        let top = (h0 + 6.0 * f.scale_height_km(h0)).min(atm.interface_altitude_km());
        let n = 24;
        let mut sum = 0.0;
        for sign in [-1.0, 1.0] {
            for k in 0..n {
                let (a, b) = (
                    h0 + (top - h0) * k as f64 / n as f64,
                    h0 + (top - h0) * (k + 1) as f64 / n as f64,
                );
                let g = |h: f64| atm.profile_factor(h, sign).ln();
                sum += ((g(b) - g(a)) / (b - a)).abs();
            }
        }
        grad = 3.0 * sigma_w * sum / (2 * n) as f64;
    }
    let gm = d.density_gm_sigma > 0.0;
    let (noise, length_km) = if gm {
        (d.density_gm_sigma, d.density_gm_correlation_length_km)
    } else {
        (DENSITY_NOISE_FLOOR, DENSITY_NOISE_LENGTH_FLOOR_KM)
    };
    let (gain, gain_why) = density_filter_gain(f, cadence, noise, length_km);
    vec![
        ("density_filter_gain", gain, gain_why),
        (
            "density_gradient_sigma_per_km",
            grad,
            if grad > 0.0 {
                format!("3 x dispersions.density_profile_sigma ({sigma_w}) x the envelope's mean |d ln(high or low / mean) / dh| over the pass altitudes")
            } else {
                "0: no profile envelope dispersed, no gradient fitted".to_string()
            },
        ),
        (
            "density_noise_sigma",
            noise,
            if gm {
                "dispersions.density_gm_sigma".to_string()
            } else {
                format!("{DENSITY_NOISE_FLOOR}: no Gauss-Markov perturbation (the filter's floor)")
            },
        ),
        (
            "density_noise_length_km",
            length_km,
            if gm {
                "dispersions.density_gm_correlation_length_km".to_string()
            } else {
                format!("{DENSITY_NOISE_LENGTH_FLOOR_KM} km: no Gauss-Markov perturbation")
            },
        ),
    ]
}

/// The density factor's filter gain k (x += k (measurement - x) at each of the estimator's
/// measurements): the steady-state gain of a Kalman filter of the factor. The factor the
/// truth flies moves with the along-path perturbation (`noise`, correlation length
/// `length_km`), modelled as a random walk whose step over one measurement period is that
/// perturbation's change over the path flown meanwhile at the entry speed: q = 2 noise^2 (1 -
/// exp(-V dt / L)). The measurement's own noise is the accelerometer's white noise (velocity
/// random walk N over the truth step h: N / sqrt(h)) over the drag at the load guidance
/// starts from (where it is largest): r = (N / sqrt(h) / D)^2. Then P- = (q + sqrt(q^2 + 4 q
/// r)) / 2 and k = P- / (P- + r): without navigation noise k = 1, the measured factor itself
/// (the perturbation is real density the truth flies, not noise to smooth).
pub fn density_filter_gain(
    f: &Side,
    cadence: &EstimatorCadence,
    noise: f64,
    length_km: f64,
) -> (f64, String) {
    let s = f.scenario;
    let vrw = s.dispersions.velocity_random_walk_m_s_sqrt_s;
    let sigma_a_m_s2 = vrw / s.sim.step_s.sqrt();
    let drag_m_s2 = cadence.guidance_min_g_load * G0_M_S2;
    let path_km = f.facts.entry_relative_speed_km_s * cadence.period_s;
    let q = 2.0 * noise * noise * (1.0 - (-path_km / length_km).exp());
    let r = (sigma_a_m_s2 / drag_m_s2).powi(2);
    let k = steady_state_gain(q, r);
    let why = if r > 0.0 {
        format!(
            "steady-state Kalman gain of a random-walk factor: step variance q = {q:.3e} (2 x {noise}^2 x (1 - exp(-{path_km:.1} km / {length_km} km)), the perturbation's change over one {}-s period at the entry speed), measurement variance r = {r:.3e} (({vrw} m/s/sqrt(s) / sqrt({} s)) / ({} g x g0))^2)",
            cadence.period_s, s.sim.step_s, cadence.guidance_min_g_load
        )
    } else {
        "1: no accelerometer noise dispersed (dispersions.velocity_random_walk_m_s_sqrt_s = 0), the measured factor is exact; the steady-state Kalman gain of a random walk measured without noise".to_string()
    };
    (k, why)
}

/// The steady-state gain of a scalar random walk of step variance `q` measured with noise of
/// variance `r` (1 without measurement noise).
pub fn steady_state_gain(q: f64, r: f64) -> f64 {
    if r <= 0.0 {
        return 1.0;
    }
    let p_prior = 0.5 * (q + (q * q + 4.0 * q * r).sqrt());
    p_prior / (p_prior + r)
}

/// How fast this entry crosses density scale heights against the reference, (V / H) over
/// the reference's (entry speed over the density scale height at the bottom of each
/// full-lift-up pull-up; 1 where that is not a positive number), with the two pull-up
/// altitudes, km. None when either nominal entry at full lift up does not exit.
pub fn scale_height_rate(inp: &DeriveInputs) -> Option<(f64, f64, f64)> {
    let (f, r) = (&inp.flown, &inp.reference);
    let (hf, hr) = (f.facts.pull_up_altitude_km?, r.facts.pull_up_altitude_km?);
    let rate = (f.facts.entry_relative_speed_km_s / f.scale_height_km(hf))
        / (r.facts.entry_relative_speed_km_s / r.scale_height_km(hr));
    Some((positive_or_one(rate), hf, hr))
}

/// A ratio of two sides' scales where it is a positive number, else 1 (the reference's).
fn positive_or_one(ratio: f64) -> f64 {
    if ratio.is_finite() && ratio > 0.0 {
        ratio
    } else {
        1.0
    }
}

/// The predictor's fixed steps from the tuned reference's (`reference`: its `step_s`,
/// `actuator_step_s`, `thin_step_s`, `thin_density_kg_m3`). RK4's error per step grows with
/// the step times the rate at which the forces change, and along a pass that rate is how
/// fast the vehicle crosses density scale heights, V / H; the drag step (`step_s`) keeps the
/// reference's h V / H at the bottoms of the two full-lift-up pull-ups, shorter for a faster entry and
/// longer for a slower one (Titan: 4.09 times the thesis's, validated by
/// `validation_predictor_step_lengthens_for_a_slow_entry`). The actuator's step resolves the
/// bank's slew, whose time is the vehicle's: it follows a faster entry down, never longer
/// than the reference's. The thin-air step (`thin_step_s`) resolves both the drag that is
/// left and the orbit's turn under gravity: the reference's scaled by the shorter of the
/// drag's time (the reference's V / H over this entry's) and the orbit's (the dynamical
/// time sqrt(r^3 / mu) at the interface over the reference's). Titan: 2.23 times the
/// thesis's orbit time, the drag's 4.09 (the drag's alone doubled the predictor's error).
/// The thin density, above which drag hardly acts, is where this vehicle's drag per unit
/// speed, rho V / (2 beta), is the reference's at its thin density. Each is the reference's
/// value when either nominal entry at full lift up does not exit.
pub fn predictor_steps(
    inp: &DeriveInputs,
    reference: &crate::guidance::predictor::PredictorFallbacks,
) -> Vec<(&'static str, f64, String)> {
    let (f, r) = (&inp.flown, &inp.reference);
    let Some((rate, hf, hr)) = scale_height_rate(inp) else {
        let why = "the reference's: the nominal entry at full lift up does not exit";
        return vec![
            ("predictor.step_s", reference.step_s, why.to_string()),
            (
                "predictor.actuator_step_s",
                reference.actuator_step_s,
                why.to_string(),
            ),
            (
                "predictor.thin_step_s",
                reference.thin_step_s,
                why.to_string(),
            ),
            (
                "predictor.thin_density_kg_m3",
                reference.thin_density_kg_m3,
                why.to_string(),
            ),
        ];
    };
    let (vf, vr) = (
        f.facts.entry_relative_speed_km_s,
        r.facts.entry_relative_speed_km_s,
    );
    // Drag: h V / H both ways; the slew: never longer; thin air: the faster of drag and orbit.
    let scale = 1.0 / rate;
    let capped = scale.min(1.0);
    let orbit = positive_or_one(f.interface_dynamical_time_s() / r.interface_dynamical_time_s());
    let thin_scale = scale.min(orbit);
    let step_why = |name: &str, v: f64, k: f64, rule: &str| {
        format!(
            "the reference's {name} {v} s x {k:.4}: {rule}, V / H = {:.4} x the reference's (entry speed over the density scale height at the bottom of the full-lift-up pull-up, {hf} km against {hr} km)",
            rate
        )
    };
    let drag_rule = "the reference's V / H over this entry's";
    let slew_rule =
        "min(1, the reference's V / H over this entry's): the bank's slew takes the vehicle's time";
    let thin_rule = format!(
        "the shorter of the drag's time (the reference's V / H over this entry's, {scale:.4}) and the orbit's (the interface dynamical time sqrt(r^3 / mu) over the reference's, {orbit:.4})"
    );
    let beta = f.scenario.vehicle.ballistic_coefficient_kg_m2
        / r.scenario.vehicle.ballistic_coefficient_kg_m2;
    let thin = reference.thin_density_kg_m3 * beta * vr / vf;
    vec![
        (
            "predictor.step_s",
            reference.step_s * scale,
            step_why("step_s", reference.step_s, scale, drag_rule),
        ),
        (
            "predictor.actuator_step_s",
            reference.actuator_step_s * capped,
            step_why(
                "actuator_step_s",
                reference.actuator_step_s,
                capped,
                slew_rule,
            ),
        ),
        (
            "predictor.thin_step_s",
            reference.thin_step_s * thin_scale,
            step_why("thin_step_s", reference.thin_step_s, thin_scale, &thin_rule),
        ),
        (
            "predictor.thin_density_kg_m3",
            thin,
            format!(
                "the reference's {} kg/m^3 x {beta:.4} (ballistic coefficient over the reference's) x {:.4} (the reference's entry speed over this one's): the same drag per unit speed",
                reference.thin_density_kg_m3,
                vr / vf
            ),
        ),
    ]
}

#[cfg(test)]
mod tests {
    use super::steady_state_gain;

    /// The closed form against the Riccati recursion it solves (P- = P + q, k = P- / (P- +
    /// r), P = (1 - k) P-), iterated from a diffuse prior to convergence: an independent
    /// formulation; and its limits, k -> 1 as r -> 0, k -> sqrt(q / r) for q << r.
    #[test]
    fn validation_density_gain_is_the_riccati_fixed_point() {
        for (q, r) in [(1e-4, 1e-6), (5.7e-5, 1e-5), (1e-6, 1e-2), (2e-3, 2e-3)] {
            let mut p = 1.0;
            let mut k = 0.0;
            for _ in 0..100_000 {
                let prior = p + q;
                k = prior / (prior + r);
                p = (1.0 - k) * prior;
            }
            let closed = steady_state_gain(q, r);
            assert!((closed - k).abs() < 1e-12, "q {q} r {r}: {closed} vs {k}");
        }
        assert_eq!(steady_state_gain(1e-4, 0.0), 1.0);
        let (q, r) = (1e-8, 1e-2);
        let k = steady_state_gain(q, r);
        assert!((k / (q / r).sqrt() - 1.0).abs() < 1e-3, "{k}");
    }
}
