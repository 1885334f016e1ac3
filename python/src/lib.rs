//! `aerocap._native`: the engine behind the Python package `aerocap` (python/aerocap). Every
//! function takes the scenario as TOML text (or none: the embedded default) and `--set`
//! overrides, exactly as the CLI does; tables cross as Arrow record batches through the C
//! data interface. The engine runs with the GIL released; a campaign flies one part per
//! `step`, so Python can stop between parts (Ctrl-C). Errors: bad input raises
//! `ScenarioError` (a ValueError) with the CLI's one-line message and `.field` / `.value`.

use aerocap::campaign::{CampaignError, MemoryCampaign, Shard};
use aerocap::corridor::jobs::{cases_columns, corridor as fly_corridor, corridor_columns};
use aerocap::corridor::{check_tolerance, grid_axes};
use aerocap::output::{columns_to_batch, standard_metadata, trajectory_columns, Column};
use aerocap::scenario::{Scenario, ScenarioError as EngineScenarioError};
use aerocap::setup::{parse_with_overrides, SetupError};
use arrow::pyarrow::{PyArrowType, ToPyArrow};
use arrow::record_batch::RecordBatch;
use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use std::collections::HashMap;
use std::sync::Arc;

create_exception!(
    _native,
    ScenarioError,
    PyValueError,
    "Bad input: the message is the CLI's one line; `.field` names the key, `.value` the value."
);

fn scenario_error(py: Python<'_>, message: String, field: &str, value: Option<&str>) -> PyErr {
    let err = ScenarioError::new_err(message);
    let v = err.value(py);
    let _ = v.setattr("field", field);
    let _ = v.setattr("value", value);
    err
}

fn from_scenario(py: Python<'_>, e: &EngineScenarioError) -> PyErr {
    scenario_error(py, e.to_string(), e.field(), e.value())
}

/// Input errors (the variants that name a field) become ScenarioError with that field and
/// value; anything else (I/O, data) a RuntimeError.
fn from_campaign(py: Python<'_>, e: CampaignError) -> PyErr {
    if e.is_input() {
        let field = e.field().unwrap_or_default();
        scenario_error(py, e.to_string(), &field, e.value().as_deref())
    } else {
        PyRuntimeError::new_err(e.to_string())
    }
}

/// A scenario that cannot be set up (a missing or bad table file, a key) is bad input.
fn from_setup(py: Python<'_>, e: SetupError) -> PyErr {
    from_campaign(py, CampaignError::Setup(e))
}

fn load(py: Python<'_>, toml_text: Option<&str>, sets: &[String]) -> PyResult<Scenario> {
    parse_with_overrides(toml_text, sets).map_err(|e| from_scenario(py, &e))
}

fn with_metadata(b: RecordBatch, md: &[(String, String)]) -> PyResult<RecordBatch> {
    let map: HashMap<String, String> = md.iter().cloned().collect();
    let schema = Arc::new(b.schema().as_ref().clone().with_metadata(map));
    b.with_schema(schema)
        .map_err(|e| PyRuntimeError::new_err(e.to_string()))
}

fn batch(cols: Vec<Column>, md: &[(String, String)]) -> PyResult<RecordBatch> {
    with_metadata(
        columns_to_batch(cols).map_err(|e| PyRuntimeError::new_err(e.to_string()))?,
        md,
    )
}

/// The effective scenario (defaults <- TOML <- overrides) as JSON.
#[pyfunction]
#[pyo3(signature = (toml_text, sets))]
fn scenario_json(py: Python<'_>, toml_text: Option<&str>, sets: Vec<String>) -> PyResult<String> {
    let s = load(py, toml_text, &sets)?;
    let table: toml::Table = toml::from_str(&s.to_toml())
        .map_err(|e| PyRuntimeError::new_err(format!("scenario round trip: {e}")))?;
    serde_json::to_string(&table).map_err(|e| PyRuntimeError::new_err(e.to_string()))
}

/// Fly the scenario's case: (summary JSON as `simulate --json`, trajectory batch or None).
#[pyfunction]
#[pyo3(signature = (toml_text, sets, record, command_line))]
fn simulate(
    py: Python<'_>,
    toml_text: Option<&str>,
    sets: Vec<String>,
    record: bool,
    command_line: &str,
) -> PyResult<(String, Option<PyArrowType<RecordBatch>>)> {
    let s = load(py, toml_text, &sets)?;
    let (out, _) = py
        .detach(|| aerocap::simulate::simulate(&s, record))
        .map_err(|e| from_setup(py, e))?;
    let json =
        serde_json::to_string(&out.summary).map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    let traj = match (record, &out.trajectory) {
        (true, Some(tr)) => {
            let md = standard_metadata(&s.to_toml(), s.entry.frame.name(), command_line);
            Some(PyArrowType(batch(trajectory_columns(tr), &md)?))
        }
        _ => None,
    };
    Ok((json, traj))
}

