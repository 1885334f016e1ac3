//! `aerocap aim`.

use super::args::{ReportArgs, ScenarioArgs};
use super::{load, print_json, CliResult};

/// `aerocap aim`.
pub fn aim(
    sc: &ScenarioArgs,
    o: aerocap::aim::AimOptions,
    out: &std::path::Path,
    report: ReportArgs,
) -> CliResult {
    aerocap::campaign::check_tolerance("--tol-deg", o.tol_deg)?;
    let s = load(sc)?;
    let r = aerocap::aim::aim(&s, &o)?;
    aerocap::aim::output::write(out, &s, &r, &s.guidance.mode)?;
    if report.json {
        return print_json(&r);
    }
    println!(
        "guided corridor {:.3} .. {:.3} deg (theoretical {} .. {}); recommended entry.flight_path_angle_deg = {:.3}: target match {:.2} % of {} (>= {:.2} % at 90 %), margins to the guided edges beyond the 3-sigma delivery error ({:.3} deg): {:.3} deg steep, {:.3} deg shallow; wrote {}/aim.json",
        r.guided_fpa_steep_deg,
        r.guided_fpa_shallow_deg,
        r.theoretical_fpa_steep_deg.map_or("-".into(), |x| format!("{x:.3}")),
        r.theoretical_fpa_shallow_deg.map_or("-".into(), |x| format!("{x:.3}")),
        r.recommended_fpa_deg,
        100.0 * r.recommended.target_match_rate,
        r.cases,
        100.0 * r.recommended.target_match_rate_lower_90,
        r.delivery_3sigma_deg,
        r.margin_to_steep_deg,
        r.margin_to_shallow_deg,
        out.display()
    );
    Ok(())
}
