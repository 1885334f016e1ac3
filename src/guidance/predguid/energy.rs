//! Energy management (Fuhry 1988, thesis 3.3.6, figure 3.7): hold the cruise altitude with a
//! second-order altitude loop around the bank that gives zero altitude acceleration:
//!   h''_cmd = -2 zeta wn h' - wn^2 clamp(h - h_c),
//!   cos(bank) = (g - v_h^2/r + D sin(gamma) + h''_cmd) / (L cos(gamma)),
//! with g = mu/r^2, v_h the inertial horizontal speed, D and L the sensed drag and
//! (estimated L/D x sensed drag) lift, gamma the relative flight-path angle.

use super::PredGuidParams;
use glam::DVec3;

/// Bank magnitude (rad, in [0, pi]) for constant-altitude cruise.
pub fn cruise_bank_rad(
    p: &PredGuidParams,
    r: DVec3,
    v: DVec3,
    v_rel: DVec3,
    drag_km_s2: f64,
    lift_to_drag: f64,
) -> f64 {
    let rn = r.length();
    let up = r / rn;
    let h = rn - p.radius_km;
    let hdot = v.dot(up);
    let vh2 = (v.length_squared() - hdot * hdot).max(0.0);
    let g = p.mu_km3_s2 / (rn * rn);
    let sin_g = (v_rel.dot(up) / v_rel.length()).clamp(-1.0, 1.0);
    let cos_g = (1.0 - sin_g * sin_g).sqrt();
    let wn = p.energy_natural_frequency_rad_s;
    let err = (h - p.cruise_altitude_km).clamp(
        -p.energy_max_altitude_error_km,
        p.energy_max_altitude_error_km,
    );
    let hdd_cmd = -2.0 * p.energy_damping_ratio * wn * hdot - wn * wn * err;
    let lift = lift_to_drag * drag_km_s2 * cos_g;
    if lift <= 0.0 {
        return p.initial_bank_rad;
    }
    let c = (g - vh2 / rn + drag_km_s2 * sin_g + hdd_cmd) / lift;
    c.clamp(-1.0, 1.0).acos()
}
