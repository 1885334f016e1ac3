//! How a Monte Carlo campaign spreads its cases over the scalar inputs
//! (`dispersions.sampling`): independent random draws, a scrambled Sobol sequence, or a Latin
//! hypercube. Each case's uniform in every input dimension is a function of (seed, case_id,
//! dimension) and, for the Latin hypercube, the campaign's case count: shards, resumes and
//! single cases reproduce the one-machine run.
//!
//! - Sobol: the point of index `case_id` of the Sobol sequence with Joe & Kuo's direction
//!   numbers (new-joe-kuo-6.21201, dimensions 2-10; dimension 1 is van der Corput's), each
//!   dimension nested-uniform (Owen) scrambled by Burley's hash (Burley 2020, "Practical
//!   hash-based Owen scrambling", JCGT 9(4)) keyed by the seed and the dimension, plus a
//!   uniform dither below its 2^-32 resolution from the case's own stream. Up to 2^32 cases.
//! - Latin hypercube: `(pi_d(case_id) + v) / N`, pi_d a permutation of 0..N keyed by the seed
//!   and the dimension (Kensler 2013, "Correlated multi-jittered sampling", Pixar technical
//!   memo 13-01: a hashed bijection with cycle walking), v uniform from the case's stream.

use crate::rng::CaseRng;
use crate::scenario::Sampling;

/// Input dimensions a campaign samples: the eight parameters of
/// `DispersionsCfg::parameters`, the density profile weight and the wind factor.
pub const SAMPLED_DIMENSIONS: usize = 10;
/// Dimension of the density profile weight and of the wind factor.
pub const DIM_PROFILE_WEIGHT: usize = 8;
pub const DIM_WIND_SCALE: usize = 9;
/// Most cases a Sobol or Latin-hypercube campaign can hold (32-bit indices).
pub const MAX_QUASI_RANDOM_CASES: u64 = 1 << 32;

/// Sobol and Latin-hypercube campaigns index cases in 32 bits.
pub fn check_cases(kind: Sampling, cases: u64, flag: &str) -> Result<(), super::CampaignError> {
    if kind == Sampling::Random || cases < MAX_QUASI_RANDOM_CASES {
        return Ok(());
    }
    Err(super::CampaignError::input(
        "cases",
        format!(
            "{flag} = {cases}: dispersions.sampling = \"{}\" holds at most {} cases (32-bit point indices); sample \"random\" beyond",
            if kind == Sampling::Sobol { "sobol" } else { "lhs" },
            MAX_QUASI_RANDOM_CASES - 1
        ),
    ))
}

/// Joe & Kuo's primitive polynomials and initial direction numbers for Sobol dimensions 2-10
/// (new-joe-kuo-6.21201): (degree s, coefficients a, m_1..m_s).
const JOE_KUO: [(u32, u32, [u32; 5]); SAMPLED_DIMENSIONS - 1] = [
    (1, 0, [1, 0, 0, 0, 0]),
    (2, 1, [1, 3, 0, 0, 0]),
    (3, 1, [1, 3, 1, 0, 0]),
    (3, 2, [1, 1, 1, 0, 0]),
    (4, 1, [1, 1, 3, 3, 0]),
    (4, 4, [1, 3, 5, 13, 0]),
    (5, 2, [1, 1, 5, 5, 17]),
    (5, 4, [1, 1, 5, 5, 5]),
    (5, 7, [1, 1, 7, 11, 19]),
];

/// The 32 direction numbers of each dimension (Bratley & Fox's recurrence).
fn directions() -> [[u32; 32]; SAMPLED_DIMENSIONS] {
    let mut v = [[0u32; 32]; SAMPLED_DIMENSIONS];
    for (k, vk) in v[0].iter_mut().enumerate() {
        *vk = 1 << (31 - k);
    }
    for (d, &(s, a, m)) in JOE_KUO.iter().enumerate() {
        let s = s as usize;
        let vd = &mut v[d + 1];
        for k in 0..s.min(32) {
            vd[k] = m[k] << (31 - k);
        }
        for k in s..32 {
            let mut x = vd[k - s] ^ (vd[k - s] >> s);
            for j in 1..s {
                if (a >> (s - 1 - j)) & 1 == 1 {
                    x ^= vd[k - j];
                }
            }
            vd[k] = x;
        }
    }
    v
}

