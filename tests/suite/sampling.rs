//! Quasi-random sampling (`dispersions.sampling`): shards compose with the one-machine run,
//! the points fill each input's range evenly, the draws keep their distributions.

use crate::common::*;
use aerocap::campaign::sampling::{Sampler, SAMPLED_DIMENSIONS};
use aerocap::campaign::{self, draw_case, HistorySelection, McOptions, Shard};
use aerocap::rng::CaseRng;
use aerocap::scenario::Sampling;
use std::path::Path;

fn opts(out: &Path, cases: u64, shard: Shard) -> McOptions {
    McOptions {
        shard,
        batch_cases: 23,
        command_line: "test".into(),
        histories: HistorySelection::None,
        ..McOptions::new(out.to_path_buf(), cases, 42)
    }
}

/// Sobol and Latin-hypercube campaigns: the union of 3 strided shards is the one-machine
/// run, row for row (each case's point depends on its id, the seed and the case count).
#[test]
fn invariance_sampled_shards_compose() {
    for kind in ["sobol", "lhs"] {
        let s = scenario(&[&format!("dispersions.sampling=\"{kind}\"")]);
        let n = 60;
        let whole = tmpdir(&format!("smp-whole-{kind}"));
        campaign::run(&s, &opts(&whole, n, Shard { index: 0, count: 1 })).unwrap();
        let reference = rows(&whole.join("cases.parquet"));
        let mut union = vec![];
        for k in 0..3 {
            let d = tmpdir(&format!("smp-{kind}-{k}"));
            campaign::run(&s, &opts(&d, n, Shard { index: k, count: 3 })).unwrap();
            union.extend(rows(&d.join("cases.parquet")));
            let _ = std::fs::remove_dir_all(&d);
        }
        union.sort_by_key(|r| r.0);
        assert!(
            union == reference,
            "{kind}: shard union differs from the single run"
        );
        let random = tmpdir(&format!("smp-random-{kind}"));
        let r = scenario(&[]);
        campaign::run(&r, &opts(&random, n, Shard { index: 0, count: 1 })).unwrap();
        assert!(
            rows(&random.join("cases.parquet")) != reference,
            "{kind}: the sampling changes the draws"
        );
        let _ = std::fs::remove_dir_all(&whole);
        let _ = std::fs::remove_dir_all(&random);
    }
}

/// The mean of each input's underlying uniform over 4,096 Sobol cases is within 1e-3 of 1/2
/// (random sampling's standard error is 1/sqrt(12 x 4096) = 4.5e-3; a scrambled (0, 12,
/// 1)-net puts one point in each 1/4096 of the range: within 1.3e-4). A Latin hypercube of
/// 1,000 cases puts exactly one case in each 1/1000 of every input.
#[test]
fn validation_sampled_points_fill_every_input() {
    let sobol = Sampler::new(Sampling::Sobol, 7, 4096, 3.0);
    for dim in 0..SAMPLED_DIMENSIONS {
        let mean = (0..4096u64)
            .map(|id| {
                let mut rng = CaseRng::new(7, id, 100 + dim as u64);
                sobol.uniform(id, dim, &mut rng).unwrap()
            })
            .sum::<f64>()
            / 4096.0;
        assert!((mean - 0.5).abs() < 1e-3, "sobol dim {dim}: mean {mean}");
    }
    let lhs = Sampler::new(Sampling::Lhs, 7, 1000, 3.0);
    for dim in 0..SAMPLED_DIMENSIONS {
        let mut seen = [false; 1000];
        for id in 0..1000u64 {
            let mut rng = CaseRng::new(7, id, 100 + dim as u64);
            let u = lhs.uniform(id, dim, &mut rng).unwrap();
            let cell = (u * 1000.0) as usize;
            assert!(!seen[cell], "lhs dim {dim}: stratum {cell} twice");
            seen[cell] = true;
        }
    }
    assert!(Sampler::new(Sampling::Random, 7, 10, 3.0)
        .uniform(0, 0, &mut CaseRng::new(7, 0, 0))
        .is_none());
}

