"""aerocap from Python: the engine's scenarios, single cases, corridors and Monte Carlo
campaigns, with Arrow tables in and out (no files, no subprocess).

``scenario`` is a TOML file path, a TOML string or a dict (sections of keys, as in the
TOML); ``overrides`` a dict of ``"section.key"`` -> value, as the CLI's ``--set``. Every
table is a ``pyarrow.Table`` with the columns and schema metadata of the CLI's Parquet file
for the same inputs (docs/datasets.md). Bad input raises :class:`ScenarioError`.
"""

from __future__ import annotations

import json
import os
import sys
from typing import Any, Callable, Dict, Mapping, Optional, Sequence, Tuple, Union

import pyarrow as pa
import pyarrow.compute as pc

from . import _native
from ._native import BUILD_COMMIT, ScenarioError, __version__

__all__ = [
    "ScenarioError",
    "scenario",
    "simulate",
    "trajectory",
    "corridor",
    "montecarlo",
    "montecarlo_summary",
    "run_cases",
    "categorical",
    "feasibility",
    "aim",
    "compare",
    "sensitivity",
    "Progress",
    "__version__",
    "BUILD_COMMIT",
]

ScenarioLike = Union[str, "os.PathLike[str]", Mapping[str, Any], None]

#: Cases per part: Ctrl-C is honoured between parts (about a second of PredGuid cases).
BATCH_CASES = 1024


def _toml_value(v: Any) -> str:
    """A Python value as a TOML literal (the right-hand side of ``--set``). NumPy scalars and
    arrays (``np.float64``, ``np.int64``, ``np.arange(...)``) are taken as the Python numbers
    and lists they hold."""
    if hasattr(v, "tolist") and not isinstance(v, (str, bytes)):
        v = v.tolist()
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return repr(int(v))
    if isinstance(v, float):
        v = float(v)
        if v != v:
            return "nan"
        if v in (float("inf"), float("-inf")):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, Mapping):
        return "{" + ", ".join(f"{k} = {_toml_value(x)}" for k, x in v.items()) + "}"
    raise TypeError(f"cannot write {type(v).__name__} as a TOML value")


def _dict_to_toml(d: Mapping[str, Any], prefix: str = "") -> str:
    lines = []
    tables = []
    for k, v in d.items():
        if isinstance(v, Mapping):
            tables.append((k, v))
        else:
            lines.append(f"{k} = {_toml_value(v)}")
    out = "\n".join(lines) + ("\n" if lines else "")
    for k, v in tables:
        name = f"{prefix}{k}"
        out += f"\n[{name}]\n" + _dict_to_toml(v, name + ".")
    return out


def _scenario_text(scenario: ScenarioLike) -> Optional[str]:
    if scenario is None:
        return None
    if isinstance(scenario, Mapping):
        return _dict_to_toml(scenario)
    if isinstance(scenario, os.PathLike) or (
        isinstance(scenario, str) and "\n" not in scenario and os.path.isfile(scenario)
    ):
        with open(scenario, encoding="utf-8") as f:
            return f.read()
    if isinstance(scenario, str):
        return scenario
    raise TypeError("scenario: a TOML path, a TOML string or a dict")


def _sets(overrides: Optional[Mapping[str, Any]]) -> list:
    return [f"{k}={_toml_value(v)}" for k, v in (overrides or {}).items()]


def _range(name: str, r: Any) -> str:
    if isinstance(r, str):
        return r
    if not isinstance(r, (tuple, list)) or len(r) != 3:
        err = ScenarioError(f"{name} = {r!r}: allowed (start, stop, step)")
        err.field, err.value = name, repr(r)
        raise err
    return ":".join(repr(float(x)) for x in r)


def _command(name: str, **kw: Any) -> str:
    args = ", ".join(f"{k}={v!r}" for k, v in kw.items() if v is not None)
    return f"python: aerocap.{name}({args})"


def scenario(scenario: ScenarioLike = None, overrides: Optional[Mapping[str, Any]] = None) -> Dict[str, Any]:
    """The effective scenario (embedded defaults <- ``scenario`` <- ``overrides``) as a dict.

    Parameters
    ----------
    scenario : a TOML file path, TOML text or a dict of sections (None: the embedded
        thesis baseline); keys carry their unit in their name (``altitude_km``, ``_deg``).
    overrides : ``{"section.key": value}``, as ``--set`` (numbers in the key's unit).

    Returns
    -------
    dict of sections, as ``aerocap scenario`` prints them (each key's unit in its name).
    """
    return json.loads(_native.scenario_json(_scenario_text(scenario), _sets(overrides)))


