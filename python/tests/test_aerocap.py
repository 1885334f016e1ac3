"""The Python package against the CLI: the same inputs give the same rows and summaries.

Run after `pip install .`: `pytest python/tests` (the CLI binary: $AEROCAP_BIN, default
target/debug/aerocap, built by `cargo test`)."""

import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pyarrow as pa
import pyarrow.parquet as pq
import pytest

import aerocap

ROOT = Path(__file__).resolve().parents[2]
BIN = os.environ.get("AEROCAP_BIN", str(ROOT / "target" / "debug" / "aerocap"))


def cli(*args, cwd=None):
    r = subprocess.run([BIN, *args], capture_output=True, text=True, cwd=cwd)
    assert r.returncode == 0, r.stderr
    return r.stdout


def plain(t: pa.Table) -> pa.Table:
    """``t`` with its dictionary-encoded columns decoded (the Python API's ``outcome`` is
    categorical; the CLI's Parquet file holds the same values as text)."""
    for i, f in enumerate(t.schema):
        if pa.types.is_dictionary(f.type):
            col = t.column(i).cast(f.type.value_type)
            t = t.set_column(i, pa.field(f.name, f.type.value_type, f.nullable, f.metadata), col)
    return t


def same_rows(a: pa.Table, b: pa.Table):
    """Equal columns, types and values (chunking and the command-line metadata aside)."""
    a = plain(a)
    assert a.schema.names == b.schema.names
    a, b = a.replace_schema_metadata(None), b.replace_schema_metadata(None)
    assert a.schema.equals(b.schema), (a.schema, b.schema)
    assert a.num_rows == b.num_rows
    for name in a.schema.names:
        x, y = a.column(name).combine_chunks(), b.column(name).combine_chunks()
        if pa.types.is_floating(x.type):
            # Bit for bit, NaN included (Arrow's equals has NaN != NaN).
            assert x.is_null().equals(y.is_null()), name
            xs = x.fill_null(0.0).to_numpy().view("u8")
            ys = y.fill_null(0.0).to_numpy().view("u8")
            assert (xs == ys).all(), name
        else:
            assert x.equals(y), name


def test_simulate_default_equals_cli():
    ours = aerocap.simulate()
    theirs = json.loads(cli("simulate", "--json").splitlines()[0])
    assert ours == theirs
    assert ours["outcome"] == "target_match"


def test_trajectory_equals_cli(tmp_path):
    cli("simulate", "--set", "vehicle.max_bank_rate_deg_s=15", "--out", str(tmp_path))
    theirs = pq.read_table(tmp_path / "trajectory.parquet")
    ours = aerocap.trajectory(overrides={"vehicle.max_bank_rate_deg_s": 15})
    same_rows(ours, theirs)
    md = ours.schema.metadata
    assert md[b"aerocap.version"] == aerocap.__version__.encode()
    assert b"[vehicle]" in md[b"aerocap.scenario_toml"]


def test_corridor_equals_cli(tmp_path):
    cli("corridor", "--speeds", "5.5:6.5:0.5", "--fpas", "-20:-10:0.5", "--out", str(tmp_path))
    cases, corr = aerocap.corridor((5.5, 6.5, 0.5), (-20, -10, 0.5))
    same_rows(cases, pq.read_table(tmp_path / "cases.parquet"))
    same_rows(corr, pq.read_table(tmp_path / "corridor.parquet"))
    assert cases.num_rows == 3 * 21


@pytest.mark.parametrize("shard", [None, "1/3"])
def test_montecarlo_equals_cli(tmp_path, shard):
    args = ["montecarlo", "--cases", "3000", "--seed", "11", "--out", str(tmp_path), "--quiet"]
    if shard:
        args += ["--shard", shard]
    cli(*args)
    table, summary = aerocap.montecarlo_summary(3000, 11, shard=shard)
    same_rows(table, pq.read_table(tmp_path / "cases.parquet"))
    assert summary == json.loads((tmp_path / "summary.json").read_text())
    md = table.schema.metadata
    assert md[b"aerocap.seed"] == b"11" and md[b"aerocap.cases"] == b"3000"
    plain = aerocap.montecarlo(3000, 11, shard=shard)
    assert plain.equals(table)


def test_scenario_dict_and_overrides():
    s = aerocap.scenario({"vehicle": {"lift_to_drag": 0.5}}, {"target.apoapsis_altitude_km": 800})
    assert s["vehicle"]["lift_to_drag"] == 0.5
    assert s["target"]["apoapsis_altitude_km"] == 800
    toml_text = "[vehicle]\nlift_to_drag = 0.5\n"
    assert aerocap.simulate(toml_text) == aerocap.simulate({"vehicle": {"lift_to_drag": 0.5}})