/// Sobol-sampled draws keep their distributions: over 4,096 cases the flight-path angle's
/// mean is within 0.5 % of sigma of the nominal and its standard deviation within 1 % of
/// sigma (normal, FNPAG's 3 sigma 0.2 deg); a uniform draw of half-width 0.3 deg has mean
/// within 0.2 % of the half-width and standard deviation within 0.5 % of w / sqrt(3).
#[test]
fn validation_sobol_draws_keep_their_distributions() {
    let s = scenario(&[
        "dispersions.sampling=\"sobol\"",
        "dispersions.heading_distribution=\"uniform\"",
        "dispersions.heading_sigma_deg=0.0",
        "dispersions.heading_half_width_deg=0.3",
    ]);
    let cfg = aerocap::setup::run_config(&s).unwrap();
    let n = 4096u64;
    let draws: Vec<_> = (0..n)
        .map(|id| draw_case(&s, &cfg, 3, n, id, false).1)
        .collect();
    let stats = |x: Vec<f64>| {
        let m = x.iter().sum::<f64>() / x.len() as f64;
        let v = x.iter().map(|a| (a - m).powi(2)).sum::<f64>() / (x.len() - 1) as f64;
        (m, v.sqrt())
    };
    let sigma = s.dispersions.flight_path_angle_sigma_deg;
    let (m, sd) = stats(draws.iter().map(|d| d.flight_path_angle_deg).collect());
    assert!(
        (m - s.entry.flight_path_angle_deg).abs() < 0.005 * sigma,
        "fpa mean {m}"
    );
    assert!((sd / sigma - 1.0).abs() < 0.01, "fpa sd {sd} vs {sigma}");
    let (m, sd) = stats(draws.iter().map(|d| d.heading_deg).collect());
    let w = 0.3;
    assert!(
        (m - s.entry.heading_deg).abs() < 0.002 * w,
        "heading mean {m}"
    );
    assert!(
        (sd / (w / 3f64.sqrt()) - 1.0).abs() < 0.005,
        "heading sd {sd}"
    );
}

/// A campaign's report.md states the run's own numbers: the counts and bounds of its
/// summary.json, every outcome, and captions whose shown and not-shown counts add up to the
/// cases (the entry-angle scatter plots every case below 20,000).
#[test]
fn validation_montecarlo_report_states_the_run() {
    let s = scenario(&["dispersions.flight_path_angle_sigma_deg=0.5"]);
    let d = tmpdir("mc-report");
    campaign::run(&s, &opts(&d, 40, Shard { index: 0, count: 1 })).unwrap();
    let report = std::fs::read_to_string(d.join("report.md")).unwrap();
    let sum: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("summary.json")).unwrap()).unwrap();
    let matches = sum["target_matches"].as_u64().unwrap();
    let rate = 100.0 * sum["target_match_rate"].as_f64().unwrap();
    let lower = 100.0 * sum["target_match_rate_lower_95"].as_f64().unwrap();
    assert!(
        report.contains(&format!(
            "- target match: {matches} of 40 cases, {rate:.2} % (95 % CI {lower:.2}-"
        )),
        "{report}"
    );
    for (outcome, n) in sum["outcome_counts"].as_object().unwrap() {
        assert!(
            report.contains(&format!("| {outcome} | {n} |")),
            "{outcome}"
        );
    }
    assert!(
        report.contains("predguid, mars, L/D 1.5"),
        "the report names law and scenario"
    );
    let caption = report
        .lines()
        .find(|l| l.starts_with("Entry angle against apoapsis, every case: "))
        .expect("scatter caption");
    let numbers: Vec<u64> = caption
        .split(|c: char| !c.is_ascii_digit())
        .filter_map(|t| t.parse().ok())
        .collect();
    assert_eq!(numbers.iter().sum::<u64>(), 40, "{caption}");
    let _ = std::fs::remove_dir_all(&d);
}
