//! Vacuum coast to the first apoapsis under the planet's zonal gravity (J2, J3, J4).
//!
//! Above the interface only gravity acts, but the zonals act for the half orbit to
//! apoapsis: the two-body apoapsis of the exit state is off by kilometres (about 12 km near
//! a 500 km Mars target, tens of km on high orbits). Method, per lane and always the same
//! work (lanes never mix, no masking):
//! 1. `COAST_STEPS` RK4 steps of gravity only over the osculating orbit's eccentric anomaly
//!    E, from the start's E0 to pi, each lasting its Kepler time dt = (dE - e d(sin E)) / n.
//!    The E grid is uniform in w = asinh(k E), k = sqrt(e / (2 (1 - e))): with
//!    1 - e cos E ~ (1 - e) + e E^2 / 2 that makes every step about the same fraction of the
//!    local dynamical time r^1.5 / sqrt(mu) (the Sundman variable), from near-circular
//!    orbits (w ~ k E: uniform in E) to near-parabolic ones (steps short near periapsis).
//! 2. `REFINE_ITERATIONS` Newton steps on rdot = r.v = 0: dt = -(r.v) / (v.v + r.a), each
//!    flown as one RK4 step, which lands on the zonal field's apoapsis (r.v = 0, r maximal).
//!
//! Frame and units as the crate: inertial km, km/s, s. Accuracy against an independent
//! integration: see the validation test `validation_coast_*`.

use crate::gravity;
use crate::planet::Planet;
use crate::vec3::V3;
use crate::F64v;

/// Steps over the half orbit (about 20 s each on a 500 km Mars capture orbit).
pub const COAST_STEPS: usize = 64;
/// Newton steps on r.v = 0 (quadratic convergence; the first step is tens of seconds).
pub const REFINE_ITERATIONS: usize = 3;

/// Where the coast ends.
#[derive(Clone, Copy, Debug)]
pub struct Apoapsis {
    /// Radius of the first apoapsis, km (+inf for a non-elliptic start).
    pub radius_km: F64v,
    /// Coast time from the start state, s (NaN for a non-elliptic start).
    pub dt_s: F64v,
    /// State at apoapsis (the start state for a non-elliptic lane).
    pub r: V3,
    pub v: V3,
}

#[inline(always)]
fn rk4(p: &Planet, r: V3, v: V3, h: F64v) -> (V3, V3) {
    let acc = |x: V3| gravity::acceleration(p, x, F64v::ONE / x.norm());
    let half = h * F64v::HALF;
    let a1 = acc(r);
    let (r2, v2) = (r.add_scaled(v, half), v.add_scaled(a1, half));
    let a2 = acc(r2);
    let (r3, v3) = (r.add_scaled(v2, half), v.add_scaled(a2, half));
    let a3 = acc(r3);
    let (r4, v4) = (r.add_scaled(v3, h), v.add_scaled(a3, h));
    let a4 = acc(r4);
    let sixth = h * F64v::splat(1.0 / 6.0);
    let two = F64v::splat(2.0);
    let comb = |a: V3, b: V3, c: V3, d: V3| {
        V3::new(
            two.mul_add(b.x + c.x, a.x + d.x),
            two.mul_add(b.y + c.y, a.y + d.y),
            two.mul_add(b.z + c.z, a.z + d.z),
        )
    };
    (
        r.add_scaled(comb(v, v2, v3, v4), sixth),
        v.add_scaled(comb(a1, a2, a3, a4), sixth),
    )
}

/// Coast every lane from (r0, v0) to its first apoapsis.
pub fn to_apoapsis(p: &Planet, r0: V3, v0: V3) -> Apoapsis {
    let mu = F64v::splat(p.mu_km3_s2);
    let rn = r0.norm();
    let energy = F64v::HALF * v0.norm2() - mu / rn;
    let elliptic = energy.simd_lt(F64v::ZERO);
    // Non-elliptic lanes fly a harmless unit orbit; their result is replaced below.
    let a = elliptic.select(-mu / (F64v::splat(2.0) * energy), rn);
    let n = (mu / (a * a * a)).sqrt();
    let e_cos = F64v::ONE - rn / a;
    let e_sin = r0.dot(v0) / (mu * a).sqrt();
    let ecc = e_cos.mul_add(e_cos, e_sin * e_sin).sqrt();
    let e0 = F64v::new(std::array::from_fn(|i| {
        e_sin.to_array()[i].atan2(e_cos.to_array()[i])
    }));
    let ecc_c = ecc.min(F64v::splat(1.0 - 1e-12));
    let k = (ecc_c / (F64v::splat(2.0) * (F64v::ONE - ecc_c)))
        .sqrt()
        .max(F64v::splat(1e-6));
    let asinh = |x: F64v| (x + x.mul_add(x, F64v::ONE).sqrt()).ln();
    let w0 = asinh(k * e0);
    let dw =
        (asinh(k * F64v::splat(std::f64::consts::PI)) - w0) * F64v::splat(1.0 / COAST_STEPS as f64);
    let (mut r, mut v, mut t) = (r0, v0, F64v::ZERO);
    let (mut e_a, mut sin_a) = (e0, e0.sin());
    for step in 1..=COAST_STEPS {
        let e_b = if step == COAST_STEPS {
            F64v::splat(std::f64::consts::PI)
        } else {
            dw.mul_add(F64v::splat(step as f64), w0).sinh() / k
        };
        let sin_b = e_b.sin();
        let h = ((e_b - e_a) - ecc * (sin_b - sin_a)) / n;
        (r, v) = rk4(p, r, v, h);
        t += h;
        (e_a, sin_a) = (e_b, sin_b);
    }
    for _ in 0..REFINE_ITERATIONS {
        let acc = gravity::acceleration(p, r, F64v::ONE / r.norm());
        let h = -r.dot(v) / (v.norm2() + r.dot(acc));
        (r, v) = rk4(p, r, v, h);
        t += h;
    }
    Apoapsis {
        radius_km: elliptic.select(r.norm(), F64v::splat(f64::INFINITY)),
        dt_s: elliptic.select(t, F64v::splat(f64::NAN)),
        r: V3::select(elliptic, r, r0),
        v: V3::select(elliptic, v, v0),
    }
}
