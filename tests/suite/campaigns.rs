//! Campaigns: Monte Carlo composition (shards, resume, threads), dispersion statistics, and
//! the corridor maps' shape.

use crate::common::*;
use aerocap::campaign::{self, draw_case, HistorySelection, McOptions, Shard};
use std::path::Path;

fn opts(out: &Path, cases: u64, shard: Shard) -> McOptions {
    McOptions {
        shard,
        batch_cases: 37,
        command_line: "test".into(),
        histories: HistorySelection::None,
        ..McOptions::new(out.to_path_buf(), cases, 42)
    }
}

#[test]
fn validation_montecarlo_shards_resume_threads_compose() {
    let s = scenario(&[]);
    let n = 120;
    let whole = tmpdir("mc-whole");
    let r = campaign::run(&s, &opts(&whole, n, Shard { index: 0, count: 1 })).unwrap();
    assert!(r.complete && r.cases_run == n);
    let reference = rows(&whole.join("cases.parquet"));
    assert_eq!(reference.len(), n as usize);
    assert!(
        reference.windows(2).all(|w| w[0].0 < w[1].0),
        "rows in case_id order"
    );

    // Union of 3 strided shards = the whole run, bit for bit.
    let mut union = vec![];
    for k in 0..3 {
        let d = tmpdir(&format!("mc-shard{k}"));
        campaign::run(&s, &opts(&d, n, Shard { index: k, count: 3 })).unwrap();
        let part = rows(&d.join("cases.parquet"));
        assert!(part.iter().all(|(id, _)| id % 3 == k));
        union.extend(part);
        let _ = std::fs::remove_dir_all(&d);
    }
    union.sort_by_key(|r| r.0);
    assert!(
        union == reference,
        "shard union differs from the single run"
    );

    // Killed after 2 parts, then resumed: identical, and the finished parts are not recomputed.
    let d = tmpdir("mc-resume");
    let mut o = opts(&d, n, Shard { index: 0, count: 1 });
    o.stop_after_parts = Some(2);
    let first = campaign::run(&s, &o).unwrap();
    assert!(!first.complete && !d.join("cases.parquet").exists());
    o.stop_after_parts = None;
    o.resume = true;
    let second = campaign::run(&s, &o).unwrap();
    assert_eq!(second.cases_resumed, 74, "2 parts of 37 reused");
    assert_eq!(second.cases_run, n - 74);
    assert!(
        rows(&d.join("cases.parquet")) == reference,
        "resumed run differs"
    );
    let _ = std::fs::remove_dir_all(&d);

    // One thread instead of all.
    let d = tmpdir("mc-1thread");
    let one = scenario(&["sim.threads=1"]);
    campaign::run(&one, &opts(&d, n, Shard { index: 0, count: 1 })).unwrap();
    let a: Vec<String> = rows(&d.join("cases.parquet"))
        .into_iter()
        .map(|r| r.1)
        .collect();
    let b: Vec<String> = reference.iter().map(|r| r.1.clone()).collect();
    assert!(a == b, "thread count changed results");
    let _ = std::fs::remove_dir_all(&d);

    // summary.json agrees with the rows.
    let sj: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(whole.join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(sj["cases"], n);
    let _ = std::fs::remove_dir_all(&whole);
}

#[test]
fn validation_zero_dispersions_reproduce_the_nominal_case() {
    let sets = [
        "dispersions.entry_speed_distribution=none",
        "dispersions.flight_path_angle_distribution=none",
        "dispersions.heading_distribution=none",
        "dispersions.latitude_distribution=none",
        "dispersions.density_bias_distribution=none",
        "dispersions.density_gm_sigma=0",
        "dispersions.lift_to_drag_scale_distribution=none",
        "dispersions.ballistic_coefficient_scale_distribution=none",
    ];
    let s = scenario(&sets);
    let cfg = config(&s);
    let nominal = run(&s, false).summary;
    for id in [0, 7, 123_456] {
        let (spec, _) = draw_case(&s, &cfg, 9, 200_000, id, false);
        let out = aerocap::engine::run_batch(&cfg, &[spec]);
        assert_eq!(
            crate::lanes::bits(&out[0].summary),
            crate::lanes::bits(&nominal),
            "case {id}"
        );
    }
}

#[test]
fn validation_dispersion_draws_match_their_distributions() {
    // 10^5 draws per parameter: mean and standard deviation within 4 standard errors of the
    // distribution's (normal sigma; uniform half-width / sqrt(3); truncated normal at +-3
    // sigma: sigma * sqrt(1 - 2*3*phi(3)/(2*Phi(3)-1)) = 0.98658 sigma).
    let s = scenario(&[
        "dispersions.entry_speed_distribution=normal",
        "dispersions.entry_speed_sigma_km_s=0.01",
        "dispersions.flight_path_angle_distribution=truncated-normal",
        "dispersions.flight_path_angle_sigma_deg=0.2",
        "dispersions.density_bias_distribution=uniform",
        "dispersions.density_bias_half_width=0.3",
    ]);
    let cfg = config(&s);
    let n = 100_000;
    let draws: Vec<_> = (0..n)
        .map(|id| draw_case(&s, &cfg, 2024, n, id, false).1)
        .collect();
    let check = |name: &str, xs: Vec<f64>, mean: f64, sd: f64| {
        let m = xs.iter().sum::<f64>() / n as f64;
        let v = xs.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n as f64 - 1.0);
        let se_mean = sd / (n as f64).sqrt();
        // Normal-theory SE of the SD; uniform and truncated normal have lower kurtosis, so
        // their true SE is smaller still.
        let se_sd = sd / (2.0 * (n as f64 - 1.0)).sqrt();
        println!(
            "{name}: mean {m:.6} (expect {mean}), sd {:.6} (expect {sd:.6})",
            v.sqrt()
        );
        assert!((m - mean).abs() < 4.0 * se_mean, "{name} mean {m}");
        assert!(
            (v.sqrt() - sd).abs() < 4.0 * se_sd,
            "{name} sd {}",
            v.sqrt()
        );
    };
    check(
        "entry speed",
        draws.iter().map(|d| d.entry_speed_km_s).collect(),
        6.0,
        0.01,
    );
    check(
        "flight-path angle",
        draws.iter().map(|d| d.flight_path_angle_deg).collect(),
        -15.0,
        0.2 * 0.986_58,
    );
    assert!(
        draws
            .iter()
            .all(|d| (d.flight_path_angle_deg + 15.0).abs() <= 0.6 + 1e-12),
        "truncated at 3 sigma"
    );
    check(
        "density bias",
        draws.iter().map(|d| d.density_bias).collect(),
        1.0,
        0.3 / 3f64.sqrt(),
    );
    assert!(draws.iter().all(|d| (d.density_bias - 1.0).abs() <= 0.3));
}

