//! The adaptive truth (`sim.integrator = "adaptive"`, Dormand-Prince 5(4)) against a fine
//! fixed-step reference over the open-loop corridor of every shipped planet reference, and
//! against the fixed 0.5 s RK4 the thesis study flies.
//!
//! The reference is the same engine at a tenth of the scenario's step (RK4 at 0.05 s: its
//! local error is 1e-5 of the 0.5 s step's, its peaks are sampled every 0.05 s); the
//! independent formulation of the dynamics is checked in `validation_dynamics`. Bounds
//! (issue 26): apoapsis within 0.1 km (1e-4 relative above 2,000 km), heat load 1e-4, peak g
//! and heat flux 1e-3, exit time 0.1 s; outcome classes equal except at an edge, where the
//! reference itself is within those bounds of a limit or the target band.

use crate::common::*;
use aerocap::engine::{run_batch, CaseSpec, Outcome, Summary};
use aerocap::scenario::{IntegratorKind, Scenario};
use aerocap::setup::parse_with_overrides;
use aerocap::simulate::case_from_scenario;

const REFERENCES: [(&str, &str); 9] = [
    ("default", ""),
    (
        "mars_capsule",
        include_str!("../../data/scenarios/mars_capsule.toml"),
    ),
    (
        "mars_mid_ld",
        include_str!("../../data/scenarios/mars_mid_ld.toml"),
    ),
    (
        "venus",
        include_str!("../../data/scenarios/venus_reference.toml"),
    ),
    (
        "earth",
        include_str!("../../data/scenarios/earth_reference.toml"),
    ),
    (
        "titan",
        include_str!("../../data/scenarios/titan_reference.toml"),
    ),
    (
        "uranus",
        include_str!("../../data/scenarios/uranus_reference.toml"),
    ),
    (
        "neptune",
        include_str!("../../data/scenarios/neptune_reference.toml"),
    ),
    (
        "neptune-no-exit-stop",
        include_str!("../../data/scenarios/neptune_reference.toml"),
    ),
];

/// Entry angles about the scenario's own (its corridor centre), deg, and the banks, deg:
/// full lift up, half lift, full lift down, for skips, captures, crashes and load limits.
const FPA_OFFSETS_DEG: [f64; 17] = [
    -4.0, -3.5, -3.0, -2.5, -2.0, -1.5, -1.0, -0.75, -0.5, -0.25, 0.0, 0.25, 0.5, 0.75, 1.0, 1.5,
    2.0,
];
const BANKS_DEG: [f64; 3] = [0.0, 90.0, 180.0];

fn grid(s: &Scenario) -> Vec<Scenario> {
    let mut out = Vec::new();
    for bank in BANKS_DEG {
        for d in FPA_OFFSETS_DEG {
            let mut c = s.clone();
            c.guidance.mode = aerocap::scenario::MODE_CONSTANT_BANK.into();
            c.guidance.constant_bank_deg = bank;
            c.entry.flight_path_angle_deg = (s.entry.flight_path_angle_deg + d).min(-0.5);
            out.push(c);
        }
    }
    out
}

fn fly(
    base: &Scenario,
    sim: impl Fn(&mut aerocap::scenario::Sim),
    grid: &[Scenario],
) -> Vec<Summary> {
    let mut s = base.clone();
    sim(&mut s.sim);
    let cfg = config(&s);
    let cases: Vec<CaseSpec> = grid
        .iter()
        .map(|g| {
            let mut c = g.clone();
            c.sim = s.sim.clone();
            case_from_scenario(&c, &cfg, false)
        })
        .collect();
    run_batch(&cfg, &cases)
        .into_iter()
        .map(|o| o.summary)
        .collect()
}

/// The largest of each difference over its bound (1 = at the bound).
fn worst(a: &Summary, r: &Summary) -> [f64; 5] {
    let apo = match (a.apoapsis_altitude_km, r.apoapsis_altitude_km) {
        (Some(x), Some(y)) if x.is_finite() && y.is_finite() => {
            (x - y).abs() / (1e-4 * y.abs()).max(0.1)
        }
        _ => 0.0,
    };
    let exit = match (a.exit_time_s, r.exit_time_s) {
        (Some(x), Some(y)) => (x - y).abs() / 0.1,
        _ => 0.0,
    };
    let relative = |x: f64, y: f64, bound: f64| {
        if y.abs() < 1e-12 {
            0.0
        } else {
            rel(x, y) / bound
        }
    };
    [
        apo,
        relative(a.heat_load_kj_cm2, r.heat_load_kj_cm2, 1e-4),
        relative(a.peak_g_load, r.peak_g_load, 1e-3),
        relative(a.peak_heat_flux_w_cm2, r.peak_heat_flux_w_cm2, 1e-3),
        exit,
    ]
}

