//! Guidance that flies any vehicle (issue acceptance), with a 15 deg/s bank actuator and both
//! laws: for the thesis vehicle, an MSL-class capsule and a mid-L/D aeroshell, a 0.05 deg
//! sweep of the entry flight-path angle over the theoretical corridor within the load limits
//! (computed independently by open-loop bisection at full lift up / down), shrunk by 15 % of
//! its width at each end, gives at least 95 % target matches and no isolated miss (a miss
//! between two matches). The default case matches at 10, 15 and 20 deg/s with both laws.

use crate::common::*;
use aerocap::corridor::bands::theoretical;
use aerocap::engine::{run_batch, Outcome};
use aerocap::scenario::Scenario;
use aerocap::setup::parse_with_overrides;
use aerocap::simulate::case_from_scenario;

const CAPSULE: &str = include_str!("../../data/scenarios/mars_capsule.toml");
const MID_LD: &str = include_str!("../../data/scenarios/mars_mid_ld.toml");

fn vehicle(name: &str, law: &str) -> Scenario {
    let file = match name {
        "thesis" => None,
        "capsule" => Some(CAPSULE),
        "mid-ld" => Some(MID_LD),
        _ => unreachable!(),
    };
    let sets = vec![
        format!("guidance.mode={law}"),
        "vehicle.max_bank_rate_deg_s=15".to_string(),
    ];
    parse_with_overrides(file, &sets).unwrap()
}

fn speed(s: &Scenario) -> f64 {
    s.entry.speed_km_s()
}

/// (fraction matched, isolated misses, swept cases, corridor) of the acceptance sweep.
fn sweep(name: &str, law: &str) -> (f64, usize, usize, (f64, f64)) {
    let s = vehicle(name, law);
    let v = speed(&s);
    let t = theoretical(&s, &[v], -80.0, -1.0, 0.001).unwrap().remove(0);
    let (lo, hi) = (
        t.fpa_constrained_steep_deg
            .expect("a corridor within the limits"),
        t.fpa_overshoot_deg.expect("an overshoot boundary"),
    );
    let w = hi - lo;
    let (a, b) = (lo + 0.15 * w, hi - 0.15 * w);
    let cfg = config(&s);
    let n = ((b - a) / 0.05).floor() as usize + 1;
    let cases: Vec<_> = (0..n)
        .map(|i| {
            let mut c = s.clone();
            c.entry.flight_path_angle_deg = a + 0.05 * i as f64;
            case_from_scenario(&c, &cfg, false)
        })
        .collect();
    let ok: Vec<bool> = run_batch(&cfg, &cases)
        .iter()
        .map(|o| o.summary.outcome == Outcome::TargetMatch)
        .collect();
    let isolated = (1..n.saturating_sub(1))
        .filter(|&i| !ok[i] && ok[i - 1] && ok[i + 1])
        .count();
    let frac = ok.iter().filter(|&&x| x).count() as f64 / n as f64;
    (frac, isolated, n, (lo, hi))
}

fn accept(name: &str, law: &str) {
    let (frac, isolated, n, (lo, hi)) = sweep(name, law);
    println!(
        "{law} / {name}: corridor within limits {lo:.3} .. {hi:.3} deg; {n} entries over the inner 70 %: {:.1} % target match, {isolated} isolated misses",
        100.0 * frac
    );
    assert!(frac >= 0.95, "{law} / {name}: {frac}");
    assert_eq!(isolated, 0, "{law} / {name}");
}

#[test]
fn validation_acceptance_predguid_thesis_vehicle() {
    accept("thesis", "predguid");
}

#[test]
fn validation_acceptance_predguid_capsule() {
    accept("capsule", "predguid");
}

#[test]
fn validation_acceptance_predguid_mid_ld() {
    accept("mid-ld", "predguid");
}

#[test]
fn validation_acceptance_fnpag_thesis_vehicle() {
    accept("thesis", "fnpag");
}

#[test]
fn validation_acceptance_fnpag_capsule() {
    accept("capsule", "fnpag");
}

#[test]
fn validation_acceptance_fnpag_mid_ld() {
    accept("mid-ld", "fnpag");
}

#[test]
fn validation_acceptance_default_case_with_rate_limits() {
    for law in ["predguid", "fnpag"] {
        for rate in [10, 15, 20] {
            let s = run(
                &scenario(&[
                    &format!("guidance.mode={law}"),
                    &format!("vehicle.max_bank_rate_deg_s={rate}"),
                ]),
                false,
            )
            .summary;
            println!(
                "{law} at {rate} deg/s: {} at {:.1} km",
                s.outcome.as_str(),
                s.apoapsis_altitude_km.unwrap_or(f64::NAN)
            );
            assert_eq!(s.outcome, Outcome::TargetMatch, "{law} at {rate} deg/s");
        }
    }
}
