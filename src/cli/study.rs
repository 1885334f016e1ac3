//! `aerocap study NAME`.

use super::args::ScenarioArgs;
use super::{command_line, load, CliResult};
use std::path::Path;

pub fn study(name: &str, sc: &ScenarioArgs, out: &Path) -> CliResult {
    if name != "thesis" {
        return Err(format!("study = {name}: allowed: thesis").into());
    }
    let s = load(sc)?;
    let t0 = std::time::Instant::now();
    let report = aerocap::study::thesis::run_thesis_study(&s, out, &command_line())?;
    println!(
        "thesis study written to {} ({:.1} s)",
        report.display(),
        t0.elapsed().as_secs_f64()
    );
    Ok(())
}
