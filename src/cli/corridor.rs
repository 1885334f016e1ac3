//! `aerocap corridor`.

use super::args::{ReportArgs, ScenarioArgs};
use super::{command_line, load, print_json, print_stats, CliResult};
use aerocap::campaign::jobs::{corridor as run_corridor, write_corridor};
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
    let (speeds, fpas) = aerocap::campaign::grid_axes(speeds, fpas)?;
    aerocap::campaign::check_tolerance("--theoretical-tol-deg", tol_deg)?;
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