@pytest.mark.parametrize(
    "overrides, field, value",
    [
        ({"vehicle.mass_kg": -1}, "vehicle.mass_kg", "-1"),
        ({"entry.flight_path_angle_deg": float("nan")}, "entry.flight_path_angle_deg", "NaN"),
        ({"vehicle.wings": 2}, "vehicle.wings", None),
    ],
)
def test_bad_input_raises_scenario_error(overrides, field, value):
    with pytest.raises(aerocap.ScenarioError) as e:
        aerocap.simulate(overrides=overrides)
    assert isinstance(e.value, ValueError)
    assert e.value.field == field
    if value is not None:
        assert e.value.value.lower() == value.lower()
    # The CLI's one line, word for word.
    sets = [f"{k}={aerocap._toml_value(v)}" for k, v in overrides.items()]
    r = subprocess.run([BIN, "simulate", *sum((["--set", s] for s in sets), [])],
                       capture_output=True, text=True)
    assert r.returncode == 2
    assert str(e.value) in r.stderr


def test_bad_campaign_input_names_the_field():
    with pytest.raises(aerocap.ScenarioError) as e:
        aerocap.montecarlo(0, 1)
    assert e.value.field == "cases"
    with pytest.raises(aerocap.ScenarioError) as e:
        aerocap.corridor((6, 5, 0.1), (-20, -10, 0.5))
    assert "speeds" in str(e.value)
    with pytest.raises(aerocap.ScenarioError) as e:
        aerocap.montecarlo(10, 1, shard="3/2")
    assert e.value.field == "shard"


def test_missing_table_file_is_a_scenario_error(tmp_path):
    # A file the scenario names but that is not there is bad input, as in the CLI (exit 2),
    # with the key and the path.
    missing = str(tmp_path / "no_such_table.csv")
    overrides = {"atmosphere.model": "table", "atmosphere.table_file": missing}
    with pytest.raises(aerocap.ScenarioError) as e:
        aerocap.simulate(overrides=overrides)
    assert e.value.field == "atmosphere.table_file"
    assert e.value.value == missing
    with pytest.raises(aerocap.ScenarioError) as e:
        aerocap.montecarlo(10, 1, overrides=overrides)
    assert e.value.field == "atmosphere.table_file"
    sets = [f"{k}={aerocap._toml_value(v)}" for k, v in overrides.items()]
    r = subprocess.run([BIN, "simulate", *sum((["--set", s] for s in sets), [])],
                       capture_output=True, text=True)
    assert r.returncode == 2
    assert str(e.value) in r.stderr


def cases_frame():
    import pandas as pd

    return pd.DataFrame(
        {
            "entry.flight_path_angle_deg": [-12.0, -11.5, -11.0, -10.5],
            "guidance.mode": ["predguid", "fnpag", "predguid", "fnpag"],
            "vehicle.max_bank_rate_deg_s": [15.0, 15.0, 10.0, 20.0],
        }
    )


def test_run_cases_from_pandas_and_pyarrow_equal_cli(tmp_path):
    df = cases_frame()
    from_pandas = aerocap.run_cases(df)
    from_arrow = aerocap.run_cases(pa.Table.from_pandas(df, preserve_index=False))
    assert from_pandas.equals(from_arrow)
    csv = tmp_path / "cases.csv"
    df.to_csv(csv, index=False)
    cli("run", "--cases", str(csv), "--out", str(tmp_path / "out"), "--quiet")
    same_rows(from_pandas, pq.read_table(tmp_path / "out" / "cases.parquet"))
    assert from_pandas.column("guidance.mode").to_pylist() == list(df["guidance.mode"])
    assert from_pandas.column("case_id").to_pylist() == [0, 1, 2, 3]


def test_run_cases_from_polars():
    pl = pytest.importorskip("polars")
    df = cases_frame()
    assert aerocap.run_cases(pl.from_pandas(df)).equals(aerocap.run_cases(df))


def test_ctrl_c_interrupts_a_long_run():
    # Python's own Ctrl-C handler, explicitly: a shell's background job (nohup ... &) starts
    # its children with SIGINT ignored, and then Python installs none.
    code = (
        "import aerocap, signal\n"
        "signal.signal(signal.SIGINT, signal.default_int_handler)\n"
        "print('started', flush=True)\n"
        "aerocap.montecarlo(10**8, 1)\n"
    )
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == "started"
    time.sleep(2.0)
    t0 = time.time()
    p.send_signal(signal.SIGINT)
    try:
        _, err = p.communicate(timeout=60)
    finally:
        p.kill()
    assert p.returncode != 0
    assert "KeyboardInterrupt" in err, err
    print(f"interrupted {time.time() - t0:.2f} s after SIGINT")


def test_readme_pandas_example():
    text = (ROOT / "README.md").read_text()
    block = re.search(r"## Python.*?```python\n(.*?)```", text, re.S)
    assert block, "README has a Python section with a python block"
    env = {"__name__": "__readme__"}
    exec(compile(block.group(1), "README.md", "exec"), env)
    pivot = env["pivot"]
    assert pivot.shape[0] > 0 and pivot.shape[1] > 0


