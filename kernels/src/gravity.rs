//! Zonal gravity: point mass + J2, J3, J4 (inertial acceleration, km/s^2).
//!
//! U = -mu/r [1 - sum_n Jn (R/r)^n Pn(s)],  s = z/r = sin(latitude), a = -grad U.
//! With grad s = (k - s i_r)/r each zonal term gives
//!   a_n = mu/r^2 Jn (R/r)^n [((n+1) Pn + s Pn') i_r - Pn' k]
//! (the standard zonal form, Vallado, Fundamentals of Astrodynamics, eq. 8-29 for J2, the
//! same derivation for J3 and J4). J2 alone reads
//!   a = -mu/r^2 [ i_r + 1.5 J2 (R/r)^2 ((1 - 5 s^2) i_r + 2 s k ) ],
//! the thesis eq. 2.9-2.13 (its pole vector was garbled in extraction). J3 and J4 are added
//! only when non-zero, so a J2-only planet flies the J2 bits.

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
    let a = V3::new(r.x * kxy, r.y * kxy, r.z * kz);
    if p.j3 == 0.0 && p.j4 == 0.0 {
        return a;
    }
    a + higher_zonals(p, r, inv_r, s, s2)
}

/// The J3 and J4 terms: radial coefficient c_r = sum Jn (R/r)^n ((n+1) Pn + s Pn') and
/// polar coefficient c_k = sum Jn (R/r)^n Pn', a = mu/r^2 (c_r i_r - c_k k).
#[inline(always)]
fn higher_zonals(p: &Planet, r: V3, inv_r: F64v, s: F64v, s2: F64v) -> V3 {
    let q = F64v::splat(p.radius_km) * inv_r;
    let q3 = q * q * q;
    let q4 = q3 * q;
    // P3 = (5 s^3 - 3 s)/2, P3' = (15 s^2 - 3)/2; 4 P3 + s P3' = (35 s^3 - 15 s)/2.
    let p3d = F64v::splat(7.5).mul_add(s2, F64v::splat(-1.5));
    let r3 = s * F64v::splat(17.5).mul_add(s2, F64v::splat(-7.5));
    // P4 = (35 s^4 - 30 s^2 + 3)/8, P4' = (35 s^3 - 15 s)/2;
    // 5 P4 + s P4' = (315 s^4 - 210 s^2 + 15)/8.
    let p4d = s * F64v::splat(17.5).mul_add(s2, F64v::splat(-7.5));
    let r4 = F64v::splat(315.0 / 8.0)
        .mul_add(s2, F64v::splat(-210.0 / 8.0))
        .mul_add(s2, F64v::splat(15.0 / 8.0));
    let (j3, j4) = (F64v::splat(p.j3) * q3, F64v::splat(p.j4) * q4);
    let c_r = j3.mul_add(r3, j4 * r4);
    let c_k = j3.mul_add(p3d, j4 * p4d);
    let mu_r2 = F64v::splat(p.mu_km3_s2) * inv_r * inv_r;
    let radial = mu_r2 * c_r * inv_r;
    V3::new(r.x * radial, r.y * radial, r.z * radial - mu_r2 * c_k)
}

/// Gravity potential U (km^2/s^2, negative, a = -grad U). Used by the invariants
/// (energy, Jacobi integral) and the gradient check.
pub fn potential(p: &Planet, r: [f64; 3]) -> f64 {
    let rn = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
    let s = r[2] / rn;
    let rr = p.radius_km / rn;
    let p2 = 0.5 * (3.0 * s * s - 1.0);
    let p3 = 0.5 * (5.0 * s * s * s - 3.0 * s);
    let p4 = (35.0 * s.powi(4) - 30.0 * s * s + 3.0) / 8.0;
    let zonal = p.j2 * rr.powi(2) * p2 + p.j3 * rr.powi(3) * p3 + p.j4 * rr.powi(4) * p4;
    -p.mu_km3_s2 / rn * (1.0 - zonal)
}

/// Scalar convenience wrapper (lane 0 of a splatted call).
pub fn acceleration_scalar(p: &Planet, r: [f64; 3]) -> [f64; 3] {
    let rv = V3::splat(r);
    let inv_r = F64v::ONE / rv.norm();
    acceleration(p, rv, inv_r).lane(0)
}
