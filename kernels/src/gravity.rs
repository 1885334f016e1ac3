//! Point-mass + J2 gravity (inertial acceleration, km/s^2).
//!
//! a = -mu/r^2 [ i_r + 1.5 J2 (R/r)^2 ((1 - 5 s^2) i_r + 2 s k ) ],  s = z/r = sin(latitude),
//! the standard zonal form (Vallado, Fundamentals of Astrodynamics, eq. 8-29), which is
//! -grad U with U = -mu/r [1 - J2 (R/r)^2 (3 s^2 - 1)/2]. The thesis eq. 2.9-2.13 has the same
//! structure; its pole vector was garbled in extraction (READING.md).

use crate::planet::Planet;
use crate::vec3::V3;
use crate::F64v;

/// Gravity acceleration at inertial position `r` (km), given `inv_r = 1/|r|`.
#[inline(always)]
pub fn acceleration(p: &Planet, r: V3, inv_r: F64v) -> V3 {
    let inv_r2 = inv_r * inv_r;
    let mu_r3 = F64v::splat(p.mu_km3_s2) * inv_r2 * inv_r;
    let s = r.z * inv_r;
    let s2 = s * s;
    // f = 1.5 J2 (R/r)^2
    let f = F64v::splat(1.5 * p.j2 * p.radius_km * p.radius_km) * inv_r2;
    let five_s2 = F64v::splat(5.0) * s2;
    let kxy = -mu_r3 * f.mul_add(F64v::ONE - five_s2, F64v::ONE);
    let kz = -mu_r3 * f.mul_add(F64v::splat(3.0) - five_s2, F64v::ONE);
    V3::new(r.x * kxy, r.y * kxy, r.z * kz)
}

/// Gravity potential U (km^2/s^2, negative, a = -grad U). Used by the invariants
/// (energy, Jacobi integral) and the gradient check.
pub fn potential(p: &Planet, r: [f64; 3]) -> f64 {
    let rn = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
    let s = r[2] / rn;
    let rr = p.radius_km / rn;
    -p.mu_km3_s2 / rn * (1.0 - p.j2 * rr * rr * 0.5 * (3.0 * s * s - 1.0))
}

/// Scalar convenience wrapper (lane 0 of a splatted call).
pub fn acceleration_scalar(p: &Planet, r: [f64; 3]) -> [f64; 3] {
    let rv = V3::splat(r);
    let inv_r = F64v::ONE / rv.norm();
    acceleration(p, rv, inv_r).lane(0)
}