def simulate(scenario: ScenarioLike = None, overrides: Optional[Mapping[str, Any]] = None) -> Dict[str, Any]:
    """Fly the scenario's case: the summary of ``aerocap simulate --json``.

    Parameters
    ----------
    scenario : a TOML file path, TOML text or a dict of sections (None: the embedded
        thesis baseline); keys carry their unit in their name (``altitude_km``, ``_deg``).
    overrides : ``{"section.key": value}``, as ``--set`` (numbers in the key's unit).

    Returns
    -------
    dict: ``outcome``, ``captured``, ``apoapsis_altitude_km``, ``periapsis_altitude_km``,
    ``inclination_deg``, ``exit_time_s``, ``peak_g_load`` (Earth g), ``peak_heat_flux_w_cm2``,
    ``heat_load_kj_cm2``, ``dv_total_m_s``, ... (units in the names; docs/datasets.md).
    """
    summary, _ = _native.simulate(_scenario_text(scenario), _sets(overrides), False, "")
    return json.loads(summary)


def trajectory(scenario: ScenarioLike = None, overrides: Optional[Mapping[str, Any]] = None) -> pa.Table:
    """Fly the scenario's case and return every step: the rows of ``simulate --out``'s
    trajectory.parquet.

    Parameters
    ----------
    scenario : a TOML file path, TOML text or a dict of sections (None: the embedded
        thesis baseline); keys carry their unit in their name (``altitude_km``, ``_deg``).
    overrides : ``{"section.key": value}``, as ``--set`` (numbers in the key's unit).

    Returns
    -------
    pyarrow.Table, one row per 0.5 s step (``sim.step_s``): ``time_s``, ``altitude_km``,
    ``bank_deg``, ``heat_load_kj_cm2``, ``lateral_speed_km_s``, ... (units in the names).
    """
    cmd = _command("trajectory", overrides=overrides)
    _, batch = _native.simulate(_scenario_text(scenario), _sets(overrides), True, cmd)
    return pa.Table.from_batches([batch])


def corridor(
    speeds: Any,
    fpas: Any,
    scenario: ScenarioLike = None,
    overrides: Optional[Mapping[str, Any]] = None,
    theoretical_tol_deg: float = 0.001,
) -> Tuple[pa.Table, pa.Table]:
    """The corridor map over entry speed x flight-path angle, as ``aerocap corridor
    --speeds A:B:STEP --fpas A:B:STEP``.

    Parameters
    ----------
    speeds : ``(start, stop, step)`` in km/s (the scenario's ``entry.frame``) or ``"A:B:STEP"``.
    fpas : ``(start, stop, step)`` entry flight-path angles in deg, or ``"A:B:STEP"``.
    scenario : a TOML file path, TOML text or a dict of sections (None: the embedded
        thesis baseline); keys carry their unit in their name (``altitude_km``, ``_deg``).
    overrides : ``{"section.key": value}``, as ``--set`` (numbers in the key's unit).
    theoretical_tol_deg : bisection tolerance of the theoretical corridor, deg.

    Returns
    -------
    ``(cases, corridor)``: one row per grid case (``entry_speed_km_s``,
    ``flight_path_angle_deg``, the summary columns) and one per speed (band edges in deg).
    """
    v, f = _range("speeds", speeds), _range("fpas", fpas)
    cmd = _command("corridor", speeds=v, fpas=f, overrides=overrides)
    cases, corr = _native.corridor(
        _scenario_text(scenario), _sets(overrides), v, f, float(theoretical_tol_deg), cmd
    )
    return categorical(pa.Table.from_batches([cases])), pa.Table.from_batches([corr])


class _Result:
    """A finished campaign: ``table`` and ``summary`` (the CLI's summary.json)."""

    def __init__(self, table: pa.Table, summary: Dict[str, Any]):
        self.table = table
        self.summary = summary


#: ``progress``: a callable ``f(cases_done, cases)`` called after every part; ``True`` a
#: tqdm bar (when tqdm is installed); ``False`` nothing; ``None`` (the default) a tqdm bar
#: only when stderr is a terminal and tqdm is installed.
Progress = Union[None, bool, Callable[[int, int], Any]]


