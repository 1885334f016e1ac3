//! The binary as a user runs it.

use crate::common::tmpdir;
use std::process::Command;

fn aerocap(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_aerocap"))
        .args(args)
        .output()
        .expect("run aerocap")
}

#[test]
fn validation_cli_simulate_json_is_one_object() {
    let o = aerocap(&["simulate", "--json"]);
    assert!(o.status.success());
    let stdout = String::from_utf8(o.stdout).unwrap();
    assert_eq!(stdout.trim().lines().count(), 1);
    let v: serde_json::Value = serde_json::from_str(stdout.trim()).unwrap();
    for k in [
        "outcome",
        "captured",
        "apoapsis_altitude_km",
        "periapsis_altitude_km",
        "inclination_deg",
        "exit_time_s",
        "time_to_apoapsis_s",
        "min_altitude_km",
        "peak_g_load",
        "peak_heat_flux_w_cm2",
        "heat_load_kj_cm2",
        "peak_dynamic_pressure_kpa",
        "dv_periapsis_raise_m_s",
        "dv_apoapsis_correction_m_s",
        "dv_plane_change_m_s",
        "dv_total_m_s",
    ] {
        assert!(v.get(k).is_some(), "missing key {k}");
    }
    assert_eq!(v["outcome"], "target_match");
}

