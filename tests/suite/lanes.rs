//! Lane invariance (determinism) and lane isolation.

use crate::common::*;
use aerocap::engine::{run_batch, CaseSpec, RunConfig, Summary};
use aerocap::scenario::Scenario;
use aerocap::simulate::case_from_scenario;

/// Every float of a summary as bits (and the discrete fields), for exact comparison.
pub fn bits(s: &Summary) -> Vec<u64> {
    let o = |x: Option<f64>| x.map_or(u64::MAX - 1, f64::to_bits);
    let mut v = vec![
        s.outcome as u64,
        s.captured as u64,
        s.status as u64,
        s.steps,
        o(s.apoapsis_altitude_km),
        o(s.periapsis_altitude_km),
        o(s.inclination_deg),
        o(s.exit_time_s),
        o(s.time_to_apoapsis_s),
        s.min_altitude_km.to_bits(),
        s.peak_g_load.to_bits(),
        s.peak_heat_flux_w_cm2.to_bits(),
        s.heat_load_kj_cm2.to_bits(),
        s.peak_dynamic_pressure_kpa.to_bits(),
        o(s.dv_total_m_s),
        s.final_time_s.to_bits(),
    ];
    v.extend([
        s.bank_reversals as u64,
        s.guidance_predictions,
        s.predictor_steps,
        o(s.phase_change_time_s),
    ]);
    v.extend(
        s.final_position_km
            .iter()
            .chain(s.final_velocity_km_s.iter())
            .map(|x| x.to_bits()),
    );
    v
}

/// 1000 varied open-loop cases: speed, angle, heading, latitude, vehicle, bank program.
fn varied_cases(base: &Scenario, cfg: &RunConfig, n: usize) -> Vec<CaseSpec> {
    (0..n)
        .map(|i| {
            let f = |k: f64| ((i as f64 + 0.5) * k).fract();
            let mut s = base.clone();
            s.entry.inertial_speed_km_s = Some(5.0 + 2.0 * f(0.618_033_988_7));
            s.entry.flight_path_angle_deg = -25.0 + 17.0 * f(0.754_877_666_2);
            s.entry.heading_deg = 360.0 * f(0.569_840_290_9);
            s.entry.latitude_deg = -40.0 + 80.0 * f(0.412_454_033_6);
            s.vehicle.lift_to_drag = 0.5 + 1.5 * f(0.236_067_977_5);
            s.vehicle.ballistic_coefficient_kg_m2 = 600.0 + 800.0 * f(0.324_717_957_2);
            s.atmosphere.density_scale = 0.7 + 0.6 * f(0.141_592_653_6);
            s.guidance.mode = aerocap::scenario::MODE_CONSTANT_BANK.into();
            if i % 3 == 0 {
                s.guidance.mode = aerocap::scenario::MODE_BANK_SCHEDULE.into();
                s.guidance.bank_schedule_time_s = vec![0.0, 60.0 + 100.0 * f(0.707_3), 250.0];
                s.guidance.bank_schedule_deg = vec![40.0, -120.0 * f(0.3), 10.0];
            } else {
                s.guidance.constant_bank_deg = -180.0 + 360.0 * f(0.8660);
            }
            aerocap::setup::validate(&s).expect("valid varied case");
            let mut c = case_from_scenario(&s, cfg, i % 97 == 0);
            c.record = i % 97 == 0;
            c
        })
        .collect()
}

fn with(cfg: &RunConfig, threads: usize, lanes: usize) -> RunConfig {
    RunConfig {
        threads,
        lanes_per_group: lanes,
        ..cfg.clone()
    }
}

#[test]
fn validation_lane_invariance_1000_open_loop_cases() {
    lane_invariance_open_loop(&[]);
}

#[test]
fn invariance_adaptive_truth_1000_open_loop_cases() {
    // Each lane on its own step sequence (rejected steps retried while its neighbours wait
    // masked): still the same bits whatever shares the vector.
    lane_invariance_open_loop(&["sim.integrator=adaptive"]);
}

fn lane_invariance_open_loop(sets: &[&str]) {
    let base = scenario(sets);
    let cfg = config(&base);
    let cases = varied_cases(&base, &cfg, 1000);
    let reference: Vec<Vec<u64>> = run_batch(&with(&cfg, 2, 4), &cases)
        .iter()
        .map(|o| bits(&o.summary))
        .collect();

    // Outcomes must be varied for the test to mean anything.
    let outs = run_batch(&with(&cfg, 2, 4), &cases);
    let kinds: std::collections::BTreeSet<_> = outs.iter().map(|o| o.summary.outcome).collect();
    assert!(kinds.len() >= 3, "outcomes {kinds:?}");

    // 1 thread.
    let one: Vec<Vec<u64>> = run_batch(&with(&cfg, 1, 4), &cases)
        .iter()
        .map(|o| bits(&o.summary))
        .collect();
    assert!(one == reference, "1 thread differs from 2");

    // One active lane per group.
    let single_lane: Vec<Vec<u64>> = run_batch(&with(&cfg, 2, 1), &cases)
        .iter()
        .map(|o| bits(&o.summary))
        .collect();
    assert!(single_lane == reference, "lanes_per_group 1 differs from 4");

    // Shuffled order (a fixed permutation), results mapped back.
    let perm: Vec<usize> = (0..cases.len())
        .map(|i| (i * 389 + 17) % cases.len())
        .collect();
    let shuffled: Vec<CaseSpec> = perm.iter().map(|&i| cases[i].clone()).collect();
    let out = run_batch(&with(&cfg, 2, 3), &shuffled);
    for (k, &i) in perm.iter().enumerate() {
        assert_eq!(
            bits(&out[k].summary),
            reference[i],
            "case {i} differs when shuffled"
        );
    }

    // Every case alone.
    let solo = with(&cfg, 1, 4);
    for (i, c) in cases.iter().enumerate() {
        let alone = run_batch(&solo, std::slice::from_ref(c));
        assert_eq!(
            bits(&alone[0].summary),
            reference[i],
            "case {i} differs when run alone"
        );
        if c.record {
            // Debug formatting of f64 round-trips exactly (and prints NaN), so equal strings = equal bits.
            let same = format!("{:?}", alone[0].trajectory) == format!("{:?}", outs[i].trajectory);
            assert!(same, "trajectory of case {i} differs");
        }
    }
}

