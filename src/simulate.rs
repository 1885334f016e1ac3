//! The `simulate` job: one scenario, one case (a batch of one).

use crate::engine::{run_batch_with_stats, BatchStats, CaseOutput, CaseSpec, RunConfig};
use crate::scenario::Scenario;
pub use crate::setup::{bank_program, case_from_scenario};
use crate::setup::{run_config, SetupError};

/// Fly the scenario's case.
pub fn simulate(s: &Scenario, record: bool) -> Result<(CaseOutput, BatchStats), SetupError> {
    let cfg = run_config(s)?;
    let case = case_from_scenario(s, &cfg, record);
    let (mut out, stats) = run_batch_with_stats(&cfg, std::slice::from_ref(&case));
    Ok((out.remove(0), stats))
}

/// Fly the scenario's case; with `path`, stream its trajectory (every step) to that Parquet
/// file in row groups (atomically: a temporary name until complete). Returns the output, the
/// batch statistics and the rows written.
pub fn simulate_to(
    s: &Scenario,
    path: Option<&std::path::Path>,
    metadata: &[(String, String)],
) -> Result<(CaseOutput, BatchStats, u64), SimulateError> {
    let cfg = run_config(s)?;
    let mut case = case_from_scenario(s, &cfg, path.is_some());
    let writer = path
        .map(|p| crate::output::TrajectoryWriter::create(p, metadata))
        .transpose()?
        .map(|w| std::sync::Arc::new(std::sync::Mutex::new(w)));
    if let Some(w) = &writer {
        case.trajectory_sink = Some(crate::engine::SinkHandle(w.clone()));
    }
    let (mut out, stats) = run_batch_with_stats(&cfg, std::slice::from_ref(&case));
    let o = out.remove(0);
    let rows = o.trajectory.as_ref().map_or(0, |t| t.total_rows());
    let failed = o.trajectory.as_ref().and_then(|t| t.sink_error.clone());
    if let Some(w) = writer {
        drop(case);
        let mut w = std::sync::Arc::try_unwrap(w)
            .map_err(|_| SimulateError::Stream("trajectory writer still shared".into()))?
            .into_inner()
            .map_err(|_| SimulateError::Stream("trajectory writer poisoned".into()))?;
        // The writer's own error, with its cause, where a write failed.
        if let Some(e) = w.take_error() {
            return Err(SimulateError::Output(e));
        }
        if let Some(e) = failed {
            return Err(SimulateError::Stream(e));
        }
        w.finish()?;
    } else if let Some(e) = failed {
        return Err(SimulateError::Stream(e));
    }
    Ok((o, stats, rows))
}

/// Why `simulate_to` stopped.
#[derive(Debug, thiserror::Error)]
pub enum SimulateError {
    #[error(transparent)]
    Config(#[from] SetupError),
    #[error(transparent)]
    Output(#[from] crate::output::OutputError),
    #[error("trajectory stream: {0}")]
    Stream(String),
}

/// `n` cases spread deterministically around the scenario entry (flight-path angle and
/// speed on a rank-1 lattice), for throughput runs. Every case is a valid scenario.
pub fn spread_cases(
    s: &Scenario,
    cfg: &RunConfig,
    n: usize,
    fpa_spread_deg: f64,
    speed_spread_km_s: f64,
) -> Result<Vec<CaseSpec>, crate::scenario::ScenarioError> {
    // Golden-ratio (Kronecker) sequence: even coverage without a random generator.
    const PHI_FRAC: f64 = 0.618_033_988_749_894_9;
    const PHI2_FRAC: f64 = 0.754_877_666_246_692_7; // 1/plastic number, second axis
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let u = (0.5 + i as f64 * PHI_FRAC).fract();
        let w = (0.5 + i as f64 * PHI2_FRAC).fract();
        let mut c = s.clone();
        c.entry.flight_path_angle_deg += fpa_spread_deg * (2.0 * u - 1.0);
        let dv = speed_spread_km_s * (2.0 * w - 1.0);
        if let Some(v) = c.entry.inertial_speed_km_s.as_mut() {
            *v += dv;
        }
        if let Some(v) = c.entry.relative_speed_km_s.as_mut() {
            *v += dv;
        }
        if i == 0 {
            c.entry.flight_path_angle_deg = s.entry.flight_path_angle_deg;
        }
        crate::setup::validate(&c)?;
        out.push(case_from_scenario(&c, cfg, false));
    }
    Ok(out)
}