/// The corridor job over `speeds` x `fpas`, theoretical corridor to 0.01 deg, quietly.
fn corridor_of(
    s: &aerocap::scenario::Scenario,
    speeds: &[f64],
    fpas: &[f64],
) -> aerocap::corridor::jobs::CorridorRun {
    aerocap::corridor::jobs::corridor(s, speeds, fpas, 0.01, aerocap::output::ProgressMode::Quiet)
        .unwrap()
}

#[test]
fn validation_corridor_maps_have_the_thesis_shape() {
    // Every thesis configuration (section 4.3): crash (or a structural limit) at the steep end,
    // target miss at the shallow end; the baseline matches at 6 km/s around -15 deg.
    let speeds = [5.0, 6.0, 7.0];
    let fpas: Vec<f64> = (0..=50).map(|i| -30.0 + 0.5 * i as f64).collect();
    for (ld, beta) in [
        (1.5, 1025.0),
        (1.0, 1025.0),
        (2.0, 1025.0),
        (1.5, 683.33),
        (1.5, 1366.67),
    ] {
        let s = scenario(&[
            &format!("vehicle.lift_to_drag={ld}"),
            &format!("vehicle.ballistic_coefficient_kg_m2={beta}"),
        ]);
        let r = corridor_of(&s, &speeds, &fpas);
        for (k, v) in speeds.iter().enumerate() {
            let row = &r.summaries[k * fpas.len()..(k + 1) * fpas.len()];
            let steep = row[0].outcome;
            let shallow = row[fpas.len() - 1].outcome;
            assert!(
                matches!(
                    steep,
                    aerocap::engine::Outcome::Crash | aerocap::engine::Outcome::StructureFailure
                ),
                "L/D {ld} beta {beta} {v} km/s: steep end {steep:?}"
            );
            assert_eq!(
                shallow,
                aerocap::engine::Outcome::TargetMiss,
                "L/D {ld} beta {beta} {v} km/s: shallow end"
            );
        }
        if (ld, beta) == (1.5, 1025.0) {
            let mid = &r.summaries[fpas.len()..2 * fpas.len()];
            for g in [-16.0, -15.5, -15.0, -14.5, -14.0] {
                let i = fpas.iter().position(|&x| x == g).unwrap();
                assert_eq!(
                    mid[i].outcome,
                    aerocap::engine::Outcome::TargetMatch,
                    "6 km/s, {g} deg"
                );
            }
            let band = r.capturable.iter().find(|b| b.speed_km_s == 6.0).unwrap();
            assert!(band.fpa_steep_deg.unwrap() <= -15.0 && band.fpa_shallow_deg.unwrap() >= -15.0);
            // The theoretical corridor contains the guided one.
            let t = r.theoretical.iter().find(|t| t.speed_km_s == 6.0).unwrap();
            assert!(
                t.fpa_undershoot_deg.unwrap() < band.fpa_steep_deg.unwrap()
                    && t.fpa_overshoot_deg.unwrap() > band.fpa_shallow_deg.unwrap(),
                "{t:?} vs {band:?}"
            );
        }
    }
}

