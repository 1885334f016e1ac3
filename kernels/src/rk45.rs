//! Dormand-Prince 5(4) step with an embedded error estimate and a per-lane step size
//! (Dormand & Prince, "A family of embedded Runge-Kutta formulae", J. Comp. Appl. Math. 6,
//! 1980; the coefficients of Hairer, Norsett & Wanner, Solving ODEs I, table 5.2). The
//! predictor uses it to take long steps where the flight is slow to change (thin air, a
//! skim) and short ones through the pull-up, each lane on its own step sequence.
//!
//! The step is local extrapolation: it advances with the fifth-order solution; the
//! difference to the embedded fourth-order one estimates the local error. The equations of
//! motion are autonomous (the atmosphere co-rotates with the inertial-frame state), so the
//! stage times c_i are not needed.

use crate::atmosphere::DensityModel;
use crate::eom::{Derivative, Diagnostics, Dynamics, LaneParams, State};
use crate::fastmath;
use crate::vec3::V3;
use crate::F64v;

/// Step-size control: the standard safety factor and growth limits (Hairer, Norsett &
/// Wanner, Solving ODEs I, II.4).
const SAFETY: f64 = 0.9;
const GROW_MAX: f64 = 4.0;
const SHRINK_MIN: f64 = 0.2;
/// Smallest adaptive step, s: a step this short is accepted whatever its error.
pub const MIN_STEP_S: f64 = 1e-3;

/// The error allowed per step: the largest position (km) and velocity (km/s) component.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    pub position_km: f64,
    pub velocity_km_s: f64,
}

/// Whether each lane's step of length `h` with error estimates `er` (km), `ev` (km/s) is
/// accepted, and the step the control proposes next:
/// h_next = h * clamp(0.9 err^(-1/5), 0.2, 4), err = max(er / tol_r, ev / tol_v), with a
/// finite guard for err = 0. The root within 1e-5 by Newton steps (a general power was 3 %
/// of the FNPAG Monte Carlo's instructions): the same step sequence in practice, bit for
/// bit the same each run.
#[inline(always)]
pub fn control(h: F64v, er: F64v, ev: F64v, tol: Tolerance) -> (F64v, F64v) {
    let err = (er / F64v::splat(tol.position_km)).max(ev / F64v::splat(tol.velocity_km_s));
    let ok = err.simd_le(F64v::ONE) | h.simd_le(F64v::splat(MIN_STEP_S));
    let fac = (F64v::splat(SAFETY) * fastmath::inv_fifth_root(err.max(F64v::splat(1e-12))))
        .max(F64v::splat(SHRINK_MIN))
        .min(F64v::splat(GROW_MAX));
    (ok, (h * fac).max(F64v::splat(MIN_STEP_S)))
}

const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
// Fifth-order weights (also the seventh stage's row: FSAL).
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
// Fifth minus fourth order weights (the error estimate).
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

/// `y + h sum(w_i k_i)` for the listed stages.
#[inline(always)]
fn combine(y: &State, h: F64v, terms: &[(f64, &Derivative)]) -> State {
    let mut r = y.r;
    let mut v = y.v;
    let mut q = y.heat_load_j_cm2;
    let mut t = y.time_s;
    for (w, k) in terms {
        let hw = h * F64v::splat(*w);
        r = r.add_scaled(k.r, hw);
        v = v.add_scaled(k.v, hw);
        q = k.heat_load_j_cm2.mul_add(hw, q);
        t = k.time_s.mul_add(hw, t);
    }
    State {
        r,
        v,
        heat_load_j_cm2: q,
        time_s: t,
    }
}

/// The stages k2..k6 of one step (k1 is the caller's).
pub type Stages = [Derivative; 5];

/// The fifth-order solution of one step and the stages k2..k6 it was built from.
#[inline(always)]
pub fn solution<A: DensityModel>(
    dy: &Dynamics<'_, A>,
    y: &State,
    k1: &Derivative,
    p: &LaneParams,
    h: F64v,
) -> (State, Stages) {
    solution_staged(dy, y, k1, |_| *p, h)
}

/// Stage times of k2..k6 as fractions of the step (k7 is at its end, as k6).
pub const STAGE_FRACTIONS: [f64; 5] = [1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0];