def _progress_callback(progress: Progress, total: int) -> Tuple[Optional[Callable[[int, int], Any]], Any]:
    """The callback to call after each part, and the bar to close at the end (or None)."""
    if callable(progress):
        return progress, None
    wanted = progress is True or (progress is None and sys.stderr.isatty())
    if not wanted:
        return None, None
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return None, None
    bar = tqdm(total=total, unit="case", desc="aerocap")

    def update(done: int, _total: int) -> None:
        bar.update(done - bar.n)

    return update, bar


def categorical(table: pa.Table) -> pa.Table:
    """``table`` with its ``outcome`` column dictionary-encoded (a pandas ``category``); the
    CLI's Parquet files hold it as text, with the same values.

    Parameters
    ----------
    table : a pyarrow.Table with an ``outcome`` text column (other tables are returned as is).

    Returns
    -------
    pyarrow.Table, the same columns (units in the names, unchanged) with ``outcome`` a
    dictionary column.
    """
    i = table.schema.get_field_index("outcome")
    if i < 0 or not pa.types.is_string(table.schema.field(i).type):
        return table
    f = table.schema.field(i)
    col = pc.dictionary_encode(table.column(i))
    field = pa.field(f.name, col.type, f.nullable, f.metadata)
    return table.set_column(i, field, col)


def _fly(campaign: Any, progress: Progress = None) -> _Result:
    # One part per step with the GIL released; KeyboardInterrupt lands between parts.
    callback, bar = _progress_callback(progress, campaign.cases)
    try:
        while campaign.step():
            if callback is not None:
                callback(campaign.cases_done, campaign.cases)
        if callback is not None:
            callback(campaign.cases_done, campaign.cases)
    finally:
        if bar is not None:
            bar.close()
    batches, summary = campaign.finish()
    return _Result(categorical(pa.Table.from_batches(batches)), json.loads(summary))


def montecarlo_summary(
    cases: int,
    seed: int,
    scenario: ScenarioLike = None,
    overrides: Optional[Mapping[str, Any]] = None,
    shard: Optional[str] = None,
    progress: Progress = None,
) -> Tuple[pa.Table, Dict[str, Any]]:
    """As :func:`montecarlo`, returning ``(table, summary)``; ``summary`` equals the CLI's
    summary.json for the same campaign.

    Parameters
    ----------
    cases : number of dispersed cases (an integer, 1 or more).
    seed : the campaign's seed (same seed, same draws, bit for bit).
    scenario : a TOML file path, TOML text or a dict of sections (None: the embedded
        thesis baseline); keys carry their unit in their name (``altitude_km``, ``_deg``).
    overrides : ``{"section.key": value}``, as ``--set`` (numbers in the key's unit).
    shard : ``"K/M"``, the K-th of M shards (merge them as ``aerocap merge``), or None.
    progress : as :data:`Progress`.

    Returns
    -------
    ``(table, summary)``: the cases (units in the column names) and the statistics
    (rates as fractions with their Clopper-Pearson bounds, delta-V in m/s, apoapsis in km).
    """
    if not isinstance(cases, int) or isinstance(cases, bool):
        err = ScenarioError(f"cases = {cases!r}: allowed range 1 or more (an integer)")
        err.field, err.value = "cases", repr(cases)
        raise err
    if cases < 1:
        err = ScenarioError(f"cases = {cases}: allowed range 1 or more")
        err.field, err.value = "cases", str(cases)
        raise err
    cmd = _command("montecarlo", cases=cases, seed=seed, overrides=overrides, shard=shard)
    c = _native.montecarlo(
        _scenario_text(scenario), _sets(overrides), cases, int(seed), shard, BATCH_CASES, cmd
    )
    r = _fly(c, progress)
    return r.table, r.summary


def montecarlo(
    cases: int,
    seed: int,
    scenario: ScenarioLike = None,
    overrides: Optional[Mapping[str, Any]] = None,
    shard: Optional[str] = None,
    progress: Progress = None,
) -> pa.Table:
    """A Monte Carlo of ``cases`` dispersed cases from ``seed``: the rows of
    ``aerocap montecarlo --cases N --seed S [--shard K/M]``'s cases.parquet (``outcome``
    dictionary-encoded: :func:`categorical`). Its statistics (the CLI's summary.json) come
    with :func:`montecarlo_summary`.

    Parameters
    ----------
    cases : number of dispersed cases (an integer, 1 or more).
    seed : the campaign's seed.
    scenario : a TOML file path, TOML text or a dict of sections (None: the embedded
        thesis baseline); keys carry their unit in their name (``altitude_km``, ``_deg``).
    overrides : ``{"section.key": value}``, as ``--set`` (numbers in the key's unit).
    shard : ``"K/M"`` or None.
    progress : as :data:`Progress`.

    Returns
    -------
    pyarrow.Table, one row per case: the draws (``entry_speed_km_s``, ``density_bias``, ...)
    and the summary columns (units in the names; docs/datasets.md).
    """
    return montecarlo_summary(cases, seed, scenario, overrides, shard, progress)[0]


