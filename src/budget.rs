//! The thesis's propulsive comparison (sections 4.6-4.7), from scenario inputs.
//!
//! Full-propulsive: Earth departure from a circular parking orbit and Mars insertion into the
//! circular target orbit, each v_pc - v_circ with v_pc = sqrt(v_inf^2 + 2 mu / r) (eq. 4.10-4.13).
//! Aerocapture: the exit orbit (apoapsis altitude and speed) gives a, rp (eq. 4.15-4.16); the
//! two-burn budgets to the target for apoapsis at target - tol, target, target + tol; the
//! plane changes of Table 4.1; the atmospheric delta-V (eq. 4.18) and the rocket equation
//! (eq. 4.19-4.20), computed correctly, with the thesis's differing values named.

use crate::engine::G0_M_S2;
use crate::orbit::{plane_change_dv_km_s, post_capture_dv};
use crate::scenario::Scenario;
use serde::Serialize;

#[derive(Debug, Clone, Serialize)]
pub struct TwoBurnCase {
    pub label: String,
    pub apoapsis_altitude_km: f64,
    pub v_apoapsis_before_km_s: f64,
    pub v_apoapsis_after_km_s: f64,
    pub dv_periapsis_raise_km_s: f64,
    pub v_periapsis_before_km_s: f64,
    pub v_periapsis_after_km_s: f64,
    pub dv_apoapsis_correction_km_s: f64,
    pub dv_total_km_s: f64,
}

#[derive(Debug, Clone, Serialize)]
pub struct PlaneChange {
    pub inclination_deg: f64,
    pub dv_km_s: f64,
}

/// A value the thesis prints differently, with the reason.
#[derive(Debug, Clone, Serialize)]
pub struct Discrepancy {
    pub quantity: String,
    pub aerocap: f64,
    pub thesis: f64,
    pub why: String,
}

#[derive(Debug, Clone, Serialize)]
pub struct Budget {
    pub earth_circular_speed_km_s: f64,
    pub earth_pericenter_speed_km_s: f64,
    pub dv_earth_departure_km_s: f64,
    pub mars_circular_speed_km_s: f64,
    pub mars_pericenter_speed_km_s: f64,
    pub dv_mars_insertion_km_s: f64,
    pub dv_propulsive_total_km_s: f64,
    pub exit_semi_major_axis_km: f64,
    pub exit_periapsis_radius_km: f64,
    pub exit_periapsis_altitude_km: f64,
    pub two_burn: Vec<TwoBurnCase>,
    pub plane_change: Vec<PlaneChange>,
    pub lateral_dv_km_s: f64,
    /// [best, worst] over the two-burn cases.
    pub dv_atmospheric_km_s: [f64; 2],
    pub insertion_dv_reduction_percent: [f64; 2],
    pub mass_ratio_propulsive: f64,
    /// [worst, best] aerocapture mass ratio m_i/m_f.
    pub mass_ratio_aerocapture: [f64; 2],
    pub final_mass_gain_percent: [f64; 2],
    pub initial_mass_reduction_percent: [f64; 2],
    pub time_to_final_orbit_s: f64,
    pub time_to_final_orbit_h: f64,
    pub discrepancies: Vec<Discrepancy>,
}

/// The budget inputs are the thesis's (the embedded default's planet, target and budget).
pub fn thesis_inputs(s: &Scenario) -> bool {
    let d = Scenario::default_thesis();
    s.budget == d.budget && s.target == d.target && s.planet == d.planet
}

/// The comparison is the thesis's Mars insertion: its `[budget]` keys (the arrival
/// v-infinity `mars_v_infinity_km_s`, the thesis's exit orbit) are Mars values, so another
/// planet is refused with the reason rather than budgeted from Mars numbers.
pub fn check_planet(s: &Scenario) -> Result<(), NotMarsError> {
    if s.planet.name == "mars" {
        return Ok(());
    }
    Err(NotMarsError {
        planet: s.planet.name.clone(),
    })
}