def test_numpy_scalars_and_arrays_are_numbers():
    """Issue 24: np.float64 and np.int64 values (a loop over np.arange) and numpy arrays are
    the numbers they hold: the same case as plain Python values, bit for bit."""
    np = pytest.importorskip("numpy")
    plain = aerocap.simulate(
        overrides={"entry.flight_path_angle_deg": -11.5, "vehicle.max_bank_rate_deg_s": 15}
    )
    for fpa, rate in [(np.float64(-11.5), np.int64(15)), (np.arange(-11.5, -11.0, 1.0)[0], 15)]:
        got = aerocap.simulate(
            overrides={"entry.flight_path_angle_deg": fpa, "vehicle.max_bank_rate_deg_s": rate}
        )
        assert got == plain
    schedule = aerocap.scenario(
        overrides={
            "guidance.mode": "bank-schedule",
            "guidance.bank_schedule_time_s": np.array([0.0, 100.0]),
            "guidance.bank_schedule_deg": np.array([70.0, 80.0]),
        }
    )
    assert schedule["guidance"]["bank_schedule_deg"] == [70.0, 80.0]


def test_feasibility_equals_cli(tmp_path):
    cli("feasibility", "--v-infinity", "2:3:0.5", "--lift-to-drag", "0.3:0.5:0.1",
        "--theoretical-tol-deg", "0.01", "--out", str(tmp_path))
    ours = aerocap.feasibility((0.3, 0.5, 0.1), v_infinity=(2, 3, 0.5), theoretical_tol_deg=0.01)
    same_rows(ours, pq.read_table(tmp_path / "feasibility.parquet"))
    assert ours.num_rows == 9


def test_compare_equals_cli(tmp_path):
    cli("compare", "--modes", "predguid,fnpag", "--cases", "40", "--seed", "3",
        "--out", str(tmp_path / "cli"))
    tables, report = aerocap.compare(["predguid", "fnpag"], cases=40, seed=3)

    def strip(x):
        # Where and how fast it ran, not what it computed.
        if isinstance(x, dict):
            return {k: strip(v) for k, v in x.items() if k not in ("dir", "cases_per_s", "wall_s")}
        if isinstance(x, list):
            return [strip(v) for v in x]
        return x

    theirs = json.loads((tmp_path / "cli" / "compare.json").read_text())
    assert strip(report) == strip(theirs)
    for mode in ("predguid", "fnpag"):
        cli_table = pq.read_table(tmp_path / "cli" / mode / "cases.parquet")
        assert plain(tables[mode]).replace_schema_metadata(None).equals(
            cli_table.combine_chunks().replace_schema_metadata(None))


def test_aim_and_sensitivity_equal_cli(tmp_path):
    capsule = str(ROOT / "data" / "scenarios" / "mars_capsule.toml")
    cli("aim", "--scenario", capsule, "--cases", "60", "--candidates", "3", "--tol-deg", "0.05",
        "--out", str(tmp_path / "aim"))
    ours = aerocap.aim(capsule, cases=60, candidates=3, tol_deg=0.05)
    assert ours == json.loads((tmp_path / "aim" / "aim.json").read_text())
    cli("sensitivity", "--cases", "50", "--out", str(tmp_path / "sens"))
    assert aerocap.sensitivity(cases=50) == json.loads((tmp_path / "sens" / "sensitivity.json").read_text())


def test_outcome_is_categorical_and_progress_reports_each_part():
    # Issue 24: `outcome` a dictionary (pandas category) column with the CLI's values, and a
    # progress callback called after every part (BATCH_CASES cases) with (done, total).
    calls = []
    t = aerocap.montecarlo(2500, 5, progress=lambda done, total: calls.append((done, total)))
    assert pa.types.is_dictionary(t.schema.field("outcome").type)
    assert t.to_pandas()["outcome"].dtype == "category"
    assert set(plain(t).column("outcome").to_pylist()) <= {
        "target_match", "target_miss", "crash", "structure_failure", "max_heat_flux", "burnout",
        "failed", "time_limit"}
    parts = -(-2500 // aerocap.BATCH_CASES)
    assert [d for d, _ in calls[:parts]] == [min(2500, aerocap.BATCH_CASES * (k + 1)) for k in range(parts)]
    assert calls[-1] == (2500, 2500) and all(total == 2500 for _, total in calls)
    # Off: no callback, the same rows.
    assert aerocap.montecarlo(2500, 5, progress=False).equals(t)


def test_every_public_function_documents_its_parameters_and_units():
    # Issue 24 ("docstrings with units on every function"): each public function's docstring
    # has a Parameters and a Returns section, names every parameter, and states units where
    # it takes or gives a physical value (km, deg, m/s, ...; "units in the names" counts).
    import inspect
    unit = re.compile(r"\b(km/s|km|deg|m/s|kg/m\^2|kJ/cm\^2|W/cm\^2|g)\b|units in the names|unit in its name|a fraction")
    functions = [n for n in aerocap.__all__ if inspect.isfunction(getattr(aerocap, n))]
    assert {"simulate", "corridor", "montecarlo", "feasibility", "aim", "compare"} <= set(functions)
    for name in functions:
        f = getattr(aerocap, name)
        doc = inspect.getdoc(f) or ""
        assert "Parameters\n----------" in doc and "Returns\n-------" in doc, name
        for p in inspect.signature(f).parameters:
            assert re.search(rf"^\s*{p} :", doc, re.M), f"{name}: parameter {p} undocumented"
        assert unit.search(doc), f"{name}: no unit"
