//! Lane-wise elementary functions for the hot path, where the arguments are finite and in
//! range by construction (an atmosphere's exponent, a Gauss-Markov decay): none of the NaN,
//! infinity and subnormal handling of the general library routines.
//!
//! `exp`: Cody & Waite's reduction x = n ln 2 + r, |r| <= ln 2 / 2, with ln 2 split in two
//! (fdlibm's e_exp.c constants), e^r by its Taylor series to r^13 (truncation below 1e-17
//! relative), 2^n assembled in the exponent bits. Within 2 ulp of the correctly rounded value
//! (kernel test `validation_fast_exp_matches_libm`). Arguments are clamped to [-708, 709]
//! (e^-708 = 3e-308, the smallest normal range; e^709 = 8e307).
//!
//! `inv_fifth_root`: x^(-1/5), for an adaptive step controller's err^(-1/5). The first guess
//! reads the bits of x as its logarithm (bits / 2^52 - 1023 ~ log2 x, within 0.09 of it):
//! bits(y) = 1.2 x 1023 x 2^52 - bits(x) / 5, worked in units of 2^12 so that the integers
//! are exact in f64 (guess within 7.4 %); three Newton steps on y^-5 = x,
//! y <- y (6 - x y^5) / 5 (no division, error about 3 e^2 each: 1.8 %, 9e-4, 2.6e-6).
//! Within 1e-5 relative for every positive normal x (kernel test
//! `validation_inv_fifth_root_matches_powf`), where a general power costs a logarithm, an
//! exponential and their special cases.

use crate::F64v;

#[cfg(not(aerocap_lanes8))]
type I64v = wide::i64x4;
#[cfg(aerocap_lanes8)]
type I64v = wide::i64x8;
#[cfg(not(aerocap_lanes8))]
type U64v = wide::u64x4;
#[cfg(aerocap_lanes8)]
type U64v = wide::u64x8;

const LN2_HI: f64 = 0.693_145_751_953_125;
const LN2_LO: f64 = 1.428_606_820_309_417_3e-6;
/// 1/k! for k = 13 down to 2, then the 1 and 1 of 1 + r.
const TAYLOR: [f64; 14] = [
    1.0 / 6_227_020_800.0,
    1.0 / 479_001_600.0,
    1.0 / 39_916_800.0,
    1.0 / 3_628_800.0,
    1.0 / 362_880.0,
    1.0 / 40_320.0,
    1.0 / 5_040.0,
    1.0 / 720.0,
    1.0 / 120.0,
    1.0 / 24.0,
    1.0 / 6.0,
    0.5,
    1.0,
    1.0,
];

/// e^x of every lane (finite x; clamped to [-708, 709]).
#[inline(always)]
pub fn exp(x: F64v) -> F64v {
    let x = x.fast_max(F64v::splat(-708.0)).fast_min(F64v::splat(709.0));
    let n = (x * F64v::splat(std::f64::consts::LOG2_E)).round_ties_even();
    let r = n.mul_neg_add(F64v::splat(LN2_HI), x);
    let r = n.mul_neg_add(F64v::splat(LN2_LO), r);
    let mut p = F64v::splat(TAYLOR[0]);
    for c in &TAYLOR[1..] {
        p = p.mul_add(r, F64v::splat(*c));
    }
    // 2^n: n + 1023 in the low bits of 2^52 + n + 1023, shifted into the exponent field.
    let biased = n + F64v::splat(1023.0 + 4_503_599_627_370_496.0);
    let bits: I64v = wide::bytemuck::cast(biased);
    let two_n: F64v = wide::bytemuck::cast(bits << 52);
    p * two_n
}

/// 2^52: a float in [2^52, 2^53) holds an integer n < 2^52 exactly in its low bits.
const TWO_52: f64 = 4_503_599_627_370_496.0;

/// x^(-1/5) of every lane (positive normal x; within 1e-5 relative, see the module docs).
#[inline(always)]
pub fn inv_fifth_root(x: F64v) -> F64v {
    let two52 = F64v::splat(TWO_52);
    let two52_bits: U64v = wide::bytemuck::cast(two52);
    // bits(x) / 2^12 as an exact float (< 2^52).
    let xb: U64v = wide::bytemuck::cast(x);
    let xd: F64v = wide::bytemuck::cast((xb >> 12) | two52_bits);
    let xd = xd - two52;
    // The same for the guess: 1.2 x 1023 x 2^40 - bits(x) / (5 x 2^12), back to bits.
    let yd = F64v::splat(1.2 * 1023.0 * 1_099_511_627_776.0) - xd * F64v::splat(0.2);
    let yb: U64v = wide::bytemuck::cast(yd + two52);
    let mut y: F64v = wide::bytemuck::cast((yb ^ two52_bits) << 12);
    let (six, fifth) = (F64v::splat(6.0), F64v::splat(0.2));
    for _ in 0..3 {
        let y2 = y * y;
        let y5 = y2 * y2 * y;
        y = y * (x * y5 - six) * (-fifth);
    }
    y
}
