//! The binary at the edges of its environment (issue 23, "No panic at the edges"): a reader
//! that closed its end of the pipe, and arguments that are not UTF-8.

use super::common::tmpdir;
use std::os::unix::ffi::OsStrExt;
use std::os::unix::process::ExitStatusExt;
use std::process::{Command, Stdio};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_aerocap"))
}

/// Run `args` with stdout a pipe whose reading end is closed before the command starts
/// writing: every write fails with EPIPE. Returns (exit status, stderr).
fn with_closed_stdout(args: &[String]) -> (std::process::ExitStatus, String) {
    let mut child = bin()
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn aerocap");
    drop(child.stdout.take());
    let out = child.wait_with_output().expect("wait");
    (
        out.status,
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn s(v: &[&str]) -> Vec<String> {
    v.iter().map(|x| x.to_string()).collect()
}

/// Every command, stdout closed: no panic; the process ends by SIGPIPE (the shell's 141), as
/// `cat` does, or succeeds; the files a campaign wrote before printing are complete.
#[test]
fn cli_every_command_with_stdout_closed() {
    let d = tmpdir("closed-stdout");
    std::fs::create_dir_all(&d).unwrap();
    let p = |name: &str| d.join(name).to_string_lossy().into_owned();
    let table = d.join("cases.csv");
    std::fs::write(&table, "entry.flight_path_angle_deg\n-15.0\n-14.5\n").unwrap();
    // Two shards to merge (stdout kept open here).
    for k in 0..2 {
        let st = bin()
            .args(["montecarlo", "--cases", "8", "--seed", "3", "--quiet"])
            .args([
                "--shard",
                &format!("{k}/2"),
                "--out",
                &p(&format!("shard{k}")),
            ])
            .output()
            .unwrap();
        assert!(
            st.status.success(),
            "{}",
            String::from_utf8_lossy(&st.stderr)
        );
    }
    let commands: Vec<(Vec<String>, Option<String>)> = vec![
        (s(&["scenario"]), None),
        (s(&["scenario", "--raw"]), None),
        (s(&["simulate"]), None),
        (s(&["simulate", "--json"]), None),
        (s(&["budget"]), None),
        (s(&["budget", "--json"]), None),
        (s(&["datasets"]), None),
        (s(&["throughput", "--cases", "16"]), None),
        (
            s(&[
                "corridor",
                "--speeds",
                "6:6:1",
                "--fpas",
                "-15:-14:1",
                "--quiet",
                "--out",
                &p("corridor"),
            ]),
            Some(p("corridor/corridor.parquet")),
        ),
        (
            s(&[
                "montecarlo",
                "--cases",
                "8",
                "--seed",
                "1",
                "--quiet",
                "--out",
                &p("mc"),
            ]),
            Some(p("mc/summary.json")),
        ),
        (
            s(&[
                "montecarlo",
                "--cases",
                "8",
                "--seed",
                "1",
                "--quiet",
                "--json",
                "--out",
                &p("mcj"),
            ]),
            Some(p("mcj/summary.json")),
        ),
        (
            s(&[
                "run",
                "--cases",
                &table.to_string_lossy(),
                "--quiet",
                "--out",
                &p("run"),
            ]),
            Some(p("run/cases.parquet")),
        ),
        (
            s(&[
                "merge",
                "--quiet",
                "--out",
                &p("merged"),
                &p("shard0"),
                &p("shard1"),
            ]),
            Some(p("merged/summary.json")),
        ),
        (
            s(&[
                "compare",
                "--modes",
                "predguid,fnpag",
                "--cases",
                "8",
                "--seed",
                "1",
                "--quiet",
                "--out",
                &p("cmp"),
            ]),
            Some(p("cmp/compare.json")),
        ),
        (
            s(&[
                "tune",
                "--law",
                "predguid",
                "--cases",
                "8",
                "--seed",
                "1",
                "--quiet",
                "--out",
                &p("tune"),
            ]),
            Some(p("tune/tune.json")),
        ),
        (
            s(&["study", "thesis", "--out", &p("study")]),
            Some(p("study/report.md")),
        ),
    ];
    for (args, written) in commands {
        let (status, err) = with_closed_stdout(&args);
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert!(
            status.success() || status.signal() == Some(libc::SIGPIPE),
            "{args:?}: {status:?} {err}"
        );
        if let Some(f) = written {
            assert!(std::path::Path::new(&f).is_file(), "{args:?}: {f} missing");
        }
    }
    let _ = std::fs::remove_dir_all(&d);
}

/// A non-UTF-8 argument is one named error line and exit 2, not a panic.
#[test]
fn cli_non_utf8_argument_is_a_named_error() {
    let bad = std::ffi::OsStr::from_bytes(b"/tmp/aerocap-\xff");
    let o = bin()
        .args(["montecarlo", "--cases", "2", "--out"])
        .arg(bad)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(
        err.contains("argument 5") && err.contains("not valid UTF-8"),
        "{err}"
    );
}

/// `compare` checks every mode before it flies any (issue 23: `--modes fnpag,nonsense` flew
/// every FNPAG case first): a bad or a repeated mode is exit 2 and no campaign directory;
/// an earlier comparison in --out is refused, and replaced with `--overwrite`.
#[test]
fn cli_compare_checks_every_mode_before_flying() {
    let d = tmpdir("compare-modes");
    for (modes, says) in [
        ("fnpag,nonsense", "nonsense"),
        ("predguid,predguid", "named twice"),
    ] {
        let o = bin()
            .args([
                "compare", "--modes", modes, "--cases", "50", "--seed", "1", "--quiet",
            ])
            .arg("--out")
            .arg(&d)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{modes}: {err}");
        assert!(err.contains(says), "{modes}: {err}");
        let first = modes.split(',').next().unwrap();
        assert!(
            !d.join(first).exists(),
            "{modes}: {first} flew before the check"
        );
    }
    // Flown again into the same --out: refused, then replaced with --overwrite (as montecarlo).
    let compare = |extra: &[&str]| {
        bin()
            .args([
                "compare",
                "--modes",
                "predguid,fnpag",
                "--cases",
                "16",
                "--seed",
                "1",
            ])
            .args(["--quiet", "--json", "--out"])
            .arg(&d)
            .args(extra)
            .output()
            .unwrap()
    };
    assert!(compare(&[]).status.success());
    let again = compare(&[]);
    assert_eq!(again.status.code(), Some(2));
    // With --json the refusal is the JSON object on stdout.
    let refusal: serde_json::Value = serde_json::from_slice(&again.stdout).unwrap();
    assert!(
        refusal["error"].as_str().unwrap().contains("--overwrite"),
        "{refusal}"
    );
    let replaced = compare(&["--overwrite"]);
    assert!(
        replaced.status.success(),
        "{}",
        String::from_utf8_lossy(&replaced.stderr)
    );
    let _ = std::fs::remove_dir_all(&d);
}

/// Issue 23, finding 8: the thesis's propulsive comparison is a Mars insertion and `study
/// thesis` a reproduction of its Mars chapter. On the Venus reference both refuse naming the
/// planet and the reason (exit 2, nothing written), rather than a "Mars insertion" from Mars
/// numbers (periapsis -5,320 km before).
#[test]
fn cli_budget_and_study_on_another_planet_refuse_naming_it() {
    let venus = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/data/scenarios/venus_reference.toml"
    );
    let d = tmpdir("study-venus");
    for (args, says) in [
        (vec!["budget", "--scenario", venus], "Mars insertion"),
        (
            vec![
                "study",
                "thesis",
                "--scenario",
                venus,
                "--out",
                d.to_str().unwrap(),
            ],
            "Mars chapter",
        ),
    ] {
        let o = bin().args(&args).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains("venus") && err.contains(says),
            "{args:?}: {err}"
        );
        assert_eq!(err.trim().lines().count(), 1, "{err}");
    }
    assert!(!d.join("report.md").exists());
}

