//! Honest end states (issue 9, section 2): a lane still inside the atmosphere at
//! `sim.max_time_s` ends `time_limit`: not captured, no orbit, no delta-V, and a Monte Carlo
//! counts it as a failure. Before, the osculating orbit inside the atmosphere was classified
//! (the default case cut at 400 s was a "target match" at 57 km altitude).

use crate::common::*;
use aerocap::campaign::{MemoryCampaign, Shard};
use aerocap::engine::{LaneStatus, Outcome};

#[test]
fn regression_time_limit_inside_the_atmosphere_is_not_a_capture() {
    // The default pass exits at 647 s; at 400 s it climbs through the lower atmosphere.
    let s = run(&scenario(&["sim.max_time_s=400"]), false).summary;
    let radius_km = 3396.2; // thesis Table 2.1 (data/scenarios/default.toml planet.radius_km)
    let [x, y, z] = s.final_position_km;
    let altitude_km = (x * x + y * y + z * z).sqrt() - radius_km;
    println!(
        "at 400 s: altitude {altitude_km:.1} km, outcome {}",
        s.outcome.as_str()
    );
    assert_eq!(s.status, LaneStatus::TimeLimit);
    assert!(altitude_km < 125.0, "{altitude_km} km");
    assert_eq!(s.outcome, Outcome::TimeLimit);
    assert!(!s.captured);
    assert_eq!(s.apoapsis_altitude_km, None);
    assert_eq!(s.dv_total_m_s, None);
    assert_eq!(s.exit_time_s, None);
    // Without a cut the same case exits and matches.
    let full = run(&scenario(&[]), false).summary;
    assert_eq!(full.outcome, Outcome::TargetMatch);
}

#[test]
fn regression_monte_carlo_counts_time_limits_as_failures() {
    // sim.max_time_s = 450 s: no dispersed case exits (the passes last 600-700 s).
    let s = scenario(&["sim.max_time_s=450"]);
    let mut c = MemoryCampaign::montecarlo(&s, 200, 7, Shard::WHOLE, 100, "test").unwrap();
    while c.step().unwrap() {}
    let (_, stats) = c.finish().unwrap();
    println!("{:?}", stats.outcome_counts);
    assert_eq!(stats.outcome_counts.get("time_limit"), Some(&200));
    assert_eq!(stats.target_matches, 0);
    assert_eq!(stats.captured, 0);
}

/// Every float column of a summary that is null, checking the others are finite.
fn null_columns(s: &aerocap::engine::Summary) -> Vec<&'static str> {
    use aerocap::schema::{Get, SUMMARY};
    let mut out = vec![];
    for f in SUMMARY {
        if let Get::F64(get) = f.get {
            match get(s) {
                None => out.push(f.name),
                Some(x) => assert!(x.is_finite(), "{} = {x} ({:?})", f.name, s.outcome),
            }
        }
    }
    out
}

fn rule_for(s: &aerocap::engine::Summary) -> &'static [&'static str] {
    use aerocap::schema::NULL_RULES;
    match s.outcome {
        Outcome::Crash | Outcome::Failed | Outcome::TimeLimit => NULL_RULES[2].null,
        _ if s.captured => NULL_RULES[0].null,
        _ => NULL_RULES[1].null,
    }
}