/// The reference case is within the bounds of a limit or of the target band's edge, or a
/// descent the time limit cuts off within 1 km of the surface (a crash at the limit).
fn at_an_edge(s: &Scenario, r: &Summary) -> bool {
    let radius = glam::DVec3::from(r.final_position_km).length();
    let cut_off = r.outcome == Outcome::TimeLimit && radius - s.planet.radius_km < 1.0;
    let near = |x: f64, limit: f64, bound: f64| rel(x, limit) < bound;
    let band = |apo: f64| {
        let t = s.target.apoapsis_altitude_km;
        let tol = s.target.apoapsis_tolerance_km;
        [t - tol, t + tol]
            .iter()
            .any(|e| (apo - e).abs() < (1e-4 * apo.abs()).max(0.1))
    };
    cut_off
        || near(r.peak_g_load, s.constraints.max_g_load, 1e-3)
        || near(
            r.peak_heat_flux_w_cm2,
            s.constraints.max_heat_flux_w_cm2,
            1e-3,
        )
        || near(r.heat_load_kj_cm2, s.constraints.max_heat_load_kj_cm2, 1e-4)
        || r.apoapsis_altitude_km.is_some_and(band)
}

#[test]
fn validation_adaptive_truth_over_the_open_loop_corridor_of_every_planet_reference() {
    let mut classes = std::collections::BTreeMap::<&str, usize>::new();
    let (mut steps_rk4, mut steps_adaptive, mut edges, mut differ_rk4) = (0u64, 0u64, 0usize, 0);
    for (name, text) in REFERENCES {
        let mut base = parse_with_overrides((!text.is_empty()).then_some(text), &[]).unwrap();
        if name.ends_with("no-exit-stop") {
            // Flown on past the exit (the coast in the truth), the vacuum arc too.
            base.sim.stop_at_exit = false;
            base.sim.max_time_s = 4000.0;
        }
        let cases = grid(&base);
        let reference = fly(&base, |m| m.step_s /= 10.0, &cases);
        let rk4 = fly(&base, |_| {}, &cases);
        let adaptive = fly(&base, |m| m.integrator = IntegratorKind::Adaptive, &cases);
        let (mut max, mut max_rk4) = ([0.0f64; 5], [0.0f64; 5]);
        let steps: (u64, u64) = (
            rk4.iter().map(|o| o.steps).sum(),
            adaptive.iter().map(|o| o.steps).sum(),
        );
        for (i, ((a, r), f)) in adaptive.iter().zip(&reference).zip(&rk4).enumerate() {
            *classes.entry(r.outcome.as_str()).or_default() += 1;
            steps_rk4 += f.steps;
            steps_adaptive += a.steps;
            if a.outcome == f.outcome {
                for (m, w) in max_rk4.iter_mut().zip(worst(a, f)) {
                    *m = m.max(w);
                }
            } else {
                differ_rk4 += 1;
            }
            if a.outcome != r.outcome {
                println!(
                    "{name} case {i}: adaptive {} against the reference's {} (fixed: {}), apoapsis {:?} km, peak g {}, heat flux {}",
                    a.outcome.as_str(), r.outcome.as_str(), f.outcome.as_str(),
                    r.apoapsis_altitude_km, r.peak_g_load, r.peak_heat_flux_w_cm2
                );
                assert!(
                    at_an_edge(&cases[i], r),
                    "{name} case {i}: outcome away from an edge"
                );
                edges += 1;
                continue;
            }
            for (m, w) in max.iter_mut().zip(worst(a, r)) {
                *m = m.max(w);
            }
        }
        println!(
            "{name}: truth steps fixed {}, adaptive {}",
            steps.0, steps.1
        );
        println!(
            "{name}: worst difference over its bound (apoapsis, heat load, peak g, heat flux, exit time): to the reference {max:.3?}, to the fixed {} s RK4 {max_rk4:.3?}",
            base.sim.step_s
        );
        assert!(max.iter().all(|w| *w <= 1.0), "{name}: {max:?}");
    }
    println!(
        "classes {classes:?}; {edges} edge cases differ from the reference, {differ_rk4} from the fixed step; truth steps fixed {steps_rk4}, adaptive {steps_adaptive} ({:.1}x fewer)",
        steps_rk4 as f64 / steps_adaptive as f64
    );
    assert!(classes.len() >= 4, "{classes:?}");
    assert!(edges <= 3, "{edges} edge cases");
}