/// The unscrambled Sobol point `index` in dimension `dim`, as 32 bits.
fn sobol_bits(v: &[[u32; 32]; SAMPLED_DIMENSIONS], index: u32, dim: usize) -> u32 {
    let mut x = 0u32;
    let mut i = index;
    let mut k = 0;
    while i != 0 {
        if i & 1 == 1 {
            x ^= v[dim][k];
        }
        i >>= 1;
        k += 1;
    }
    x
}

/// Burley's hash-based nested uniform scramble of a 32-bit fixed-point value.
fn owen_scramble(x: u32, key: u32) -> u32 {
    let mut y = x.reverse_bits();
    y = y.wrapping_add(key);
    y ^= y.wrapping_mul(0x6c50_b47c);
    y ^= y.wrapping_mul(0xb82f_1e52);
    y ^= y.wrapping_mul(0xc7af_e638);
    y ^= y.wrapping_mul(0x8d22_f6e6);
    y.reverse_bits()
}

/// Kensler's hashed permutation of 0..n (n >= 1): `i` -> its image, a bijection for each key.
fn permute(mut i: u32, n: u32, key: u32) -> u32 {
    let mut w = n - 1;
    w |= w >> 1;
    w |= w >> 2;
    w |= w >> 4;
    w |= w >> 8;
    w |= w >> 16;
    loop {
        i ^= key;
        i = i.wrapping_mul(0xe170_893d);
        i ^= key >> 16;
        i ^= (i & w) >> 4;
        i ^= key >> 8;
        i = i.wrapping_mul(0x0929_eb3f);
        i ^= key >> 23;
        i ^= (i & w) >> 1;
        i = i.wrapping_mul(1 | key >> 27);
        i = i.wrapping_mul(0x6935_fa69);
        i ^= (i & w) >> 11;
        i = i.wrapping_mul(0x74dc_b303);
        i ^= (i & w) >> 2;
        i = i.wrapping_mul(0x9e50_1cc3);
        i ^= (i & w) >> 2;
        i = i.wrapping_mul(0xc860_a3df);
        i &= w;
        i ^= i >> 5;
        if i < n {
            break;
        }
    }
    ((i as u64 + key as u64) % n as u64) as u32
}

/// A dimension's 32-bit key from the seed (one SplitMix64 stream per dimension).
fn key(seed: u64, dim: usize, salt: u64) -> u32 {
    (CaseRng::new(seed, salt, 0x5A4D_0000 + dim as u64).next_u64() >> 32) as u32
}

/// The sampler of one campaign.
#[derive(Debug, Clone)]
pub struct Sampler {
    kind: Sampling,
    seed: u64,
    cases: u64,
    /// Phi(-k) of the scenario's truncation at k sigmas.
    lower_tail: f64,
    directions: Option<Box<[[u32; 32]; SAMPLED_DIMENSIONS]>>,
}

impl Sampler {
    /// The sampler of a campaign of `cases` cases of `seed`, truncated normals cut at
    /// `truncation_sigmas`.
    pub fn new(kind: Sampling, seed: u64, cases: u64, truncation_sigmas: f64) -> Sampler {
        Sampler {
            kind,
            seed,
            cases,
            lower_tail: normal_lower_tail(truncation_sigmas),
            directions: (kind == Sampling::Sobol).then(|| Box::new(directions())),
        }
    }

    pub fn kind(&self) -> Sampling {
        self.kind
    }

    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The draw of `d` at the uniform `u` (its inverse CDF): normal sigma Phi^-1(u),
    /// truncated normal sigma Phi^-1(Phi(-k) + u (1 - 2 Phi(-k))), uniform
    /// half_width (2u - 1).
    pub fn quantile(&self, d: crate::scenario::Dist, u: f64) -> f64 {
        use crate::scenario::DistributionKind as K;
        match d.kind {
            K::None => 0.0,
            K::Normal => d.sigma * normal_quantile(u),
            K::TruncatedNormal => {
                let p = self.lower_tail + u * (1.0 - 2.0 * self.lower_tail);
                d.sigma * normal_quantile(p)
            }
            K::Uniform => d.half_width * (2.0 * u - 1.0),
        }
    }

