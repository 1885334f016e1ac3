"""Interop check: aerocap's Parquet outputs as an Arrow/pandas user reads them.

Runs a small corridor and a small Monte Carlo with the given aerocap binary, then checks the
schema, dtypes and row counts, the key-value metadata, and recomputes the capture rate and the
post-capture delta-V p99 with pandas to match summary.json (pandas' default linear quantile is
what aerocap documents). Prints 'N passed, 0 failed' and exits non-zero on any failure.
"""
import json
import math
import subprocess
import sys
import tempfile
from pathlib import Path

import pandas as pd
import pyarrow.parquet as pq

aerocap = sys.argv[1]
checks = []


def check(name, ok, detail=""):
    checks.append((name, bool(ok), detail))
    print(("ok   " if ok else "FAIL ") + name + (f" ({detail})" if detail else ""))


with tempfile.TemporaryDirectory() as d:
    d = Path(d)
    subprocess.run([aerocap, "corridor", "--speeds", "5.5:6.5:0.5", "--fpas", "-20:-10:1", "--out", str(d / "corr")], check=True, capture_output=True)
    cases = pq.read_table(d / "corr" / "cases.parquet")
    df = cases.to_pandas()
    check("corridor rows", len(df) == 3 * 11, len(df))
    for col, dtype in [("case_id", "uint64"), ("entry_speed_km_s", "float64"), ("flight_path_angle_deg", "float64"),
                       ("captured", "bool"), ("apoapsis_altitude_km", "float64"), ("dv_total_m_s", "float64"),
                       ("peak_g_load", "float64"), ("bank_reversals", "uint64")]:
        check(f"corridor column {col} is {dtype}", col in df and str(df[col].dtype) == dtype, str(df[col].dtype) if col in df else "missing")
    check("corridor column outcome is a string column", str(cases.schema.field("outcome").type) in ("string", "large_string"), cases.schema.field("outcome").type)
    check("corridor outcomes are known classes", set(df.outcome) <= {"target_match", "target_miss", "crash", "structure_failure", "max_heat_flux", "burnout", "failed", "time_limit"}, set(df.outcome))
    md = pq.ParquetFile(d / "corr" / "cases.parquet").metadata.metadata or {}
    check("Arrow schema carries the same metadata", (cases.schema.metadata or {}).get(b"aerocap.version") == md.get(b"aerocap.version"))
    check("corridor metadata has the scenario", b"aerocap.scenario_toml" in md and b"[entry]" in md.get(b"aerocap.scenario_toml", b""))
    corr = pd.read_parquet(d / "corr" / "corridor.parquet")
    check("corridor.parquet has one row per speed", len(corr) == 3, len(corr))
    check("map written", (d / "corr" / "corridor_map.svg").exists() and (d / "corr" / "corridor_map.png").exists())

    n = 400
    subprocess.run([aerocap, "montecarlo", "--cases", str(n), "--seed", "7", "--out", str(d / "mc"), "--quiet", "--batch-cases", "150", "--histories", "first:2"],
                   check=True, capture_output=True)
    mc = pq.read_table(d / "mc" / "cases.parquet")
    m = mc.to_pandas()
    s = json.loads((d / "mc" / "summary.json").read_text())
    check("montecarlo rows", len(m) == n, len(m))
    check("montecarlo row groups = parts", pq.ParquetFile(d / "mc" / "cases.parquet").num_row_groups == 3)
    check("case ids 0..n in order", list(m.case_id) == list(range(n)))
    meta = pq.ParquetFile(d / "mc" / "cases.parquet").metadata.metadata or {}
    check("montecarlo metadata has seed", meta.get(b"aerocap.seed") == b"7", meta.get(b"aerocap.seed"))
    smeta = mc.schema.metadata or {}
    for key in [b"aerocap.seed", b"aerocap.campaign", b"aerocap.build_commit", b"aerocap.scenario_toml"]:
        check(f"montecarlo Arrow schema metadata has {key.decode()} = footer's", key in smeta and smeta.get(key) == meta.get(key))
    version = subprocess.run([aerocap, "--version"], check=True, capture_output=True, text=True).stdout.split()[-1]
    check("build commit is a commit id", len(meta.get(b"aerocap.build_commit", b"").split(b"-")[0]) in (40, 7) or meta.get(b"aerocap.build_commit") == b"unknown", meta.get(b"aerocap.build_commit"))
    check("version matches the binary", meta.get(b"aerocap.version", b"").decode() == version, (meta.get(b"aerocap.version"), version))
    manifest = json.loads((d / "mc" / "manifest.json").read_text())
    check("manifest is complete and hashes cases.parquet", manifest["complete"] and "cases.parquet" in manifest["outputs"])
    check("manifest identity matches the run", manifest["identity"]["seed"] == 7 and manifest["identity"]["cases"] == n and manifest["identity"]["batch_cases"] == 150)
    for col in ["entry_speed_km_s", "flight_path_angle_deg", "density_bias", "lift_to_drag_scale", "ballistic_coefficient_scale"]:
        check(f"montecarlo column {col} is float64", str(m[col].dtype) == "float64")
    capture_rate = m.captured.mean()
    check("capture rate matches summary.json", math.isclose(capture_rate, s["capture_rate"], rel_tol=0, abs_tol=1e-12), f"{capture_rate} vs {s['capture_rate']}")
    dv = m.loc[m.captured, "dv_total_m_s"].dropna()
    p99 = dv.quantile(0.99)
    check("dv p99 matches summary.json", math.isclose(p99, s["dv_total_m_s"]["p99"], rel_tol=1e-12), f"{p99} vs {s['dv_total_m_s']['p99']}")
    counts = m.outcome.value_counts().to_dict()
    check("outcome counts match", counts == s["outcome_counts"], counts)
    check("summary percentiles are exact at this size", s["dv_total_m_s"]["method"] == "exact")
    h = pd.read_parquet(d / "mc" / "histories.parquet")
    check("histories are long form for cases 0 and 1", set(h.case_id) == {0, 1} and "altitude_km" in h and "phase" in h)

failed = sum(1 for _, ok, _ in checks if not ok)
print(f"{len(checks) - failed} passed, {failed} failed")
sys.exit(1 if failed else 0)
