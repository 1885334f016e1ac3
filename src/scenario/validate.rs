//! Scenario validation: one rule per numeric key ([`SECTION_RULES`]: range, unit, reason),
//! checked on the scenario as TOML so that every key is checked whether or not the current
//! mode reads it; then the cross-field conditions ([`cross_checks`]), which name both keys.
//! Every error names the field, the value and the allowed range.

use super::dispersions::{MAX_FACTOR_SIGMA, MAX_GM_SIGMA, MAX_PROFILE_SIGMA};
use super::rules::{check_table, Ends, Rule};
use super::{AtmosphereKind, EntryFrame, GuidanceMode, Scenario, ScenarioError};

const INF: f64 = f64::INFINITY;

const fn closed_open(key: &'static str, lo: f64, hi: f64, unit: &'static str) -> Rule {
    Rule::new(key, lo, hi, Ends::OpenHi, unit)
}
const fn open_closed(key: &'static str, lo: f64, hi: f64, unit: &'static str) -> Rule {
    Rule::new(key, lo, hi, Ends::OpenLo, unit)
}
const fn open(key: &'static str, lo: f64, hi: f64, unit: &'static str) -> Rule {
    Rule::new(key, lo, hi, Ends::Open, unit)
}
/// A dispersion's sigma or half-width: [0, 1000].
const fn spread(key: &'static str) -> Rule {
    Rule::closed(key, 0.0, 1e3, "").because(">= 0")
}

const PLANET: &[Rule] = &[
    Rule::positive("radius_km", "km"),
    Rule::positive("mu_km3_s2", "km^3/s^2"),
    Rule::closed("rotation_rate_rad_s", -1e-2, 1e-2, "rad/s"),
    Rule::closed("j2", -0.1, 0.1, ""),
    Rule::closed("j3", -0.1, 0.1, ""),
    Rule::closed("j4", -0.1, 0.1, ""),
];

const ATMOSPHERE: &[Rule] = &[
    Rule::positive("interface_altitude_km", "km"),
    Rule::closed("density_scale", 0.0, 100.0, ""),
    Rule::closed("wind_scale", 0.0, 100.0, ""),
];

const ENTRY: &[Rule] = &[
    // altitude_km: against the interface, in cross_checks.
    open_closed("relative_speed_km_s", 0.0, 100.0, "km/s"),
    open_closed("inertial_speed_km_s", 0.0, 100.0, "km/s"),
    open("flight_path_angle_deg", -90.0, 90.0, "deg"),
    Rule::finite("heading_deg", "deg"),
    open("latitude_deg", -90.0, 90.0, "deg"),
    Rule::finite("longitude_deg", "deg"),
];

const VEHICLE: &[Rule] = &[
    Rule::positive("mass_kg", "kg"),
    Rule::positive("reference_area_m2", "m^2"),
    Rule::positive("ballistic_coefficient_kg_m2", "kg/m^2"),
    Rule::closed("lift_to_drag", 0.0, 10.0, ""),
    Rule::positive("nose_radius_m", "m"),
    Rule::closed("max_bank_rate_deg_s", 0.0, 1000.0, "deg/s").because("0 = no limit"),
    Rule::closed("max_bank_accel_deg_s2", 0.0, 1.0e4, "deg/s^2").because("0 = no limit"),
];

const GUIDANCE: &[Rule] = &[
    Rule::closed("constant_bank_deg", -180.0, 180.0, "deg"),
    Rule::closed("bank_schedule_deg", -180.0, 180.0, "deg"),
    closed_open("bank_schedule_time_s", 0.0, INF, "s"),
];

const TARGET: &[Rule] = &[
    Rule::positive("periapsis_altitude_km", "km"),
    Rule::positive("apoapsis_altitude_km", "km"),
    Rule::positive("apoapsis_tolerance_km", "km"),
    Rule::closed("inclination_deg", 0.0, 180.0, "deg"),
    Rule::closed("node_deg", -360.0, 360.0, "deg"),
];