#[test]
fn invariance_dispersion_draws_per_parameter_streams() {
    // The same seed draws the same inputs whatever the guidance law, and a parameter's draw
    // does not move when another parameter's distribution is switched off.
    let base = scenario(&[]);
    let fn_s = scenario(&["guidance.mode=fnpag"]);
    let no_heading = scenario(&["dispersions.heading_distribution=none"]);
    for id in [0, 1, 77, 123_456] {
        let a = draw_case(&base, &config(&base), 5, 200_000, id, false).1;
        let b = draw_case(&fn_s, &config(&fn_s), 5, 200_000, id, false).1;
        let c = draw_case(&no_heading, &config(&no_heading), 5, 200_000, id, false).1;
        assert_eq!(a, b, "case {id}: law changed the draws");
        assert_eq!(
            a.flight_path_angle_deg.to_bits(),
            c.flight_path_angle_deg.to_bits()
        );
        assert_eq!(a.density_bias.to_bits(), c.density_bias.to_bits());
        assert_eq!(
            c.heading_deg, base.entry.heading_deg,
            "heading not dispersed"
        );
        assert_ne!(a.heading_deg, base.entry.heading_deg);
    }
}

/// Beyond `EXACT_LIMIT` values the percentiles come from the DDSketch: each within its stated
/// relative error of the exact linear-interpolation percentile (plus the spacing of adjacent
/// order statistics, which the sketch's rounding to a rank may cross).
#[test]
fn validation_quantile_sketch_within_its_error_bound() {
    use aerocap::campaign::{percentile, stats::SKETCH_RELATIVE_ERROR, Quantiles};
    let n = 3 * aerocap::campaign::stats::EXACT_LIMIT;
    let mut rng = aerocap::rng::CaseRng::new(7, 0, 0);
    // A delta-V-like positive quantity and an apoapsis-error-like one crossing zero.
    type Draw = Box<dyn FnMut(&mut aerocap::rng::CaseRng) -> f64>;
    let draws: [(&str, Draw); 2] = [
        (
            "uniform 150..450",
            Box::new(|r| 150.0 + 300.0 * r.uniform()),
        ),
        ("normal(0, 5)", Box::new(|r| 5.0 * r.normal())),
    ];
    for (what, mut draw) in draws {
        let mut q = Quantiles::default();
        let mut all = Vec::with_capacity(n);
        for _ in 0..n {
            let x = draw(&mut rng);
            q.push(x);
            all.push(x);
        }
        all.sort_by(f64::total_cmp);
        let p = q.finish();
        assert_eq!(
            p.method,
            format!("ddsketch-{SKETCH_RELATIVE_ERROR}"),
            "{what}"
        );
        assert_eq!(p.count, n);
        assert_eq!(p.max, all.last().copied(), "{what}: max is exact");
        let mean = all.iter().sum::<f64>() / n as f64;
        assert!(
            (p.mean.unwrap() - mean).abs() <= 1e-9 * mean.abs().max(1.0),
            "{what}: mean"
        );
        for (level, got) in [
            (0.01, p.p1),
            (0.05, p.p5),
            (0.5, p.p50),
            (0.95, p.p95),
            (0.99, p.p99),
        ] {
            let exact = percentile(&all, level).unwrap();
            let i = (level * (n - 1) as f64) as usize;
            let spacing = all[i + 1] - all[i.saturating_sub(1)];
            let tol = SKETCH_RELATIVE_ERROR * exact.abs() + spacing;
            let got = got.unwrap();
            assert!(
                (got - exact).abs() <= tol,
                "{what} p{}: {got} vs exact {exact} (tol {tol})",
                level * 100.0
            );
        }
        let k = (n as f64 * 0.001).ceil() as usize;
        let cvar = all[n - k..].iter().sum::<f64>() / k as f64;
        let got = p.cvar99_9.unwrap();
        assert!(
            (got - cvar).abs() <= SKETCH_RELATIVE_ERROR * cvar.abs(),
            "{what} cvar: {got} vs {cvar}"
        );
    }
}