    /// Case `case_id`'s uniform in (0, 1) for input dimension `dim`, None for random
    /// sampling (the input then draws from its own stream as before). `rng` is the input's
    /// stream (the dither and the jitter come from it).
    pub fn uniform(&self, case_id: u64, dim: usize, rng: &mut CaseRng) -> Option<f64> {
        const SCALE: f64 = 1.0 / 4_294_967_296.0;
        match self.kind {
            Sampling::Random => None,
            Sampling::Sobol => {
                let v = self.directions.as_ref()?;
                let x = sobol_bits(v, case_id as u32, dim);
                let y = owen_scramble(x, key(self.seed, dim, 1));
                Some((y as f64 + rng.uniform()) * SCALE)
            }
            Sampling::Lhs => {
                let n = self.cases.clamp(1, MAX_QUASI_RANDOM_CASES - 1) as u32;
                let stratum = permute(case_id as u32 % n, n, key(self.seed, dim, 2));
                Some((stratum as f64 + rng.uniform()) / n as f64)
            }
        }
    }
}

/// The standard normal quantile: Wichura's AS 241 (PPND16, Applied Statistics 37(3),
/// 1988), about 1e-16 relative; its coefficients as published.
#[allow(clippy::excessive_precision)]
pub fn normal_quantile(p: f64) -> f64 {
    const A: [f64; 8] = [
        3.387_132_872_796_366_608,
        1.331_416_678_917_843_774_5e2,
        1.971_590_950_306_551_442_7e3,
        1.373_169_376_550_946_112_5e4,
        4.592_195_393_154_987_145_7e4,
        6.726_577_092_700_870_085_3e4,
        3.343_057_558_358_812_810_5e4,
        2.509_080_928_730_122_672_7e3,
    ];
    const B: [f64; 8] = [
        1.0,
        4.231_333_070_160_091_125_2e1,
        6.871_870_074_920_579_083e2,
        5.394_196_021_424_751_107_7e3,
        2.121_379_430_158_659_586_7e4,
        3.930_789_580_009_271_061e4,
        2.872_908_573_572_194_267_4e4,
        5.226_495_278_852_854_561e3,
    ];
    const C: [f64; 8] = [
        1.423_437_110_749_683_577_34,
        4.630_337_846_156_545_295_9,
        5.769_497_221_460_691_405_5,
        3.647_848_324_763_204_605_04,
        1.270_458_252_452_368_382_58,
        2.417_807_251_774_506_117_7e-1,
        2.272_384_498_926_918_458_33e-2,
        7.745_450_142_783_414_076_4e-4,
    ];
    const D: [f64; 8] = [
        1.0,
        2.053_191_626_637_758_821_87,
        1.676_384_830_183_803_849_4,
        6.897_673_349_851_000_045_5e-1,
        1.481_039_764_274_800_745_9e-1,
        1.519_866_656_361_645_719_66e-2,
        5.475_938_084_995_344_946e-4,
        1.050_750_071_644_416_843_24e-9,
    ];
    const E: [f64; 8] = [
        6.657_904_643_501_103_777_2,
        5.463_784_911_164_114_369_9,
        1.784_826_539_917_291_335_8,
        2.965_605_718_285_048_912_3e-1,
        2.653_218_952_657_612_309_3e-2,
        1.242_660_947_388_078_438_6e-3,
        2.711_555_568_743_487_578_15e-5,
        2.010_334_399_292_288_132_65e-7,
    ];
    const F: [f64; 8] = [
        1.0,
        5.998_322_065_558_879_376_9e-1,
        1.369_298_809_227_358_053_1e-1,
        1.487_536_129_085_061_485_25e-2,
        7.868_691_311_456_132_591e-4,
        1.846_318_317_510_054_681_8e-5,
        1.421_511_758_316_445_888_7e-7,
        2.044_263_103_389_939_785_64e-15,
    ];
    let poly = |c: &[f64; 8], x: f64| c.iter().rev().fold(0.0, |acc, &k| acc * x + k);
    let q = p - 0.5;
    if q.abs() <= 0.425 {
        let r = 0.180_625 - q * q;
        return q * poly(&A, r) / poly(&B, r);
    }
    let r = if q < 0.0 { p } else { 1.0 - p };
    let r = (-r.ln()).sqrt();
    let z = if r <= 5.0 {
        poly(&C, r - 1.6) / poly(&D, r - 1.6)
    } else {
        poly(&E, r - 5.0) / poly(&F, r - 5.0)
    };
    if q < 0.0 {
        -z
    } else {
        z
    }
}