const HEATING: &[Rule] = &[open_closed("sutton_graves_k_si", 0.0, 1e-2, "kg^0.5/m")];

const CONSTRAINTS: &[Rule] = &[
    Rule::positive("max_g_load", "g"),
    Rule::positive("max_heat_flux_w_cm2", "W/cm^2"),
    Rule::positive("max_heat_load_kj_cm2", "kJ/cm^2"),
];

const SIM: &[Rule] = &[
    open_closed("max_time_s", 0.0, 1.0e7, "s"),
    // step_s: against max_time_s, in cross_checks.
    Rule::closed("lanes_per_group", 0.0, aerocap_kernels::LANES as f64, "")
        .because("0 = all; at most the SIMD width of this build"),
    Rule::closed("threads", 0.0, 1024.0, "").because("0 = all cores"),
    open_closed("adaptive_tolerance_km_s", 0.0, 1e-3, "km/s"),
    open_closed("adaptive_max_step_s", 0.0, 1e4, "s"),
];

const DISPERSIONS: &[Rule] = &[
    Rule::closed("truncation_sigmas", 0.1, 10.0, ""),
    spread("entry_speed_sigma_km_s"),
    spread("entry_speed_half_width_km_s"),
    spread("flight_path_angle_sigma_deg"),
    spread("flight_path_angle_half_width_deg"),
    spread("heading_sigma_deg"),
    spread("heading_half_width_deg"),
    spread("latitude_sigma_deg"),
    spread("latitude_half_width_deg"),
    spread("density_bias_sigma"),
    spread("density_bias_half_width"),
    spread("lift_to_drag_scale_sigma"),
    spread("lift_to_drag_scale_half_width"),
    spread("ballistic_coefficient_scale_sigma"),
    spread("ballistic_coefficient_scale_half_width"),
    spread("nose_radius_sigma_m"),
    spread("nose_radius_half_width_m"),
    Rule::closed("density_gm_sigma", 0.0, MAX_GM_SIGMA, "")
        .because("the factor 1 + delta is floored at 0; at most 1 % of the path may need it"),
    Rule::positive("density_gm_correlation_length_km", "km"),
    Rule::closed("density_profile_sigma", 0.0, MAX_PROFILE_SIGMA, "")
        .because("the weight is redrawn outside [-1, 1]; at most 1 % of the draws may need it"),
    Rule::closed("wind_scale_sigma", 0.0, MAX_FACTOR_SIGMA, "")
        .because("the factor 1 + draw is redrawn below 0; at most 1 % of the draws may need it"),
    Rule::closed("nav_position_sigma_km", 0.0, 100.0, "km"),
    Rule::closed("nav_velocity_sigma_m_s", 0.0, 100.0, "m/s"),
    Rule::closed("accel_bias_sigma_m_s2", 0.0, 1.0, "m/s^2"),
    Rule::closed("accel_scale_sigma", 0.0, 0.1, "").because("fraction"),
    Rule::closed("velocity_random_walk_m_s_sqrt_s", 0.0, 1.0, "m/s/sqrt(s)"),
];

const BUDGET: &[Rule] = &[
    Rule::positive("earth_mu_km3_s2", "km^3/s^2"),
    Rule::positive("earth_radius_km", "km"),
    closed_open("earth_parking_altitude_km", 0.0, INF, "km"),
    closed_open("earth_v_infinity_km_s", 0.0, INF, "km/s"),
    closed_open("mars_v_infinity_km_s", 0.0, INF, "km/s"),
    Rule::positive("isp_s", "s"),
    Rule::finite("exit_apoapsis_altitude_km", "km"),
    Rule::positive("exit_apoapsis_speed_km_s", "km/s"),
    closed_open("lateral_dv_km_s", 0.0, INF, "km/s"),
    Rule::closed("plane_change_inclinations_deg", 0.0, 180.0, "deg"),
    closed_open("time_to_final_orbit_s", 0.0, INF, "s"),
];

