//! Thesis sections 4.5-4.7: every reproducible number of READING.md to 1e-4 km/s.

use crate::common::*;
use aerocap::budget::budget;

fn close(name: &str, got: f64, thesis: f64, tol: f64) {
    assert!(
        (got - thesis).abs() <= tol,
        "{name}: aerocap {got} vs thesis {thesis} (tol {tol})"
    );
}

#[test]
fn validation_budget_thesis_numbers() {
    let b = budget(&scenario(&[]));
    let kms = 1e-4 + 1e-9; // the thesis prints 4 decimals: half a unit of rounding, plus its own
    close(
        "Earth circular speed",
        b.earth_circular_speed_km_s,
        7.7843,
        kms,
    );
    close(
        "Earth pericentre speed",
        b.earth_pericenter_speed_km_s,
        11.3970,
        kms,
    );
    close("Earth departure dV", b.dv_earth_departure_km_s, 3.6127, kms);
    close(
        "Mars circular speed",
        b.mars_circular_speed_km_s,
        3.3155,
        kms,
    );
    close(
        "Mars pericentre speed",
        b.mars_pericenter_speed_km_s,
        5.3858,
        kms,
    );
    close("Mars insertion dV", b.dv_mars_insertion_km_s, 2.0703, kms);
    // The thesis truncates to 4 decimals (3.61275 -> 3.6127, 2.07036 -> 2.0703) and adds the
    // truncated legs: its total can sit up to two truncations (2e-4) below the exact sum.
    close(
        "propulsive total",
        b.dv_propulsive_total_km_s,
        5.6830,
        2.0 * kms,
    );
    close("exit a", b.exit_semi_major_axis_km, 3571.94, 0.01);
    close("exit rp", b.exit_periapsis_radius_km, 3233.20, 0.015);
    close(
        "exit periapsis altitude",
        b.exit_periapsis_altitude_km,
        -162.99,
        0.015,
    );
    let thesis = [
        (3.1892, 3.3477, 0.1585, 3.3047, 3.3155, 0.0107, 0.1692),
        (3.1575, 3.3155, 0.1579, 3.3155, 3.3155, 0.0, 0.1579),
        (3.1265, 3.2839, 0.1573, 3.3260, 3.3155, 0.0106, 0.1679),
    ];
    for (c, t) in b.two_burn.iter().zip(thesis) {
        close("Va1", c.v_apoapsis_before_km_s, t.0, kms);
        close("Va2", c.v_apoapsis_after_km_s, t.1, kms);
        close("dV1", c.dv_periapsis_raise_km_s, t.2, kms);
        close("Vp1", c.v_periapsis_before_km_s, t.3, kms);
        close("Vp2", c.v_periapsis_after_km_s, t.4, kms);
        close("dV2", c.dv_apoapsis_correction_km_s, t.5, kms);
        close("dV total", c.dv_total_km_s, t.6, kms);
    }
    for (p, t) in b.plane_change.iter().zip([0.0272, 0.1001, 0.7903]) {
        close("plane change (Table 4.1)", p.dv_km_s, t, kms);
    }
    close("atmospheric dV low", b.dv_atmospheric_km_s[0], 1.8010, kms);
    close("atmospheric dV high", b.dv_atmospheric_km_s[1], 1.8123, kms);
    close(
        "reduction low %",
        b.insertion_dv_reduction_percent[0],
        86.99,
        0.01,
    );
    close(
        "reduction high %",
        b.insertion_dv_reduction_percent[1],
        87.54,
        0.01,
    );
    // Rocket equation computed correctly (READING.md): 1.9303, not the thesis's 1.9229.
    close(
        "propulsive mass ratio",
        b.mass_ratio_propulsive,
        (2070.3f64 / (321.0 * 9.80665)).exp(),
        2e-4,
    );
    close(
        "propulsive mass ratio",
        b.mass_ratio_propulsive,
        1.9303,
        1e-4,
    );
    close(
        "aerocapture mass ratio (worst)",
        b.mass_ratio_aerocapture[0],
        1.0893,
        1e-4,
    );
    close(
        "aerocapture mass ratio (best)",
        b.mass_ratio_aerocapture[1],
        1.0854,
        1e-4,
    );
    close(
        "final mass gain low",
        b.final_mass_gain_percent[0],
        77.20,
        0.01,
    );
    close(
        "final mass gain high",
        b.final_mass_gain_percent[1],
        77.84,
        0.01,
    );
    close("hours", b.time_to_final_orbit_h, 1.6314, 1e-4);
    assert!(b.discrepancies.iter().any(|d| d.thesis == 1.9229));
}

