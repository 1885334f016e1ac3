//! Entry conventions and the thesis's eq. 3.2.

use crate::common::*;
use aerocap::frames::{entry_state, spherical, thesis_relative_speed_km_s};

#[test]
fn validation_thesis_eq_3_2_examples() {
    let s = scenario(&[]);
    let cfg = config(&s);
    let rp = 2.0 * R_MARS;
    let vp = (MU * (2.0 / rp - 1.0 / (2.0 * rp))).sqrt();
    // Example 1 (thesis 4.1): 2.5939 km/s.
    let v1 = thesis_relative_speed_km_s(&cfg.planet, rp, 0.0, vp, 0.0, 0.0);
    assert!((v1 - 2.5939).abs() < 5e-5, "{v1}");
    // Example 2: the thesis prints 2.7349; its own eq. 3.2 gives 2.7480 (READING.md).
    let v2 = thesis_relative_speed_km_s(&cfg.planet, rp, 45f64.to_radians(), vp, 0.0, 15f64.to_radians());
    assert!((v2 - 2.7480).abs() < 5e-5, "{v2}");
}

#[test]
fn validation_entry_frames_at_the_baseline() {
    // READING.md: 6 km/s, -15 deg read as an exact inertial state gives a relative FPA of
    // -15.64 deg; the thesis convention flies -15 deg relative.
    let inertial = scenario(&["entry.frame=inertial"]);
    let cfg = config(&inertial);
    let e = entry_state(&cfg.planet, &inertial.entry);
    let sph = spherical(&cfg.planet, 0.0, e.r_km, e.v_km_s);
    assert!((sph.flight_path_angle_deg + 15.64).abs() < 0.005, "{}", sph.flight_path_angle_deg);
    assert!((e.v_km_s.length() - 6.0).abs() < 1e-12);

    let thesis = scenario(&[]);
    let e = entry_state(&cfg.planet, &thesis.entry);
    let sph = spherical(&cfg.planet, 0.0, e.r_km, e.v_km_s);
    assert!((sph.flight_path_angle_deg + 15.0).abs() < 1e-9);
    assert!(sph.heading_deg.abs() < 1e-9);
    // Relative speed = |V_i d - omega r e| with the same angles (eq. 3.2).
    let w = OMEGA * (R_MARS + 131.1);
    let (g, vi) = (15f64.to_radians(), 6.0);
    let expect = ((vi * g.cos() - w).powi(2) + (vi * g.sin()).powi(2)).sqrt();
    assert!((sph.speed_relative_km_s - expect).abs() < 1e-12);

    // Relative frame: speed and angles of the relative velocity exactly.
    let rel_s = scenario(&["entry.frame=relative", "entry.relative_speed_km_s=5.8", "entry.heading_deg=33", "entry.latitude_deg=-20", "entry.longitude_deg=40"]);
    let e = entry_state(&cfg.planet, &rel_s.entry);
    let sph = spherical(&cfg.planet, 0.0, e.r_km, e.v_km_s);
    assert!((sph.speed_relative_km_s - 5.8).abs() < 1e-12);
    assert!((sph.heading_deg - 33.0).abs() < 1e-9 && (sph.flight_path_angle_deg + 15.0).abs() < 1e-9);
    assert!((sph.latitude_deg + 20.0).abs() < 1e-9 && (sph.longitude_deg - 40.0).abs() < 1e-9);
    assert!((sph.altitude_km - 131.1).abs() < 1e-9);
}
