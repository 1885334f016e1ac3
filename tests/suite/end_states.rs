//! Honest end states (issue 9, section 2): a lane still inside the atmosphere at
//! `sim.max_time_s` ends `time_limit`: not captured, no orbit, no delta-V, and a Monte Carlo
//! counts it as a failure. Before, the osculating orbit inside the atmosphere was classified
//! (the default case cut at 400 s was a "target match" at 57 km altitude).

use crate::common::*;
use aerocap::engine::{LaneStatus, Outcome};
use aerocap::montecarlo::{MemoryCampaign, Shard};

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