/// docs/datasets.md is the generated column reference, and the published datasets carry
/// exactly the defined columns in the defined order.
#[test]
fn regression_dataset_columns_are_the_schema() {
    let doc =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/datasets.md")).unwrap();
    assert!(
        doc == aerocap::datasets::markdown(),
        "docs/datasets.md is stale: run `cargo run -- datasets > docs/datasets.md`"
    );
    let names = |path: &Path| -> Vec<String> {
        let f = std::fs::File::open(path).unwrap();
        let b = parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder::try_new(f).unwrap();
        b.schema()
            .fields()
            .iter()
            .map(|f| f.name().clone())
            .collect()
    };
    let def = |fields: &[&str]| fields.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    let summary: Vec<&str> = aerocap::schema::SUMMARY.iter().map(|f| f.name).collect();
    let draws: Vec<&str> = aerocap::campaign::columns::DRAWS
        .iter()
        .map(|f| f.name)
        .collect();
    let d = tmpdir("schema-mc");
    campaign::run(&scenario(&[]), &opts(&d, 10, Shard { index: 0, count: 1 })).unwrap();
    assert_eq!(
        names(&d.join("cases.parquet")),
        def(&[draws.clone(), summary.clone()].concat())
    );
    let _ = std::fs::remove_dir_all(&d);
    let d = tmpdir("schema-traj");
    std::fs::create_dir_all(&d).unwrap();
    let p = d.join("trajectory.parquet");
    aerocap::simulate::simulate_to(&scenario(&[]), Some(&p), &[]).unwrap();
    let traj: Vec<&str> = aerocap::schema::TRAJECTORY.iter().map(|f| f.name).collect();
    assert_eq!(names(&p), def(&traj));
    // Every column the statistics read is a defined one.
    for c in aerocap::campaign::publish::READ_COLUMNS {
        assert!(
            summary.contains(&c) || draws.contains(&c),
            "{c} is read but not defined"
        );
    }
    let _ = std::fs::remove_dir_all(&d);
}