def _to_batches(table: Any) -> list:
    if isinstance(table, pa.RecordBatch):
        return [table]
    if isinstance(table, pa.Table):
        return table.combine_chunks().to_batches()
    mod = type(table).__module__.split(".")[0]
    if mod == "pandas":
        return pa.Table.from_pandas(table, preserve_index=False).to_batches()
    if mod == "polars":
        return table.to_arrow().to_batches()
    if hasattr(table, "__arrow_c_stream__"):
        return pa.table(table).to_batches()
    raise TypeError("table: a pandas or polars DataFrame, or a pyarrow Table / RecordBatch")


def run_cases(
    table: Any,
    scenario: ScenarioLike = None,
    overrides: Optional[Mapping[str, Any]] = None,
    progress: Progress = None,
) -> pa.Table:
    """Fly one case per row of ``table``: the rows of ``aerocap run --cases FILE``'s
    cases.parquet (``outcome`` dictionary-encoded).

    Parameters
    ----------
    table : pandas, polars or pyarrow; columns are scenario keys in their units
        (``entry.flight_path_angle_deg``, ``vehicle.lift_to_drag``, ...; ``case_id`` is
        reserved: the row index is the case id).
    scenario : a TOML file path, TOML text or a dict of sections (None: the embedded
        thesis baseline); keys carry their unit in their name (``altitude_km``, ``_deg``).
    overrides : ``{"section.key": value}``, as ``--set`` (numbers in the key's unit).
    progress : as :data:`Progress`.

    Returns
    -------
    pyarrow.Table, one row per input row with the summary columns (units in the names).
    """
    cmd = _command("run_cases", overrides=overrides)
    c = _native.run_cases(
        _scenario_text(scenario), _sets(overrides), _to_batches(table), None, BATCH_CASES, cmd
    )
    return _fly(c, progress).table


def feasibility(
    lift_to_drag: Any,
    speeds: Any = None,
    v_infinity: Any = None,
    ballistic_coefficients: Any = None,
    scenario: ScenarioLike = None,
    overrides: Optional[Mapping[str, Any]] = None,
    fpa_bracket: Tuple[float, float] = (-89.0, -0.5),
    theoretical_tol_deg: float = 0.001,
) -> pa.Table:
    """The feasibility chart's table, as ``aerocap feasibility``'s feasibility.parquet.

    Parameters
    ----------
    lift_to_drag : ``(start, stop, step)`` of L/D (dimensionless) or ``"A:B:STEP"``.
    speeds : interface speeds, km/s, in the scenario's entry frame (or give ``v_infinity``).
    v_infinity : arrival hyperbolic excess speeds, km/s (vis-viva at the interface).
    ballistic_coefficients : kg/m^2 (None: the scenario's).
    scenario : a TOML file path, TOML text or a dict of sections (None: the embedded
        thesis baseline); keys carry their unit in their name (``altitude_km``, ``_deg``).
    overrides : ``{"section.key": value}``, as ``--set`` (numbers in the key's unit).
    fpa_bracket : ``(lo, hi)`` entry angles the bisections search, deg.
    theoretical_tol_deg : bisection tolerance, deg.

    Returns
    -------
    pyarrow.Table, one row per point: ``theoretical_fpa_undershoot_deg`` /
    ``_overshoot_deg`` / ``theoretical_width_deg`` (deg), and along each limiting trajectory
    ``peak_g_load_*`` (Earth g), ``peak_heat_flux_w_cm2_*``, ``heat_load_kj_cm2_*``.
    """
    v = None if v_infinity is None else _range("v_infinity", v_infinity)
    sp = None if speeds is None else _range("speeds", speeds)
    ld = _range("lift_to_drag", lift_to_drag)
    b = None if ballistic_coefficients is None else _range("ballistic_coefficients", ballistic_coefficients)
    cmd = _command("feasibility", v_infinity=v, speeds=sp, lift_to_drag=ld, overrides=overrides)
    lo, hi = fpa_bracket
    t = _native.feasibility(
        _scenario_text(scenario), _sets(overrides), v, sp, ld, b,
        (float(lo), float(hi)), float(theoretical_tol_deg), cmd,
    )
    return pa.Table.from_batches([t])


