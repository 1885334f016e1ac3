//! Dispersed acceptance of every vehicle scenario (issue 21): each scenario of
//! `data/scenarios/` flown by each law with a 15 deg/s bank actuator under its own dispersion
//! set (the default's, or the planet reference's sourced set), aimed where the file aims.
//! Acceptance: >= 99.7 % target match over 4,000 cases, no crash, no hyperbolic exit
//! (`validation_dispersed_all`, `cargo test -- --ignored`; its table is in docs/guidance.md).
//! CI flies 1,000 cases of the combinations that are cheap enough, with the same bound.

use aerocap::campaign::{McStats, MemoryCampaign, Shard};
use aerocap::setup::parse_with_overrides;

/// The vehicle scenarios: (name, file text; None = the embedded default).
const SCENARIOS: [(&str, Option<&str>); 8] = [
    ("default", None),
    (
        "mars_capsule",
        Some(include_str!("../../data/scenarios/mars_capsule.toml")),
    ),
    (
        "mars_mid_ld",
        Some(include_str!("../../data/scenarios/mars_mid_ld.toml")),
    ),
    (
        "venus_reference",
        Some(include_str!("../../data/scenarios/venus_reference.toml")),
    ),
    (
        "earth_reference",
        Some(include_str!("../../data/scenarios/earth_reference.toml")),
    ),
    (
        "titan_reference",
        Some(include_str!("../../data/scenarios/titan_reference.toml")),
    ),
    (
        "uranus_reference",
        Some(include_str!("../../data/scenarios/uranus_reference.toml")),
    ),
    (
        "neptune_reference",
        Some(include_str!("../../data/scenarios/neptune_reference.toml")),
    ),
];

/// The bound on the target-match rate.
const MIN_MATCH_RATE: f64 = 0.997;
/// The Monte Carlo seed (any: the bound holds for the campaign, not for one seed's luck).
const SEED: u64 = 1;

fn fly(name: &str, law: &str, cases: u64) -> McStats {
    let text = SCENARIOS
        .iter()
        .find(|(n, _)| *n == name)
        .expect("scenario")
        .1;
    let sets = [
        format!("guidance.mode={law}"),
        "vehicle.max_bank_rate_deg_s=15".into(),
    ];
    let s = parse_with_overrides(text, &sets).expect("scenario");
    let mut c = MemoryCampaign::montecarlo(&s, cases, SEED, Shard::WHOLE, 4096, "dispersed")
        .expect("campaign");
    while c.step().expect("part") {}
    c.finish().expect("stats").1
}

/// The failures of one combination against the acceptance (empty: it passes); prints its row.
fn check(name: &str, law: &str, cases: u64) -> Vec<String> {
    let st = fly(name, law, cases);
    let crashes = st.outcome_counts.get("crash").copied().unwrap_or(0);
    let hyperbolic = st
        .failure_signatures
        .get("hyperbolic")
        .copied()
        .unwrap_or(0);
    println!(
        "| {name} | {law} | {:.2} % of {cases} | {crashes} | {hyperbolic} | {:.0} / {:.0} | {:?} |",
        100.0 * st.target_match_rate,
        st.dv_total_m_s.p50.unwrap_or(f64::NAN),
        st.dv_total_m_s.p99.unwrap_or(f64::NAN),
        st.failure_signatures
    );
    let mut f = vec![];
    if st.target_match_rate < MIN_MATCH_RATE {
        f.push(format!(
            "{name} / {law}: target match {:.4}",
            st.target_match_rate
        ));
    }
    if crashes + hyperbolic > 0 {
        f.push(format!(
            "{name} / {law}: {crashes} crashes, {hyperbolic} hyperbolic"
        ));
    }
    f
}

#[test]
fn validation_dispersed_ci_subset() {
    // The Mars vehicles and Earth, with both laws, 1,000 cases each (seconds per campaign);
    // the planet references that need minutes are in `validation_dispersed_all`.
    let mut failures = vec![];
    for name in ["default", "mars_capsule", "mars_mid_ld", "earth_reference"] {
        for law in ["predguid", "fnpag"] {
            failures.extend(check(name, law, 1000));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
#[ignore = "the full dispersed acceptance: 16 campaigns of 4,000 cases; docs/guidance.md"]
fn validation_dispersed_all() {
    println!("| scenario | law | target match | crashes | hyperbolic | delta-V p50 / p99 (m/s) | failure signatures |\n|---|---|---|---|---|---|---|");
    let mut failures = vec![];
    for (name, _) in SCENARIOS {
        for law in ["predguid", "fnpag"] {
            failures.extend(check(name, law, 4000));
        }
    }
    assert!(
        failures.is_empty(),
        "{} failures: {failures:#?}",
        failures.len()
    );
}
