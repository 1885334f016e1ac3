//! Event location inside a step: crash (altitude 0) and atmospheric exit (climbing through
//! the interface). The event time is found per lane by the Illinois variant of regula falsi
//! on tau in (0, h], re-integrating the step from its start with the step's own kernel (RK4,
//! or the Dormand-Prince 5(4) solution of the adaptive truth), so the event state carries
//! the integrator's full accuracy (not an interpolation).
//!
//! A lane stops iterating as soon as it converges, and a converged lane is never touched
//! again, so its event time depends on its own values only (lane invariance).

use aerocap_kernels::{DensityModel, Dynamics, F64v, State};

/// Altitude tolerance at the event, km (1 cm; far below any reported digit).
pub const EVENT_ALTITUDE_TOL_KM: f64 = 1e-5;
/// Bracket width at which iteration stops regardless, s.
pub const EVENT_TIME_TOL_S: f64 = 1e-9;
/// Iteration cap (Illinois converges superlinearly; 4-8 iterations are typical).
pub const EVENT_MAX_ITER: usize = 60;

#[inline(always)]
fn altitude(dy: &Dynamics<'_, impl DensityModel>, s: &State) -> F64v {
    s.r.norm() - F64v::splat(dy.planet.radius_km)
}

/// For lanes in `mask`, find tau in (0, h] where altitude = `target_km`, given the step start
/// `y0` (altitude g0 + target) and the full-step end (g1 + target), with g0, g1 of opposite
/// sign (or g1 = 0). `step(tau)` integrates every lane from `y0` over its own tau. Returns
/// the event state and tau; lanes outside `mask` are unspecified. Also returns the number
/// of re-integrations spent.
#[allow(clippy::too_many_arguments)]
pub fn locate<A: DensityModel>(
    dy: &Dynamics<'_, A>,
    y0: &State,
    h: F64v,
    target_km: F64v,
    g0: F64v,
    g1: F64v,
    mask: F64v,
    step: impl Fn(F64v) -> State,
) -> (State, F64v, u64) {
    let (mut a, mut ga) = (F64v::ZERO, g0);
    let (mut b, mut gb) = (h, g1);
    let mut tau = h;
    let mut y_ev = *y0;
    let tol_alt = F64v::splat(EVENT_ALTITUDE_TOL_KM);
    let tol_t = F64v::splat(EVENT_TIME_TOL_S);
    // A lane whose full step lands on the target already is done.
    let mut done = !mask | gb.abs().simd_lt(tol_alt);
    let mut evals = 0;
    if (done & mask).any() {
        y_ev = State::select(done & mask, &step(h), &y_ev);
        evals += 1;
    }
    for _ in 0..EVENT_MAX_ITER {
        if done.all() {
            break;
        }
        let denom = gb - ga;
        let secant = b - gb * (b - a) / denom;
        let mid = (a + b) * F64v::HALF;
        let ok = denom.simd_ne(F64v::ZERO) & secant.is_finite();
        let c = ok.select(secant, mid);
        let c = done.select(tau, c);
        let yc = step(c);
        evals += 1;
        let gc = altitude(dy, &yc) - target_km;
        let upd = !done;
        tau = upd.select(c, tau);
        y_ev = State::select(upd, &yc, &y_ev);
        let conv = upd & (gc.abs().simd_lt(tol_alt) | (b - a).abs().simd_lt(tol_t));
        // Illinois update of the bracket, for lanes still iterating.
        let go = upd & !conv;
        let flip = (gc * gb).simd_lt(F64v::ZERO);
        let na = flip.select(b, a);
        let nga = flip.select(gb, ga * F64v::HALF);
        a = go.select(na, a);
        ga = go.select(nga, ga);
        b = go.select(c, b);
        gb = go.select(gc, gb);
        done |= conv;
    }
    (y_ev, tau, evals)
}