/// Issue 23, finding 1: a campaign is identified by the content of the files its scenario
/// reads, not their paths. A wind table edited after 2 parts: `--resume` refuses, naming the
/// key and both hashes; shards flown with different contents of one path do not merge.
#[test]
fn regression_resume_and_merge_refuse_a_changed_input_file() {
    let d = tmpdir("mc-input-file");
    std::fs::create_dir_all(&d).unwrap();
    let wind = d.join("wind.csv");
    let write_wind = |east: f64| {
        std::fs::write(
            &wind,
            format!("altitude_km,east_m_s,north_m_s\n0,{east},0\n200,{east},0\n"),
        )
        .unwrap()
    };
    write_wind(10.0);
    let s = scenario(&[&format!("atmosphere.wind_table_file={}", wind.display())]);
    let run_dir = d.join("run");
    let mut o = opts(&run_dir, 120, Shard::WHOLE);
    o.stop_after_parts = Some(2);
    let first = campaign::run(&s, &o).unwrap();
    assert!(!first.complete);
    write_wind(20.0);
    o.stop_after_parts = None;
    o.resume = true;
    let e = campaign::run(&s, &o).unwrap_err().to_string();
    assert!(
        e.contains("atmosphere.wind_table_file") && e.matches("sha256").count() == 2,
        "{e}"
    );
    // Two shards of one campaign, the table edited between them.
    let shard = |k: u64, east: f64| {
        write_wind(east);
        let sd = d.join(format!("shard{k}"));
        campaign::run(&s, &opts(&sd, 40, Shard { index: k, count: 2 })).unwrap();
        sd
    };
    let (a, b) = (shard(0, 10.0), shard(1, 20.0));
    let e = campaign::merge(&d.join("merged"), &[a, b], "test", false)
        .unwrap_err()
        .to_string();
    assert!(e.contains("atmosphere.wind_table_file"), "{e}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn validation_corridor_map_draws_the_corridor_edges() {
    // Issue 24: the map draws the theoretical corridor (black: full lift up reaching the
    // target, full lift down) and the steep edge within the limits (gold), one vertex per
    // speed whose edge lies on the grid: the SVG's 3-pixel polylines of those colours carry
    // exactly those vertices.
    let speeds = [5.0, 5.5, 6.0, 6.5, 7.0];
    let fpas: Vec<f64> = (0..=50).map(|i| -30.0 + 0.5 * i as f64).collect();
    let s = scenario(&[]);
    let r = corridor_of(&s, &speeds, &fpas);
    let d = tmpdir("corridor-edges");
    aerocap::corridor::jobs::write_corridor(&d, &r, &s, "test", "edges", "map").unwrap();
    let svg = std::fs::read_to_string(d.join("map.svg")).unwrap();
    let vertices = |color: &str| -> Vec<usize> {
        svg.split("<polyline")
            .skip(1)
            .filter(|p| p.contains(&format!("stroke=\"{color}\" stroke-width=\"3\"")))
            .map(|p| {
                let pts = p
                    .split("points=\"")
                    .nth(1)
                    .unwrap()
                    .split('"')
                    .next()
                    .unwrap();
                pts.split_whitespace().count()
            })
            .collect()
    };
    let on_grid = |f: fn(&aerocap::corridor::bands::TheoreticalCorridor) -> Option<f64>| {
        r.theoretical
            .iter()
            .filter_map(f)
            .filter(|x| (-30.25..=-4.75).contains(x))
            .count()
    };
    let black = vertices("#000000");
    let lift_up = on_grid(|t| t.fpa_undershoot_deg);
    let lift_down = on_grid(|t| t.fpa_overshoot_deg);
    assert_eq!(black, vec![lift_up, lift_down], "{svg:.0}");
    assert_eq!(
        lift_down,
        speeds.len(),
        "every speed has its overshoot edge on the grid"
    );
    let gold = vertices("#FFD700");
    assert_eq!(gold, vec![on_grid(|t| t.fpa_constrained_steep_deg)]);
    assert!(gold[0] >= 2, "the within-limits edge is drawn");
    let _ = std::fs::remove_dir_all(&d);
}