/// The budget asked of a planet other than Mars (`planet.name`).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("planet.name = \"{planet}\": the propulsive comparison (thesis 4.6-4.7) is a Mars insertion; its [budget] keys (mars_v_infinity_km_s, the thesis's exit orbit exit_apoapsis_altitude_km / exit_apoapsis_speed_km_s) are Mars values, not computed for another planet")]
pub struct NotMarsError {
    pub planet: String,
}

pub fn budget(s: &Scenario) -> Budget {
    let b = &s.budget;
    let mu_m = s.planet.mu_km3_s2;
    let rm = s.planet.radius_km;
    let r_park = b.earth_radius_km + b.earth_parking_altitude_km;
    let ve_circ = (b.earth_mu_km3_s2 / r_park).sqrt();
    let ve_pc = (b.earth_v_infinity_km_s.powi(2) + 2.0 * b.earth_mu_km3_s2 / r_park).sqrt();
    let dv_e = ve_pc - ve_circ;
    let r_t = rm + s.target.apoapsis_altitude_km;
    let rp_t = rm + s.target.periapsis_altitude_km;
    let a_t = 0.5 * (r_t + rp_t);
    // Insertion burn at the target periapsis, into the target orbit.
    let vm_circ = (mu_m * (2.0 / rp_t - 1.0 / a_t)).sqrt();
    let vm_pc = (b.mars_v_infinity_km_s.powi(2) + 2.0 * mu_m / rp_t).sqrt();
    let dv_m = vm_pc - vm_circ;

    let ra_exit = rm + b.exit_apoapsis_altitude_km;
    let a_exit = 1.0 / (2.0 / ra_exit - b.exit_apoapsis_speed_km_s.powi(2) / mu_m);
    let rp_exit = 2.0 * a_exit - ra_exit;

    let two_burn = two_burn_cases(s, rp_exit);
    let v_final = (mu_m * (2.0 / r_t - 1.0 / a_t)).sqrt();
    let plane_change = b
        .plane_change_inclinations_deg
        .iter()
        .map(|&i| PlaneChange {
            inclination_deg: i,
            dv_km_s: plane_change_dv_km_s(v_final, i.to_radians()),
        })
        .collect();

    let best = two_burn
        .iter()
        .map(|c| c.dv_total_km_s)
        .fold(f64::INFINITY, f64::min);
    let worst = two_burn.iter().map(|c| c.dv_total_km_s).fold(0.0, f64::max);
    let dv_atm = [
        dv_m - worst - b.lateral_dv_km_s,
        dv_m - best - b.lateral_dv_km_s,
    ];
    let ve = b.isp_s * G0_M_S2 / 1000.0; // km/s
    let mr_prop = (dv_m / ve).exp();
    let mr_aero = [
        ((dv_m - dv_atm[0]) / ve).exp(),
        ((dv_m - dv_atm[1]) / ve).exp(),
    ];
    let gain = mr_aero.map(|m| (mr_prop / m - 1.0) * 100.0);
    let reduction = mr_aero.map(|m| (1.0 - m / mr_prop) * 100.0);

    // The thesis's printed values compare only with the thesis's inputs.
    let discrepancies = if thesis_inputs(s) {
        thesis_discrepancies(b, dv_m, mr_prop, gain, reduction)
    } else {
        Vec::new()
    };

    Budget {
        earth_circular_speed_km_s: ve_circ,
        earth_pericenter_speed_km_s: ve_pc,
        dv_earth_departure_km_s: dv_e,
        mars_circular_speed_km_s: vm_circ,
        mars_pericenter_speed_km_s: vm_pc,
        dv_mars_insertion_km_s: dv_m,
        dv_propulsive_total_km_s: dv_e + dv_m,
        exit_semi_major_axis_km: a_exit,
        exit_periapsis_radius_km: rp_exit,
        exit_periapsis_altitude_km: rp_exit - rm,
        two_burn,
        plane_change,
        lateral_dv_km_s: b.lateral_dv_km_s,
        dv_atmospheric_km_s: dv_atm,
        insertion_dv_reduction_percent: dv_atm.map(|d| d / dv_m * 100.0),
        mass_ratio_propulsive: mr_prop,
        mass_ratio_aerocapture: mr_aero,
        final_mass_gain_percent: gain,
        initial_mass_reduction_percent: reduction,
        time_to_final_orbit_s: b.time_to_final_orbit_s,
        time_to_final_orbit_h: b.time_to_final_orbit_s / 3600.0,
        discrepancies,
    }
}

