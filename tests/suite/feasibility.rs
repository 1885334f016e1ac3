//! `aerocap feasibility` (issue 25, item 1): every point's corridor edges checked by flying
//! the engine on either side of them (simulate, not the bisection), the limiting
//! trajectory's loads against the same flight, the speed axis from v-infinity against
//! vis-viva, and the command's files.

use crate::common::*;
use aerocap::corridor::feasibility::{feasibility, FeasibilityAxes, Speeds};

#[test]
fn validation_feasibility_edges_bracket_the_target() {
    let s = scenario(&[]);
    let axes = FeasibilityAxes::new(
        &s,
        Speeds::VInfinity(vec![2.0, 3.5]),
        vec![0.3, 1.5],
        vec![146.0, 1025.0],
    );
    let pts = feasibility(&s, &axes, (-60.0, -1.0), 1e-4).unwrap();
    assert_eq!(pts.len(), 8);
    let target = s.target.apoapsis_altitude_km;
    for p in &pts {
        let v = p.v_infinity_km_s.unwrap();
        let r = s.planet.radius_km + s.entry.altitude_km;
        assert!(
            rel(
                p.point.speed_km_s,
                (v * v + 2.0 * s.planet.mu_km3_s2 / r).sqrt()
            ) < 1e-15
        );
        let fly = |fpa: f64, bank: f64| {
            let mut c = s.clone();
            c.guidance.mode = "constant-bank".into();
            c.guidance.constant_bank_deg = bank;
            c.entry.set_speed_km_s(p.point.speed_km_s);
            c.vehicle.lift_to_drag = p.point.lift_to_drag;
            c.vehicle.ballistic_coefficient_kg_m2 = p.point.ballistic_coefficient_kg_m2;
            c.entry.flight_path_angle_deg = fpa;
            run(&c, false).summary
        };
        let (up, down) = (
            p.corridor.fpa_undershoot_deg.unwrap(),
            p.corridor.fpa_overshoot_deg.unwrap(),
        );
        for (edge, bank) in [(up, 0.0), (down, 180.0)] {
            // Steeper: below the target or trapped / crashed; shallower: above or hyperbolic.
            assert!(
                fly(edge - 0.01, bank)
                    .apoapsis_altitude_km
                    .is_none_or(|a| a < target),
                "{p:?}"
            );
            assert!(
                fly(edge + 0.01, bank)
                    .apoapsis_altitude_km
                    .is_none_or(|a| a > target),
                "{p:?}"
            );
        }
        // The limiting trajectories' loads are those of the flights at the roots.
        let u = fly(up, 0.0);
        assert_eq!(p.undershoot.peak_g_load, Some(u.peak_g_load));
        assert_eq!(
            p.undershoot.peak_heat_flux_w_cm2,
            Some(u.peak_heat_flux_w_cm2)
        );
        let d = fly(down, 180.0);
        assert_eq!(p.overshoot.heat_load_kj_cm2, Some(d.heat_load_kj_cm2));
        assert!((p.corridor.width_deg.unwrap() - (down - up)).abs() < 1e-12);
    }
    // Wider with more lift, narrower with a faster arrival (AMAT's charts; Girija 2021).
    let w = |i: usize| pts[i].corridor.width_deg.unwrap();
    // Order: speed-major, then L/D, then beta: [v0 ld0 b0, v0 ld0 b1, v0 ld1 b0, ...].
    assert!(w(2) > w(0) && w(3) > w(1), "L/D 1.5 wider than 0.3");
}

#[test]
fn cli_feasibility_writes_its_table_and_charts() {
    let dir = tmpdir("feasibility-cli");
    let _ = std::fs::remove_dir_all(&dir);
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_aerocap"))
        .args([
            "feasibility",
            "--speeds",
            "5.5:6.5:0.5",
            "--lift-to-drag",
            "0.5:1.5:0.5",
            "--theoretical-tol-deg",
            "0.01",
            "--out",
            dir.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let batches = read_batches(&dir.join("feasibility.parquet"));
    let schema = batches[0].schema();
    for c in [
        "entry_speed_km_s",
        "lift_to_drag",
        "ballistic_coefficient_kg_m2",
        "theoretical_fpa_undershoot_deg",
        "theoretical_fpa_overshoot_deg",
        "theoretical_width_deg",
        "peak_g_load_undershoot",
        "peak_heat_flux_w_cm2_undershoot",
        "heat_load_kj_cm2_undershoot",
        "peak_g_load_overshoot",
        "peak_heat_flux_w_cm2_overshoot",
        "heat_load_kj_cm2_overshoot",
    ] {
        assert!(schema.field_with_name(c).is_ok(), "{c}");
    }
    assert_eq!(batches.iter().map(|b| b.num_rows()).sum::<usize>(), 9);
    for name in ["g_load", "heat_flux", "heat_load"] {
        assert!(
            dir.join(format!("feasibility_beta1025_{name}.svg"))
                .exists(),
            "{name}"
        );
    }
    // report.md counts the run's points and names the charts it wrote.
    let with: usize = batches
        .iter()
        .map(|b| {
            let c = b.column_by_name("theoretical_width_deg").unwrap();
            c.len() - c.null_count()
        })
        .sum();
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(
        report.contains(&format!("- 9 points, {with} with a theoretical corridor")),
        "{report}"
    );
    assert!(report.contains("![feasibility_beta1025_g_load](feasibility_beta1025_g_load.svg)"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn validation_feasibility_rows_are_the_corridor_and_widen_with_lift() {
    // Each row equals `corridor`'s theoretical corridor of the same point at the same
    // tolerance (bit for bit: the bisections of different points do not interact), and at a
    // fixed speed and target the width grows with L/D (more lift up widens the undershoot
    // side, more lift down the overshoot side).
    let s = scenario(&[]);
    let lds = vec![0.2, 0.4, 0.6, 0.9, 1.2];
    let axes = FeasibilityAxes::new(&s, Speeds::Interface(vec![6.0]), lds.clone(), vec![1025.0]);
    let pts = feasibility(&s, &axes, (-40.0, -5.0), 1e-3).unwrap();
    for (p, &ld) in pts.iter().zip(&lds) {
        let one = scenario(&[&format!("vehicle.lift_to_drag={ld}")]);
        let c = aerocap::corridor::bands::theoretical(&one, &[6.0], -40.0, -5.0, 1e-3)
            .unwrap()
            .remove(0);
        assert_eq!(p.corridor, c, "L/D {ld}");
    }
    for w in pts.windows(2) {
        assert!(w[1].corridor.width_deg.unwrap() > w[0].corridor.width_deg.unwrap());
    }
}
