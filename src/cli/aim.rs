//! `aerocap aim` and `aerocap sensitivity` (mission design on a Monte Carlo).

use super::args::{ReportArgs, ScenarioArgs};
use super::{load, print_json, CliResult};

/// `aerocap aim`.
pub fn aim(
    sc: &ScenarioArgs,
    o: aerocap::aim::AimOptions,
    out: &std::path::Path,
    report: ReportArgs,
) -> CliResult {
    aerocap::corridor::check_tolerance("--tol-deg", o.tol_deg)?;
    let s = load(sc)?;
    let r = aerocap::aim::aim(&s, &o)?;
    aerocap::aim::output::write(out, &s, &r, s.guidance.mode.as_str())?;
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

/// `aerocap sensitivity`.
pub fn sensitivity(
    sc: &ScenarioArgs,
    cases: u64,
    seed: u64,
    out: &std::path::Path,
    report: ReportArgs,
) -> CliResult {
    let s = load(sc)?;
    let r = aerocap::sensitivity::sensitivity(&s, cases, seed)?;
    aerocap::sensitivity::output::write(out, &s, &r)?;
    if report.json {
        return print_json(&r);
    }
    println!(
        "{} cases, seed {}: target match {}",
        r.cases,
        r.seed,
        r.all.target_match_text()
    );
    println!("| input | rho(delta-V) | rho(apoapsis error) | rho(peak g) | rho(heat load) |\n|---|---|---|---|---|");
    let f = |x: Option<f64>| x.map_or("-".to_string(), |v| format!("{v:+.3}"));
    for i in &r.inputs {
        println!(
            "| {} | {} | {} | {} | {} |",
            i.input,
            f(i.spearman_dv_total_m_s),
            f(i.spearman_apoapsis_error_km),
            f(i.spearman_peak_g_load),
            f(i.spearman_heat_load_kj_cm2)
        );
    }
    println!("| factor | alone: target match / delta-V p99 | all but it: target match / delta-V p99 |\n|---|---|---|");
    let m = |st: &aerocap::campaign::McStats| {
        format!(
            "{:.2} % / {} m/s",
            100.0 * st.target_match_rate,
            f(st.dv_total_m_s.p99).trim_start_matches('+')
        )
    };
    for o in &r.one_at_a_time {
        println!("| {} | {} | {} |", o.factor, m(&o.alone), m(&o.all_but));
    }
    println!("wrote {}/sensitivity.json, tornado_dv_p99", out.display());
    Ok(())
}
