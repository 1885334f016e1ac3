//! Rates with their confidence: the exact (Clopper-Pearson 1934) binomial interval of a
//! rate of k successes in n cases, from the quantiles of the beta distribution
//! (lower = B^-1(a; k, n - k + 1), upper = B^-1(1 - a; k + 1, n - k)), and the cases a
//! campaign needs to show a requirement such as "99.73 % with 90 % confidence".

use serde::{Deserialize, Serialize};

/// Two-sided confidence of the interval every rate carries.
pub const TWO_SIDED_CONFIDENCE: f64 = 0.95;
/// Confidence of the one-sided lower bound a mission requirement is stated with.
pub const ONE_SIDED_CONFIDENCE: f64 = 0.90;
/// The requirement a campaign is measured against: the 3-sigma success rate of mission
/// requirements ("99.73 % with 90 % confidence").
pub const REQUIRED_RATE: f64 = 0.9973;

/// A rate and its Clopper-Pearson bounds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RateBounds {
    /// Two-sided [`TWO_SIDED_CONFIDENCE`] interval.
    pub lower_95: f64,
    pub upper_95: f64,
    /// One-sided [`ONE_SIDED_CONFIDENCE`] lower bound.
    pub lower_90: f64,
}

impl RateBounds {
    /// The bounds of `k` successes in `n` cases (n = 0: the whole [0, 1]).
    pub fn of(k: usize, n: usize) -> RateBounds {
        let a2 = 0.5 * (1.0 - TWO_SIDED_CONFIDENCE);
        RateBounds {
            lower_95: lower_bound(k, n, a2),
            upper_95: upper_bound(k, n, a2),
            lower_90: lower_bound(k, n, 1.0 - ONE_SIDED_CONFIDENCE),
        }
    }
}

/// Whether a campaign shows [`REQUIRED_RATE`] at [`ONE_SIDED_CONFIDENCE`], and if not, how
/// many cases would, with no more failures than it had.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Requirement {
    pub rate: f64,
    pub confidence: f64,
    pub met: bool,
    /// The fewest cases whose lower bound reaches the rate with this campaign's failures
    /// and no more (None when met, or when no number of cases can: never here, since the
    /// bound tends to 1).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cases_needed: Option<usize>,
}

impl Requirement {
    pub fn of(k: usize, n: usize) -> Requirement {
        let alpha = 1.0 - ONE_SIDED_CONFIDENCE;
        let met = n > 0 && lower_bound(k, n, alpha) >= REQUIRED_RATE;
        Requirement {
            rate: REQUIRED_RATE,
            confidence: ONE_SIDED_CONFIDENCE,
            met,
            cases_needed: (!met).then(|| cases_needed(n - k.min(n), alpha)),
        }
    }
}

/// The fewest cases N whose lower bound with `failures` failures reaches [`REQUIRED_RATE`]:
/// the bound grows with N at a fixed failure count, so doubling then bisection.
fn cases_needed(failures: usize, alpha: f64) -> usize {
    let ok = |n: usize| lower_bound(n - failures, n, alpha) >= REQUIRED_RATE;
    let mut hi = (failures + 1).max(2);
    while !ok(hi) {
        hi *= 2;
    }
    let mut lo = failures.max(1);
    while hi - lo > 1 {
        let mid = lo + (hi - lo) / 2;
        if ok(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    hi
}

/// Lower bound p with P(X >= k | n, p) = alpha: B^-1(alpha; k, n - k + 1); 0 when k = 0.
pub fn lower_bound(k: usize, n: usize, alpha: f64) -> f64 {
    if k == 0 || n == 0 {
        return 0.0;
    }
    beta_quantile(alpha, k as f64, (n - k + 1) as f64)
}

/// Upper bound p with P(X <= k | n, p) = alpha: B^-1(1 - alpha; k + 1, n - k); 1 when k = n.
pub fn upper_bound(k: usize, n: usize, alpha: f64) -> f64 {
    if k >= n {
        return 1.0;
    }
    beta_quantile(1.0 - alpha, (k + 1) as f64, (n - k) as f64)
}

/// The beta distribution's quantile by bisection on its CDF (monotone in x) to 1e-15.
fn beta_quantile(q: f64, a: f64, b: f64) -> f64 {
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    while hi - lo > 1e-15 {
        let mid = 0.5 * (lo + hi);
        if regularized_beta(mid, a, b) < q {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// I_x(a, b), the regularized incomplete beta function: the continued fraction of
/// Numerical Recipes (3rd ed., 6.4) by the modified Lentz method, on the side where it
/// converges fast (x < (a + 1) / (a + b + 2)), the symmetry I_x(a, b) = 1 - I_{1-x}(b, a)
/// on the other.
pub fn regularized_beta(x: f64, a: f64, b: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let ln_front = ln_gamma(a + b) - ln_gamma(a) - ln_gamma(b) + a * x.ln() + b * (1.0 - x).ln();
    if x < (a + 1.0) / (a + b + 2.0) {
        ln_front.exp() * continued_fraction(x, a, b) / a
    } else {
        1.0 - ln_front.exp() * continued_fraction(1.0 - x, b, a) / b
    }
}

/// The continued fraction of I_x(a, b) (Numerical Recipes 6.4.5), modified Lentz.
fn continued_fraction(x: f64, a: f64, b: f64) -> f64 {
    const TINY: f64 = 1e-300;
    const EPS: f64 = 1e-16;
    const MAX_TERMS: usize = 100_000;
    let (qab, qap, qam) = (a + b, a + 1.0, a - 1.0);
    let mut c = 1.0;
    let mut d = 1.0 - qab * x / qap;
    if d.abs() < TINY {
        d = TINY;
    }
    d = 1.0 / d;
    let mut h = d;
    for m in 1..=MAX_TERMS {
        let m = m as f64;
        let m2 = 2.0 * m;
        for aa in [
            m * (b - m) * x / ((qam + m2) * (a + m2)),
            -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2)),
        ] {
            d = 1.0 + aa * d;
            if d.abs() < TINY {
                d = TINY;
            }
            c = 1.0 + aa / c;
            if c.abs() < TINY {
                c = TINY;
            }
            d = 1.0 / d;
            h *= d * c;
        }
        if (d * c - 1.0).abs() < EPS {
            break;
        }
    }
    h
}

/// ln Gamma(x), x > 0: the Lanczos approximation (g = 7, 9 terms; relative error near
/// 1e-15), with the reflection-free shift for x < 0.5 unnecessary here (a, b >= 1).
#[allow(clippy::excessive_precision)]
fn ln_gamma(x: f64) -> f64 {
    const G: f64 = 7.0;
    const C: [f64; 9] = [
        0.999_999_999_999_809_93,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_13,
        -176.615_029_162_140_59,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_571_6e-6,
        1.505_632_735_149_311_6e-7,
    ];
    let x = x - 1.0;
    let mut s = C[0];
    for (i, c) in C.iter().enumerate().skip(1) {
        s += c / (x + i as f64);
    }
    let t = x + G + 0.5;
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + s.ln()
}
