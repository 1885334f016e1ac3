//! `aerocap study thesis`: the thesis's chapter 4 on a scenario (the embedded default unless
//! given), as one report. Every title and caption is built from the scenario and the numbers
//! of this run; where the thesis is compared, its value stands next to ours.

use super::error::StudyError;
use super::text::{describe_scenario, Describe};
use crate::budget;
use crate::corridor::jobs::{corridor, write_corridor, CorridorRun};
use crate::engine::{Outcome, Summary, Trajectory, TrajectoryRow};
use crate::output::{standard_metadata, write_trajectory, ProgressMode};
use crate::plots::{line_plot, Series};
use crate::scenario::{apply_override, Scenario};
use crate::simulate::simulate;
use std::fmt::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The five vehicle configurations of thesis sections 4.3-4.4 (L/D, beta).
pub const CONFIGURATIONS: [(f64, f64); 5] = [
    (1.5, 1025.0),
    (1.0, 1025.0),
    (2.0, 1025.0),
    (1.5, 683.33),
    (1.5, 1366.67),
];
/// Thesis section 3.4 grid.
pub const SPEEDS: (f64, f64, f64) = (5.0, 7.0, 0.25);
pub const FPAS: (f64, f64, f64) = (-30.0, -5.0, 0.5);
/// Thesis Table 4.1: margin, inclination (deg), plane change (km/s).
pub const MARGINS: [(f64, f64, f64); 3] = [
    (0.025, 0.47, 0.0272),
    (0.1, 1.73, 0.1001),
    (0.4, 13.69, 0.7903),
];

fn with(s: &Scenario, sets: &[String]) -> Result<Scenario, StudyError> {
    let mut t: toml::Table = toml::from_str(&s.to_toml())?;
    for a in sets {
        apply_override(&mut t, a)?;
    }
    let text = toml::to_string(&t)?;
    Ok(crate::setup::parse_flying(
        Some(&text),
        &[],
        crate::scenario::LawsFlown::Recorded,
    )?)
}

fn config_name(ld: f64, beta: f64) -> String {
    format!("ld{ld}_beta{beta}").replace('.', "p")
}

fn series(tr: &Trajectory, label: &str, f: impl Fn(&TrajectoryRow) -> f64) -> Series {
    Series {
        label: label.to_string(),
        points: tr.rows.iter().map(|r| (r.time_s, f(r))).collect(),
    }
}

fn opt(x: Option<f64>, d: usize) -> String {
    x.map_or("-".to_string(), |v| format!("{v:.d$}"))
}

struct Report {
    md: String,
    dir: PathBuf,
    command_line: String,
}

impl Report {
    fn figure(&mut self, stem: &str, caption: &str) {
        let _ = writeln!(self.md, "![{stem}]({stem}.png)\n\n*{caption}*\n");
    }
    fn plot(
        &mut self,
        stem: &str,
        title: &str,
        yl: &str,
        ss: &[Series],
        caption: &str,
    ) -> Result<(), StudyError> {
        line_plot(&self.dir.join(stem), title, "time [s]", yl, ss)?;
        self.figure(stem, caption);
        Ok(())
    }
}

pub fn run_thesis_study(
    base: &Scenario,
    out: &Path,
    command_line: &str,
) -> Result<PathBuf, StudyError> {
    let start = Instant::now();
    if base.planet.name != "mars" {
        // Every section reproduces a Mars figure or table of the thesis (chapter 4), and the
        // budget is a Mars insertion: on another planet nothing of it has a thesis value.
        return Err(StudyError::Unsupported {
            field: "planet.name",
            value: format!("\"{}\"", base.planet.name),
            message: "study thesis reproduces the thesis's Mars chapter (its figures, tables and the Mars insertion budget); fly this planet with simulate, montecarlo, compare or corridor".to_string(),
        });
    }
    std::fs::create_dir_all(out).map_err(|e| StudyError::io(out, e))?;
    let mut rep = Report {
        md: String::new(),
        dir: out.to_path_buf(),
        command_line: command_line.to_string(),
    };
    let _ = writeln!(
        rep.md,
        "# aerocap: the thesis study\n\nEverything below was produced by `{command_line}` on {}. Thesis values come from its text (figures 4.7-4.37 and Table 4.1) and are quoted next to aerocap's.\n",
        describe_scenario(base)
    );
    let ma = model_assessment(base, &mut rep)?;
    let runs = configurations(base, &mut rep)?;
    corridors(&runs, &mut rep)?;
    lateral(base, &mut rep)?;
    budget_section(base, &ma, &mut rep);
    let _ = writeln!(
        rep.md,
        "---\nStudy wall time {:.1} s.",
        start.elapsed().as_secs_f64()
    );
    let path = out.join("report.md");
    crate::output::write_text_atomic(&path, &rep.md)?;
    Ok(path)
}

