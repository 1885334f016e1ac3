//! Osculating Keplerian elements from an inertial state (km, km/s).

use glam::DVec3;
use std::f64::consts::PI;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Elements {
    /// v^2/2 - mu/r, km^2/s^2 (= MJ/kg).
    pub specific_energy_km2_s2: f64,
    /// Negative for hyperbolic orbits.
    pub semi_major_axis_km: f64,
    pub eccentricity: f64,
    pub inclination_rad: f64,
    pub periapsis_radius_km: f64,
    /// `None` for parabolic or hyperbolic orbits.
    pub apoapsis_radius_km: Option<f64>,
    /// Angular momentum vector, km^2/s.
    pub h: DVec3,
    /// True anomaly, rad in [0, 2 pi).
    pub true_anomaly_rad: f64,
    mu: f64,
}

impl Elements {
    pub fn from_rv(mu_km3_s2: f64, r: DVec3, v: DVec3) -> Elements {
        let rn = r.length();
        let h = r.cross(v);
        let energy = 0.5 * v.length_squared() - mu_km3_s2 / rn;
        let e_vec = v.cross(h) / mu_km3_s2 - r / rn;
        let e = e_vec.length();
        let p = h.length_squared() / mu_km3_s2;
        let a = -mu_km3_s2 / (2.0 * energy);
        let rp = p / (1.0 + e);
        let ra = if e < 1.0 && energy < 0.0 {
            Some(a * (1.0 + e))
        } else {
            None
        };
        let inc = (h.z / h.length()).clamp(-1.0, 1.0).acos();
        let cos_nu = if e > 1e-12 {
            (e_vec.dot(r) / (e * rn)).clamp(-1.0, 1.0)
        } else {
            1.0
        };
        let mut nu = cos_nu.acos();
        if r.dot(v) < 0.0 {
            nu = 2.0 * PI - nu;
        }
        Elements {
            specific_energy_km2_s2: energy,
            semi_major_axis_km: a,
            eccentricity: e,
            inclination_rad: inc,
            periapsis_radius_km: rp,
            apoapsis_radius_km: ra,
            h,
            true_anomaly_rad: nu,
            mu: mu_km3_s2,
        }
    }

    pub fn is_elliptic(&self) -> bool {
        self.apoapsis_radius_km.is_some()
    }

    /// Orbital period, s (elliptic only).
    pub fn period_s(&self) -> Option<f64> {
        self.is_elliptic()
            .then(|| 2.0 * PI * (self.semi_major_axis_km.powi(3) / self.mu).sqrt())
    }

    /// Time from this state to the next apoapsis passage, s (elliptic only), by Kepler's
    /// equation.
    pub fn time_to_apoapsis_s(&self) -> Option<f64> {
        if !self.is_elliptic() {
            return None;
        }
        let e = self.eccentricity;
        let nu = self.true_anomaly_rad;
        // eccentric anomaly in [0, 2 pi)
        let ea = 2.0 * (((1.0 - e) / (1.0 + e)).sqrt() * (nu / 2.0).tan()).atan();
        let ea = ea.rem_euclid(2.0 * PI);
        let m = ea - e * ea.sin();
        let n = (self.mu / self.semi_major_axis_km.powi(3)).sqrt();
        let dm = (PI - m).rem_euclid(2.0 * PI);
        Some(dm / n)
    }
}
