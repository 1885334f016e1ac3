//! Thesis section 4.1: two vacuum Kepler orbits (atmosphere off, J2 = 0, 10 s step,
//! 48070 s), periapsis 2 R, apoapsis 3 rp; period 48072 s (eq. 4.4).

use crate::common::*;
use aerocap::orbit::Elements;
use glam::DVec3;

struct Drift {
    energy_rel: f64,
    momentum_rel: f64,
}

fn kepler_case(lat: f64, lon: f64, heading: f64) -> Drift {
    let rp = 2.0 * R_MARS;
    let ra = 3.0 * rp;
    let a = 0.5 * (rp + ra);
    let vp = (MU * (2.0 / rp - 1.0 / a)).sqrt(); // vis-viva, eq. 4.3
    let period = 2.0 * std::f64::consts::PI * (a.powi(3) / MU).sqrt();
    assert!((period - 48072.0).abs() < 1.0, "eq. 4.4 period {period}");
    let sets = [
        "atmosphere.enabled=false".to_string(),
        "guidance.mode=constant-bank".to_string(),
        "planet.j2=0".to_string(),
        "entry.frame=inertial".to_string(),
        format!("entry.altitude_km={}", R_MARS),
        format!("entry.inertial_speed_km_s={vp}"),
        "entry.flight_path_angle_deg=0".to_string(),
        format!("entry.latitude_deg={lat}"),
        format!("entry.longitude_deg={lon}"),
        format!("entry.heading_deg={heading}"),
        "sim.step_s=10".to_string(),
        "sim.max_time_s=48070".to_string(),
    ];
    let s = scenario(&sets.iter().map(String::as_str).collect::<Vec<_>>());
    let out = run(&s, true);
    let tr = out.trajectory.unwrap();
    assert_eq!(tr.rows.len(), 4808, "4807 steps + entry row");
    assert_eq!(out.summary.final_time_s, 48070.0);

    // Apoapsis: refine the sampled maximum with a parabola through its neighbours.
    let r: Vec<f64> = tr.rows.iter().map(|x| x.radius_km).collect();
    let i = (1..r.len() - 1)
        .max_by(|&a, &b| r[a].total_cmp(&r[b]))
        .unwrap();
    let (y0, y1, y2) = (r[i - 1], r[i], r[i + 1]);
    let r_max = y1 - 0.125 * (y2 - y0).powi(2) / (y2 - 2.0 * y1 + y0);
    assert!(rel(r_max, ra) < 1e-6, "apoapsis {r_max} vs {ra}");
    assert!(rel(r[0], rp) < 1e-12);

    // Period: twice the apoapsis passage time (zero of r.v, linear between samples).
    let rdot: Vec<f64> = tr
        .rows
        .iter()
        .map(|x| {
            DVec3::new(x.x_km, x.y_km, x.z_km).dot(DVec3::new(x.vx_km_s, x.vy_km_s, x.vz_km_s))
        })
        .collect();
    let k = (1..rdot.len())
        .find(|&k| rdot[k - 1] > 0.0 && rdot[k] <= 0.0)
        .unwrap();
    let (t0, t1) = (tr.rows[k - 1].time_s, tr.rows[k].time_s);
    let t_apo = t0 + (t1 - t0) * rdot[k - 1] / (rdot[k - 1] - rdot[k]);
    assert!(
        (2.0 * t_apo - 48072.0).abs() < 1.0,
        "measured period {}",
        2.0 * t_apo
    );
    assert!(
        (2.0 * t_apo - period).abs() < 0.01,
        "measured {} vs eq. 4.4 {period}",
        2.0 * t_apo
    );

    // Osculating elements at the end of the run.
    let last = tr.rows.last().unwrap();
    let (r_end, v_end) = (
        DVec3::new(last.x_km, last.y_km, last.z_km),
        DVec3::new(last.vx_km_s, last.vy_km_s, last.vz_km_s),
    );
    let el = Elements::from_rv(MU, r_end, v_end);
    assert!(
        rel(el.periapsis_radius_km, rp) < 1e-6,
        "rp {}",
        el.periapsis_radius_km
    );
    assert!(
        rel(el.apoapsis_radius_km.unwrap(), ra) < 1e-6,
        "ra {:?}",
        el.apoapsis_radius_km
    );
    // Plane: inclination from the entry latitude and heading (spherical trigonometry).
    let inc_expect = (lat.to_radians().cos() * heading.to_radians().cos()).acos();
    assert!((el.inclination_rad - inc_expect).abs() < 1e-9);

    let e0 = 0.5 * vp * vp - MU / rp;
    let h0 = rp * vp;
    let drift = Drift {
        energy_rel: ((0.5 * v_end.length_squared() - MU / r_end.length()) - e0).abs() / e0.abs(),
        momentum_rel: (r_end.cross(v_end).length() - h0).abs() / h0,
    };
    println!("Kepler lat {lat} lon {lon} heading {heading}: energy drift {:.2e}, angular momentum drift {:.2e} (relative, one orbit)", drift.energy_rel, drift.momentum_rel);
    drift
}

#[test]
fn validation_kepler_example_1() {
    let d = kepler_case(0.0, 0.0, 0.0);
    assert!(d.energy_rel < 1e-9 && d.momentum_rel < 1e-9);
}

#[test]
fn validation_kepler_example_2() {
    let d = kepler_case(45.0, 90.0, 15.0);
    assert!(d.energy_rel < 1e-9 && d.momentum_rel < 1e-9);
}