/// Issue 23, finding 9 (messages): a 300-character value is cut in the one-line error (its
/// start and its length), and resuming a finished campaign whose cases.parquet was deleted
/// says it is missing and what to do, not a bare "No such file or directory".
#[test]
fn cli_messages_cut_long_values_and_name_missing_outputs() {
    let long = "x".repeat(300);
    let o = bin()
        .args(["simulate", "--set", &format!("guidance.mode={long}")])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("(302 characters)") && err.len() < 250, "{err}");
    let d = tmpdir("missing-output");
    let mc = |extra: &[&str]| {
        bin()
            .args(["montecarlo", "--cases", "20", "--quiet", "--out"])
            .arg(&d)
            .args(extra)
            .output()
            .unwrap()
    };
    assert!(mc(&[]).status.success());
    std::fs::remove_file(d.join("cases.parquet")).unwrap();
    let o = mc(&["--resume"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("cases.parquet: missing") && err.contains("--overwrite"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&d);
}

/// Issue 24 ("Why", inputs): a speed key of the frame not flown is refused when the user set
/// it (it was silently ignored, byte-identical output); a positive or radian-looking entry
/// angle is refused by every command (it flew and reported "target_miss"); planet names are
/// case-insensitive; a mistyped key or value gets "did you mean".
#[test]
fn cli_inputs_that_cannot_take_effect_or_look_wrong_are_refused() {
    let err = |args: &[&str]| {
        let o = bin().args(args).output().unwrap();
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        String::from_utf8_lossy(&o.stderr).into_owned()
    };
    let e = err(&["simulate", "--set", "entry.relative_speed_km_s=5.0"]);
    assert!(
        e.contains("entry.relative_speed_km_s: has no effect with entry.frame = \"thesis\""),
        "{e}"
    );
    // Issue 26: the adaptive truth's tolerance under the fixed-step integrator.
    let e = err(&["simulate", "--set", "sim.adaptive_tolerance_km_s=1e-7"]);
    assert!(
        e.contains("sim.adaptive_tolerance_km_s: has no effect with sim.integrator = \"rk4\""),
        "{e}"
    );
    // A predictor's slew step cap where nothing slews (the default's ideal actuator), and
    // in FNPAG's adaptive predictor under a rate limit alone (the slew flown exactly); with
    // an acceleration limit it takes effect.
    let e = err(&[
        "simulate",
        "--set",
        "guidance.predguid.predictor.actuator_step_s=1",
    ]);
    assert!(
        e.contains(
            "guidance.predguid.predictor.actuator_step_s: has no effect with an ideal actuator"
        ),
        "{e}"
    );
    let fnpag_cap = [
        "scenario",
        "--set",
        "guidance.mode=fnpag",
        "--set",
        "vehicle.max_bank_rate_deg_s=15",
        "--set",
        "guidance.fnpag.predictor.actuator_step_s=1",
    ];
    let e = err(&fnpag_cap);
    assert!(
        e.contains("has no effect with an adaptive predictor and a rate limit alone"),
        "{e}"
    );
    let with_accel = [
        &fnpag_cap[..],
        &["--set", "vehicle.max_bank_accel_deg_s2=10"],
    ]
    .concat();
    assert!(bin().args(&with_accel).output().unwrap().status.success());
    for cmd in [
        &["simulate"][..],
        &[
            "montecarlo",
            "--cases",
            "4",
            "--quiet",
            "--out",
            "/nonexistent/never-written",
        ][..],
        &["budget"][..],
    ] {
        for (fpa, says) in [("11", "(-90, 0) deg"), ("-0.19", "looks like radians")] {
            let mut a = cmd.to_vec();
            let set = format!("entry.flight_path_angle_deg={fpa}");
            a.extend(["--set", &set]);
            let e = err(&a);
            assert!(e.contains(says), "{a:?}: {e}");
        }
    }
    let json = |name: &str| {
        let o = bin()
            .args([
                "simulate",
                "--json",
                "--set",
                &format!("planet.name={name}"),
            ])
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        o.stdout
    };
    assert_eq!(json("Mars"), json("mars"));
    // planet.name alone flies the planet's own arrival (it flew the Mars entry, 869 km below
    // Neptune's interface, and crashed).
    let neptune: serde_json::Value = serde_json::from_slice(&json("neptune")).unwrap();
    assert_eq!(neptune["captured"], true, "{neptune}");
    assert!(
        neptune["apoapsis_altitude_km"].as_f64().unwrap() > 1000.0,
        "{neptune}"
    );
    let e = err(&["simulate", "--set", "entry.altitud_km=3"]);
    assert!(e.contains("did you mean \"altitude_km\""), "{e}");
    let e = err(&["simulate", "--set", "guidance.mode=fnpg"]);
    assert!(e.contains("did you mean \"fnpag\""), "{e}");
    let e = err(&["simulate", "--set", "planet.name=nepture"]);
    assert!(e.contains("did you mean \"neptune\""), "{e}");
    // A law table's key while another law flies: refused in simulate (PredGuid flies by
    // default) and in compare when no mode of --modes reads it; taken where its law flies.
    let sigma0 = "guidance.fnpag.sigma0_deg=30";
    let e = err(&["simulate", "--set", sigma0]);
    assert!(
        e.contains("guidance.fnpag.sigma0_deg: has no effect with guidance.mode = \"predguid\""),
        "{e}"
    );
    let e = err(&[
        "compare",
        "--modes",
        "predguid,constant-bank",
        "--set",
        sigma0,
        "--out",
        "/nonexistent/x",
    ]);
    assert!(e.contains("add fnpag to --modes"), "{e}");
    let flies = |args: &[&str]| {
        let o = bin().args(args).output().unwrap();
        assert!(
            o.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    };
    flies(&["simulate", "--set", "guidance.mode=fnpag", "--set", sigma0]);
    // The printed scenario carries every law's table at its defaults: read back, it flies.
    let printed = bin().arg("scenario").output().unwrap();
    let file = std::env::temp_dir().join(format!("aerocap-printed-{}.toml", std::process::id()));
    std::fs::write(&file, &printed.stdout).unwrap();
    flies(&["simulate", "--scenario", file.to_str().unwrap()]);
    let _ = std::fs::remove_file(&file);
}

/// Issue 24: compare's progress lines name the law they count, and a line before the first
/// case has flown states that (no "0 / N ... ETA -").
#[test]
fn cli_compare_progress_names_the_law() {
    let d = tmpdir("compare-progress");
    let o = bin()
        .args([
            "compare",
            "--modes",
            "predguid,fnpag",
            "--cases",
            "200",
            "--seed",
            "1",
        ])
        .args(["--progress-every-s", "0.2", "--out"])
        .arg(&d)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let err = String::from_utf8_lossy(&o.stderr);
    let lines: Vec<&str> = err.lines().filter(|l| l.contains(" / 200 cases")).collect();
    assert!(!lines.is_empty(), "{err}");
    for law in ["predguid", "fnpag"] {
        assert!(
            lines
                .iter()
                .any(|l| l.starts_with(&format!("compare {law}: "))),
            "{err}"
        );
    }
    assert!(
        lines
            .iter()
            .all(|l| l.starts_with("compare ") && !l.contains("ETA -")),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&d);
}