#[test]
fn validation_post_capture_dv_matches_vis_viva() {
    // The engine's budget on a captured orbit equals the budget module's algebra:
    // case B of thesis 4.6 (exit orbit of apoapsis 500 km, rp 3233.2 km) costs 0.1579 km/s.
    let d = aerocap::orbit::post_capture_dv(
        MU,
        3233.20,
        R_MARS + 500.0,
        R_MARS + 500.0,
        R_MARS + 500.0,
        1.73f64.to_radians(),
    );
    assert!((d.periapsis_raise_km_s - 0.1579).abs() < 1e-4);
    assert!(d.apoapsis_correction_km_s < 1e-12);
    assert!((d.plane_change_km_s - 0.1001).abs() < 1e-4);
}

#[test]
fn validation_plane_change_is_the_wedge_to_the_target_plane() {
    // Thesis eq. 4.6-4.7: dV = 2 V sin(eps/2), eps = acos(i_h . n_dp), V the final circular
    // orbit's speed (500 km). The open-loop 70.75 deg bank turns the orbit ~42 deg: for the
    // equatorial target eps is the inclination; the entry plane of this equatorial entry is
    // the same plane; a target plane tilted by 10 deg about the node line shrinks the wedge.
    let v_final = (MU / (R_MARS + 500.0)).sqrt();
    let fly = |sets: &[&str]| {
        let mut all = vec!["guidance.mode=constant-bank"];
        all.extend_from_slice(sets);
        run(&scenario(&all), false).summary
    };
    let eq = fly(&[]);
    let inc = eq.inclination_deg.unwrap();
    let dv = eq.dv_plane_change_m_s.unwrap();
    let want = 2.0 * v_final * (0.5 * inc.to_radians()).sin() * 1e3;
    println!("inclination {inc:.4} deg: plane change {dv:.3} m/s (2 V sin(i/2) = {want:.3})");
    assert!(inc > 30.0);
    assert!((dv - want).abs() < 1e-9 * want);
    let entry = fly(&["target.plane=entry"]);
    assert!((entry.dv_plane_change_m_s.unwrap() - dv).abs() < 1e-6);
    // A target plane of 10 deg inclination and node O: spherical trigonometry gives
    // cos eps = cos i cos 10 + sin i sin 10 cos(O_orbit - O), so over O = 0, 90, 180, 270 deg
    // the sum of opposite cosines is 2 cos i cos 10 and the squared differences add to
    // (2 sin i sin 10)^2, whatever the orbit's node.
    let c: Vec<f64> = [0.0, 90.0, 180.0, 270.0]
        .iter()
        .map(|node| {
            let n = format!("target.node_deg={node}");
            let s = fly(&["target.inclination_deg=10", &n]);
            let eps = 2.0 * (s.dv_plane_change_m_s.unwrap() * 1e-3 / (2.0 * v_final)).asin();
            println!(
                "target 10 deg, node {node}: wedge {:.3} deg",
                eps.to_degrees()
            );
            eps.cos()
        })
        .collect();
    let (i, t) = (inc.to_radians(), 10f64.to_radians());
    assert!((c[0] + c[2] - 2.0 * i.cos() * t.cos()).abs() < 1e-9);
    assert!((c[1] + c[3] - 2.0 * i.cos() * t.cos()).abs() < 1e-9);
    let b2 = (c[0] - c[2]).powi(2) + (c[1] - c[3]).powi(2);
    assert!((b2 - (2.0 * i.sin() * t.sin()).powi(2)).abs() < 1e-9);
}
