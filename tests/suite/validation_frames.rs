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
    let v2 = thesis_relative_speed_km_s(
        &cfg.planet,
        rp,
        45f64.to_radians(),
        vp,
        0.0,
        15f64.to_radians(),
    );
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
    assert!(
        (sph.flight_path_angle_deg + 15.64).abs() < 0.005,
        "{}",
        sph.flight_path_angle_deg
    );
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
    let rel_s = scenario(&[
        "entry.frame=relative",
        "entry.relative_speed_km_s=5.8",
        "entry.heading_deg=33",
        "entry.latitude_deg=-20",
        "entry.longitude_deg=40",
    ]);
    let e = entry_state(&cfg.planet, &rel_s.entry);
    let sph = spherical(&cfg.planet, 0.0, e.r_km, e.v_km_s);
    assert!((sph.speed_relative_km_s - 5.8).abs() < 1e-12);
    assert!(
        (sph.heading_deg - 33.0).abs() < 1e-9 && (sph.flight_path_angle_deg + 15.0).abs() < 1e-9
    );
    assert!((sph.latitude_deg + 20.0).abs() < 1e-9 && (sph.longitude_deg - 40.0).abs() < 1e-9);
    assert!((sph.altitude_km - 131.1).abs() < 1e-9);
}

#[test]
fn validation_table_atmosphere_through_the_engine() {
    // A CSV table sampled from the COSPAR model every 0.25 km (log-linear in between) flies
    // the default pass to within 0.5 km of apoapsis of the analytic model; a table with a
    // typo is rejected naming the file.
    use aerocap::kernels::DensityModel;
    let s = scenario(&[]);
    let cfg = config(&s);
    let mut csv = String::from(
        "# sampled from data/atmosphere/cospar_thesis.toml\naltitude_km,density_kg_m3\n",
    );
    for i in 0..=(131.1f64 / 0.25) as usize + 1 {
        let h = (i as f64 * 0.25).min(131.1);
        csv.push_str(&format!(
            "{h},{:e}\n",
            cfg.atmosphere.density_scalar_kg_m3(h)
        ));
    }
    let dir = std::env::temp_dir().join(format!("aerocap-table-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("cospar.csv");
    std::fs::write(&path, csv).unwrap();
    let table = scenario(&[
        "atmosphere.model=table",
        &format!("atmosphere.table_file=\"{}\"", path.display()),
    ]);
    let a = run(&s, false).summary.apoapsis_altitude_km.unwrap();
    let b = run(&table, false).summary.apoapsis_altitude_km.unwrap();
    assert!((a - b).abs() < 0.5, "analytic {a} km vs table {b} km");
    std::fs::write(&path, "altitude_km,density_kg_m3\n0,0.0156\n10,x\n").unwrap();
    let e = aerocap::setup::run_config(&table).unwrap_err().to_string();
    assert!(
        e.contains("atmosphere.table_file") && e.contains("data row 2"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