/// The corridor map: (cases batch, corridor batch), as `corridor --speeds --fpas`.
#[pyfunction]
#[pyo3(signature = (toml_text, sets, speeds, fpas, theoretical_tol_deg, command_line))]
fn corridor(
    py: Python<'_>,
    toml_text: Option<&str>,
    sets: Vec<String>,
    speeds: &str,
    fpas: &str,
    theoretical_tol_deg: f64,
    command_line: &str,
) -> PyResult<(PyArrowType<RecordBatch>, PyArrowType<RecordBatch>)> {
    let s = load(py, toml_text, &sets)?;
    let (v, f) = grid_axes(speeds, fpas).map_err(|e| from_campaign(py, e))?;
    check_tolerance("theoretical_tol_deg", theoretical_tol_deg)
        .map_err(|e| from_campaign(py, e))?;
    let run = py
        .detach(|| {
            fly_corridor(
                &s,
                &v,
                &f,
                theoretical_tol_deg,
                aerocap::output::ProgressMode::Quiet,
            )
        })
        .map_err(|e| from_campaign(py, e))?;
    let md = standard_metadata(&s.to_toml(), s.entry.frame.name(), command_line);
    Ok((
        PyArrowType(batch(cases_columns(&run), &md)?),
        PyArrowType(batch(corridor_columns(&run), &md)?),
    ))
}

/// A campaign flown part by part (`step`), then `finish`ed into (batches, summary JSON).
#[pyclass(module = "aerocap._native")]
struct Campaign {
    /// A Mutex makes the class Sync (the parquet writer types inside are Send only).
    inner: std::sync::Mutex<Option<MemoryCampaign>>,
}

impl Campaign {
    fn new(c: MemoryCampaign) -> Campaign {
        Campaign {
            inner: std::sync::Mutex::new(Some(c)),
        }
    }
    fn lock(&self) -> std::sync::MutexGuard<'_, Option<MemoryCampaign>> {
        self.inner.lock().unwrap_or_else(|e| e.into_inner())
    }
}

fn shard_of(py: Python<'_>, shard: Option<&str>) -> PyResult<Shard> {
    match shard {
        None => Ok(Shard::WHOLE),
        Some(t) => Shard::parse(t).map_err(|e| scenario_error(py, e.to_string(), "shard", Some(t))),
    }
}

#[pymethods]
impl Campaign {
    /// Fly the next part (GIL released); False once every part has flown.
    fn step(&self, py: Python<'_>) -> PyResult<bool> {
        let mut guard = self.lock();
        let c = guard
            .as_mut()
            .ok_or_else(|| PyRuntimeError::new_err("campaign already finished"))?;
        py.detach(|| c.step()).map_err(|e| from_campaign(py, e))
    }
    #[getter]
    fn cases(&self) -> u64 {
        self.lock().as_ref().map_or(0, |c| c.cases())
    }
    #[getter]
    fn cases_done(&self) -> u64 {
        self.lock().as_ref().map_or(0, |c| c.cases_done())
    }
    /// (record batches, summary JSON as summary.json).
    fn finish(&self, py: Python<'_>) -> PyResult<(Py<PyAny>, String)> {
        let c = self
            .lock()
            .take()
            .ok_or_else(|| PyRuntimeError::new_err("campaign already finished"))?;
        let (batches, stats) = c.finish().map_err(|e| from_campaign(py, e))?;
        let json = serde_json::to_string_pretty(&stats)
            .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
        Ok((batches.to_pyarrow(py)?.unbind(), json))
    }
}

/// A Monte Carlo campaign of `cases` dispersed cases, as `montecarlo --cases --seed --shard`.
#[pyfunction]
#[pyo3(signature = (toml_text, sets, cases, seed, shard, batch_cases, command_line))]
#[allow(clippy::too_many_arguments)]
fn montecarlo(
    py: Python<'_>,
    toml_text: Option<&str>,
    sets: Vec<String>,
    cases: u64,
    seed: u64,
    shard: Option<&str>,
    batch_cases: u64,
    command_line: &str,
) -> PyResult<Campaign> {
    let s = load(py, toml_text, &sets)?;
    let shard = shard_of(py, shard)?;
    let c = MemoryCampaign::montecarlo(&s, cases, seed, shard, batch_cases, command_line)
        .map_err(|e| from_campaign(py, e))?;
    Ok(Campaign::new(c))
}

/// A campaign of one case per table row, as `run --cases FILE`.
#[pyfunction]
#[pyo3(signature = (toml_text, sets, batches, shard, batch_cases, command_line))]
fn run_cases(
    py: Python<'_>,
    toml_text: Option<&str>,
    sets: Vec<String>,
    batches: PyArrowType<Vec<RecordBatch>>,
    shard: Option<&str>,
    batch_cases: u64,
    command_line: &str,
) -> PyResult<Campaign> {
    let s = load(py, toml_text, &sets)?;
    let shard = shard_of(py, shard)?;
    let c = MemoryCampaign::table(&s, &batches.0, shard, batch_cases, command_line)
        .map_err(|e| from_campaign(py, e))?;
    Ok(Campaign::new(c))
}

