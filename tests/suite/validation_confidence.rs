//! Rates with their confidence (issue 25): the Clopper-Pearson bounds against
//! scipy.stats.beta.ppf (SciPy 1.x, the same definition: lower = B^-1(a; k, n - k + 1),
//! upper = B^-1(1 - a; k + 1, n - k)) to 1e-9, the closed forms at the ends (k = n:
//! lower = a^(1/n); k = 0: upper = 1 - a^(1/n)), and the cases needed for 99.73 % at 90 %.

use aerocap::campaign::confidence::{RateBounds, Requirement};

#[test]
fn validation_clopper_pearson_matches_scipy() {
    // (k, n, lower_95, upper_95, lower_90), from scipy.stats.beta.ppf.
    let cases = [
        (5, 10, 0.187086028447, 0.812913971553, 0.267318098687),
        (95, 100, 0.887165088895, 0.983568120818, 0.909228530386),
        (3988, 4000, 0.994765473714, 0.998448925146, 0.995557816857),
        (2000, 2000, 0.998157260207, 1.0, 0.998849369937),
        (0, 50, 0.0, 0.071121736464, 0.0),
        (
            999_990,
            1_000_000,
            0.999981609721,
            0.999995204601,
            0.999984593400,
        ),
    ];
    for (k, n, lo, hi, l90) in cases {
        let b = RateBounds::of(k, n);
        for (got, want, what) in [
            (b.lower_95, lo, "lower_95"),
            (b.upper_95, hi, "upper_95"),
            (b.lower_90, l90, "lower_90"),
        ] {
            assert!(
                (got - want).abs() < 1e-9,
                "{k} of {n}: {what} {got} against {want}"
            );
        }
    }
    // The closed forms at the ends.
    for n in [1usize, 7, 852, 100_000] {
        let all = RateBounds::of(n, n);
        assert!((all.lower_95 - 0.025f64.powf(1.0 / n as f64)).abs() < 1e-12);
        assert!((all.lower_90 - 0.1f64.powf(1.0 / n as f64)).abs() < 1e-12);
        let none = RateBounds::of(0, n);
        assert!((none.upper_95 - (1.0 - 0.025f64.powf(1.0 / n as f64))).abs() < 1e-12);
    }
}

#[test]
fn validation_cases_needed_for_the_requirement() {
    // 99.73 % at 90 % with zero failures takes ln(0.1) / ln(0.9973) = 851.7 -> 852 cases;
    // with 1, 3 and 12 failures 1,440, 2,473 and 6,583 (scipy.stats.beta.ppf, smallest N).
    assert_eq!(Requirement::of(851, 851).cases_needed, Some(852));
    assert!(Requirement::of(852, 852).met);
    assert_eq!(Requirement::of(852, 852).cases_needed, None);
    assert_eq!(Requirement::of(99, 100).cases_needed, Some(1440));
    assert_eq!(Requirement::of(997, 1000).cases_needed, Some(2473));
    assert_eq!(Requirement::of(3988, 4000).cases_needed, Some(6583));
    assert!(!Requirement::of(0, 0).met);
}