#[test]
fn validation_null_rules_hold_for_every_end_state() {
    // One case of each rule of docs/datasets.md "Null rules", flown, compared column by column.
    let cases: Vec<(&str, aerocap::engine::Summary)> = vec![
        ("captured", run(&scenario(&[]), false).summary),
        (
            "hyperbolic",
            run(
                &scenario(&[
                    "guidance.mode=constant-bank",
                    "guidance.constant_bank_deg=0",
                ]),
                false,
            )
            .summary,
        ),
        (
            "crash",
            run(
                &scenario(&[
                    "guidance.mode=constant-bank",
                    "guidance.constant_bank_deg=180",
                ]),
                false,
            )
            .summary,
        ),
        (
            "time_limit",
            run(&scenario(&["sim.max_time_s=400"]), false).summary,
        ),
        (
            "crash after an exit",
            run(
                &scenario(&[
                    "guidance.mode=constant-bank",
                    "guidance.constant_bank_deg=74",
                    "sim.stop_at_exit=false",
                ]),
                false,
            )
            .summary,
        ),
        ("failed", {
            let s = scenario(&[]);
            let cfg = config(&s);
            let mut c = aerocap::simulate::case_from_scenario(&s, &cfg, false);
            c.ballistic_coefficient_kg_m2 = f64::NAN;
            aerocap::engine::run_batch(&cfg, &[c]).remove(0).summary
        }),
    ];
    let mut seen = std::collections::BTreeSet::new();
    for (name, s) in &cases {
        seen.insert(s.outcome.as_str());
        let mut want: Vec<&str> = rule_for(s).to_vec();
        if s.status != LaneStatus::Exited && s.exit_time_s.is_none() {
            want.push("exit_time_s");
        }
        if s.phase_change_time_s.is_none() {
            want.push("phase_change_time_s");
        }
        // Diagnostics (docs/datasets.md "Null rules"): no Gauss-Markov perturbation in a
        // single case; the guidance columns are null for open loop, the start time and the
        // estimator errors until the first command, the last prediction until the first one.
        want.extend([
            "density_perturbation_mean",
            "density_perturbation_at_peak_q",
        ]);
        let open_loop = ["hyperbolic", "crash", "crash after an exit"].contains(name);
        for col in &aerocap::schema::DIAGNOSTIC_COLUMNS[..8] {
            let null = match *col {
                _ if open_loop => true,
                "last_predicted_apoapsis_km" => s.guidance_predictions == 0,
                "saturated_lift_up_s" | "saturated_lift_down_s" => false,
                // A non-finite truth (the failed case's NaN ballistic coefficient) has no
                // density-factor error.
                "density_factor_error_peak_q" | "density_factor_error_exit"
                    if *name == "failed" =>
                {
                    true
                }
                _ => s.diagnostics.guidance_start_time_s.is_none(),
            };
            if null {
                want.push(col);
            }
        }
        let mut got = null_columns(s);
        got.sort();
        want.sort();
        println!(
            "{name}: {} (captured {}), null {got:?}",
            s.outcome.as_str(),
            s.captured
        );
        assert_eq!(got, want, "{name}");
    }
    // The hyperbolic exit and the re-entry crash are what they claim to be.
    assert!(!cases[1].1.captured && cases[1].1.exit_time_s.is_some());
    assert_eq!(cases[4].1.outcome, Outcome::Crash);
    assert!(cases[4].1.exit_time_s.is_some());
    for o in [
        "target_match",
        "target_miss",
        "crash",
        "time_limit",
        "failed",
    ] {
        assert!(seen.contains(o), "no case ended {o}");
    }
}

#[test]
fn regression_exit_time_is_recorded_when_the_flight_goes_on() {
    // stop_at_exit = false flies on after the exit; the exit is still located and recorded,
    // and the orbit is the exit's (coasted), so both settings report the same capture.
    let stop = run(&scenario(&[]), false).summary;
    let on = run(
        &scenario(&["sim.stop_at_exit=false", "sim.max_time_s=1500"]),
        false,
    )
    .summary;
    println!(
        "exit {:?} / {:?} s, apoapsis {:?} / {:?} km, final time {} s",
        stop.exit_time_s,
        on.exit_time_s,
        stop.apoapsis_altitude_km,
        on.apoapsis_altitude_km,
        on.final_time_s
    );
    assert_eq!(on.status, LaneStatus::TimeLimit);
    assert_eq!(on.final_time_s, 1500.0);
    assert_eq!(on.exit_time_s, stop.exit_time_s);
    assert_eq!(on.apoapsis_altitude_km, stop.apoapsis_altitude_km);
    assert_eq!(on.time_to_apoapsis_s, stop.time_to_apoapsis_s);
    assert_eq!(on.outcome, Outcome::TargetMatch);
}
