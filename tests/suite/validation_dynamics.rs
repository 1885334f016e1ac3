//! Dynamics invariants and the independent-formulation cross-check.

use crate::common::*;
use aerocap::frames::{entry_state, spherical};
use aerocap::kernels::gravity;
use aerocap::kernels::DensityModel;
use glam::DVec3;

/// Thesis eq. 2.21-2.23 / 2.41-2.43 in Vinh's spherical form over a rotating planet, signs
/// derived independently (Coriolis -2 w x V and centrifugal -w x (w x r) projected on the
/// velocity, the vertical normal and the horizontal normal to the left), with J2 gravity as
/// a radial part g_r (inwards) and a north part g_n. Positive bank turns lift to the right.
/// State: [r km, lon rad (planet-fixed), lat rad, V km/s (relative), gamma rad, psi rad].
struct Vinh<'a> {
    atm: &'a aerocap::kernels::AtmosphereModel,
    j2: f64,
    inv_beta: f64,
    ld: f64,
    bank: f64,
}

impl Vinh<'_> {
    fn rhs(&self, y: &[f64; 6]) -> [f64; 6] {
        let [r, _lon, lat, v, g, psi] = *y;
        let rho = self.atm.density_scalar_kg_m3(r - R_MARS);
        let d = 0.5 * rho * (v * 1e3).powi(2) * self.inv_beta * 1e-3; // km/s^2
        let l = self.ld * d;
        let (sl, cl) = lat.sin_cos();
        let (sg, cg) = g.sin_cos();
        let (sp, cp) = psi.sin_cos();
        let rr = R_MARS / r;
        let gr = MU / (r * r) * (1.0 + 1.5 * self.j2 * rr * rr * (1.0 - 3.0 * sl * sl));
        let gn = -3.0 * MU * self.j2 * R_MARS * R_MARS * sl * cl / r.powi(4);
        let w = OMEGA;
        let f_v = -d - gr * sg + gn * cg * sp;
        let f_u = l * self.bank.cos() - gr * cg - gn * sg * sp;
        let f_l = -l * self.bank.sin() + gn * cp;
        [
            v * sg,
            v * cg * cp / (r * cl),
            v * cg * sp / r,
            f_v + w * w * r * cl * (sg * cl - cg * sl * sp),
            (f_u + v * v / r * cg
                + 2.0 * w * v * cl * cp
                + w * w * r * cl * (cg * cl + sg * sl * sp))
                / v,
            (f_l - v * v / r * cg * cg * cp * sl / cl + 2.0 * w * v * (sg * cl * sp - cg * sl)
                - w * w * r * sl * cl * cp)
                / (v * cg),
        ]
    }

    fn rk4(&self, y: [f64; 6], h: f64) -> [f64; 6] {
        let add = |a: &[f64; 6], k: &[f64; 6], s: f64| std::array::from_fn(|i| a[i] + s * k[i]);
        let k1 = self.rhs(&y);
        let k2 = self.rhs(&add(&y, &k1, h / 2.0));
        let k3 = self.rhs(&add(&y, &k2, h / 2.0));
        let k4 = self.rhs(&add(&y, &k3, h));
        std::array::from_fn(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
    }
}

/// Engine (at `engine_step_s`) and Vinh (at 0.05 s) after a 600 s pass: relative differences
/// in radius and relative speed, and angle differences (deg) in latitude, longitude, heading.
fn cross_check(engine_step_s: f64) -> (f64, f64, [f64; 3]) {
    cross_check_with(engine_step_s, "rk4")
}

fn cross_check_with(engine_step_s: f64, integrator: &str) -> (f64, f64, [f64; 3]) {
    // An inclined, rotating, oblate pass: latitude and heading non-zero so that every
    // Coriolis, centrifugal and J2 term is exercised; 600 s from the interface with the
    // atmosphere on (the density is negligible after ~6 min). The interface is raised to
    // 1000 km so that no located exit event splits a step: both formulations share the grid.
    let s = scenario(&[
        "guidance.mode=constant-bank",
        "atmosphere.interface_altitude_km=1000",
        "entry.latitude_deg=20",
        "entry.longitude_deg=-35",
        "entry.heading_deg=30",
        "sim.stop_at_exit=false",
        "sim.max_time_s=600",
        &format!("sim.step_s={engine_step_s}"),
        &format!("sim.integrator={integrator}"),
    ]);
    let cfg = config(&s);
    let out = run(&s, false).summary;
    assert_eq!(out.final_time_s, 600.0);
    let (r_e, v_e) = (
        DVec3::from(out.final_position_km),
        DVec3::from(out.final_velocity_km_s),
    );
    let end = spherical(&cfg.planet, 600.0, r_e, v_e);

    let e = entry_state(&cfg.planet, &s.entry);
    let sph = spherical(&cfg.planet, 0.0, e.r_km, e.v_km_s);
    let mut y = [
        sph.radius_km,
        sph.longitude_deg.to_radians(),
        sph.latitude_deg.to_radians(),
        sph.speed_relative_km_s,
        sph.flight_path_angle_deg.to_radians(),
        sph.heading_deg.to_radians(),
    ];
    let vinh = Vinh {
        atm: &cfg.atmosphere,
        j2: s.planet.j2,
        inv_beta: 1.0 / s.vehicle.ballistic_coefficient_kg_m2,
        ld: s.vehicle.lift_to_drag,
        bank: s.guidance.constant_bank_deg.to_radians(),
    };
    let h = 0.05; // 10x finer than the engine: the reference carries no integration error
    for _ in 0..12_000 {
        y = vinh.rk4(y, h);
    }
    let (r_rel, v_rel) = (rel(end.radius_km, y[0]), rel(end.speed_relative_km_s, y[3]));
    println!(
        "Vinh cross-check, engine step {engine_step_s} s, at 600 s: radius {:.6} vs {:.6} km (rel {r_rel:.1e}), relative speed {:.9} vs {:.9} km/s (rel {v_rel:.1e})",
        end.radius_km, y[0], end.speed_relative_km_s, y[3]
    );
    let angles = [
        end.latitude_deg - y[2].to_degrees(),
        aerocap::frames::wrap_deg(end.longitude_deg - y[1].to_degrees()),
        end.heading_deg - y[5].to_degrees(),
    ];
    (r_rel, v_rel, angles)
}

