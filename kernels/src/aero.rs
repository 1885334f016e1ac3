//! Aerodynamic acceleration of a trimmed, bank-to-steer vehicle.
//!
//! Drag opposes the planet-relative velocity; lift is perpendicular to it, in the vertical
//! plane at zero bank ("full lift up"), and bank rotates it about the relative velocity.
//! Sign: a positive bank turns lift to the right of the relative velocity
//! (n_side = v x r / |v x r|, towards -north when flying east), the aircraft convention.
//! D/m = q/beta, L/m = (L/D) q/beta (thesis eq. 2.34-2.36).

use crate::vec3::V3;
use crate::F64v;

/// Aerodynamic acceleration in km/s^2. `v_rel` km/s (its norm `speed_km_s`), `r` km,
/// `drag_accel_m_s2` = q/beta.
#[inline(always)]
pub fn acceleration(
    r: V3,
    v_rel: V3,
    speed_km_s: F64v,
    drag_accel_m_s2: F64v,
    lift_to_drag: F64v,
    cos_bank: F64v,
    sin_bank: F64v,
) -> V3 {
    let s = v_rel.cross(r);
    // |v x r| vanishes only for vertical flight, excluded by the entry checks; the floors keep
    // such a lane finite for one evaluation so that it fails cleanly instead of poisoning output.
    let speed = speed_km_s.max(F64v::splat(1e-300));
    let s_norm = s.norm().max(F64v::splat(1e-300));
    // One division for both unit vectors (the square roots and divisions bound the cost).
    let inv_vs = F64v::ONE / (speed * s_norm);
    let vhat = v_rel.scale(inv_vs * s_norm);
    let n_side = s.scale(inv_vs * speed);
    let n_up = n_side.cross(vhat);
    let d_km = drag_accel_m_s2 * F64v::splat(1e-3);
    let l_km = d_km * lift_to_drag;
    let lc = l_km * cos_bank;
    let ls = l_km * sin_bank;
    V3::new(
        lc.mul_add(n_up.x, ls.mul_add(n_side.x, -d_km * vhat.x)),
        lc.mul_add(n_up.y, ls.mul_add(n_side.y, -d_km * vhat.y)),
        lc.mul_add(n_up.z, ls.mul_add(n_side.z, -d_km * vhat.z)),
    )
}

/// Sensed aerodynamic load in g: (q/beta) sqrt(1 + (L/D)^2) / g0.
#[inline(always)]
pub fn g_load(drag_accel_m_s2: F64v, lift_to_drag: F64v, g0_m_s2: f64) -> F64v {
    drag_accel_m_s2 * lift_to_drag.mul_add(lift_to_drag, F64v::ONE).sqrt() / F64v::splat(g0_m_s2)
}