type RowFn = fn(&TrajectoryRow) -> f64;

/// Thesis 4.2: the single case, its table and eleven time histories.
fn model_assessment(base: &Scenario, rep: &mut Report) -> Result<Summary, StudyError> {
    let (ma, _) = simulate(base, true)?;
    let tr = ma.trajectory.clone().ok_or(StudyError::NoTrajectory)?;
    write_trajectory(
        &rep.dir.join("model_assessment_trajectory.parquet"),
        &tr,
        &standard_metadata(&base.to_toml(), base.entry.frame.name(), &rep.command_line),
    )?;
    let s = &ma.summary;
    let _ = writeln!(
        rep.md,
        "## Model assessment (thesis 4.2)\n\n| quantity | aerocap | thesis |\n|---|---|---|"
    );
    let rows: [(&str, String, &str); 11] = [
        ("outcome", s.outcome.as_str().to_string(), "target match"),
        (
            "apoapsis altitude [km]",
            opt(s.apoapsis_altitude_km, 1),
            "514.48 (exit orbit of 4.6)",
        ),
        ("phase change [s]", opt(s.phase_change_time_s, 0), "~305"),
        ("atmospheric exit [s]", opt(s.exit_time_s, 0), "~643"),
        (
            "apoapsis reached [s]",
            opt(s.time_to_apoapsis_s, 0),
            "~2500",
        ),
        ("peak load [g]", format!("{:.2}", s.peak_g_load), "< 5"),
        (
            "peak heat flux [W/cm^2]",
            format!("{:.1}", s.peak_heat_flux_w_cm2),
            "< 150",
        ),
        (
            "heat load [kJ/cm^2]",
            format!("{:.2}", s.heat_load_kj_cm2),
            "~15.75",
        ),
        (
            "minimum altitude [km]",
            format!("{:.1}", s.min_altitude_km),
            "near the 34 km cruise",
        ),
        (
            "bank reversals",
            s.bank_reversals.to_string(),
            "several (figure 4.9)",
        ),
        ("inclination [deg]", opt(s.inclination_deg, 2), "1.73"),
    ];
    for (q, a, t) in rows {
        let _ = writeln!(rep.md, "| {q} | {a} | {t} |");
    }
    let _ = writeln!(rep.md);
    let d = Describe::new(&tr, s);
    let plots: [(&str, &str, &str, RowFn, String); 11] = [
        ("ma_altitude", "Altitude", "altitude [km]", |r| r.altitude_km, d.altitude()),
        ("ma_altitude_zoom", "Altitude below 60 km", "altitude [km]", |r| r.altitude_km.min(60.0), d.cruise()),
        ("ma_bank", "Commanded bank", "bank [deg]", |r| r.commanded_bank_deg, d.bank()),
        ("ma_lateral", "Lateral velocity", "lateral speed [km/s]", |r| r.lateral_speed_km_s, d.lateral(base)),
        ("ma_speed", "Inertial velocity", "inertial speed [km/s]", |r| r.speed_inertial_km_s, d.speed()),
        ("ma_energy", "Specific energy", "energy [MJ/kg]", |r| r.specific_energy_mj_kg, d.energy()),
        ("ma_density", "Density", "density [kg/m^3]", |r| r.density_kg_m3, d.peak("Density along the path (figure 4.13)", |r| r.density_kg_m3, "kg/m^3", 3, true)),
        ("ma_gload", "Aerodynamic load", "load [g]", |r| r.g_load, d.compare_peak("Aerodynamic load (figure 4.14)", |r| r.g_load, "g", 2, 5.0, "below 5 g")),
        ("ma_qdyn", "Dynamic pressure", "q [kPa]", |r| r.dynamic_pressure_kpa, d.peak("Dynamic pressure (figure 4.15)", |r| r.dynamic_pressure_kpa, "kPa", 1, false)),
        ("ma_heatflux", "Heat flux", "heat flux [W/cm^2]", |r| r.heat_flux_w_cm2, d.compare_peak("Stagnation heat flux (figure 4.16)", |r| r.heat_flux_w_cm2, "W/cm^2", 1, 150.0, "below 150 W/cm^2")),
        ("ma_heatload", "Heat load", "heat load [kJ/cm^2]", |r| r.heat_load_kj_cm2, format!("Heat load (figure 4.17): {:.2} kJ/cm^2 at the end of the pass; the thesis reports about 15.75.", s.heat_load_kj_cm2)),
    ];
    for (stem, title, yl, f, cap) in plots {
        rep.plot(stem, title, yl, &[series(&tr, "", f)], &cap)?;
    }
    Ok(ma.summary)
}