#[test]
fn validation_nonfinite_lane_fails_alone() {
    let base = scenario(&[]);
    let cfg = config(&base);
    let mut cases = varied_cases(&base, &cfg, 4);
    cases[2].ballistic_coefficient_kg_m2 = f64::NAN;
    let out = run_batch(&with(&cfg, 1, 4), &cases);
    assert_eq!(out[2].summary.outcome, aerocap::engine::Outcome::Failed);
    let reason = out[2].summary.failure_reason.as_deref().unwrap();
    assert!(
        reason.contains("non-finite") && reason.contains("t = 0.5 s"),
        "{reason}"
    );
    for i in [0, 1, 3] {
        let alone = run_batch(&with(&cfg, 1, 4), std::slice::from_ref(&cases[i]));
        assert_eq!(
            bits(&out[i].summary),
            bits(&alone[0].summary),
            "neighbour {i} poisoned"
        );
        assert_ne!(out[i].summary.outcome, aerocap::engine::Outcome::Failed);
    }
}

#[test]
fn validation_events_are_located_inside_the_step() {
    // Crash at altitude 0 and exit at the interface, not at step boundaries.
    let crash = run(
        &scenario(&[
            "guidance.mode=constant-bank",
            "guidance.constant_bank_deg=180",
        ]),
        false,
    )
    .summary;
    assert_eq!(crash.outcome, aerocap::engine::Outcome::Crash);
    let r = glam::DVec3::from(crash.final_position_km).length();
    assert!(
        (r - R_MARS).abs() < 1e-5,
        "crash altitude {} km",
        r - R_MARS
    );
    assert!(crash.final_time_s.fract() != 0.0 && crash.final_time_s.fract() != 0.5);
    let exit = run(&scenario(&["guidance.mode=constant-bank"]), false).summary;
    let r = glam::DVec3::from(exit.final_position_km).length();
    assert!(
        (r - R_MARS - 131.1).abs() < 1e-5,
        "exit altitude {} km",
        r - R_MARS
    );
    assert_eq!(exit.exit_time_s, Some(exit.final_time_s));
}

#[test]
fn invariance_fnpag_bits_whatever_threads_lanes_and_order() {
    // FNPAG's adaptive predictor reuses a lane's last derivative (first same as last) only
    // where it is the one the step would compute, so its predictions (and the closed loop)
    // must not depend on what shares a vector: a 12 x 8 grid (speed 5.5-6.5 km/s, FPA -17
    // to -10.5 deg, 15 deg/s actuator) flown with 2 threads x 8 lanes, 1 thread x 1 lane,
    // 3 lanes per group and shuffled gives the same bits.
    fnpag_invariance(&[]);
}

#[test]
fn invariance_adaptive_truth_fnpag_bits_whatever_threads_lanes_and_order() {
    // The adaptive truth closed loop: a chunk step takes each lane to its next pass in as
    // many of its own steps as it needs; the same grid, the same four layouts.
    fnpag_invariance(&["sim.integrator=adaptive"]);
}

fn fnpag_invariance(sets: &[&str]) {
    let mut all = vec!["guidance.mode=fnpag", "vehicle.max_bank_rate_deg_s=15"];
    all.extend_from_slice(sets);
    let base = scenario(&all);
    let cfg = config(&base);
    let cases: Vec<CaseSpec> = (0..96)
        .map(|i| {
            let mut s = base.clone();
            s.entry.inertial_speed_km_s = Some(5.5 + (i % 12) as f64 / 11.0);
            s.entry.flight_path_angle_deg = -17.0 + 6.5 * (i / 12) as f64 / 7.0;
            case_from_scenario(&s, &cfg, false)
        })
        .collect();
    let run = |threads, lanes, cases: &[CaseSpec]| -> Vec<Vec<u64>> {
        run_batch(&with(&cfg, threads, lanes), cases)
            .iter()
            .map(|o| bits(&o.summary))
            .collect()
    };
    let reference = run(2, 8, &cases);
    let matched = reference.iter().filter(|b| b[0] == 0).count();
    println!("FNPAG grid: {matched} of 96 target matches");
    assert!(matched > 20, "{matched}");
    assert!(run(1, 1, &cases) == reference, "1 thread x 1 lane differs");
    assert!(run(2, 3, &cases) == reference, "3 lanes per group differs");
    let perm: Vec<usize> = (0..96).map(|i| (i * 37 + 5) % 96).collect();
    let shuffled: Vec<CaseSpec> = perm.iter().map(|&i| cases[i].clone()).collect();
    for (k, b) in run(2, 8, &shuffled).iter().enumerate() {
        assert_eq!(
            b, &reference[perm[k]],
            "case {} differs when shuffled",
            perm[k]
        );
    }
}
