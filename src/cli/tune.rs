//! `aerocap tune`.

use super::args::{ReportArgs, ScenarioArgs};
use super::{command_line, load, print_json, CliResult};
use std::path::Path;

pub fn tune(
    sc: &ScenarioArgs,
    law: Option<&str>,
    cases: u64,
    seed: u64,
    out: &Path,
    report: ReportArgs,
) -> CliResult {
    let mut sc = sc.clone();
    if let Some(l) = law {
        sc.sets.push(format!("guidance.mode={l}"));
    }
    let s = load(&sc)?;
    let quiet = report.quiet || report.json;
    let r = aerocap::tune::tune(&s, cases, seed, |t| {
        if !quiet {
            eprintln!(
                "tune: pass {} {} -> {:?}: target match {:.2} %, delta-V p99 {} m/s",
                t.pass + 1,
                t.key,
                t.values,
                100.0 * t.target_match_rate,
                t.dv_p99_m_s.map_or("-".into(), |v| format!("{v:.1}"))
            );
        }
    })?;
    let mut md =
        aerocap::output::standard_metadata(&s.to_toml(), s.entry.frame.name(), &command_line());
    md.extend(aerocap::setup::derived_metadata(&s)?);
    aerocap::tune::output::write(out, &r, &md)?;
    if report.json {
        return print_json(&r);
    }
    let (d, t) = (&r.evaluation_derived, &r.evaluation_tuned);
    let p99 = |x: Option<f64>| x.map_or("-".into(), |v| format!("{v:.1}"));
    println!(
        "{} on {} fresh cases: target match {:.2} % (derived {:.2} %), delta-V p99 {} m/s (derived {}); tuned {:?} (derived {:?})",
        r.law,
        r.cases,
        100.0 * t.target_match_rate,
        100.0 * d.target_match_rate,
        p99(t.dv_total_m_s.p99),
        p99(d.dv_total_m_s.p99),
        r.tuned,
        r.derived
    );
    println!(
        "wrote {}/{}.toml, search.parquet, tune.json",
        out.display(),
        r.law
    );
    Ok(())
}