/// Thesis 4.3-4.4: the five configurations at the baseline entry, and their corridor grids.
fn configurations(
    base: &Scenario,
    rep: &mut Report,
) -> Result<Vec<(f64, f64, CorridorRun)>, StudyError> {
    let speeds = crate::corridor::Range {
        start: SPEEDS.0,
        stop: SPEEDS.1,
        step: SPEEDS.2,
    }
    .values();
    let fpas = crate::corridor::Range {
        start: FPAS.0,
        stop: FPAS.1,
        step: FPAS.2,
    }
    .values();
    let mut runs = vec![];
    let mut overlay: Vec<(String, Trajectory, Summary)> = vec![];
    for (ld, beta) in CONFIGURATIONS {
        let sc = with(
            base,
            &[
                format!("vehicle.lift_to_drag={ld}"),
                format!("vehicle.ballistic_coefficient_kg_m2={beta}"),
            ],
        )?;
        let (o, _) = simulate(&sc, true)?;
        let tr = o.trajectory.ok_or(StudyError::NoTrajectory)?;
        overlay.push((format!("L/D {ld}, beta {beta}"), tr, o.summary));
        let r = corridor(&sc, &speeds, &fpas, 0.001, ProgressMode::Quiet)?;
        write_corridor(
            &rep.dir.join(config_name(ld, beta)),
            &r,
            &sc,
            &rep.command_line,
            &format!(
                "Outcomes, L/D {ld}, beta {beta} kg/m^2, {}",
                sc.guidance.mode
            ),
            "corridor_map",
        )?;
        runs.push((ld, beta, r));
    }
    overlay_figures(base, &overlay, rep)?;
    Ok(runs)
}

/// Thesis 4.3, figures 4.19-4.25: the five configurations' trajectories overlaid.
fn overlay_figures(
    base: &Scenario,
    overlay: &[(String, Trajectory, Summary)],
    rep: &mut Report,
) -> Result<(), StudyError> {
    let e = &base.entry;
    let _ = writeln!(
        rep.md,
        "## Five configurations at {:.2} km/s, {} deg (thesis 4.3)\n",
        base.entry.speed_km_s(),
        e.flight_path_angle_deg
    );
    let by = |f: &dyn Fn(&Summary) -> f64, unit: &str, d: usize| -> String {
        overlay
            .iter()
            .map(|(l, _, s)| format!("{l}: {:.d$} {unit}", f(s)))
            .collect::<Vec<_>>()
            .join("; ")
    };
    let extreme = |f: &dyn Fn(&Summary) -> f64| -> &str {
        overlay
            .iter()
            .max_by(|a, b| f(&a.2).total_cmp(&f(&b.2)))
            .map(|x| x.0.as_str())
            .unwrap_or("-")
    };
    let caps = [
        format!(
            "Altitude (figure 4.19). Minimum altitudes: {}.",
            by(&|s| s.min_altitude_km, "km", 1)
        ),
        "Magnified below 60 km (figure 4.20).".to_string(),
        format!(
            "Density (figure 4.21); the deepest pass is {} ({:.1} km).",
            overlay
                .iter()
                .min_by(|a, b| a.2.min_altitude_km.total_cmp(&b.2.min_altitude_km))
                .map_or("-", |x| x.0.as_str()),
            overlay
                .iter()
                .map(|x| x.2.min_altitude_km)
                .fold(f64::INFINITY, f64::min)
        ),
        format!(
            "Aerodynamic load (figure 4.23). Peaks: {}.",
            by(&|s| s.peak_g_load, "g", 2)
        ),
        format!(
            "Heat flux (figure 4.24). Peaks: {}; highest: {}.",
            by(&|s| s.peak_heat_flux_w_cm2, "W/cm^2", 1),
            extreme(&|s| s.peak_heat_flux_w_cm2)
        ),
        format!(
            "Heat load (figure 4.25). At exit: {}; highest: {}.",
            by(&|s| s.heat_load_kj_cm2, "kJ/cm^2", 2),
            extreme(&|s| s.heat_load_kj_cm2)
        ),
    ];
    let overlays: [(&str, &str, &str, RowFn); 6] = [
        ("cfg_altitude", "Altitude", "altitude [km]", |r| {
            r.altitude_km
        }),
        (
            "cfg_altitude_zoom",
            "Altitude below 60 km",
            "altitude [km]",
            |r| r.altitude_km.min(60.0),
        ),
        ("cfg_density", "Density", "density [kg/m^3]", |r| {
            r.density_kg_m3
        }),
        ("cfg_gload", "Aerodynamic load", "load [g]", |r| r.g_load),
        ("cfg_heatflux", "Heat flux", "heat flux [W/cm^2]", |r| {
            r.heat_flux_w_cm2
        }),
        ("cfg_heatload", "Heat load", "heat load [kJ/cm^2]", |r| {
            r.heat_load_kj_cm2
        }),
    ];
    for ((stem, title, yl, f), cap) in overlays.into_iter().zip(caps) {
        let ss: Vec<Series> = overlay.iter().map(|(l, t, _)| series(t, l, f)).collect();
        rep.plot(stem, title, yl, &ss, &cap)?;
    }
    Ok(())
}

