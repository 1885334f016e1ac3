//! `aerocap aim` (issue 25, item 3): the guided corridor's edges checked by flying the
//! closed loop on either side (simulate, not the bisection), the recommended aim the best of
//! the candidates flown, its margins the stated arithmetic, and the files.

use crate::common::*;
use aerocap::aim::{aim, output, AimOptions};
use aerocap::engine::Outcome;

#[test]
fn validation_aim_finds_the_guided_corridor_and_the_best_aim() {
    let s = aerocap::setup::parse_with_overrides(
        Some(include_str!("../../data/scenarios/mars_capsule.toml")),
        &[],
    )
    .unwrap();
    let o = AimOptions {
        cases: 100,
        seed: 3,
        candidates: 5,
        tol_deg: 0.02,
    };
    let r = aim(&s, &o).unwrap();
    let flies = |fpa: f64| {
        let mut c = s.clone();
        c.entry.flight_path_angle_deg = fpa;
        run(&c, false).summary.outcome == Outcome::TargetMatch
    };
    // Each edge matches, and a tolerance beyond it misses (the bisection's bracket).
    assert!(flies(r.guided_fpa_steep_deg) && !flies(r.guided_fpa_steep_deg - o.tol_deg));
    assert!(flies(r.guided_fpa_shallow_deg) && !flies(r.guided_fpa_shallow_deg + o.tol_deg));
    // Inside the theoretical corridor, to the search's margin beyond it.
    let (ts, th) = (
        r.theoretical_fpa_steep_deg.unwrap(),
        r.theoretical_fpa_shallow_deg.unwrap(),
    );
    assert!(r.guided_fpa_steep_deg >= ts - aerocap::aim::BEYOND_THEORETICAL_DEG);
    assert!(r.guided_fpa_shallow_deg <= th + aerocap::aim::BEYOND_THEORETICAL_DEG);
    // The recommendation is a candidate with the highest rate.
    let best = r
        .candidates
        .iter()
        .map(|c| c.target_match_rate)
        .fold(0.0, f64::max);
    assert_eq!(r.recommended.target_match_rate, best);
    assert!(r
        .candidates
        .iter()
        .any(|c| c.flight_path_angle_deg == r.recommended_fpa_deg));
    // 3 sigma of the capsule's normal 0.0667 deg delivery error, and the margins from it.
    assert!(
        (r.delivery_3sigma_deg - 3.0 * s.dispersions.flight_path_angle_sigma_deg).abs() < 1e-12
    );
    assert!(
        (r.margin_to_steep_deg
            - (r.recommended_fpa_deg - r.guided_fpa_steep_deg - r.delivery_3sigma_deg))
            .abs()
            < 1e-12
    );
    // A candidate's rate is its Monte Carlo's: the recommended aim flown again.
    let mut at = s.clone();
    at.entry.flight_path_angle_deg = r.recommended_fpa_deg;
    let mut mc = aerocap::campaign::MemoryCampaign::montecarlo(
        &at,
        100,
        3,
        aerocap::campaign::Shard::WHOLE,
        4096,
        "t",
    )
    .unwrap();
    while mc.step().unwrap() {}
    assert_eq!(
        mc.finish().unwrap().1.target_match_rate,
        r.recommended.target_match_rate
    );
    // The aim's rate is at least that 0.3 deg either side of it, on the same draws.
    for d in [-0.3, 0.3] {
        let mut c = s.clone();
        c.entry.flight_path_angle_deg = r.recommended_fpa_deg + d;
        let mut mc = aerocap::campaign::MemoryCampaign::montecarlo(
            &c,
            100,
            3,
            aerocap::campaign::Shard::WHOLE,
            4096,
            "t",
        )
        .unwrap();
        while mc.step().unwrap() {}
        let rate = mc.finish().unwrap().1.target_match_rate;
        assert!(
            r.recommended.target_match_rate >= rate,
            "aim {} {}: {rate}",
            r.recommended_fpa_deg,
            d
        );
    }
    let dir = tmpdir("aim");
    output::write(&dir, &s, &r, "predguid").unwrap();
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("aim.json")).unwrap()).unwrap();
    assert_eq!(
        v["recommended_fpa_deg"].as_f64(),
        Some(r.recommended_fpa_deg)
    );
    assert!(dir.join("aim_success.svg").exists() && dir.join("aim_success.png").exists());
    // report.md states the recommendation and every candidate of the run.
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(report.contains(&format!(
        "recommended `entry.flight_path_angle_deg = {:.3}`: target match {:.2} %",
        r.recommended_fpa_deg,
        100.0 * r.recommended.target_match_rate
    )));
    for c in &r.candidates {
        assert!(report.contains(&format!(
            "| {:.3} | {:.2} % |",
            c.flight_path_angle_deg,
            100.0 * c.target_match_rate
        )));
    }
    let _ = std::fs::remove_dir_all(&dir);
}