/// Phi(-k), the standard normal's lower tail below -k (k >= 0): 1/2 minus the density's
/// integral over [0, k] by composite Simpson with 4,000 panels (error below 1e-15 for the
/// k <= 10 the truncation allows).
pub fn normal_lower_tail(k: f64) -> f64 {
    const PANELS: usize = 4000;
    let h = k / PANELS as f64;
    let phi = |x: f64| (-0.5 * x * x).exp() / (2.0 * std::f64::consts::PI).sqrt();
    let mut sum = phi(0.0) + phi(k);
    for i in 1..PANELS {
        sum += if i % 2 == 1 { 4.0 } else { 2.0 } * phi(i as f64 * h);
    }
    0.5 - sum * h / 3.0
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Dimension 2 from its direction numbers by hand (Joe & Kuo d = 2: s = 1, m_1 = 1, so
    /// v = 1/2, 3/4, 5/8, ...): the point of index i is the XOR of the v_k of i's set bits
    /// (the direct index order; the first 2^m points are the net of the Gray-code order).
    #[test]
    fn validation_sobol_dimension_two_from_its_direction_numbers() {
        let v = directions();
        let got: Vec<f64> = (0..8)
            .map(|i| sobol_bits(&v, i, 1) as f64 / 4_294_967_296.0)
            .collect();
        assert_eq!(got, [0.0, 0.5, 0.75, 0.25, 0.625, 0.125, 0.375, 0.875]);
    }

    /// Every dimension's first 2^m points (m <= 12) fall one in each interval of width 2^-m:
    /// the defining (0, m, 1)-net property, which wrong direction numbers break.
    #[test]
    fn validation_sobol_points_stratify_every_dimension() {
        let v = directions();
        for dim in 0..SAMPLED_DIMENSIONS {
            for m in [1u32, 4, 8, 12] {
                let n = 1u32 << m;
                let mut seen = vec![false; n as usize];
                for i in 0..n {
                    let cell = (sobol_bits(&v, i, dim) >> (32 - m)) as usize;
                    assert!(!seen[cell], "dim {dim}, m {m}: cell {cell} twice");
                    seen[cell] = true;
                }
            }
        }
    }

    /// Kensler's permutation is a bijection of 0..n for sizes around powers of two.
    #[test]
    fn invariance_permutation_is_a_bijection() {
        for n in [1u32, 2, 3, 7, 8, 9, 1000, 4096, 4097] {
            let mut seen = vec![false; n as usize];
            for i in 0..n {
                let j = permute(i, n, 0x1234_5678 ^ n) as usize;
                assert!(!seen[j], "n = {n}: {j} twice");
                seen[j] = true;
            }
        }
    }

    /// AS 241 against quantiles to 16 digits (Abramowitz & Stegun 26.2 table values) and
    /// its symmetry.
    #[test]
    fn validation_normal_quantile_matches_tabulated_values() {
        let cases = [
            (0.975, 1.959_963_984_540_054),
            (0.995, 2.575_829_303_548_901),
            (0.841_344_746_068_542_9, 1.0),
            (0.5, 0.0),
            (1e-10, -6.361_340_902_404_056),
        ];
        for (p, z) in cases {
            assert!((normal_quantile(p) - z).abs() < 1e-13, "p = {p}");
        }
        assert!((normal_quantile(0.2) + normal_quantile(0.8)).abs() < 1e-15);
    }

    /// Phi(-3) = 0.0013498980316301 (to 13 digits) and Phi(0) = 1/2.
    #[test]
    fn validation_normal_lower_tail() {
        assert!((normal_lower_tail(3.0) - 0.001_349_898_031_630_095).abs() < 1e-15);
        assert!((normal_lower_tail(0.0) - 0.5).abs() < 1e-15);
    }
}