/// Thesis 4.4: outcome tables, maps and the capturable / theoretical corridors.
fn corridors(runs: &[(f64, f64, CorridorRun)], rep: &mut Report) -> Result<(), StudyError> {
    let n_cases: usize = runs.iter().map(|r| r.2.summaries.len()).sum();
    let wall: f64 = runs.iter().map(|r| r.2.stats.wall_s).sum();
    let _ = writeln!(rep.md, "## Corridor maps (thesis 4.4, figures 4.28-4.32)\n\n{n_cases} closed-loop cases ({} per configuration) in {wall:.2} s of engine time.\n", runs.first().map_or(0, |r| r.2.summaries.len()));
    let _ = writeln!(rep.md, "| configuration | target match | target miss | crash | structure failure | max heat flux | burnout |\n|---|---|---|---|---|---|---|");
    let count = |r: &CorridorRun, o: Outcome| r.summaries.iter().filter(|s| s.outcome == o).count();
    for (ld, beta, r) in runs {
        use Outcome::*;
        let _ = writeln!(
            rep.md,
            "| L/D {ld}, beta {beta} | {} | {} | {} | {} | {} | {} |",
            count(r, TargetMatch),
            count(r, TargetMiss),
            count(r, Crash),
            count(r, StructureFailure),
            count(r, MaxHeatFlux),
            count(r, Burnout)
        );
    }
    let _ = writeln!(rep.md);
    map_figures(runs, rep);
    capturable(runs, rep)
}

/// The corridor map of each configuration, with what it shows at each end.
fn map_figures(runs: &[(f64, f64, CorridorRun)], rep: &mut Report) {
    let count = |r: &CorridorRun, o: Outcome| r.summaries.iter().filter(|s| s.outcome == o).count();
    for (ld, beta, r) in runs {
        let stem = format!("{}/corridor_map", config_name(*ld, *beta));
        // What the map shows at each end of the angle range, for the fastest and slowest speed.
        let ends = |pick_steep: bool| -> String {
            let mut outcomes: Vec<&str> = r
                .points
                .iter()
                .zip(&r.summaries)
                .filter(|(p, _)| {
                    p.flight_path_angle_deg == if pick_steep { FPAS.0 } else { FPAS.1 }
                })
                .map(|(_, s)| s.outcome.as_str())
                .collect();
            outcomes.sort();
            outcomes.dedup();
            outcomes.join(" / ")
        };
        let widest = r
            .capturable
            .iter()
            .max_by(|a, b| a.width_deg.total_cmp(&b.width_deg));
        let cap = format!(
            "L/D {ld}, beta {beta} kg/m^2: {} target matches of {}; at {} deg: {}; at {} deg: {}; widest capturable band {} at {} km/s.",
            count(r, Outcome::TargetMatch), r.summaries.len(), FPAS.0, ends(true), FPAS.1, ends(false),
            widest.map_or("-".to_string(), |b| format!("{} .. {} deg", opt(b.fpa_steep_deg, 1), opt(b.fpa_shallow_deg, 1))),
            widest.map_or("-".to_string(), |b| format!("{:.2}", b.speed_km_s)),
        );
        rep.figure(&stem, &cap);
    }
}