/// Every scenario section's rules (the law tables under `[guidance.<law>]` carry their own,
/// in each law's `params.rs`). Planet first: other checks depend on it.
pub const SECTION_RULES: &[(&str, &[Rule])] = &[
    ("planet", PLANET),
    ("atmosphere", ATMOSPHERE),
    ("entry", ENTRY),
    ("vehicle", VEHICLE),
    ("guidance", GUIDANCE),
    ("target", TARGET),
    ("heating", HEATING),
    ("constraints", CONSTRAINTS),
    ("sim", SIM),
    ("dispersions", DISPERSIONS),
    ("budget", BUDGET),
];

pub fn validate(s: &Scenario) -> Result<(), ScenarioError> {
    let table = toml::Table::try_from(s).map_err(|e| ScenarioError::Type {
        field: "scenario".into(),
        message: e.to_string(),
    })?;
    for (section, rules) in SECTION_RULES {
        if let Some(toml::Value::Table(t)) = table.get(*section) {
            check_table(section, t, rules)?;
        }
    }
    cross_checks(s)
}

/// A rule with ranges from other keys, checked on one value.
fn check(rule: Rule, field: &'static str, v: f64) -> Result<(), ScenarioError> {
    Rule { key: field, ..rule }.check_value(field, v)
}

/// Conditions that tie keys together (each names the keys involved).
fn cross_checks(s: &Scenario) -> Result<(), ScenarioError> {
    let a = &s.atmosphere;
    if a.model == AtmosphereKind::Table && a.table_file.trim().is_empty() {
        return Err(ScenarioError::range(
            "atmosphere.table_file",
            "\"\"",
            "a CSV file path when atmosphere.model = \"table\"",
        ));
    }
    let entry_altitude = if a.enabled {
        open_closed("", 0.0, a.interface_altitude_km, "km")
            .because("above the surface, at or below atmosphere.interface_altitude_km")
    } else {
        Rule::positive("", "km").because("above the surface")
    };
    check(entry_altitude, "entry.altitude_km", s.entry.altitude_km)?;
    if a.enabled {
        // An entry descends through the interface (the Monte Carlo's physical range of the
        // angle is (-90, 0) deg); 0 and above stay for vacuum runs (Kepler orbits).
        check(
            Rule::new("", -90.0, 0.0, Ends::Open, "deg")
                .because("with the atmosphere enabled: an entry descends"),
            "entry.flight_path_angle_deg",
            s.entry.flight_path_angle_deg,
        )?;
    }
    entry_speed_present(s)?;
    validate_guidance_mode(s)?;
    bank_schedule(s)?;
    let t = &s.target;
    check(
        Rule::new("", t.periapsis_altitude_km, INF, Ends::OpenHi, "km")
            .because(">= target.periapsis_altitude_km"),
        "target.apoapsis_altitude_km",
        t.apoapsis_altitude_km,
    )?;
    let m = &s.sim;
    check(
        open_closed("", 0.0, m.max_time_s, "s").because("at most sim.max_time_s"),
        "sim.step_s",
        m.step_s,
    )?;
    if m.max_time_s / m.step_s > 1.0e8 {
        return Err(ScenarioError::range(
            "sim.step_s",
            m.step_s,
            "at least sim.max_time_s / 1e8",
        ));
    }
    super::dispersions::check_physical(s)?;
    validate_law_tables(s)
}

/// The speed key of the entry frame is given.
fn entry_speed_present(s: &Scenario) -> Result<(), ScenarioError> {
    let e = &s.entry;
    let (field, value, frames) = match e.frame {
        EntryFrame::Relative => (
            "entry.relative_speed_km_s",
            e.relative_speed_km_s,
            "\"relative\"",
        ),
        _ => (
            "entry.inertial_speed_km_s",
            e.inertial_speed_km_s,
            "\"inertial\" or \"thesis\"",
        ),
    };
    match value {
        Some(_) => Ok(()),
        None => Err(ScenarioError::range(
            field,
            "missing",
            &format!("(0, 100] km/s, required when entry.frame is {frames}"),
        )),
    }
}