/// The feasibility chart's table, as `feasibility` (`speeds` interface speeds, or
/// `v_infinity` arrival speeds, "A:B:S").
#[pyfunction]
#[pyo3(signature = (toml_text, sets, v_infinity, speeds, lift_to_drag, ballistic_coefficients, fpa_bracket, theoretical_tol_deg, command_line))]
#[allow(clippy::too_many_arguments)]
fn feasibility(
    py: Python<'_>,
    toml_text: Option<&str>,
    sets: Vec<String>,
    v_infinity: Option<&str>,
    speeds: Option<&str>,
    lift_to_drag: &str,
    ballistic_coefficients: Option<&str>,
    fpa_bracket: (f64, f64),
    theoretical_tol_deg: f64,
    command_line: &str,
) -> PyResult<PyArrowType<RecordBatch>> {
    use aerocap::corridor::feasibility::{self as f, AxesText, FeasibilityAxes};
    let s = load(py, toml_text, &sets)?;
    let text = AxesText {
        v_infinity,
        speeds,
        lift_to_drag,
        ballistic_coefficients,
    };
    let axes =
        FeasibilityAxes::parse(&s, text, |k| k.to_string()).map_err(|e| from_campaign(py, e))?;
    check_tolerance("theoretical_tol_deg", theoretical_tol_deg)
        .map_err(|e| from_campaign(py, e))?;
    let pts = py
        .detach(|| f::feasibility(&s, &axes, fpa_bracket, theoretical_tol_deg))
        .map_err(|e| from_scenario(py, &e))?;
    let md = standard_metadata(&s.to_toml(), s.entry.frame.name(), command_line);
    Ok(PyArrowType(batch(
        f::feasibility_columns(&axes, &pts),
        &md,
    )?))
}

/// `aim`'s report as JSON (`aim.json`).
#[pyfunction]
#[pyo3(signature = (toml_text, sets, cases, seed, candidates, tol_deg))]
fn aim_json(
    py: Python<'_>,
    toml_text: Option<&str>,
    sets: Vec<String>,
    cases: u64,
    seed: u64,
    candidates: usize,
    tol_deg: f64,
) -> PyResult<String> {
    use aerocap::aim::{aim, AimError, AimOptions};
    let s = load(py, toml_text, &sets)?;
    let o = AimOptions {
        cases,
        seed,
        candidates,
        tol_deg,
    };
    let r = py.detach(|| aim(&s, &o)).map_err(|e| match e {
        AimError::Scenario(e) => from_scenario(py, &e),
        AimError::Campaign(e) => from_campaign(py, e),
        e => scenario_error(py, e.to_string(), "", None),
    })?;
    serde_json::to_string(&r).map_err(|e| PyRuntimeError::new_err(e.to_string()))
}

/// `sensitivity`'s report as JSON (`sensitivity.json`).
#[pyfunction]
#[pyo3(signature = (toml_text, sets, cases, seed))]
fn sensitivity_json(
    py: Python<'_>,
    toml_text: Option<&str>,
    sets: Vec<String>,
    cases: u64,
    seed: u64,
) -> PyResult<String> {
    let s = load(py, toml_text, &sets)?;
    let r = py
        .detach(|| aerocap::sensitivity::sensitivity(&s, cases, seed))
        .map_err(|e| from_campaign(py, e))?;
    serde_json::to_string(&r).map_err(|e| PyRuntimeError::new_err(e.to_string()))
}

/// `compare`'s report as JSON (`compare.json`); each law's campaign directory under `out`.
#[pyfunction]
#[pyo3(signature = (toml_text, sets, modes, cases, seed, out, command_line))]
#[allow(clippy::too_many_arguments)]
fn compare_json(
    py: Python<'_>,
    toml_text: Option<&str>,
    sets: Vec<String>,
    modes: Vec<String>,
    cases: u64,
    seed: u64,
    out: &str,
    command_line: &str,
) -> PyResult<String> {
    let flown = aerocap::scenario::LawsFlown::Modes(&modes);
    let s = aerocap::setup::parse_flying(toml_text, &sets, flown)
        .map_err(|e| from_scenario(py, &e))?;
    let mut o = aerocap::campaign::McOptions::new(std::path::PathBuf::from(out), cases, seed);
    o.command_line = command_line.to_string();
    o.progress = aerocap::output::ProgressMode::Quiet;
    let r = py
        .detach(|| aerocap::campaign::compare(&s, &modes, &o))
        .map_err(|e| from_campaign(py, e))?;
    serde_json::to_string(&r).map_err(|e| PyRuntimeError::new_err(e.to_string()))
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("ScenarioError", m.py().get_type::<ScenarioError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("BUILD_COMMIT", aerocap::output::BUILD_COMMIT)?;
    m.add_function(wrap_pyfunction!(scenario_json, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(corridor, m)?)?;
    m.add_function(wrap_pyfunction!(montecarlo, m)?)?;
    m.add_function(wrap_pyfunction!(run_cases, m)?)?;
    m.add_function(wrap_pyfunction!(feasibility, m)?)?;
    m.add_function(wrap_pyfunction!(aim_json, m)?)?;
    m.add_function(wrap_pyfunction!(compare_json, m)?)?;
    m.add_function(wrap_pyfunction!(sensitivity_json, m)?)?;
    m.add_class::<Campaign>()?;
    Ok(())
}