def aim(
    scenario: ScenarioLike = None,
    overrides: Optional[Mapping[str, Any]] = None,
    cases: int = 1000,
    seed: int = 1,
    candidates: int = 9,
    tol_deg: float = 0.01,
) -> Dict[str, Any]:
    """Where to aim: ``aerocap aim``'s aim.json.

    Parameters
    ----------
    scenario : a TOML file path, TOML text or a dict of sections (None: the embedded
        thesis baseline); keys carry their unit in their name (``altitude_km``, ``_deg``).
    overrides : ``{"section.key": value}``, as ``--set`` (numbers in the key's unit).
    cases : Monte Carlo cases per candidate aim.
    seed : the draws' seed (common to every candidate).
    candidates : candidate aims spread over the guided corridor.
    tol_deg : bisection tolerance of the guided corridor's edges, deg.

    Returns
    -------
    dict: the guided and theoretical corridors' edges (deg), each candidate's target-match
    rate (a fraction) with its bounds, ``recommended_fpa_deg`` and its 3-sigma margins (deg).
    """
    return json.loads(
        _native.aim_json(_scenario_text(scenario), _sets(overrides), int(cases), int(seed), int(candidates), float(tol_deg))
    )


def compare(
    modes: Sequence[str] = ("predguid", "fnpag"),
    cases: int = 1000,
    seed: int = 1,
    scenario: ScenarioLike = None,
    overrides: Optional[Mapping[str, Any]] = None,
    out: Optional[Union[str, os.PathLike]] = None,
) -> Tuple[Dict[str, pa.Table], Dict[str, Any]]:
    """The same Monte Carlo flown by each law of ``modes`` (common draws), as
    ``aerocap compare --modes A,B --cases N --seed S``.

    Parameters
    ----------
    modes : guidance modes; the first is the reference of the paired differences.
    cases : dispersed cases per law.
    seed : the draws' seed (common to every law).
    scenario : a TOML file path, TOML text or a dict of sections (None: the embedded
        thesis baseline); keys carry their unit in their name (``altitude_km``, ``_deg``).
    overrides : ``{"section.key": value}``, as ``--set`` (numbers in the key's unit).
    out : directory for the laws' campaigns (kept), or None for a temporary one.

    Returns
    -------
    ``({mode: cases table}, report)``: the report is compare.json (each law's rates as
    fractions with their confidence bounds, paired delta-V differences in m/s, heat load in
    kJ/cm^2).
    """
    import pyarrow.parquet as pq
    import tempfile

    def fly(d: str) -> Tuple[Dict[str, pa.Table], Dict[str, Any]]:
        cmd = _command("compare", overrides=overrides)
        report = json.loads(
            _native.compare_json(
                _scenario_text(scenario), _sets(overrides), [str(m) for m in modes],
                int(cases), int(seed), str(d), cmd,
            )
        )
        tables = {
            law["mode"]: categorical(pq.read_table(os.path.join(d, law["mode"], "cases.parquet")))
            for law in report["laws"]
        }
        return tables, report

    if out is not None:
        return fly(os.fspath(out))
    with tempfile.TemporaryDirectory(prefix="aerocap-compare-") as d:
        tables, report = fly(d)
        # The tables are read into memory before the directory goes.
        return {k: v.combine_chunks() for k, v in tables.items()}, report


def sensitivity(
    scenario: ScenarioLike = None,
    overrides: Optional[Mapping[str, Any]] = None,
    cases: int = 1000,
    seed: int = 1,
) -> Dict[str, Any]:
    """What drives failure: ``aerocap sensitivity``'s sensitivity.json.

    Parameters
    ----------
    scenario : a TOML file path, TOML text or a dict of sections (None: the embedded
        thesis baseline); keys carry their unit in their name (``altitude_km``, ``_deg``).
    overrides : ``{"section.key": value}``, as ``--set`` (numbers in the key's unit).
    cases : Monte Carlo cases.
    seed : the draws' seed.

    Returns
    -------
    dict: rank correlations (dimensionless) of each dispersion with failure and delta-V,
    failure rate (a fraction) by decile of each draw, one-at-a-time campaigns (delta-V p99
    in m/s).
    """
    return json.loads(_native.sensitivity_json(_scenario_text(scenario), _sets(overrides), int(cases), int(seed)))