#[test]
fn validation_cli_bad_input_exits_with_one_line() {
    for args in [
        vec!["simulate", "--set", "vehicle.mass_kg=-3"],
        vec!["simulate", "--set", "entry.altitude_km=nan"],
        vec!["simulate", "--scenario", "/nonexistent/s.toml"],
        vec!["budget", "--set", "budget.isp_s=0"],
    ] {
        let o = aerocap(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8(o.stderr).unwrap();
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
        assert!(
            err.starts_with("error: ") && !err.contains("panicked"),
            "{err}"
        );
    }
}

#[test]
fn validation_cli_trajectory_parquet() {
    use parquet::file::reader::{FileReader, SerializedFileReader};
    let dir = std::env::temp_dir().join(format!("aerocap-cli-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let o = aerocap(&["simulate", "--json", "--out", dir.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let path = dir.join("trajectory.parquet");
    let names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    assert_eq!(
        names,
        vec!["trajectory.parquet".to_string()],
        "no temporary file left behind"
    );
    let r = SerializedFileReader::new(std::fs::File::open(&path).unwrap()).unwrap();
    let md = r.metadata().file_metadata();
    let steps = v["steps"].as_u64().unwrap() as i64;
    assert_eq!(
        md.num_rows(),
        steps + 1,
        "one row per step plus the entry state"
    );
    let cols: Vec<String> = md
        .schema_descr()
        .columns()
        .iter()
        .map(|c| c.name().to_string())
        .collect();
    for c in [
        "time_s",
        "altitude_km",
        "bank_deg",
        "heat_load_kj_cm2",
        "lateral_speed_km_s",
        "vz_km_s",
    ] {
        assert!(cols.contains(&c.to_string()), "missing column {c}");
    }
    for c in [
        "phase",
        "desired_bank_deg",
        "commanded_bank_deg",
        "predicted_apoapsis_km",
        "density_bias_estimate",
    ] {
        assert!(cols.contains(&c.to_string()), "missing guidance column {c}");
    }
    assert_eq!(cols.len(), 28);
    let kv = md.key_value_metadata().unwrap();
    let toml = kv
        .iter()
        .find(|k| k.key == "aerocap.scenario_toml")
        .and_then(|k| k.value.clone())
        .unwrap();
    // The embedded scenario round-trips through the file's metadata.
    let back = aerocap::setup::parse_with_overrides(Some(&toml), &[]).unwrap();
    assert_eq!(back, aerocap::scenario::Scenario::default_thesis());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn validation_cli_budget_json() {
    let o = aerocap(&["budget", "--json"]);
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!((v["dv_mars_insertion_km_s"].as_f64().unwrap() - 2.0703).abs() < 1e-4);
}

#[test]
fn invariance_compare_flies_the_same_draws_under_each_law() {
    use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
    let dir = std::env::temp_dir().join(format!("aerocap-compare-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let o = aerocap(&[
        "compare",
        "--modes",
        "predguid,fnpag",
        "--cases",
        "24",
        "--seed",
        "5",
        "--quiet",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let inputs = |mode: &str| -> Vec<String> {
        let f = std::fs::File::open(dir.join(mode).join("cases.parquet")).unwrap();
        let r = ParquetRecordBatchReaderBuilder::try_new(f)
            .unwrap()
            .build()
            .unwrap();
        let mut rows = vec![];
        for b in r {
            let b = b.unwrap();
            for name in [
                "case_id",
                "entry_speed_km_s",
                "flight_path_angle_deg",
                "density_bias",
            ] {
                rows.push(format!("{:?}", b.column_by_name(name).unwrap()));
            }
        }
        rows
    };
    assert_eq!(
        inputs("predguid"),
        inputs("fnpag"),
        "the laws flew different cases"
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("compare.json")).unwrap()).unwrap();
    assert_eq!(v["laws"].as_array().unwrap().len(), 2);
    assert_eq!(v["laws"][1]["stats"]["cases"], 24);
    let both = v["paired"][0]["cases_both_captured"].as_u64().unwrap();
    let cap = |i: usize| v["laws"][i]["stats"]["captured"].as_u64().unwrap();
    assert!(both <= cap(0).min(cap(1)) && both + 24 >= cap(0) + cap(1));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn cli_json_errors_are_one_object_on_stdout() {
    // Issue 24: with --json an error is one JSON object on stdout ({"error", "field",
    // "value"}), with the same exit code as the text error (2); stderr stays empty of it.
    for (args, field, value) in [
        (
            vec![
                "simulate",
                "--json",
                "--set",
                "entry.flight_path_angle_deg=5",
            ],
            Some("entry.flight_path_angle_deg"),
            Some("5"),
        ),
        (
            vec![
                "montecarlo",
                "--json",
                "--cases",
                "3",
                "--out",
                "/nonexistent/x",
                "--set",
                "vehicle.lift_to_drg=1",
            ],
            Some("vehicle.lift_to_drg"),
            None,
        ),
        (vec!["simulate", "--json", "--bogus"], None, None),
    ] {
        let o = aerocap(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let stdout = String::from_utf8(o.stdout).unwrap();
        assert_eq!(stdout.trim().lines().count(), 1, "{args:?}: {stdout}");
        let v: serde_json::Value = serde_json::from_str(stdout.trim()).unwrap();
        assert!(v["error"].as_str().is_some_and(|e| !e.is_empty()), "{v}");
        assert_eq!(v["field"].as_str(), field, "{args:?}: {v}");
        assert_eq!(v["value"].as_str(), value, "{args:?}: {v}");
        // Without --json the same error is one line on stderr.
        let plain: Vec<&str> = args.iter().copied().filter(|a| *a != "--json").collect();
        let p = aerocap(&plain);
        assert_eq!(p.status.code(), Some(2));
        assert!(String::from_utf8_lossy(&p.stderr).starts_with("error: "));
    }
}

#[test]
fn cli_montecarlo_json_is_the_summary_layout() {
    // Issue 24: montecarlo --json prints summary.json's keys at its top level (equal
    // values), the run's facts under "run".
    let dir = std::env::temp_dir().join(format!("aerocap-mcjson-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let o = aerocap(&[
        "montecarlo",
        "--json",
        "--quiet",
        "--cases",
        "16",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let file: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    for (k, want) in file.as_object().unwrap() {
        assert_eq!(&v[k], want, "{k}");
    }
    assert_eq!(v["run"]["cases_run"], 16);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn cli_a_table_file_the_model_does_not_read_is_an_error() {
    // Issue 24, no silent keys: atmosphere.table_file under the COSPAR model flew COSPAR.
    let o = aerocap(&["simulate", "--set", "atmosphere.table_file=/x.csv"]);
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        e.contains("atmosphere.table_file") && e.contains("no effect"),
        "{e}"
    );
}

#[test]
fn cli_simulate_plots_draw_the_histories_naming_the_law() {
    // Issue 24: `simulate --out DIR --plots` draws altitude, speed, bank, g-load, heat flux
    // and lateral speed against time, each title naming the law and planet; `--plots`
    // without `--out` is a usage error naming --out.
    let d = tmpdir("simulate-plots");
    let o = aerocap(&[
        "simulate",
        "--set",
        "guidance.mode=fnpag",
        "--out",
        d.to_str().unwrap(),
        "--plots",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for stem in [
        "altitude",
        "speed",
        "bank",
        "g_load",
        "heat_flux",
        "lateral_speed",
    ] {
        let svg = std::fs::read_to_string(d.join(format!("{stem}.svg"))).unwrap();
        assert!(
            svg.contains("fnpag, mars"),
            "{stem}: the title names the law"
        );
        assert!(
            std::fs::metadata(d.join(format!("{stem}.png")))
                .unwrap()
                .len()
                > 1000
        );
    }
    let o = aerocap(&["simulate", "--plots"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--out"));
    let _ = std::fs::remove_dir_all(&d);
}

/// Issue 24 ("Names say what they hold"): in the relative frame the corridor's speed columns
/// hold relative speeds and say so: `entry_speed_km_s` (cases and corridor) equals the grid's
/// speeds as written, the frame is in each file's metadata (`aerocap.entry_frame`) and the
/// map's speed axis names it (it read "entry inertial speed" over relative speeds).
#[test]
fn cli_corridor_speed_columns_name_their_frame() {
    use parquet::file::reader::{FileReader, SerializedFileReader};
    let d = tmpdir("corridor-frame");
    let o = aerocap(&[
        "corridor",
        "--quiet",
        "--set",
        "entry.frame=relative",
        "--set",
        "entry.relative_speed_km_s=5.8",
        "--speeds",
        "5.5:6.0:0.5",
        "--fpas",
        "-13:-12:1",
        "--out",
        d.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for (file, rows) in [("cases.parquet", 4), ("corridor.parquet", 2)] {
        let path = d.join(file);
        let speeds = aerocap::output::read_f64(&path, &["entry_speed_km_s"]).unwrap();
        let mut got: Vec<f64> = speeds[0].iter().map(|v| v.unwrap()).collect();
        got.dedup();
        assert_eq!(got, vec![5.5, 6.0], "{file}");
        assert_eq!(speeds[0].len(), rows, "{file}");
        let r = SerializedFileReader::new(std::fs::File::open(&path).unwrap()).unwrap();
        let kv = r
            .metadata()
            .file_metadata()
            .key_value_metadata()
            .unwrap()
            .clone();
        let frame = kv.iter().find(|k| k.key == "aerocap.entry_frame");
        assert_eq!(
            frame.and_then(|k| k.value.as_deref()),
            Some("relative"),
            "{file}"
        );
    }
    let svg = std::fs::read_to_string(d.join("corridor_map.svg")).unwrap();
    assert!(
        svg.contains("entry speed (relative frame) [km/s]"),
        "map axis"
    );
    assert!(!svg.contains("inertial speed"), "map axis");
    // Clean tick labels: the numbers as written ("6", not "6.0").
    let ticks: Vec<&str> = svg
        .split("</text>")
        .filter_map(|t| t.rsplit('>').next().map(str::trim))
        .filter(|t| t.parse::<f64>().is_ok())
        .collect();
    assert!(ticks.len() >= 4, "{ticks:?}");
    assert!(ticks.iter().all(|t| !t.ends_with(".0")), "{ticks:?}");
    assert!(ticks.contains(&"-13") && ticks.contains(&"6"), "{ticks:?}");
    // The Monte Carlo's entry_speed_km_s says its frame the same way.
    let mc = d.join("mc");
    let o = aerocap(&[
        "montecarlo",
        "--quiet",
        "--cases",
        "4",
        "--set",
        "entry.frame=relative",
        "--set",
        "entry.relative_speed_km_s=5.8",
        "--out",
        mc.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let r =
        SerializedFileReader::new(std::fs::File::open(mc.join("cases.parquet")).unwrap()).unwrap();
    let kv = r
        .metadata()
        .file_metadata()
        .key_value_metadata()
        .unwrap()
        .clone();
    let frame = kv.iter().find(|k| k.key == "aerocap.entry_frame");
    assert_eq!(frame.and_then(|k| k.value.as_deref()), Some("relative"));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn cli_throughput_reports_the_stepping_alone_limit() {
    // The limit is the batch's own lane-steps at the kernels' measured cost (issue 26): its
    // rate recomputed from the reported counts and costs, the share of it, and the kernel
    // each law's predictor steps with (PredGuid fixed / tiered RK4, FNPAG adaptive RK45).
    for (mode, kernel) in [
        ("predguid", "rk4"),
        ("fnpag", "rk45"),
        ("constant-bank", "none"),
    ] {
        let o = aerocap(&[
            "throughput",
            "--cases",
            "24",
            "--json",
            "--set",
            &format!("guidance.mode={mode}"),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let f = |k: &str| {
            v[k].as_f64()
                .unwrap_or_else(|| panic!("{mode}: {k} in {v}"))
        };
        assert_eq!(v["predictor_kernel"], kernel, "{mode}");
        let truth = f("truth_ns_per_lane_step");
        let pred = f("predictor_ns_per_lane_step");
        assert!(
            truth > 0.0 && (pred > 0.0) == (kernel != "none"),
            "{mode}: {v}"
        );
        let ns = f("lane_steps") * truth + f("predictor_lane_steps") * pred;
        let limit = f("threads") * f("cases") / (ns * 1e-9);
        assert!(
            ((f("stepping_alone_cases_per_s") - limit) / limit).abs() < 1e-12,
            "{mode}"
        );
        assert!((f("fraction_of_stepping_alone") - f("cases_per_s") / limit).abs() < 1e-12);
        assert_eq!(f("truth_lane_steps_per_case"), f("lane_steps") / f("cases"));
    }
}

#[test]
fn cli_a_law_without_its_stress_reserve_is_cautioned_before_it_flies() {
    // Issue 21: no silent collapse. The Uranus reference's FNPAG scan finds no phase-2 bank
    // that passes every stress flight of its dispersions (docs/guidance.md: 94.5 % of 4,000
    // cases); the thesis default's passes. The campaign says so on stderr before it flies,
    // with the same words `aerocap scenario` prints; the default says nothing.
    let dir = tmpdir("caution");
    let uranus = "data/scenarios/uranus_reference.toml";
    let run = |extra: &[&str], out: &str| {
        let out = dir.join(out);
        let mut args = vec![
            "montecarlo",
            "--cases",
            "8",
            "--seed",
            "1",
            "--quiet",
            "--out",
        ];
        args.push(out.to_str().unwrap());
        args.extend_from_slice(extra);
        let o = aerocap(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8_lossy(&o.stderr).to_string()
    };
    let err = run(&["--scenario", uranus], "uranus");
    let line = err
        .lines()
        .find(|l| l.starts_with("caution: guidance.fnpag: no sigma_d_deg in [90, 180] deg"))
        .unwrap_or_else(|| panic!("no caution in: {err}"));
    let text = line.trim_start_matches("caution: guidance.fnpag: ");
    let sc = aerocap(&["scenario", "--scenario", uranus]);
    let printed = String::from_utf8_lossy(&sc.stdout);
    assert!(printed.contains(&format!("# CAUTION: {text}")), "{printed}");
    assert!(text.contains("stress cases match (first miss: "), "{text}");
    let quiet = run(&[], "default");
    assert!(!quiet.contains("caution"), "{quiet}");
    // A law that flies no plan bank is stress-flown all the same: Titan's PredGuid (no
    // energy management) misses stress flights (docs/guidance.md: 99.70 % of 4,000 cases).
    let titan = aerocap(&[
        "scenario",
        "--scenario",
        "data/scenarios/titan_reference.toml",
        "--set",
        "guidance.mode=predguid",
    ]);
    let printed = String::from_utf8_lossy(&titan.stdout);
    assert!(
        printed
            .contains("# CAUTION: with energy_management = 0 (no plan bank), the stress flights"),
        "{printed}"
    );
}

#[test]
fn invariance_derived_values_whatever_threads() {
    // Setup's plan-bank scan checks its candidates in waves of one per thread and reads the
    // verdicts in scan order: the derived values and their account are the one-thread
    // scan's whatever the thread count (FNPAG's default stops at 145 deg, the twelfth bank:
    // the end of a wave of 2, the second of a wave of 5, whose last three checks are not
    // read).
    let derived = |threads: &str| {
        let o = aerocap(&[
            "scenario",
            "--set",
            "guidance.mode=fnpag",
            "--set",
            &format!("sim.threads={threads}"),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let text = String::from_utf8(o.stdout).unwrap();
        let block: Vec<String> = text
            .lines()
            .skip_while(|l| !l.starts_with("# Derived at setup"))
            .take_while(|l| l.starts_with('#'))
            .map(String::from)
            .collect();
        assert!(block.iter().any(|l| l.contains("sigma_d_deg = ")), "{text}");
        block
    };
    let one = derived("1");
    assert_eq!(derived("2"), one);
    assert_eq!(derived("5"), one);
}

#[test]
fn invariance_scenario_printed_derived_values_fly_the_same_case() {
    // `aerocap scenario` prints each derived value as a scenario writes it (a word where the
    // key takes words: energy_management = "cruise", not its metadata's 1; a period as the
    // whole command periods it flies: Titan's 8.18 s targeting period as 8): set back as
    // explicit keys they fly the same case, bit for bit (the thesis vehicle, and Titan's
    // slow entry under both laws, where the similarity rules move every value).
    let titan = "data/scenarios/titan_reference.toml";
    for (scenario, law) in [
        (None, "predguid"),
        (Some(titan), "predguid"),
        (Some(titan), "fnpag"),
    ] {
        let run = |cmd: &str, sets: &[String]| {
            let mut a = vec![
                cmd.to_string(),
                "--set".into(),
                format!("guidance.mode={law}"),
            ];
            if let Some(f) = scenario {
                a.extend(["--scenario".to_string(), f.to_string()]);
            }
            for kv in sets {
                a.extend(["--set".to_string(), kv.clone()]);
            }
            if cmd == "simulate" {
                a.push("--json".into());
            }
            let refs: Vec<&str> = a.iter().map(String::as_str).collect();
            let o = aerocap(&refs);
            assert!(
                o.status.success(),
                "{a:?}: {}",
                String::from_utf8_lossy(&o.stdout)
            );
            String::from_utf8(o.stdout).unwrap()
        };
        let printed = run("scenario", &[]);
        let head = format!("# Derived at setup for [guidance.{law}]");
        let keys: Vec<String> = printed
            .lines()
            .skip_while(|l| !l.starts_with(&head))
            .skip(1)
            .take_while(|l| l.starts_with("#   "))
            .map(|l| {
                let kv = l.trim_start_matches("#   ").split(" (").next().unwrap();
                format!("guidance.{law}.{}", kv.replacen(" = ", "=", 1))
            })
            .collect();
        assert!(keys.len() >= 6, "{law} {scenario:?}: {keys:#?}");
        if scenario.is_none() {
            let word = "guidance.predguid.energy_management=\"cruise\"".to_string();
            assert!(keys.contains(&word), "{keys:#?}");
        }
        assert_eq!(
            run("simulate", &keys),
            run("simulate", &[]),
            "{law} {scenario:?}"
        );
    }
    // The metadata's number for a word key names the words.
    let o = aerocap(&[
        "simulate",
        "--json",
        "--set",
        "guidance.predguid.energy_management=1",
    ]);
    let err = String::from_utf8_lossy(&o.stdout);
    let v: serde_json::Value = serde_json::from_str(err.trim()).unwrap();
    let message = v["error"].as_str().unwrap();
    assert!(
        message.contains(r#"expected "auto", "cruise" or "none", found 1"#),
        "{err}"
    );
    // With --json the error names the field and the value set on the command line.
    assert_eq!(v["field"], "guidance.predguid.energy_management");
    assert_eq!(v["value"], "1");
}
