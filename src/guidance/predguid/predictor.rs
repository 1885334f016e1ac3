//! The predictor (thesis 3.3.10-3.3.11, figures 3.11-3.12): fly each asking lane's current
//! state forward at a constant bank with the guidance's own model (nominal atmosphere x the
//! estimated density bias, estimated L/D, nominal ballistic coefficient), RK4 at
//! `predictor_step_s`, with the same SIMD kernels as the truth, masked per lane, until:
//! - atmospheric exit (climbing above the interface): apoapsis of the two-body orbit there
//!   (+inf if hyperbolic); no event refinement is needed since that orbit is constant in
//!   vacuum, whichever post-exit state it is read from;
//! - capture, apoapsis -inf: altitude 0, or inertial energy below -mu / r_interface (then the
//!   vehicle can never climb back to the interface: drag only removes energy), or the
//!   prediction outlasts `predictor_max_time_s`.
//! A lane's result depends on its own inputs only.

use aerocap_kernels::{f64x4, rk4, DensityModel, Dynamics, LaneParams, State, LANES};

/// Result per lane: apoapsis altitude (km) and RK4 steps used.
pub struct Prediction {
    pub apoapsis_altitude_km: [f64; LANES],
    pub steps: [u64; LANES],
    /// Group RK4 steps (each advances every lane).
    pub group_steps: u64,
}

pub fn predict<A: DensityModel>(
    dy: &Dynamics<'_, A>,
    y0: &State,
    p: &LaneParams,
    mask: f64x4,
    step_s: f64,
    max_time_s: f64,
) -> Prediction {
    let mu = f64x4::splat(dy.planet.mu_km3_s2);
    let radius = f64x4::splat(dy.planet.radius_km);
    let r_iface = dy.planet.radius_km + dy.atmosphere.interface_altitude_km();
    let e_floor = f64x4::splat(-dy.planet.mu_km3_s2 / r_iface);
    let iface = f64x4::splat(r_iface);
    let h = f64x4::splat(step_s);
    let mut y = *y0;
    let mut active = mask;
    let mut apo = f64x4::splat(f64::NEG_INFINITY);
    let mut steps = [0u64; LANES];
    let mut t = 0.0;
    let mut group_steps = 0;
    while active.any() {
        let y1 = rk4::step(dy, &y, p, h);
        group_steps += 1;
        t += step_s;
        for (i, s) in steps.iter_mut().enumerate() {
            if active.to_bitmask() & (1 << i) != 0 {
                *s += 1;
            }
        }
        let r = y1.r.norm();
        let v2 = y1.v.norm2();
        let rdot = y1.r.dot(y1.v);
        let energy = f64x4::HALF * v2 - mu / r;
        let exited = active & r.simd_ge(iface) & rdot.simd_gt(f64x4::ZERO);
        if exited.any() {
            // Two-body apoapsis: a = -mu / 2E, e^2 = 1 - h^2 / (mu a), ra = a (1 + e).
            let hh = y1.r.cross(y1.v).norm2();
            let a = -mu / (f64x4::splat(2.0) * energy);
            let e = (f64x4::ONE - hh / (mu * a)).max(f64x4::ZERO).sqrt();
            let ra = a * (f64x4::ONE + e) - radius;
            let hyperbolic = energy.simd_ge(f64x4::ZERO);
            let ra = hyperbolic.select(f64x4::splat(f64::INFINITY), ra);
            apo = exited.select(ra, apo);
        }
        let crashed = active & (r - radius).simd_le(f64x4::ZERO);
        let trapped = active & energy.simd_lt(e_floor);
        let done = exited | crashed | trapped;
        y = State::select(active, &y1, &y);
        active &= !done;
        if t >= max_time_s {
            break; // what is still active counts as captured (apo stays -inf)
        }
    }
    Prediction {
        apoapsis_altitude_km: apo.to_array(),
        steps,
        group_steps,
    }
}