/// The two-burn budgets from the exit periapsis to the target orbit, for an exit apoapsis at
/// target - tolerance, target and target + tolerance (thesis 4.6, cases A, B, C).
fn two_burn_cases(s: &Scenario, rp_exit: f64) -> Vec<TwoBurnCase> {
    let mu_m = s.planet.mu_km3_s2;
    let rm = s.planet.radius_km;
    let r_t = rm + s.target.apoapsis_altitude_km;
    let rp_t = rm + s.target.periapsis_altitude_km;
    let tol = s.target.apoapsis_tolerance_km;
    let apo = s.target.apoapsis_altitude_km;
    [("A", apo - tol), ("B", apo), ("C", apo + tol)]
        .into_iter()
        .map(|(label, h_apo)| {
            let d = post_capture_dv(mu_m, rp_exit, rm + h_apo, rp_t, r_t, 0.0);
            TwoBurnCase {
                label: label.to_string(),
                apoapsis_altitude_km: h_apo,
                v_apoapsis_before_km_s: d.v_apoapsis_before_km_s,
                v_apoapsis_after_km_s: d.v_apoapsis_after_km_s,
                dv_periapsis_raise_km_s: d.periapsis_raise_km_s,
                v_periapsis_before_km_s: d.v_periapsis_before_km_s,
                v_periapsis_after_km_s: d.v_periapsis_after_km_s,
                dv_apoapsis_correction_km_s: d.apoapsis_correction_km_s,
                dv_total_km_s: d.total_km_s,
            }
        })
        .collect()
}

/// The values the thesis prints (section 4.7, eq. 4.19-4.20), to show where they differ.
mod thesis_printed {
    /// The propulsive mass ratio the thesis prints (its own inputs give 1.9303).
    pub const MASS_RATIO_PROPULSIVE: f64 = 1.9229;
    /// Final mass gain, %, low and high ends.
    pub const FINAL_MASS_GAIN_PERCENT: [f64; 2] = [76.53, 77.16];
    /// Initial mass reduction, %, low and high ends.
    pub const INITIAL_MASS_REDUCTION_PERCENT: [f64; 2] = [43.35, 43.55];
    /// Time to the final orbit, h.
    pub const TIME_TO_FINAL_ORBIT_H: f64 = 1.6214;
}

/// Where the thesis's printed values differ from the computed ones, and why.
fn thesis_discrepancies(
    b: &crate::scenario::BudgetCfg,
    dv_m: f64,
    mr_prop: f64,
    gain: [f64; 2],
    reduction: [f64; 2],
) -> Vec<Discrepancy> {
    use thesis_printed as t;
    let slip = "built on the mass ratio 1.9229 instead of 1.9303";
    let mut out = vec![Discrepancy {
        quantity: "mass_ratio_propulsive".into(),
        aerocap: mr_prop,
        thesis: t::MASS_RATIO_PROPULSIVE,
        why: format!("exp({:.1} / ({} s x {G0_M_S2} m/s^2)) = {mr_prop:.4}; the thesis's 1.9229 does not follow from its own inputs", dv_m * 1000.0, b.isp_s),
    }];
    for (i, end) in ["low end", "high end"].into_iter().enumerate() {
        out.push(Discrepancy {
            quantity: format!("final_mass_gain_percent ({end})"),
            aerocap: gain[i],
            thesis: t::FINAL_MASS_GAIN_PERCENT[i],
            why: slip.into(),
        });
    }
    for (i, end) in ["low end", "high end"].into_iter().enumerate() {
        out.push(Discrepancy {
            quantity: format!("initial_mass_reduction_percent ({end})"),
            aerocap: reduction[i],
            thesis: t::INITIAL_MASS_REDUCTION_PERCENT[i],
            why: slip.into(),
        });
    }
    let hours = b.time_to_final_orbit_s / 3600.0;
    out.push(Discrepancy {
        quantity: "time_to_final_orbit_h".into(),
        aerocap: hours,
        thesis: t::TIME_TO_FINAL_ORBIT_H,
        why: format!(
            "{} s / 3600 = {hours:.4} h (arithmetic slip in the thesis)",
            b.time_to_final_orbit_s
        ),
    });
    out
}

