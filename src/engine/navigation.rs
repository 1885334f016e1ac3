//! Navigation errors: what the guidance reads instead of the truth (Monte Carlo draws; a
//! case without them flies perfect navigation, the thesis's assumption).
//!
//! Model (inertial frame, per case): an initial knowledge error dr0, dv0 at entry, then
//! dead reckoning with an accelerometer of bias b (a constant inertial vector: a body-fixed
//! bias rotating with the bank is not modelled), scale-factor error s and white noise n of
//! velocity random walk N (m/s/sqrt(s)): over a step h, n = N / sqrt(h) w with w ~ N(0, 1)
//! per axis, so the velocity error it leaves grows as N sqrt(t) whatever the step. The sensed
//! acceleration is a_m = (1 + s) a + b + n, and the navigated state integrates its error,
//! dv' = s a + b + n, dr' = dv (gravity-gradient error
//! dynamics, ~(mu/r^3) t^2 ~ 30 % of dr over a 10-minute pass, are neglected).

use super::case::NavigationErrors;
use crate::guidance::law::Nav;
use crate::rng::{CaseRng, STREAM_NAV_NOISE};
use aerocap_kernels::{DensityModel, Dynamics};
use glam::DVec3;

pub(crate) struct NavLane {
    spec: NavigationErrors,
    dr_km: DVec3,
    dv_km_s: DVec3,
    /// The noise of the last step, km/s^2 (what the accelerometer adds to a reading now).
    noise_km_s2: DVec3,
    rng: CaseRng,
}

impl NavLane {
    pub fn new(spec: NavigationErrors) -> NavLane {
        NavLane {
            dr_km: DVec3::from(spec.position_error_km),
            dv_km_s: DVec3::from(spec.velocity_error_km_s),
            noise_km_s2: DVec3::ZERO,
            rng: CaseRng::new(spec.seed, spec.case_id, STREAM_NAV_NOISE),
            spec,
        }
    }

    /// The accelerometer error for the true sensed acceleration `a` (km/s^2), without noise.
    fn sensor_error(&self, a_km_s2: DVec3) -> DVec3 {
        a_km_s2 * self.spec.accel_scale + DVec3::from(self.spec.accel_bias_m_s2) * 1e-3
    }

    /// Dead reckoning over a step of `h_s` with the truth's sensed acceleration `a`.
    pub fn advance(&mut self, a_km_s2: DVec3, h_s: f64) {
        let vrw = self.spec.velocity_random_walk_m_s_sqrt_s * 1e-3;
        let sigma = vrw / h_s.sqrt();
        self.noise_km_s2 = if vrw > 0.0 && h_s > 0.0 {
            DVec3::new(self.rng.normal(), self.rng.normal(), self.rng.normal()) * sigma
        } else {
            DVec3::ZERO
        };
        let da = self.sensor_error(a_km_s2) + self.noise_km_s2;
        self.dr_km += self.dv_km_s * h_s + da * (0.5 * h_s * h_s);
        self.dv_km_s += da * h_s;
    }

    /// The navigated state and sensed acceleration in place of the truth's.
    pub fn navigate<A: DensityModel>(&self, truth: &Nav, dy: &Dynamics<'_, A>) -> Nav {
        let r = truth.r + self.dr_km;
        let v = truth.v + self.dv_km_s;
        Nav {
            r,
            v,
            v_rel: v - DVec3::new(0.0, 0.0, dy.planet.omega_rad_s).cross(r),
            a_aero_km_s2: truth.a_aero_km_s2
                + self.sensor_error(truth.a_aero_km_s2)
                + self.noise_km_s2,
            ..*truth
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec() -> NavigationErrors {
        NavigationErrors {
            position_error_km: [0.5, -0.2, 0.1],
            velocity_error_km_s: [1e-3, 0.0, -2e-3],
            accel_bias_m_s2: [2e-3, -1e-3, 5e-4],
            accel_scale: 1e-3,
            velocity_random_walk_m_s_sqrt_s: 0.0,
            seed: 1,
            case_id: 2,
        }
    }

    #[test]
    fn validation_dead_reckoning_is_the_analytic_error_growth() {
        // Constant true acceleration a, bias b, scale s, no noise: the error acceleration
        // da = s a + b is constant, so dv(t) = dv0 + da t, dr(t) = dr0 + dv0 t + da t^2 / 2
        // exactly, whatever the steps.
        let s = spec();
        let a = DVec3::new(-0.02, 0.005, 0.001); // km/s^2 (2 g of drag-like acceleration)
        let mut n = NavLane::new(s);
        let steps = [0.5, 0.5, 0.25, 0.5, 0.125, 0.5, 1.0, 0.5];
        let mut t = 0.0;
        for _ in 0..100 {
            for h in steps {
                n.advance(a, h);
                t += h;
            }
        }
        let da = a * s.accel_scale + DVec3::from(s.accel_bias_m_s2) * 1e-3;
        let dv = DVec3::from(s.velocity_error_km_s) + da * t;
        let dr = DVec3::from(s.position_error_km)
            + DVec3::from(s.velocity_error_km_s) * t
            + da * (0.5 * t * t);
        assert!(
            (n.dv_km_s - dv).length() < 1e-15 * t * t,
            "{:?} vs {dv:?}",
            n.dv_km_s
        );
        assert!(
            (n.dr_km - dr).length() < 1e-12 * dr.length(),
            "{:?} vs {dr:?}",
            n.dr_km
        );
    }

    #[test]
    fn validation_accelerometer_noise_is_a_velocity_random_walk() {
        // Random walk N: after t = n h each velocity axis has variance N^2 t, whatever h; over
        // 400 independent cases the sample variance is within 15 % (the relative standard
        // error of a variance from 1,200 normal samples is 4 %), at two step sizes.
        for (h, n_steps) in [(0.5, 200), (0.125, 800)] {
            let sigma = 1e-3;
            let mut sum2 = 0.0;
            let cases = 400;
            for case_id in 0..cases {
                let mut s = spec();
                s.position_error_km = [0.0; 3];
                s.velocity_error_km_s = [0.0; 3];
                s.accel_bias_m_s2 = [0.0; 3];
                s.accel_scale = 0.0;
                s.velocity_random_walk_m_s_sqrt_s = sigma;
                s.case_id = case_id;
                let mut n = NavLane::new(s);
                for _ in 0..n_steps {
                    n.advance(DVec3::ZERO, h);
                }
                sum2 += n.dv_km_s.length_squared();
            }
            let var = sum2 / (3 * cases) as f64;
            let want = (sigma * 1e-3).powi(2) * h * n_steps as f64;
            assert!((var / want - 1.0).abs() < 0.15, "h {h}: {var} vs {want}");
        }
    }
}