/// Thesis 4.4, figures 4.33-4.34: the capturable corridor against L/D and beta, and its
/// table against the theoretical corridor.
fn capturable(runs: &[(f64, f64, CorridorRun)], rep: &mut Report) -> Result<(), StudyError> {
    let _ = writeln!(
        rep.md,
        "## Capturable corridor (thesis 4.4, figures 4.33-4.34)\n"
    );
    for (stem, title, pick) in [
        (
            "corridor_ld",
            "Capturable corridor vs L/D (beta 1025)",
            (|ld: f64, b: f64| b == 1025.0 && ld > 0.0) as fn(f64, f64) -> bool,
        ),
        (
            "corridor_beta",
            "Capturable corridor vs beta (L/D 1.5)",
            |ld: f64, _b: f64| ld == 1.5,
        ),
    ] {
        let mut ss = vec![];
        for (ld, beta, r) in runs.iter().filter(|(l, b, _)| pick(*l, *b)) {
            for (side, f) in [("steep", true), ("shallow", false)] {
                ss.push(Series {
                    label: format!("{side}, L/D {ld} beta {beta}"),
                    points: r
                        .capturable
                        .iter()
                        .filter_map(|c| {
                            if f {
                                c.fpa_steep_deg
                            } else {
                                c.fpa_shallow_deg
                            }
                            .map(|g| (c.speed_km_s, g))
                        })
                        .collect(),
                });
            }
        }
        line_plot(
            &rep.dir.join(stem),
            title,
            "entry inertial speed [km/s]",
            "entry flight-path angle [deg]",
            &ss,
        )?;
        rep.figure(stem, "Steepest and shallowest grid angle of the widest band of consecutive target matches at each speed.");
    }
    let _ = writeln!(rep.md, "| configuration | speed [km/s] | capturable [deg] | theoretical (full lift up .. full lift down) [deg] | within the load limits [deg] | matches inside the theoretical corridor |\n|---|---|---|---|---|---|");
    for (ld, beta, r) in runs {
        for ((c, t), (full, _)) in r
            .capturable
            .iter()
            .zip(&r.theoretical)
            .zip(&r.coverage)
            .filter(|((c, _), _)| [5.0, 6.0, 7.0].contains(&c.speed_km_s))
        {
            let _ = writeln!(rep.md, "| L/D {ld}, beta {beta} | {:.2} | {} .. {} | {} .. {} (width {}) | {} .. {} | {} of {} |",
                c.speed_km_s, opt(c.fpa_steep_deg, 1), opt(c.fpa_shallow_deg, 1),
                opt(t.fpa_undershoot_deg, 3), opt(t.fpa_overshoot_deg, 3), opt(t.width_deg, 3),
                opt(t.fpa_constrained_steep_deg, 3), opt(t.fpa_overshoot_deg, 3), full.target_matches, full.cases);
        }
    }
    let _ = writeln!(rep.md);
    Ok(())
}