#[test]
fn validation_cross_formulation_vinh_600s_pass() {
    // The engine at the thesis's 0.5 s step against the fine-step spherical reference.
    let (r_rel, v_rel, ang) = cross_check(0.5);
    assert!(r_rel < 1e-6, "radius differs by {r_rel:e}");
    assert!(v_rel < 1e-6, "speed differs by {v_rel:e}");
    assert!(
        ang.iter().all(|a| a.abs() < 1e-4),
        "lat/lon/heading differ by {ang:?} deg"
    );
}

#[test]
fn validation_cross_formulation_vinh_600s_pass_adaptive_truth() {
    // The adaptive truth (Dormand-Prince 5(4) at its default tolerance, its steps landing on
    // the 600 s end) against the same fine-step spherical reference, to the fixed step's
    // bounds.
    let (r_rel, v_rel, ang) = cross_check_with(0.5, "adaptive");
    assert!(r_rel < 1e-6, "radius differs by {r_rel:e}");
    assert!(v_rel < 1e-6, "speed differs by {v_rel:e}");
    assert!(
        ang.iter().all(|a| a.abs() < 1e-4),
        "lat/lon/heading differ by {ang:?} deg"
    );
}

#[test]
fn validation_cross_formulation_same_step_agrees_to_rounding() {
    // At the same 0.05 s step the two formulations agree to rounding: the Cartesian engine
    // and the spherical equations are the same physics (any sign error would show here).
    let (r_rel, v_rel, ang) = cross_check(0.05);
    assert!(r_rel < 1e-11 && v_rel < 1e-11, "{r_rel:e} {v_rel:e}");
    assert!(ang.iter().all(|a| a.abs() < 1e-8), "{ang:?}");
}

#[test]
fn validation_jacobi_integral_rotating_j2_vacuum() {
    // J2 and rotation on, atmosphere off: the potential is axisymmetric about the spin axis,
    // so the Jacobi integral C = |v_rel|^2/2 - w^2 (x^2 + y^2)/2 + U = E - w h_z is conserved.
    // One sol (88775 s) on the inclined orbit of thesis Example 2.
    jacobi_drift(&[], 88775.0);
}

#[test]
fn validation_jacobi_integral_rotating_j2_j3_j4_vacuum() {
    // The zonal field stays axisymmetric with J3 and J4 (JPL MAR097, Jacobson 2010): the same
    // integral over half a sol (issue 9: 1e-9).
    jacobi_drift(
        &["planet.j3=3.1475e-5", "planet.j4=-1.5387e-5"],
        0.5 * 88775.0,
    );
}

fn jacobi_drift(extra: &[&str], duration_s: f64) {
    let rp = 2.0 * R_MARS;
    let vp = (MU * (2.0 / rp - 1.0 / (2.0 * rp))).sqrt();
    let sets = [
        "atmosphere.enabled=false".to_string(),
        "guidance.mode=constant-bank".to_string(),
        "entry.frame=inertial".to_string(),
        format!("entry.altitude_km={R_MARS}"),
        format!("entry.inertial_speed_km_s={vp}"),
        "entry.flight_path_angle_deg=0".into(),
        "entry.latitude_deg=45".into(),
        "entry.longitude_deg=90".into(),
        "entry.heading_deg=15".into(),
        "sim.step_s=5".into(),
        format!("sim.max_time_s={duration_s}"),
    ];
    let sets: Vec<String> = sets
        .into_iter()
        .chain(extra.iter().map(|x| x.to_string()))
        .collect();
    let s = scenario(&sets.iter().map(String::as_str).collect::<Vec<_>>());
    let cfg = config(&s);
    let tr = run(&s, true).trajectory.unwrap();
    let jacobi = |x: &aerocap::engine::TrajectoryRow| {
        let r = DVec3::new(x.x_km, x.y_km, x.z_km);
        let v = DVec3::new(x.vx_km_s, x.vy_km_s, x.vz_km_s);
        let vr = v - DVec3::new(0.0, 0.0, OMEGA).cross(r);
        0.5 * vr.length_squared() - 0.5 * OMEGA * OMEGA * (r.x * r.x + r.y * r.y)
            + gravity::potential(&cfg.planet, r.to_array())
    };
    let c0 = jacobi(&tr.rows[0]);
    let worst = tr
        .rows
        .iter()
        .map(|x| ((jacobi(x) - c0) / c0).abs())
        .fold(0.0, f64::max);
    // J2 must actually act: the node regresses, so the angular momentum direction moves.
    let h = |x: &aerocap::engine::TrajectoryRow| {
        DVec3::new(x.x_km, x.y_km, x.z_km)
            .cross(DVec3::new(x.vx_km_s, x.vy_km_s, x.vz_km_s))
            .normalize()
    };
    let turn = h(&tr.rows[0])
        .angle_between(h(tr.rows.last().unwrap()))
        .to_degrees();
    println!("Jacobi integral over {duration_s} s {extra:?}: max relative drift {worst:.2e}; orbit normal moved {turn:.3} deg by the zonals");
    assert!(turn > 0.01);
    assert!(worst < 1e-9, "Jacobi drift {worst}");
}