/// [`solution`] with the parameters of each stage k2..k6 (`params(i)`, at the fraction
/// `STAGE_FRACTIONS[i]` of the step): a bank that slews within the step is flown at each
/// stage's time (the equations are autonomous in everything else).
#[inline(always)]
pub fn solution_staged<A: DensityModel>(
    dy: &Dynamics<'_, A>,
    y: &State,
    k1: &Derivative,
    params: impl Fn(usize) -> LaneParams,
    h: F64v,
) -> (State, Stages) {
    let k2 = dy.derivative(&combine(y, h, &[(A21, k1)]), &params(0));
    let k3 = dy.derivative(&combine(y, h, &[(A31, k1), (A32, &k2)]), &params(1));
    let k4 = dy.derivative(
        &combine(y, h, &[(A41, k1), (A42, &k2), (A43, &k3)]),
        &params(2),
    );
    let k5 = dy.derivative(
        &combine(y, h, &[(A51, k1), (A52, &k2), (A53, &k3), (A54, &k4)]),
        &params(3),
    );
    let k6 = dy.derivative(
        &combine(
            y,
            h,
            &[(A61, k1), (A62, &k2), (A63, &k3), (A64, &k4), (A65, &k5)],
        ),
        &params(4),
    );
    let y5 = combine(
        y,
        h,
        &[(B1, k1), (B3, &k3), (B4, &k4), (B5, &k5), (B6, &k6)],
    );
    (y5, [k2, k3, k4, k5, k6])
}

/// The fifth-order state only (five evaluations; event location re-integrates with it).
#[inline(always)]
pub fn step_solution<A: DensityModel>(
    dy: &Dynamics<'_, A>,
    y: &State,
    k1: &Derivative,
    p: &LaneParams,
    h: F64v,
) -> State {
    solution(dy, y, k1, p, h).0
}

/// The local error estimate (fifth minus fourth order) of a step from its stages and `k7`,
/// the derivative at the fifth-order state: the whole error state.
#[inline(always)]
pub fn error(h: F64v, k1: &Derivative, stages: &Stages, k7: &Derivative) -> State {
    let [_, k3, k4, k5, k6] = stages;
    let zero = State {
        r: V3::splat([0.0; 3]),
        v: V3::splat([0.0; 3]),
        heat_load_j_cm2: F64v::ZERO,
        time_s: F64v::ZERO,
    };
    combine(
        &zero,
        h,
        &[(E1, k1), (E3, k3), (E4, k4), (E5, k5), (E6, k6), (E7, k7)],
    )
}

/// The largest component of a position or velocity error.
#[inline(always)]
pub fn max_abs(a: V3) -> F64v {
    a.x.abs().max(a.y.abs()).max(a.z.abs())
}

/// One step of every lane with its own `h`. `k1` is the derivative at `y` (pass the last
/// accepted step's `k7` to skip an evaluation). Returns the fifth-order state, the error
/// estimate of position (km) and velocity (km/s) as the largest component, and `k7`, the
/// derivative at the new state.
#[inline(always)]
pub fn step<A: DensityModel>(
    dy: &Dynamics<'_, A>,
    y: &State,
    k1: &Derivative,
    p: &LaneParams,
    h: F64v,
) -> (State, F64v, F64v, Derivative) {
    step_staged(dy, y, k1, |_| *p, h)
}

/// [`step`] with the parameters of each stage k2..k6 as in [`solution_staged`]; k7 flies
/// the last stage's (the step's end).
#[inline(always)]
pub fn step_staged<A: DensityModel>(
    dy: &Dynamics<'_, A>,
    y: &State,
    k1: &Derivative,
    params: impl Fn(usize) -> LaneParams,
    h: F64v,
) -> (State, F64v, F64v, Derivative) {
    let (y5, stages) = solution_staged(dy, y, k1, &params, h);
    let k7 = dy.derivative(&y5, &params(4));
    let e = error(h, k1, &stages, &k7);
    (y5, max_abs(e.r), max_abs(e.v), k7)
}

/// One attempt of the adaptive truth: its fifth-order state and error estimate, with the
/// flight quantities at both ends (from k1 and k7, free) and k1 for event location.
pub struct TruthStep {
    pub y: State,
    pub error: State,
    pub k1: Derivative,
    pub start: Diagnostics,
    pub end: Diagnostics,
}

/// Seven evaluations: k1 and k7 with their diagnostics, the five stages between.
#[inline(always)]
pub fn step_with_diagnostics<A: DensityModel>(
    dy: &Dynamics<'_, A>,
    y: &State,
    p: &LaneParams,
    h: F64v,
) -> TruthStep {
    let (k1, start) = dy.derivative_with_diagnostics(y, p);
    let (y5, stages) = solution(dy, y, &k1, p, h);
    let (k7, end) = dy.derivative_with_diagnostics(&y5, p);
    let error = error(h, &k1, &stages, &k7);
    TruthStep {
        y: y5,
        error,
        k1,
        start,
        end,
    }
}