/// Thesis 4.5, Table 4.1.
fn lateral(base: &Scenario, rep: &mut Report) -> Result<(), StudyError> {
    let _ = writeln!(rep.md, "## Lateral margin (thesis 4.5, Table 4.1)\n\n| margin | inclination [deg] | thesis | plane change [km/s] | thesis | reversals |\n|---|---|---|---|---|---|");
    let mut lat = vec![];
    let mut incs = vec![];
    let mut revs = vec![];
    for (m, th_inc, th_dv) in MARGINS {
        let sc = with(base, &[format!("guidance.predguid.lateral_margin={m}")])?;
        let (o, _) = simulate(&sc, true)?;
        let s = &o.summary;
        let _ = writeln!(
            rep.md,
            "| {m} | {} | {th_inc} | {} | {th_dv} | {} |",
            opt(s.inclination_deg, 2),
            opt(s.dv_plane_change_m_s.map(|d| d / 1000.0), 4),
            s.bank_reversals
        );
        incs.push(s.inclination_deg.unwrap_or(f64::NAN));
        revs.push(s.bank_reversals);
        lat.push(series(
            o.trajectory.as_ref().ok_or(StudyError::NoTrajectory)?,
            &format!("margin {m}"),
            |r| r.lateral_speed_km_s,
        ));
    }
    let ordered = incs.windows(2).all(|w| w[1] > w[0]);
    let _ = writeln!(
        rep.md,
        "\n{}\n",
        if ordered {
            "As in the thesis, a wider corridor leaves a larger plane error here. Single-case values depend on where in its lateral oscillation each pass exits.".to_string()
        } else {
            format!("Unlike the thesis, the plane error does not grow with the margin in these single cases ({}); single-case values depend on where in its lateral oscillation each pass exits.", incs.iter().map(|x| format!("{x:.2}")).collect::<Vec<_>>().join(" / "))
        }
    );
    line_plot(
        &rep.dir.join("lateral_margins"),
        "Lateral velocity for three margins",
        "time [s]",
        "lateral speed [km/s]",
        &lat,
    )?;
    let cap = format!(
        "Lateral velocity (figure 4.36): margins {} reverse {} times.",
        MARGINS
            .iter()
            .map(|m| m.0.to_string())
            .collect::<Vec<_>>()
            .join(" / "),
        revs.iter()
            .map(|r| r.to_string())
            .collect::<Vec<_>>()
            .join(" / ")
    );
    rep.figure("lateral_margins", &cap);
    Ok(())
}

/// Thesis 4.6-4.7: the budget from the thesis's exit orbit, and the same from aerocap's.
fn budget_section(base: &Scenario, ma: &Summary, rep: &mut Report) {
    let b = budget::budget(base);
    let _ = writeln!(
        rep.md,
        "## Delta-V budget against propulsive insertion (thesis 4.6-4.7)\n\nFrom the scenario's `[budget]` exit orbit (`exit_apoapsis_altitude_km` = {} km at `exit_apoapsis_speed_km_s` = {} km/s{}):\n\n```\n{}```\n",
        base.budget.exit_apoapsis_altitude_km,
        base.budget.exit_apoapsis_speed_km_s,
        if budget::thesis_inputs(base) {
            ", the thesis's model-assessment exit orbit"
        } else {
            ""
        },
        budget::render(&b)
    );
    let own = aerocap_exit(base, ma);
    match own {
        Some((apo, v)) => {
            let mut s = base.clone();
            s.budget.exit_apoapsis_altitude_km = apo;
            s.budget.exit_apoapsis_speed_km_s = v;
            if let Some(pc) = ma.dv_plane_change_m_s {
                s.budget.lateral_dv_km_s = pc / 1000.0;
            }
            let ob = budget::budget(&s);
            let _ = writeln!(
                rep.md,
                "From aerocap's own exit orbit of the model assessment above (apoapsis {apo:.2} km at {v:.4} km/s, periapsis {:.2} km; its plane change {:.4} km/s). The time to final orbit is still the scenario's `budget.time_to_final_orbit_s`; aerocap's pass reached its first apoapsis {} s after entry:\n\n```\n{}```\n",
                ma.periapsis_altitude_km.unwrap_or(f64::NAN),
                s.budget.lateral_dv_km_s,
                opt(ma.time_to_apoapsis_s, 0),
                budget::render(&ob)
            );
        }
        None => {
            let _ = writeln!(rep.md, "aerocap's model assessment did not end on a captured orbit ({}), so there is no exit orbit of its own to budget.\n", ma.outcome.as_str());
        }
    }
}

/// Apoapsis altitude and the speed there of the assessment's exit orbit.
fn aerocap_exit(base: &Scenario, s: &Summary) -> Option<(f64, f64)> {
    let (ra, rp) = (
        base.planet.radius_km + s.apoapsis_altitude_km?,
        base.planet.radius_km + s.periapsis_altitude_km?,
    );
    let a = 0.5 * (ra + rp);
    let v = (base.planet.mu_km3_s2 * (2.0 / ra - 1.0 / a)).sqrt();
    Some((s.apoapsis_altitude_km?, v))
}
