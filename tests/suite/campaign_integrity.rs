//! Campaign integrity through the binary, one table-driven test per finding of issue 8:
//! resume after a kill, one writer, campaign identity, corrupted parts, physical draws,
//! bounded memory, own files only, build provenance, shard merge, progress and `--json`,
//! report text, and `run --cases`.

use crate::common::*;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_aerocap"))
}

fn aerocap(args: &[&str]) -> Output {
    bin().args(args).output().expect("run aerocap")
}

/// The error a refused command reports: the JSON object's `error` with `--json`, else stderr.
fn error_text(o: &Output) -> String {
    serde_json::from_slice::<serde_json::Value>(&o.stdout)
        .ok()
        .and_then(|v| v["error"].as_str().map(str::to_string))
        .unwrap_or_else(|| stderr(o))
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).to_string()
}

fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Campaign arguments shared by a test: `montecarlo --out DIR --quiet` plus `extra`.
fn mc(out: &Path, extra: &[&str]) -> Vec<String> {
    let mut a: Vec<String> = ["montecarlo", "--out", path(out), "--quiet"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    a.extend(extra.iter().map(|s| s.to_string()));
    a
}

fn run_ok(args: &[String]) -> Output {
    let o = bin().args(args).output().unwrap();
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    o
}

fn finished_parts(out: &Path) -> usize {
    std::fs::read_dir(out.join("parts"))
        .map(|d| {
            d.filter_map(|e| e.ok())
                .filter(|e| e.file_name().to_string_lossy().ends_with(".json"))
                .count()
        })
        .unwrap_or(0)
}

/// Start a campaign, SIGKILL it once `parts` parts are finished; true when it was still
/// running then (an interrupted campaign, not a finished one).
fn kill_after_parts(args: &[String], out: &Path, parts: usize) -> bool {
    let mut child = bin()
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    while finished_parts(out) < parts && t0.elapsed() < Duration::from_secs(120) {
        if child.try_wait().unwrap().is_some() {
            return false;
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    let running = child.try_wait().unwrap().is_none();
    let _ = child.kill();
    let _ = child.wait();
    running
}

fn manifest(out: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap()
}

fn json(o: &Output) -> serde_json::Value {
    let s = String::from_utf8_lossy(&o.stdout);
    serde_json::from_str(s.trim()).unwrap_or_else(|e| panic!("not one JSON document ({e}): {s}"))
}

fn ids(out: &Path) -> Vec<u64> {
    rows(&out.join("cases.parquet"))
        .into_iter()
        .map(|r| r.0)
        .collect()
}

fn bytes(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// Peak resident size (kB) of a running process, from /proc.
fn vm_hwm_kb(child: &Child) -> Option<u64> {
    let s = std::fs::read_to_string(format!("/proc/{}/status", child.id())).ok()?;
    s.lines()
        .find(|l| l.starts_with("VmHWM:"))?
        .split_whitespace()
        .nth(1)?
        .parse()
        .ok()
}

/// Finding 1: a killed run resumed with another batch size is refused; resumed with its own
/// it completes with every id exactly once, equal to an uninterrupted run.
#[test]
fn cli_resume_after_kill_is_exact_and_refuses_another_batch_size() {
    let reference = tmpdir("int-resume-ref");
    run_ok(&mc(
        &reference,
        &["--cases", "4500", "--seed", "11", "--batch-cases", "500"],
    ));
    let d = tmpdir("int-resume");
    let args = mc(
        &d,
        &["--cases", "4500", "--seed", "11", "--batch-cases", "500"],
    );
    assert!(
        kill_after_parts(&args, &d, 4),
        "the run finished before it could be killed"
    );
    assert_eq!(manifest(&d)["complete"], false);
    for (batch, ok, names) in [("1000", false, "--batch-cases"), ("500", true, "")] {
        let mut a = mc(
            &d,
            &["--cases", "4500", "--seed", "11", "--batch-cases", batch],
        );
        a.extend(["--resume".to_string(), "--json".to_string()]);
        let o = bin().args(&a).output().unwrap();
        assert_eq!(o.status.success(), ok, "batch {batch}: {}", stderr(&o));
        if !ok {
            assert_eq!(o.status.code(), Some(2));
            assert!(error_text(&o).contains(names), "{}", error_text(&o));
            continue;
        }
        let r = json(&o);
        assert!(r["run"]["cases_resumed"].as_u64().unwrap() >= 2000, "{r}");
        assert_eq!(ids(&d), (0..4500).collect::<Vec<u64>>());
        assert!(rows(&d.join("cases.parquet")) == rows(&reference.join("cases.parquet")));
        assert_eq!(
            bytes(&d.join("summary.json")),
            bytes(&reference.join("summary.json"))
        );
    }
    for x in [d, reference] {
        let _ = std::fs::remove_dir_all(x);
    }
}

/// Finding 2: a second writer into a running campaign's directory exits 2 naming the lock and
/// its owner; once the owner is gone the lock is stale and the next run takes it.
#[test]
fn cli_second_writer_exits_2_naming_the_lock_owner() {
    let d = tmpdir("int-lock");
    let mut first = bin()
        .args(mc(&d, &["--cases", "200000", "--seed", "21"]))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let lock = d.join(".aerocap.lock");
    let t0 = Instant::now();
    // The owner's record is written right after the exclusive create: wait for both (under a
    // loaded test machine the first writer can take seconds to start).
    let owned = |p: &std::path::Path| std::fs::read_to_string(p).is_ok_and(|s| s.contains("pid="));
    while !owned(&lock) && t0.elapsed() < Duration::from_secs(120) {
        std::thread::sleep(Duration::from_millis(5));
    }
    assert!(owned(&lock), "the first writer never took the lock");
    let second = aerocap(&[
        "montecarlo",
        "--out",
        path(&d),
        "--cases",
        "3000",
        "--seed",
        "22",
    ]);
    let err = stderr(&second);
    let _ = first.kill();
    let _ = first.wait();
    assert_eq!(second.status.code(), Some(2), "{err}");
    assert!(err.contains(".aerocap.lock"), "{err}");
    assert!(err.contains(&format!("pid={}", first.id())), "{err}");
    assert!(
        err.contains("--seed 21"),
        "names the owner's command: {err}"
    );
    // The killed owner's lock is stale: an --overwrite run takes it and finishes.
    run_ok(&mc(&d, &["--cases", "300", "--seed", "22", "--overwrite"]));
    assert!(!lock.exists(), "the lock is released at the end");
    let _ = std::fs::remove_dir_all(&d);
}

/// Finding 3: `--resume` of a finished campaign with any other identity is refused, naming the
/// field, and leaves the directory as it was; the same identity is a no-op.
#[test]
fn cli_resume_of_another_campaign_is_refused_naming_the_field() {
    let d = tmpdir("int-identity");
    let base = ["--cases", "600", "--seed", "11", "--batch-cases", "200"];
    run_ok(&mc(&d, &base));
    let before = bytes(&d.join("cases.parquet"));
    let cases: [(&[&str], Option<&str>); 6] = [
        (&["--seed", "12"], Some("--seed")),
        (&["--cases", "700"], Some("--cases")),
        (&["--set", "vehicle.mass_kg=3000"], Some("scenario")),
        (&["--shard", "0/2"], Some("--shard")),
        (&["--histories", "first:2"], Some("--histories")),
        (&[], None),
    ];
    for (change, field) in cases {
        // Later flags win over `base` for the same key: build the argument list per row.
        let mut a: Vec<&str> = vec!["montecarlo", "--out", path(&d), "--quiet", "--resume"];
        let changed: Vec<&str> = change.iter().step_by(2).copied().collect();
        for kv in base.chunks(2) {
            if !changed.contains(&kv[0]) {
                a.extend(kv);
            }
        }
        a.extend(change);
        let o = aerocap(&a);
        match field {
            Some(f) => {
                assert_eq!(o.status.code(), Some(2), "{change:?}");
                let e = stderr(&o);
                assert!(e.contains(f) && e.contains("differs"), "{change:?}: {e}");
            }
            None => {
                assert!(o.status.success(), "{}", stderr(&o));
                assert!(String::from_utf8_lossy(&o.stdout).contains("nothing to do"));
            }
        }
        assert_eq!(
            bytes(&d.join("cases.parquet")),
            before,
            "{change:?} changed the data"
        );
    }
    let _ = std::fs::remove_dir_all(&d);
}

/// Finding 4: a corrupted or foreign part is recomputed on resume, never merged; a finished
/// dataset changed afterwards is refused.
#[test]
fn cli_corrupted_or_foreign_parts_are_recomputed_and_changed_datasets_refused() {
    let args = ["--cases", "3000", "--seed", "11", "--batch-cases", "300"];
    let reference = tmpdir("int-corrupt-ref");
    run_ok(&mc(&reference, &args));
    let foreign = tmpdir("int-corrupt-foreign");
    run_ok(&mc(
        &foreign,
        &["--cases", "3000", "--seed", "99", "--batch-cases", "300"],
    ));
    // The foreign campaign's parts were removed at publication: fly 2 parts again and keep them.
    let foreign_parts = tmpdir("int-corrupt-foreign-parts");
    let fa = mc(
        &foreign_parts,
        &["--cases", "3000", "--seed", "99", "--batch-cases", "300"],
    );
    assert!(kill_after_parts(&fa, &foreign_parts, 2));

    type Damage = fn(&Path, &Path);
    let damages: [(&str, Damage); 3] = [
        ("8 bytes overwritten", |parts, _| {
            use std::io::{Seek, SeekFrom, Write};
            let mut f = std::fs::OpenOptions::new()
                .write(true)
                .open(parts.join("part-000001.parquet"))
                .unwrap();
            f.seek(SeekFrom::Start(200)).unwrap();
            f.write_all(&[0xff; 8]).unwrap();
        }),
        ("truncated", |parts, _| {
            let p = parts.join("part-000001.parquet");
            let n = std::fs::metadata(&p).unwrap().len();
            std::fs::OpenOptions::new()
                .write(true)
                .open(&p)
                .unwrap()
                .set_len(n / 2)
                .unwrap();
        }),
        ("another campaign's part", |parts, foreign| {
            for ext in ["parquet", "json"] {
                let f = format!("part-000001.{ext}");
                std::fs::copy(foreign.join("parts").join(&f), parts.join(&f)).unwrap();
            }
        }),
    ];
    for (what, damage) in damages {
        let d = tmpdir("int-corrupt");
        assert!(kill_after_parts(&mc(&d, &args), &d, 3), "{what}");
        damage(&d.join("parts"), &foreign_parts);
        let mut a = mc(&d, &args);
        a.extend(["--resume".into(), "--json".into()]);
        let r = json(&run_ok(&a));
        let why = r["run"]["parts_recomputed"].as_array().unwrap();
        assert!(
            why.iter()
                .any(|w| w.as_str().unwrap().starts_with("part 1:")),
            "{what}: {r}"
        );
        assert!(
            rows(&d.join("cases.parquet")) == rows(&reference.join("cases.parquet")),
            "{what}: the resumed data differ from the clean run"
        );
        let _ = std::fs::remove_dir_all(&d);
    }

    // A finished dataset changed afterwards: resume refuses, naming the file.
    let p = reference.join("cases.parquet");
    let mut b = bytes(&p);
    b[500..508].copy_from_slice(&[1; 8]);
    std::fs::write(&p, b).unwrap();
    let mut a = mc(&reference, &args);
    a.push("--resume".into());
    let o = bin().args(&a).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("cases.parquet"), "{}", stderr(&o));
    for x in [reference, foreign, foreign_parts] {
        let _ = std::fs::remove_dir_all(x);
    }
}

/// Finding 5: a distribution that would draw impossible inputs is rejected naming the key;
/// one that only rarely reaches the bound is truncated there by redraw and nothing impossible
/// is flown.
#[test]
fn validation_dispersions_impossible_draws_rejected_or_truncated() {
    let rejected: [(&[&str], &str); 5] = [
        (
            &[
                "dispersions.density_bias_distribution=normal",
                "dispersions.density_bias_half_width=0",
                "dispersions.density_bias_sigma=0.6",
            ],
            "dispersions.density_bias_sigma",
        ),
        (
            &[
                "dispersions.ballistic_coefficient_scale_distribution=normal",
                "dispersions.ballistic_coefficient_scale_half_width=0",
                "dispersions.ballistic_coefficient_scale_sigma=0.6",
            ],
            "dispersions.ballistic_coefficient_scale_sigma",
        ),
        (
            &["dispersions.flight_path_angle_sigma_deg=30"],
            "dispersions.flight_path_angle_sigma_deg",
        ),
        (
            &["dispersions.entry_speed_sigma_km_s=3"],
            "dispersions.entry_speed_sigma_km_s",
        ),
        // A width the distribution does not use would be silently ignored.
        (
            &["dispersions.density_bias_sigma=0.3"],
            "dispersions.density_bias_sigma",
        ),
    ];
    let d = tmpdir("int-draws");
    for (sets, key) in rejected {
        let mut a = mc(&d, &["--cases", "100"]);
        for s in sets {
            a.extend(["--set".to_string(), s.to_string()]);
        }
        let o = bin().args(&a).output().unwrap();
        assert_eq!(o.status.code(), Some(2), "{sets:?}");
        assert!(stderr(&o).contains(key), "{sets:?}: {}", stderr(&o));
        assert!(!d.join("cases.parquet").exists());
    }
    // sigma 0.4 on the density factor 1 + x: P(x <= -1) = 0.6 %, inside the 1 % allowed; the
    // redraw keeps every factor above 0. FPA sigma 6 deg about -15.76: P(FPA >= 0) = 0.4 %.
    let mut a = mc(&d, &["--cases", "2000", "--batch-cases", "2000"]);
    for s in [
        "dispersions.density_bias_distribution=normal",
        "dispersions.density_bias_half_width=0",
        "dispersions.density_bias_sigma=0.4",
        "dispersions.flight_path_angle_sigma_deg=6",
    ] {
        a.extend(["--set".to_string(), s.to_string()]);
    }
    run_ok(&a);
    let c = aerocap::output::read_f64_columns(
        &d.join("cases.parquet"),
        &["density_bias", "flight_path_angle_deg"],
    )
    .unwrap();
    let bias: Vec<f64> = c.values[0].iter().map(|x| x.unwrap()).collect();
    let fpa: Vec<f64> = c.values[1].iter().map(|x| x.unwrap()).collect();
    assert!(
        bias.iter().all(|b| 1.0 + b > 0.0),
        "a density factor <= 0 was flown"
    );
    assert!(
        fpa.iter().all(|g| *g < 0.0 && *g > -90.0),
        "an impossible FPA was flown"
    );
    // The draws are still the written distribution: sample sd within 5 % of 0.4 (the 0.6 %
    // redrawn tail moves it by < 1 %; the sampling sd of an sd estimate at n = 2000 is 1.6 %).
    let mean = bias.iter().sum::<f64>() / bias.len() as f64;
    let sd =
        (bias.iter().map(|b| (b - mean).powi(2)).sum::<f64>() / (bias.len() - 1) as f64).sqrt();
    assert!((sd / 0.4 - 1.0).abs() < 0.05, "density bias sd {sd}");
    let _ = std::fs::remove_dir_all(&d);
}

/// Finding 6: memory is set by --batch-cases for any --cases; grid sizes and tolerances are
/// checked before any work; a long trajectory streams to disk.
#[test]
fn cli_memory_is_bounded_and_sizes_checked_first() {
    for cases in ["1000000000000", "100000000"] {
        let d = tmpdir("int-huge");
        let mut child = bin()
            .args(mc(&d, &["--cases", cases, "--batch-cases", "4096"]))
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        // Sample the peak for at least 3 s and until a part is written (the tests share cores).
        let mut peak = 0;
        let t0 = Instant::now();
        while t0.elapsed() < Duration::from_secs(3)
            || (finished_parts(&d) < 1 && t0.elapsed() < Duration::from_secs(120))
        {
            assert!(
                child.try_wait().unwrap().is_none(),
                "--cases {cases} stopped by itself"
            );
            peak = peak.max(vm_hwm_kb(&child).unwrap_or(0));
            std::thread::sleep(Duration::from_millis(100));
        }
        let _ = child.kill();
        let _ = child.wait();
        assert!(finished_parts(&d) >= 1, "--cases {cases}: no part finished");
        // Case ids are lazy: no per-case allocation up front (1e8 ids alone are 800 MB).
        assert!(
            peak > 0 && peak < 150_000,
            "--cases {cases}: peak resident {peak} kB"
        );
        let _ = std::fs::remove_dir_all(&d);
    }

    let d = tmpdir("int-grid");
    let refused: [(&[&str], &str); 4] = [
        (&["--speeds", "1:1e10:1"], "--speeds"),
        (
            &["--speeds", "5:7:0.001", "--fpas=-30:-5:0.001"],
            "at most 1000000",
        ),
        (&["--theoretical-tol-deg", "1e-15"], "--theoretical-tol-deg"),
        (&["--speeds", "7:5:0.25"], "--speeds"),
    ];
    for (extra, needle) in refused {
        let mut a = vec!["corridor", "--out", path(&d), "--quiet"];
        a.extend(extra);
        let t0 = Instant::now();
        let o = aerocap(&a);
        assert_eq!(o.status.code(), Some(2), "{extra:?}");
        assert!(stderr(&o).contains(needle), "{extra:?}: {}", stderr(&o));
        assert!(
            t0.elapsed() < Duration::from_secs(5),
            "{extra:?} was not refused first"
        );
    }

    // 10^6 steps of a vacuum fly-by: held in memory the rows alone would be > 230 MB.
    let mut child = bin()
        .args([
            "simulate",
            "--out",
            path(&d),
            "--json",
            "--set",
            "atmosphere.enabled=false",
            "--set",
            "sim.stop_at_exit=false",
            "--set",
            "sim.max_time_s=10000",
            "--set",
            "sim.step_s=0.01",
            "--set",
            "entry.flight_path_angle_deg=-3",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let mut peak = 0;
    while child.try_wait().unwrap().is_none() {
        peak = peak.max(vm_hwm_kb(&child).unwrap_or(0));
        std::thread::sleep(Duration::from_millis(20));
    }
    let o = child.wait_with_output().unwrap();
    assert!(o.status.success());
    let steps = json(&o)["steps"].as_u64().unwrap();
    assert_eq!(steps, 1_000_000);
    let f = std::fs::File::open(d.join("trajectory.parquet")).unwrap();
    let meta = parquet::file::reader::SerializedFileReader::new(f).unwrap();
    use parquet::file::reader::FileReader;
    assert_eq!(meta.metadata().file_metadata().num_rows() as u64, steps + 1);
    assert!(
        meta.metadata().num_row_groups() > 1,
        "rows streamed in row groups"
    );
    assert!(peak < 150_000, "simulate --out peak resident {peak} kB");
    let _ = std::fs::remove_dir_all(&d);
}

/// Finding 7: the user's files in --out and --out/parts survive a run and an --overwrite;
/// aerocap's own stale temporaries (dead writer) are removed, a live writer's are not.
#[test]
fn cli_only_own_files_are_removed() {
    let d = tmpdir("int-own");
    std::fs::create_dir_all(d.join("parts")).unwrap();
    // With files that only look like parts (issue 23, finding 9): no sidecar of this
    // campaign says aerocap wrote them.
    let mine: [PathBuf; 6] = [
        d.join("parts/notes.txt"),
        d.join("other.txt"),
        d.join("parts/part-x.csv"),
        d.join("parts/part-000099.parquet"),
        d.join("parts/part-000099.json"),
        d.join("parts/histories-000099.parquet"),
    ];
    for p in &mine {
        std::fs::write(p, "the user's").unwrap();
    }
    // pid 4194304 is above Linux's pid_max limit: no such process can exist.
    let stale = d.join("cases.parquet.aerocap-tmp-4194304");
    let live = d.join("summary.json.aerocap-tmp-1");
    let users = d.join("draft.tmp-4194304");
    std::fs::write(&users, "x").unwrap();
    std::fs::write(&stale, "x").unwrap();
    std::fs::write(&live, "x").unwrap();
    let o = run_ok(&{
        let mut a = mc(&d, &["--cases", "300", "--json"]);
        a.push("--overwrite".into());
        a
    });
    assert_eq!(json(&o)["run"]["temporaries_removed"], 1);
    assert!(
        !stale.exists() && live.exists(),
        "pid 1 is alive: its file is not ours to remove"
    );
    assert!(users.exists(), "a user's *.tmp-N file is not aerocap's");
    run_ok(&{
        let mut a = mc(&d, &["--cases", "400", "--seed", "5"]);
        a.push("--overwrite".into());
        a
    });
    for p in &mine {
        assert_eq!(
            std::fs::read_to_string(p).unwrap(),
            "the user's",
            "{}",
            p.display()
        );
    }
    assert_eq!(ids(&d).len(), 400);
    let _ = std::fs::remove_dir_all(&d);
}

/// Finding 8: the build commit in the metadata is the binary's, whatever repository the
/// command runs in; Monte Carlo metadata sits in the Arrow schema and the Parquet footer.
#[test]
fn cli_build_commit_is_the_binary_s_whatever_the_directory() {
    let cwd = tmpdir("int-commit-repo");
    std::fs::create_dir_all(&cwd).unwrap();
    let git = |args: &[&str]| {
        Command::new("git")
            .args(args)
            .current_dir(&cwd)
            .env("GIT_AUTHOR_NAME", "t")
            .env("GIT_AUTHOR_EMAIL", "t@t")
            .env("GIT_COMMITTER_NAME", "t")
            .env("GIT_COMMITTER_EMAIL", "t@t")
            .output()
    };
    let foreign_commit = match git(&["init", "-q"])
        .and_then(|_| git(&["commit", "-q", "--allow-empty", "-m", "x"]))
        .and_then(|_| git(&["rev-parse", "HEAD"]))
    {
        Ok(o) if o.status.success() => String::from_utf8_lossy(&o.stdout).trim().to_string(),
        _ => String::from("no-git-here"),
    };
    let o = bin()
        .args(["montecarlo", "--out", "mc", "--cases", "50", "--quiet"])
        .current_dir(&cwd)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let f = std::fs::File::open(cwd.join("mc/cases.parquet")).unwrap();
    let b = parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder::try_new(f).unwrap();
    let footer: std::collections::HashMap<String, String> = b
        .metadata()
        .file_metadata()
        .key_value_metadata()
        .unwrap()
        .iter()
        .map(|kv| (kv.key.clone(), kv.value.clone().unwrap_or_default()))
        .collect();
    let schema: std::collections::HashMap<String, String> =
        b.schema().metadata().clone().into_iter().collect();
    for (name, md) in [("footer", &footer), ("schema", &schema)] {
        let commit = md
            .get("aerocap.build_commit")
            .unwrap_or_else(|| panic!("{name}: no commit"));
        assert_eq!(commit, aerocap::output::BUILD_COMMIT, "{name}");
        assert!(
            !commit.starts_with(&foreign_commit),
            "{name}: the cwd's repository"
        );
        for k in [
            "aerocap.scenario_toml",
            "aerocap.seed",
            "aerocap.campaign",
            "aerocap.version",
        ] {
            assert!(md.contains_key(k), "{name}: no {k}");
        }
    }
    let _ = std::fs::remove_dir_all(&cwd);
}

/// Finding 9: shards merge into exactly the one-machine dataset; a wrong set of shards is
/// refused naming what is wrong; progress lines off a terminal; --json is one document.
#[test]
fn invariance_merge_of_shards_equals_the_one_machine_run() {
    let base = ["--cases", "2500", "--seed", "5", "--batch-cases", "400"];
    let one = tmpdir("int-merge-one");
    run_ok(&mc(&one, &base));
    let shards: Vec<PathBuf> = (0..3).map(|k| tmpdir(&format!("int-merge-s{k}"))).collect();
    for (k, s) in shards.iter().enumerate() {
        let mut a = mc(s, &base);
        a.extend(["--shard".into(), format!("{k}/3")]);
        run_ok(&a);
    }
    let other = tmpdir("int-merge-other");
    run_ok(&mc(
        &other,
        &[
            "--cases",
            "2500",
            "--seed",
            "6",
            "--batch-cases",
            "400",
            "--shard",
            "2/3",
        ],
    ));
    let merged = tmpdir("int-merge-out");
    let m = |dirs: &[&PathBuf]| {
        let mut a = vec![
            "merge".to_string(),
            "--out".into(),
            merged.display().to_string(),
            "--json".into(),
        ];
        a.extend(dirs.iter().map(|d| d.display().to_string()));
        bin().args(&a).output().unwrap()
    };
    let refused: [(Vec<&PathBuf>, &str); 3] = [
        (vec![&shards[0], &shards[1]], "shard 2/3 is missing"),
        (vec![&shards[0], &shards[1], &shards[1]], "given twice"),
        (vec![&shards[0], &shards[1], &other], "--seed"),
    ];
    for (dirs, needle) in refused {
        let o = m(&dirs);
        assert_eq!(o.status.code(), Some(2));
        assert!(
            error_text(&o).contains(needle),
            "{needle}: {}",
            error_text(&o)
        );
    }
    let o = m(&[&shards[2], &shards[0], &shards[1]]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(json(&o)["cases"], 2500);
    assert!(rows(&merged.join("cases.parquet")) == rows(&one.join("cases.parquet")));
    assert_eq!(
        bytes(&merged.join("summary.json")),
        bytes(&one.join("summary.json"))
    );
    for d in shards.iter().chain([&one, &other, &merged]) {
        let _ = std::fs::remove_dir_all(d);
    }
}

#[test]
fn cli_progress_lines_off_a_terminal_and_one_json_document() {
    let d = tmpdir("int-progress");
    let o = aerocap(&[
        "montecarlo",
        "--out",
        path(&d),
        "--cases",
        "3000",
        "--batch-cases",
        "3000",
        "--progress-every-s",
        "0.1",
    ]);
    assert!(o.status.success());
    let err = stderr(&o);
    let lines: Vec<&str> = err
        .lines()
        .filter(|l| l.starts_with("montecarlo: "))
        .collect();
    assert!(lines.len() >= 2, "progress lines: {err}");
    for l in &lines {
        assert!(
            l.contains(" / 3000 cases (") && l.contains("cases/s, ETA "),
            "{l}"
        );
    }
    // One part of 3000 cases: the lines count cases, not parts.
    let counts: Vec<u64> = lines
        .iter()
        .map(|l| l[12..].split(' ').next().unwrap().parse().unwrap())
        .collect();
    assert!(
        counts.iter().any(|&c| c > 0 && c < 3000),
        "per-case progress: {counts:?}"
    );
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("cases: target match")
            && serde_json::from_str::<serde_json::Value>(stdout.trim()).is_err()
    );

    let json_runs: [Vec<String>; 3] = [
        mc(&d, &["--cases", "200", "--overwrite", "--json"]),
        [
            "corridor",
            "--out",
            path(&d),
            "--speeds",
            "5:6:1",
            "--fpas=-20:-10:5",
            "--json",
            "--quiet",
        ]
        .map(String::from)
        .to_vec(),
        [
            "compare",
            "--out",
            path(&d.join("cmp")),
            "--modes",
            "predguid,fnpag",
            "--cases",
            "20",
            "--json",
            "--quiet",
        ]
        .map(String::from)
        .to_vec(),
    ];
    for a in json_runs {
        let o = run_ok(&a);
        let v = json(&o);
        assert!(v.is_object(), "{a:?}");
    }
    let o = aerocap(&[
        "montecarlo",
        "--out",
        path(&d),
        "--cases",
        "50",
        "--overwrite",
        "--quiet",
    ]);
    assert!(
        o.status.success() && o.stderr.is_empty(),
        "--quiet: {}",
        stderr(&o)
    );
    let bad = aerocap(&["montecarlo", "--out", path(&d), "--progress-every-s", "nan"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(stderr(&bad).contains("--progress-every-s"));
    let _ = std::fs::remove_dir_all(&d);
}

/// Finding 10: the study report names the scenario it ran and states this run's numbers.
#[test]
fn cli_study_report_is_built_from_the_run() {
    let d = tmpdir("int-study");
    let sc = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/data/scenarios/mars_mid_ld.toml"
    );
    let o = aerocap(&["study", "thesis", "--scenario", sc, "--out", path(&d)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let md = std::fs::read_to_string(d.join("report.md")).unwrap();
    let sim = json(&aerocap(&["simulate", "--scenario", sc, "--json"]));
    assert!(md.contains("a user scenario") && !md.contains("embedded default"));
    assert!(
        md.contains("L/D 0.5, beta 300 kg/m^2"),
        "names the scenario's vehicle"
    );
    let g = sim["peak_g_load"].as_f64().unwrap();
    let q = sim["peak_heat_flux_w_cm2"].as_f64().unwrap();
    assert!(md.contains(&format!("| peak load [g] | {g:.2} | < 5 |")));
    // The thesis's bounds are compared, not asserted: the side is this run's.
    let side = |x: f64, b: f64| if x < b { "below" } else { "above" };
    assert!(
        md.contains(&format!("peak {g:.2} g at"))
            && md.contains(&format!("{} the thesis's 5 ", side(g, 5.0)))
    );
    assert!(
        md.contains(&format!("peak {q:.1} W/cm^2 at"))
            && md.contains(&format!("{} the thesis's 150 ", side(q, 150.0)))
    );
    let apo = sim["apoapsis_altitude_km"].as_f64().unwrap();
    assert!(md.contains(&format!(
        "From aerocap's own exit orbit of the model assessment above (apoapsis {apo:.2} km"
    )));
    assert!(md.contains("From the scenario's `[budget]` exit orbit"));
    // The thesis's printed budget values are compared only for the thesis's inputs.
    assert!(
        !md.contains("Where the thesis prints other values")
            || md.matches("Where the thesis prints").count() == 1
    );
    let _ = std::fs::remove_dir_all(&d);
}

/// `run --cases`: each row of a table flies exactly as `simulate --set` with its keys.
#[test]
fn cli_run_case_table_matches_simulate() {
    let d = tmpdir("int-table");
    std::fs::create_dir_all(&d).unwrap();
    let csv = d.join("doe.csv");
    std::fs::write(
        &csv,
        "# a 3-case design over the law and its constants\nentry.flight_path_angle_deg,vehicle.lift_to_drag,guidance.mode,guidance.predguid.lateral_margin\n-15.5,1.5,predguid,0.1\n-14.0,1.2,fnpag,\n-16.0,1.8,predguid,0.025\n",
    )
    .unwrap();
    let out = d.join("out");
    let o = aerocap(&["run", "--cases", path(&csv), "--out", path(&out), "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let c = aerocap::output::read_f64_columns(
        &out.join("cases.parquet"),
        &["apoapsis_altitude_km", "heat_load_kj_cm2"],
    )
    .unwrap();
    let rows: [&[&str]; 3] = [
        &[
            "entry.flight_path_angle_deg=-15.5",
            "vehicle.lift_to_drag=1.5",
            "guidance.predguid.lateral_margin=0.1",
        ],
        &[
            "entry.flight_path_angle_deg=-14.0",
            "vehicle.lift_to_drag=1.2",
            "guidance.mode=fnpag",
        ],
        &[
            "entry.flight_path_angle_deg=-16.0",
            "vehicle.lift_to_drag=1.8",
            "guidance.predguid.lateral_margin=0.025",
        ],
    ];
    for (i, sets) in rows.into_iter().enumerate() {
        let mut a = vec!["simulate", "--json"];
        for s in sets {
            a.extend(["--set", s]);
        }
        let s = json(&aerocap(&a));
        assert_eq!(
            c.values[0][i],
            s["apoapsis_altitude_km"].as_f64(),
            "row {i}"
        );
        assert_eq!(c.values[1][i], s["heat_load_kj_cm2"].as_f64(), "row {i}");
    }
    // A bad cell names its row and key.
    let bad: [(&str, &str); 4] = [
        (
            "vehicle.mass_kg\n3000\n-5\n",
            "case table row 1: vehicle.mass_kg",
        ),
        // A cell of a law's table in a row another law flies (issue 24, no silent keys).
        (
            "guidance.mode,guidance.predguid.lateral_margin\npredguid,0.1\nfnpag,0.2\n",
            "case table row 1: guidance.predguid.lateral_margin: has no effect in a row that flies guidance.mode = \"fnpag\"",
        ),
        (
            "target.apoapsis_altitude_km\n500\n600\n",
            "case table row 1: [target]",
        ),
        ("vehicle.wingspan_m\n3\n", "vehicle.wingspan_m"),
    ];
    for (text, needle) in bad {
        std::fs::write(&csv, text).unwrap();
        let o = aerocap(&[
            "run",
            "--cases",
            path(&csv),
            "--out",
            path(&d.join("bad")),
            "--quiet",
        ]);
        assert_eq!(o.status.code(), Some(2), "{text}");
        assert!(
            error_text(&o).contains(needle),
            "{needle}: {}",
            error_text(&o)
        );
        assert!(!d.join("bad/cases.parquet").exists());
    }
    let _ = std::fs::remove_dir_all(&d);
}

/// Issue 23, finding 2: a merge can be re-run into its own `--out`. Finished: verified and
/// left alone (exit 0, the files untouched). Interrupted (what a kill leaves: the manifest not
/// complete, a temporary of a dead process): redone, the temporary removed, the rows those of
/// the first merge. Another campaign there: refused in merge's words, `--overwrite` replaces.
#[test]
fn cli_merge_reruns_into_its_own_out() {
    let d = tmpdir("int-merge-rerun");
    let shards: Vec<PathBuf> = (0..2).map(|k| d.join(format!("s{k}"))).collect();
    for (k, s) in shards.iter().enumerate() {
        run_ok(&mc(
            s,
            &[
                "--cases",
                "300",
                "--seed",
                "9",
                "--shard",
                &format!("{k}/2"),
            ],
        ));
    }
    let out = d.join("merged");
    let merge = |extra: &[&str]| {
        let mut a = vec!["merge", "--quiet", "--out", path(&out)];
        a.extend(extra);
        a.extend(shards.iter().map(|s| path(s)));
        aerocap(&a)
    };
    assert!(merge(&[]).status.success());
    let first = rows(&out.join("cases.parquet"));
    let summary = std::fs::read(out.join("summary.json")).unwrap();
    let again = merge(&[]);
    assert!(again.status.success(), "{}", stderr(&again));
    assert!(String::from_utf8_lossy(&again.stdout).contains("finished already"));
    // Interrupted: manifest not complete, a temporary of a process that is gone.
    let m = out.join("manifest.json");
    let text = std::fs::read_to_string(&m).unwrap();
    std::fs::write(
        &m,
        text.replace("\"complete\": true", "\"complete\": false"),
    )
    .unwrap();
    let dead_pid = (4_000_000..4_100_000)
        .find(|p| !Path::new(&format!("/proc/{p}")).exists())
        .unwrap();
    let tmp = out.join(format!("cases.parquet.aerocap-tmp-{dead_pid}"));
    std::fs::write(&tmp, b"partial").unwrap();
    let redo = merge(&[]);
    assert!(redo.status.success(), "{}", stderr(&redo));
    assert!(!tmp.exists(), "the dead merge's temporary was left");
    assert!(rows(&out.join("cases.parquet")) == first);
    assert_eq!(std::fs::read(out.join("summary.json")).unwrap(), summary);
    // Another campaign in --out.
    let other = d.join("other");
    run_ok(&mc(&other, &["--cases", "10", "--seed", "9"]));
    let refused = aerocap(&[
        "merge",
        "--quiet",
        "--out",
        path(&other),
        path(&shards[0]),
        path(&shards[1]),
    ]);
    assert_eq!(refused.status.code(), Some(2));
    let e = stderr(&refused);
    assert!(e.contains("--overwrite") && !e.contains("--resume"), "{e}");
    let replaced = aerocap(&[
        "merge",
        "--quiet",
        "--overwrite",
        "--out",
        path(&other),
        path(&shards[0]),
        path(&shards[1]),
    ]);
    assert!(replaced.status.success(), "{}", stderr(&replaced));
    assert!(rows(&other.join("cases.parquet")) == first);
    let _ = std::fs::remove_dir_all(&d);
}

/// Issue 23, finding 7: a shard with no case (`--cases 2 --shard 2/3`) is a valid campaign
/// (exit 0, a `cases.parquet` with every column and no row) and the three shards merge into
/// the one-process run: the same rows and the same `summary.json` bytes.
#[test]
fn cli_empty_shard_is_a_campaign_and_merges() {
    let d = tmpdir("int-empty-shard");
    let shards: Vec<PathBuf> = (0..3).map(|k| d.join(format!("s{k}"))).collect();
    for (k, s) in shards.iter().enumerate() {
        run_ok(&mc(
            s,
            &["--cases", "2", "--seed", "4", "--shard", &format!("{k}/3")],
        ));
    }
    assert!(rows(&shards[2].join("cases.parquet")).is_empty());
    let one = d.join("one");
    run_ok(&mc(&one, &["--cases", "2", "--seed", "4"]));
    let fields = |p: &Path| {
        let f = std::fs::File::open(p).unwrap();
        let b = parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder::try_new(f).unwrap();
        b.schema()
            .fields()
            .iter()
            .map(|f| f.name().clone())
            .collect::<Vec<_>>()
    };
    assert_eq!(
        fields(&shards[2].join("cases.parquet")),
        fields(&one.join("cases.parquet"))
    );
    let merged = d.join("merged");
    let mut a = vec!["merge", "--quiet", "--out", path(&merged)];
    a.extend(shards.iter().map(|s| path(s)));
    let o = aerocap(&a);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(rows(&merged.join("cases.parquet")) == rows(&one.join("cases.parquet")));
    assert_eq!(
        std::fs::read(merged.join("summary.json")).unwrap(),
        std::fs::read(one.join("summary.json")).unwrap()
    );
    let _ = std::fs::remove_dir_all(&d);
}

/// Issue 23, finding 3: case tables as their writers meant them. A UTF-8 byte-order mark,
/// quoted headers and text (R's `write.csv`, pandas `QUOTE_NONNUMERIC`) and an integer key
/// (`guidance.fnpag.targeting_mode`) from a CSV and from an integer Parquet column fly as
/// `simulate --set` does; a bad cell names its own row, line and column; a repeated column
/// is refused naming both positions; `cases.parquet` stays readable.
#[test]
fn cli_case_tables_parse_as_their_writers_meant() {
    let d = tmpdir("int-table-parse");
    std::fs::create_dir_all(&d).unwrap();
    let simulate = aerocap(&[
        "simulate",
        "--json",
        "--set",
        "entry.flight_path_angle_deg=-15",
        "--set",
        "guidance.mode=fnpag",
        "--set",
        "guidance.fnpag.targeting_mode=2",
    ]);
    let want = json(&simulate)["apoapsis_altitude_km"].as_f64();
    let csv = d.join("quoted.csv");
    std::fs::write(
        &csv,
        "\u{feff}\"entry.flight_path_angle_deg\",\"guidance.mode\",\"guidance.fnpag.targeting_mode\"\n-15,\"fnpag\",2\n",
    )
    .unwrap();
    // The same table as Parquet with an int64 column.
    let pq = d.join("ints.parquet");
    aerocap::output::write_parquet_atomic(
        &pq,
        vec![
            aerocap::output::Column::F64("entry.flight_path_angle_deg", vec![Some(-15.0)]),
            aerocap::output::Column::Str("guidance.mode", vec!["fnpag".into()]),
            aerocap::output::Column::U64("guidance.fnpag.targeting_mode", vec![2]),
        ],
        &[],
    )
    .unwrap();
    for (k, table) in [&csv, &pq].into_iter().enumerate() {
        let out = d.join(format!("out{k}"));
        let o = aerocap(&[
            "run",
            "--cases",
            path(table),
            "--out",
            path(&out),
            "--quiet",
        ]);
        assert!(o.status.success(), "{}: {}", table.display(), stderr(&o));
        let c = aerocap::output::read_f64_columns(
            &out.join("cases.parquet"),
            &["apoapsis_altitude_km"],
        )
        .unwrap();
        assert_eq!(c.values[0][0], want, "{}", table.display());
    }
    let bad: [(&str, &str); 2] = [
        (
            "entry.flight_path_angle_deg\n-15\n-14\n-13\nabc\n",
            "row 3 (line 5), column entry.flight_path_angle_deg: \"abc\"",
        ),
        (
            "entry.flight_path_angle_deg,vehicle.lift_to_drag,entry.flight_path_angle_deg\n-15,1.5,-14\n",
            "named twice (columns 1 and 3)",
        ),
    ];
    for (text, needle) in bad {
        std::fs::write(&csv, text).unwrap();
        let o = aerocap(&[
            "run",
            "--cases",
            path(&csv),
            "--out",
            path(&d.join("bad")),
            "--quiet",
        ]);
        assert_eq!(o.status.code(), Some(2), "{text}");
        assert!(
            error_text(&o).contains(needle),
            "{needle}: {}",
            error_text(&o)
        );
    }
    let _ = std::fs::remove_dir_all(&d);
}

/// Issue 23, finding 9: a lock naming a live pid that now runs another process (pid reuse, a
/// restarted container: its start time differs from the one the lock recorded) is stale and
/// taken over; naming that live process with its own start time, it refuses.
#[test]
fn cli_lock_of_a_reused_pid_is_taken_over() {
    let d = tmpdir("int-lock-reused");
    std::fs::create_dir_all(&d).unwrap();
    let lock = d.join(".aerocap.lock");
    let host = std::fs::read_to_string("/proc/sys/kernel/hostname")
        .unwrap()
        .trim()
        .to_string();
    // A live process that is not an aerocap writer: this test's own.
    let pid = std::process::id();
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).unwrap();
    let start: u64 = stat[stat.rfind(')').unwrap() + 1..]
        .split_whitespace()
        .nth(19)
        .unwrap()
        .parse()
        .unwrap();
    let write_lock = |ticks: u64| {
        std::fs::write(
            &lock,
            format!("host={host} pid={pid} proc_start_ticks={ticks} started_unix_s=1 command=aerocap montecarlo"),
        )
        .unwrap()
    };
    write_lock(start);
    let o = aerocap(&["montecarlo", "--out", path(&d), "--cases", "20", "--quiet"]);
    assert_eq!(
        o.status.code(),
        Some(2),
        "a live owner refuses: {}",
        stderr(&o)
    );
    assert!(stderr(&o).contains(&format!("pid={pid}")), "{}", stderr(&o));
    write_lock(start + 1);
    run_ok(&mc(&d, &["--cases", "20"]));
    assert!(!lock.exists(), "the lock is released at the end");
    let _ = std::fs::remove_dir_all(&d);
}

/// Issue 23, finding 4: memory is bounded by the batch whatever the scenario. A
/// 10^6-point bank schedule (16 MB of arrays) over 10^4 dispersed cases is held once, not
/// once per case (it was 320 KB a case for 20,000 points: 160 GB here); a scenario file
/// past its limit (`/dev/zero`) is refused naming the limit.
#[test]
fn cli_memory_is_bounded_with_a_long_schedule() {
    let d = tmpdir("int-long-schedule");
    std::fs::create_dir_all(&d).unwrap();
    let n = 1_000_000;
    let times: Vec<String> = (0..n).map(|i| format!("{}", i as f64 * 0.01)).collect();
    let banks = vec!["70.75"; n];
    let scenario = d.join("long.toml");
    std::fs::write(
        &scenario,
        format!(
            "[guidance]\nmode = \"bank-schedule\"\nbank_schedule_time_s = [{}]\nbank_schedule_deg = [{}]\n",
            times.join(","),
            banks.join(",")
        ),
    )
    .unwrap();
    let out = d.join("mc");
    let mut child = bin()
        .args([
            "montecarlo",
            "--cases",
            "10000",
            "--seed",
            "3",
            "--quiet",
            "--scenario",
        ])
        .args([path(&scenario), "--out", path(&out)])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut peak = 0;
    let t0 = Instant::now();
    while child.try_wait().unwrap().is_none() && t0.elapsed() < Duration::from_secs(300) {
        peak = peak.max(vm_hwm_kb(&child).unwrap_or(0));
        std::thread::sleep(Duration::from_millis(20));
    }
    let _ = child.kill();
    let o = child.wait_with_output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(ids(&out).len(), 10_000);
    println!("10^6-point schedule, 10^4 cases: peak resident {peak} kB");
    assert!(peak > 0 && peak < 600_000, "peak resident {peak} kB");
    let o = aerocap(&["simulate", "--scenario", "/dev/zero"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("64 MiB"), "{}", stderr(&o));
    let _ = std::fs::remove_dir_all(&d);
}

/// Issue 23, finding 4 (histories): `--histories every:1` streams each part's histories to
/// its file window by window (at most 128 recorded cases in memory) and the publish step
/// reads them back as a stream: 1,500 cases in one part stay under 400 MB resident (before:
/// every history of the part in memory, twice, about 0.3 MB a case each time). Case 0's
/// history is the same rows whether it flies with 1,499 other recorded cases or alone.
#[test]
fn cli_histories_memory_is_bounded_by_the_window() {
    let d = tmpdir("int-histories-memory");
    let every = d.join("every");
    let mut child = bin()
        .args(mc(
            &every,
            &["--cases", "1000", "--seed", "2", "--histories", "every:1"],
        ))
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut peak = 0;
    let t0 = Instant::now();
    while child.try_wait().unwrap().is_none() && t0.elapsed() < Duration::from_secs(300) {
        peak = peak.max(vm_hwm_kb(&child).unwrap_or(0));
        std::thread::sleep(Duration::from_millis(20));
    }
    let _ = child.kill();
    let o = child.wait_with_output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    // Unbounded, 1,000 histories would hold about 1 GB (issue 23: 1 MB a case).
    println!("--histories every:1, 1,000 cases: peak resident {peak} kB");
    assert!(peak > 0 && peak < 400_000, "peak resident {peak} kB");
    let first = d.join("first");
    // Case 0 is f(seed, 0) whatever the campaign's size: one case is enough.
    run_ok(&mc(
        &first,
        &["--cases", "1", "--seed", "2", "--histories", "first:1"],
    ));
    let case0 = |dir: &Path| -> Vec<(u64, String)> {
        rows(&dir.join("histories.parquet"))
            .into_iter()
            .filter(|r| r.0 == 0)
            .collect()
    };
    let (a, b) = (case0(&every), case0(&first));
    assert!(
        !a.is_empty() && a == b,
        "case 0: {} rows against {}",
        a.len(),
        b.len()
    );
    let _ = std::fs::remove_dir_all(&d);
}

/// Issue 23, finding 2, with a real kill: a merge SIGKILLed while it writes (its temporary
/// on disk) leaves no complete dataset; the same merge run again removes the dead merge's
/// temporaries, completes, and equals the one-process run (rows and summary.json bytes).
#[test]
fn cli_merge_killed_midway_then_rerun_completes() {
    let d = tmpdir("int-merge-kill");
    // Histories make the merge long enough to be caught while it writes.
    let shards: Vec<PathBuf> = (0..2).map(|k| d.join(format!("s{k}"))).collect();
    for (k, s) in shards.iter().enumerate() {
        run_ok(&mc(
            s,
            &[
                "--cases",
                "600",
                "--seed",
                "13",
                "--histories",
                "every:1",
                "--shard",
                &format!("{k}/2"),
            ],
        ));
    }
    let out = d.join("merged");
    let args: Vec<String> = [
        "merge",
        "--quiet",
        "--out",
        path(&out),
        path(&shards[0]),
        path(&shards[1]),
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let temporary = |dir: &Path| {
        std::fs::read_dir(dir)
            .map(|r| {
                r.flatten()
                    .any(|e| e.file_name().to_string_lossy().contains(".aerocap-tmp-"))
            })
            .unwrap_or(false)
    };
    // A kill that lands between two files (one renamed, the next not yet begun) leaves no
    // temporary: try again until one lands mid-write.
    let mut killed = false;
    for _ in 0..10 {
        let _ = std::fs::remove_dir_all(&out);
        let mut child = bin()
            .args(&args)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        let t0 = Instant::now();
        while !temporary(&out) && t0.elapsed() < Duration::from_secs(60) {
            if child.try_wait().unwrap().is_some() {
                break;
            }
            std::thread::sleep(Duration::from_millis(2));
        }
        if child.try_wait().unwrap().is_none() {
            child.kill().unwrap();
            let _ = child.wait();
            if temporary(&out) {
                killed = true;
                break;
            }
        }
    }
    assert!(killed, "no merge of 10 was killed while it wrote a file");
    assert!(temporary(&out), "the killed merge left its temporary");
    // Killed before its manifest was written (a race under load) or after: not complete.
    let complete = out.join("manifest.json").exists() && manifest(&out)["complete"] == true;
    assert!(!complete, "a killed merge is not complete");
    let o = bin().args(&args).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        !temporary(&out),
        "the rerun left the dead merge's temporaries"
    );
    let one = d.join("one");
    run_ok(&mc(
        &one,
        &["--cases", "600", "--seed", "13", "--histories", "every:1"],
    ));
    assert!(rows(&out.join("cases.parquet")) == rows(&one.join("cases.parquet")));
    assert_eq!(
        std::fs::read(out.join("summary.json")).unwrap(),
        std::fs::read(one.join("summary.json")).unwrap()
    );
    let _ = std::fs::remove_dir_all(&d);
}
