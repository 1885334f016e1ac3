//! One attempted step of every slot (fixed RK4 or Dormand-Prince 5(4)) and the exit orbit.

use super::lanes::Lanes;
use super::table::{Adaptive, PredictorSettings};
use aerocap_kernels::actuator::{moving, slew, BankLimits, BankState};
use aerocap_kernels::{rk4, rk45, DensityModel, Dynamics, F64v, State, V3};

/// One attempted step of every slot.
pub(super) struct Advanced {
    pub(super) y: State,
    pub(super) t: F64v,
    /// Lanes whose step is accepted (always all, fixed step).
    pub(super) accepted: F64v,
}

/// The bank each slot flies over its step (profile, actuator) and one step: fixed RK4, or a
/// Dormand-Prince 5(4) attempt that may be rejected (then the slot's state and actuator stay,
/// and its next step is shorter).
pub(super) fn advance<A: DensityModel>(
    dy: &Dynamics<'_, A>,
    settings: &PredictorSettings,
    limits: BankLimits,
    v: &mut Lanes,
    active: F64v,
    radius_km: F64v,
) -> Advanced {
    let ideal = limits.is_ideal();
    let mut h = match settings.adaptive {
        None => settings
            .tiers
            .step_s(v.y.r.norm() - radius_km, settings.step_s),
        Some(a) => v.h.min(F64v::splat(a.max_step_s)),
    };
    let before = v.t.simd_lt(v.switch);
    let target = before.select(v.first, v.second);
    if !ideal {
        let moving = moving(v.act, target);
        h = moving.select(h.min(F64v::splat(settings.actuator_step_s)), h);
    }
    // A step that would cross the profile switch ends on it.
    let to_switch = v.switch - v.t;
    let cut = to_switch.simd_gt(F64v::ZERO) & to_switch.simd_lt(h);
    let h = cut.select(to_switch, h);
    let mut act1 = v.act;
    if ideal {
        v.p.cos_bank = before.select(v.first_cs.0, v.second_cs.0);
        v.p.sin_bank = before.select(v.first_cs.1, v.second_cs.1);
    } else {
        let (act, mid) = slew(v.act, target, v.via, h, limits);
        act1 = act;
        let (s, c) = mid.sin_cos();
        v.p.cos_bank = c;
        v.p.sin_bank = s;
    }
    let t1 = cut.select(v.switch, v.t + h);
    let (y1, accepted) = match settings.adaptive {
        None => (
            rk4::step(dy, &v.y, &v.p, h),
            F64v::splat(f64::from_bits(u64::MAX)),
        ),
        Some(a) => dormand_prince(dy, v, active, cut, h, a),
    };
    v.act = BankState {
        bank_rad: (accepted & active).select(act1.bank_rad, v.act.bank_rad),
        rate_rad_s: (accepted & active).select(act1.rate_rad_s, v.act.rate_rad_s),
    };
    Advanced {
        y: y1,
        t: t1,
        accepted,
    }
}

/// One Dormand-Prince 5(4) attempt of every slot: the fifth-order state and the accepted
/// lanes; the next step size and the first stage for the next attempt are stored in `v`.
fn dormand_prince<A: DensityModel>(
    dy: &Dynamics<'_, A>,
    v: &mut Lanes,
    active: F64v,
    cut: F64v,
    h: F64v,
    a: Adaptive,
) -> (State, F64v) {
    // The stored first stage where it is the derivative this step would compute
    // (same state, same bank bits): the same result, one evaluation fewer.
    let reuse = v.k_valid & v.p.cos_bank.simd_eq(v.k_cos) & v.p.sin_bank.simd_eq(v.k_sin);
    let k1 = if (active & !reuse).any() {
        State::select(reuse, &v.k, &dy.derivative(&v.y, &v.p))
    } else {
        v.k
    };
    let (y5, er, ev, k7) = rk45::step(dy, &v.y, &k1, &v.p, h);
    let (ok, next) = rk45::control(h, er, ev, a.tolerance());
    // After an accepted cut step the next one starts from the step size the control
    // wanted before the cut.
    let grown = (cut & ok).select(v.h.max(next), next);
    v.h = active.select(grown, v.h);
    v.k = State::select(ok, &k7, &k1);
    v.k_cos = v.p.cos_bank;
    v.k_sin = v.p.sin_bank;
    v.k_valid = active;
    (y5, ok)
}

/// Two-body apoapsis and periapsis altitudes and the unit orbit normal of the states (r, v):
/// a = -mu / 2E, e^2 = 1 - h^2 / (mu a), ra = a (1 + e); hyperbolic: ra = +inf.
pub(super) fn exit_orbit(r: V3, v: V3, mu: F64v, radius: F64v) -> (F64v, F64v, V3) {
    let energy = F64v::HALF * v.norm2() - mu / r.norm();
    let hv = r.cross(v);
    let hh = hv.norm2();
    let a = -mu / (F64v::splat(2.0) * energy);
    let e = (F64v::ONE - hh / (mu * a)).max(F64v::ZERO).sqrt();
    let ra = a * (F64v::ONE + e) - radius;
    let hyperbolic = energy.simd_ge(F64v::ZERO);
    let ra = hyperbolic.select(F64v::splat(f64::INFINITY), ra);
    // rp = h^2 / (mu (1 + e)) holds for every conic.
    let rp = hh / (mu * (F64v::ONE + e)) - radius;
    let n = hv.scale(F64v::ONE / hh.sqrt().max(F64v::splat(1e-300)));
    (ra, rp, n)
}