/// The readable report.
pub fn render(b: &Budget) -> String {
    use std::fmt::Write;
    let mut o = String::new();
    let _ = writeln!(o, "Propulsive comparison (thesis sections 4.6-4.7)");
    let _ = writeln!(
        o,
        "  Earth departure: v_circ {:.4} km/s, v_pericenter {:.4} km/s, dV {:.4} km/s",
        b.earth_circular_speed_km_s, b.earth_pericenter_speed_km_s, b.dv_earth_departure_km_s
    );
    let _ = writeln!(
        o,
        "  Mars insertion:  v_circ {:.4} km/s, v_pericenter {:.4} km/s, dV {:.4} km/s",
        b.mars_circular_speed_km_s, b.mars_pericenter_speed_km_s, b.dv_mars_insertion_km_s
    );
    let _ = writeln!(
        o,
        "  Full-propulsive total: {:.4} km/s",
        b.dv_propulsive_total_km_s
    );
    let _ = writeln!(
        o,
        "Aerocapture exit orbit: a {:.2} km, rp {:.2} km (periapsis altitude {:.2} km)",
        b.exit_semi_major_axis_km, b.exit_periapsis_radius_km, b.exit_periapsis_altitude_km
    );
    for c in &b.two_burn {
        let _ = writeln!(
            o,
            "  case {} (apoapsis {:.0} km): Va1 {:.4} -> Va2 {:.4} (dV1 {:.4}); Vp1 {:.4} -> Vp2 {:.4} (dV2 {:.4}); total {:.4} km/s",
            c.label, c.apoapsis_altitude_km, c.v_apoapsis_before_km_s, c.v_apoapsis_after_km_s, c.dv_periapsis_raise_km_s, c.v_periapsis_before_km_s, c.v_periapsis_after_km_s, c.dv_apoapsis_correction_km_s, c.dv_total_km_s
        );
    }
    for p in &b.plane_change {
        let _ = writeln!(
            o,
            "  plane change {:.2} deg: {:.4} km/s",
            p.inclination_deg, p.dv_km_s
        );
    }
    let _ = writeln!(o, "Atmospheric dV (lateral {:.4} km/s): {:.4} - {:.4} km/s, {:.2} - {:.2} % of the insertion dV", b.lateral_dv_km_s, b.dv_atmospheric_km_s[0], b.dv_atmospheric_km_s[1], b.insertion_dv_reduction_percent[0], b.insertion_dv_reduction_percent[1]);
    let _ = writeln!(
        o,
        "Rocket equation: m_i/m_f propulsive {:.4}, aerocapture {:.4} - {:.4}",
        b.mass_ratio_propulsive, b.mass_ratio_aerocapture[1], b.mass_ratio_aerocapture[0]
    );
    let _ = writeln!(
        o,
        "  final mass gain {:.2} - {:.2} %, or initial mass reduction {:.2} - {:.2} %",
        b.final_mass_gain_percent[0],
        b.final_mass_gain_percent[1],
        b.initial_mass_reduction_percent[0],
        b.initial_mass_reduction_percent[1]
    );
    let _ = writeln!(
        o,
        "Time to final orbit: {:.1} s = {:.4} h",
        b.time_to_final_orbit_s, b.time_to_final_orbit_h
    );
    if !b.discrepancies.is_empty() {
        let _ = writeln!(o, "Where the thesis prints other values:");
    }
    for d in &b.discrepancies {
        let _ = writeln!(
            o,
            "  {}: aerocap {:.4}, thesis {:.4} - {}",
            d.quantity, d.aerocap, d.thesis, d.why
        );
    }
    o
}
