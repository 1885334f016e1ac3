//! `aerocap corridor`.

use super::args::{FeasibilityCmd, ReportArgs, ScenarioArgs};
use super::{command_line, load, print_json, print_stats, CliResult};
use aerocap::corridor::jobs::{corridor as run_corridor, write_corridor};
use std::path::Path;

pub fn corridor(
    sc: &ScenarioArgs,
    speeds: &str,
    fpas: &str,
    out: &Path,
    tol_deg: f64,
    report: ReportArgs,
) -> CliResult {
    let s = load(sc)?;
    let (speeds, fpas) = aerocap::corridor::grid_axes(speeds, fpas)?;
    aerocap::corridor::check_tolerance("--theoretical-tol-deg", tol_deg)?;
    let progress = report.progress()?;
    let run = run_corridor(&s, &speeds, &fpas, tol_deg, progress)?;
    let title = format!(
        "L/D {}, beta {} kg/m^2, {}",
        s.vehicle.lift_to_drag, s.vehicle.ballistic_coefficient_kg_m2, s.guidance.mode
    );
    write_corridor(out, &run, &s, &command_line(), &title, "corridor_map")?;
    let r = run.report(out);
    if report.json {
        print_json(&r)?;
    } else {
        print!("{}", r.text());
    }
    if !report.quiet {
        print_stats("corridor", &run.stats);
    }
    Ok(())
}

/// The bracket `lo:hi` (deg) of the bisections.
fn bracket(text: &str) -> Result<(f64, f64), String> {
    let bad = || format!("--fpa-bracket = {text}: expected lo:hi deg with -90 < lo < hi < 0");
    let (a, b) = text.split_once(':').ok_or_else(bad)?;
    let (lo, hi) = (
        a.trim().parse::<f64>().map_err(|_| bad())?,
        b.trim().parse::<f64>().map_err(|_| bad())?,
    );
    if !(lo > -90.0 && lo < hi && hi < 0.0) {
        return Err(bad());
    }
    Ok((lo, hi))
}

pub fn feasibility(a: &FeasibilityCmd) -> CliResult {
    use aerocap::corridor::feasibility::{self as f, AxesText, FeasibilityAxes};
    let s = load(&a.sc)?;
    let text = AxesText {
        v_infinity: a.v_infinity.as_deref(),
        speeds: a.speeds.as_deref(),
        lift_to_drag: &a.lift_to_drag,
        ballistic_coefficients: a.ballistic_coefficients.as_deref(),
    };
    let axes = FeasibilityAxes::parse(&s, text, |k| format!("--{}", k.replace('_', "-")))?;
    aerocap::corridor::check_tolerance("--theoretical-tol-deg", a.theoretical_tol_deg)?;
    let (out, report) = (&a.out, a.report);
    let t0 = std::time::Instant::now();
    let pts = f::feasibility(&s, &axes, bracket(&a.fpa_bracket)?, a.theoretical_tol_deg)?;
    let wall_s = t0.elapsed().as_secs_f64();
    let charts = aerocap::corridor::feasibility_output::write_feasibility(
        out,
        &s,
        &axes,
        &pts,
        &command_line(),
    )?;
    let with = pts
        .iter()
        .filter(|p| p.corridor.width_deg.is_some())
        .count();
    if report.json {
        return print_json(&serde_json::json!({
            "dir": out,
            "points": pts.len(),
            "points_with_corridor": with,
            "wall_s": wall_s,
            "charts": charts,
        }));
    }
    println!(
        "{} points ({} with a corridor) in {wall_s:.2} s; wrote {}/feasibility.parquet and {} charts",
        pts.len(),
        with,
        out.display(),
        charts.len()
    );
    Ok(())
}
