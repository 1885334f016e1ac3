//! Aerodynamic property estimation (thesis 3.3.3, figure 3.4): from the sensed aerodynamic
//! acceleration, the measured density (with the nominal ballistic coefficient) over the
//! nominal model density gives the density bias; the lift over drag components give L/D.
//! Both pass through first-order filters x += k (measurement - x).

use glam::DVec3;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sensed {
    /// Drag acceleration (along -v_rel), km/s^2.
    pub drag_km_s2: f64,
    /// Lift acceleration magnitude (perpendicular to v_rel), km/s^2.
    pub lift_km_s2: f64,
}

/// Split a sensed aerodynamic acceleration into drag and lift.
pub fn split(a_aero_km_s2: DVec3, v_rel: DVec3) -> Sensed {
    let vhat = v_rel.normalize_or_zero();
    let drag = -a_aero_km_s2.dot(vhat);
    let lift = (a_aero_km_s2 + vhat * drag).length();
    Sensed {
        drag_km_s2: drag,
        lift_km_s2: lift,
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
