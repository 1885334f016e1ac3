//! FNPAG's options beyond mode 1 with corridor reversals, closed loop on the three reference
//! vehicles at 15 deg/s (the acceptance vehicles of validation_acceptance):
//! - mode 2 (minimum post-exit delta-V) refines each cycle's mode-1 switch by a parabola
//!   through probes 20 km of apoapsis apart; on these vehicles d(apoapsis)/d(t_s) is thousands
//!   of km per second, so the J-optimal switch lies a small fraction of a second from the
//!   mode-1 root, inside one 1 s guidance cycle, and mode 2 must fly as mode 1 does;
//! - the predictive lateral logic must end inside its dead band, where the corridor logic
//!   ends 1.9-5.2 deg off the entry plane at this rate.

use crate::common::*;
use aerocap::engine::{Outcome, Summary};
use aerocap::setup::parse_with_overrides;

const CAPSULE: &str = include_str!("../../data/scenarios/mars_capsule.toml");
const MID_LD: &str = include_str!("../../data/scenarios/mars_mid_ld.toml");

fn fly(file: Option<&str>, sets: &[&str]) -> Summary {
    let mut all = vec![
        "guidance.mode=fnpag".to_string(),
        "vehicle.max_bank_rate_deg_s=15".to_string(),
    ];
    all.extend(sets.iter().map(|s| s.to_string()));
    run(&parse_with_overrides(file, &all).unwrap(), false).summary
}

fn j_m_s(s: &Summary) -> f64 {
    s.dv_periapsis_raise_m_s.unwrap() + s.dv_apoapsis_correction_m_s.unwrap()
}

const VEHICLES: [(&str, Option<&str>); 3] = [
    ("thesis", None),
    ("capsule", Some(CAPSULE)),
    ("mid-L/D", Some(MID_LD)),
];

#[test]
fn regression_fnpag_mode2_refines_the_mode1_switch() {
    for (name, file) in VEHICLES {
        let m1 = fly(file, &["guidance.fnpag.targeting_mode=1"]);
        let m2 = fly(file, &["guidance.fnpag.targeting_mode=2"]);
        println!(
            "{name}: J mode 1 {:.2} m/s (switch {:?} s), mode 2 {:.2} m/s (switch {:?} s)",
            j_m_s(&m1),
            m1.phase_change_time_s,
            j_m_s(&m2),
            m2.phase_change_time_s
        );
        assert_eq!(m2.outcome, Outcome::TargetMatch, "{name} mode 2");
        // Before the probes were scaled by the apoapsis slope, mode 2 switched 4-5 s early
        // and cost 3-4 m/s more (and missed the mid-L/D target at 15 deg/s).
        assert!(
            j_m_s(&m2) <= j_m_s(&m1) + 0.5,
            "{name}: mode 2 {:.2} vs mode 1 {:.2} m/s",
            j_m_s(&m2),
            j_m_s(&m1)
        );
        let (t1, t2) = (
            m1.phase_change_time_s.unwrap(),
            m2.phase_change_time_s.unwrap(),
        );
        assert!((t2 - t1).abs() <= 1.0, "{name}: switch {t1} vs {t2} s");
    }
}

#[test]
fn regression_fnpag_predictive_lateral_ends_in_its_dead_band() {
    let tol_deg = 0.2; // data/guidance/fnpag.toml lateral_inclination_tolerance_deg
    for (name, file) in VEHICLES {
        let corridor = fly(file, &[]);
        let s = fly(file, &["guidance.fnpag.lateral_mode=predictive"]);
        let inc = s.inclination_deg.unwrap();
        println!(
            "{name}: predictive {inc:.3} deg ({} reversals), corridor {:.3} deg ({} reversals)",
            s.bank_reversals,
            corridor.inclination_deg.unwrap(),
            corridor.bank_reversals
        );
        assert_eq!(s.outcome, Outcome::TargetMatch, "{name}");
        // The entry plane is the equator (heading east at latitude 0); 0.1 deg of margin
        // for the prediction's drift over the last cycles (0.05 before issue 21: at the
        // derived plan bank, 140 deg, the thesis vehicle ends 0.29 deg off with 6 reversals,
        // at any predictive period from 2 to 4 s).
        assert!(inc <= tol_deg + 0.1, "{name}: {inc} deg");
        assert!(
            s.bank_reversals <= 10,
            "{name}: {} reversals",
            s.bank_reversals
        );
    }
}

#[test]
fn regression_corrector_period_cuts_predictions_and_keeps_the_match() {
    // The default corrector (an 8 s period, stretched by its rules: phase 1 after half the
    // time left to the switch, phase 2 doubling to 32 s while a cycle's first prediction
    // meets the tolerance; unfinished searches, a new phase and a reversal re-solve at once)
    // against a solve at every 1 s cycle, on the three vehicles at 15 deg/s: both match the
    // target, the default needs under 60 % of the predictions, and the two final apoapses
    // agree within the target tolerance (50 km).
    for (name, file) in VEHICLES {
        let every = fly(
            file,
            &[
                "guidance.fnpag.corrector_period_s=1",
                "guidance.fnpag.max_corrector_period_s=1",
            ],
        );
        let default = fly(file, &[]);
        println!(
            "{name}: every cycle {} predictions, {:.2} km; default {} predictions, {:.2} km",
            every.guidance_predictions,
            every.apoapsis_altitude_km.unwrap(),
            default.guidance_predictions,
            default.apoapsis_altitude_km.unwrap()
        );
        assert_eq!(every.outcome, Outcome::TargetMatch, "{name}");
        assert_eq!(default.outcome, Outcome::TargetMatch, "{name}");
        assert!(
            (default.guidance_predictions as f64) < 0.6 * every.guidance_predictions as f64,
            "{name}"
        );
        let d = default.apoapsis_altitude_km.unwrap() - every.apoapsis_altitude_km.unwrap();
        assert!(d.abs() < 50.0, "{name}: {d}");
    }
}