/// Most points of a bank schedule: 10^6 (its TOML, about 40 MB, is in every dataset's
/// metadata; 5 * 10^6 points made a cases.parquet pyarrow could not open).
pub const MAX_BANK_SCHEDULE_POINTS: usize = 1_000_000;

/// A bank schedule has one bank per time, times increasing from 0.
fn bank_schedule(s: &Scenario) -> Result<(), ScenarioError> {
    let g = &s.guidance;
    let longest = g.bank_schedule_time_s.len().max(g.bank_schedule_deg.len());
    if longest > MAX_BANK_SCHEDULE_POINTS {
        return Err(ScenarioError::range(
            "guidance.bank_schedule_time_s",
            format!("{longest} points"),
            &format!("at most {MAX_BANK_SCHEDULE_POINTS} points (every dataset's metadata holds the scenario)"),
        ));
    }
    if g.mode != GuidanceMode::BankSchedule {
        return Ok(());
    }
    let n = g.bank_schedule_time_s.len();
    if n == 0 || n != g.bank_schedule_deg.len() {
        return Err(ScenarioError::range(
            "guidance.bank_schedule_deg",
            format!("{} values for {} times", g.bank_schedule_deg.len(), n),
            "one bank per time, at least one",
        ));
    }
    if g.bank_schedule_time_s[0] != 0.0 {
        return Err(ScenarioError::range(
            "guidance.bank_schedule_time_s[0]",
            g.bank_schedule_time_s[0],
            "0 s (the schedule starts at entry)",
        ));
    }
    for (i, w) in g.bank_schedule_time_s.windows(2).enumerate() {
        if w[1] <= w[0] {
            return Err(ScenarioError::range(
                &format!("guidance.bank_schedule_time_s[{}]", i + 1),
                w[1],
                &format!("({}, inf) s (increasing from 0)", w[0]),
            ));
        }
    }
    Ok(())
}

/// `guidance.mode` names an open-loop program or a registered law.
fn validate_guidance_mode(s: &Scenario) -> Result<(), ScenarioError> {
    let g = &s.guidance;
    let known = |m: &str| crate::data_files::LAW_DEFAULTS.iter().any(|(n, _)| *n == m);
    if g.is_closed_loop() && !known(g.mode.as_str()) {
        return Err(ScenarioError::range(
            "guidance.mode",
            format!("\"{}\"", g.mode),
            &format!(
                "one of constant-bank, bank-schedule, {}",
                crate::data_files::law_names()
            ),
        ));
    }
    Ok(())
}

/// Every extra key of `[guidance]` is a law's table (its keys are checked by the law:
/// `crate::setup::validate`).
fn validate_law_tables(s: &Scenario) -> Result<(), ScenarioError> {
    use crate::data_files::{law_names, LAW_DEFAULTS};
    for (name, value) in &s.guidance.laws {
        let field = format!("guidance.{name}");
        if !LAW_DEFAULTS.iter().any(|(n, _)| n == name) {
            // A key that moved into a law table gets a pointer to its new home.
            let home = LAW_DEFAULTS.iter().find(|(_, text)| {
                text.parse::<toml::Table>()
                    .is_ok_and(|t| t.contains_key(name))
            });
            let keys = format!(
                "mode, constant_bank_deg, bank_schedule_time_s, bank_schedule_deg, {}",
                law_names()
            );
            let allowed = match home {
                Some((law, _)) => format!(
                    "{keys}; {law} constants live in [guidance.{law}], e.g. guidance.{law}.{name}"
                ),
                None => keys,
            };
            return Err(ScenarioError::UnknownKey { field, allowed });
        }
        if !value.is_table() {
            return Err(ScenarioError::Type {
                field,
                message: format!(
                    "expected a table [guidance.{name}], found {}",
                    value.type_str()
                ),
            });
        }
    }
    Ok(())
}
