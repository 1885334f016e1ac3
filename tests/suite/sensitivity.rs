//! `aerocap sensitivity` (issue 25, item 5): Spearman's rho against scipy.stats.spearmanr,
//! the ranking on a campaign built to have a known driver, and the one-at-a-time campaigns
//! equal to single-dispersion campaigns bit for bit.

use crate::common::*;
use aerocap::sensitivity::rank::{rate_by_decile, spearman};

#[test]
fn validation_spearman_matches_scipy() {
    // scipy.stats.spearmanr([1,2,2,3,5,4,7,7], [2,1,4,3,6,5,9,8]) = 0.9157291161525718
    // (ties at their mean rank).
    let x = [1.0, 2.0, 2.0, 3.0, 5.0, 4.0, 7.0, 7.0];
    let y = [2.0, 1.0, 4.0, 3.0, 6.0, 5.0, 9.0, 8.0].map(Some);
    assert!((spearman(&x, &y).unwrap() - 0.9157291161525718).abs() < 1e-14);
    // Deciles: 20 cases, failures in the top two tenths only.
    let x: Vec<f64> = (0..20).map(|i| i as f64).collect();
    let hit: Vec<bool> = (0..20).map(|i| i >= 16).collect();
    let r = rate_by_decile(&x, &hit);
    assert_eq!(r[..8].iter().map(|v| v.unwrap()).sum::<f64>(), 0.0);
    assert_eq!((r[8], r[9]), (Some(1.0), Some(1.0)));
}

#[test]
fn validation_sensitivity_ranks_the_known_driver_and_pairs_its_draws() {
    // Only the flight-path angle dispersed widely (normal, 0.3 deg) and L/D slightly (+-1 %):
    // the angle ranks first for the apoapsis error... of the open-loop thesis entry flown at
    // a constant bank (guidance would take the error out), and its one-at-a-time campaign
    // is the campaign with only that dispersion, bit for bit.
    let sets = [
        "guidance.mode=constant-bank",
        "entry.flight_path_angle_deg=-13",
        "dispersions.flight_path_angle_sigma_deg=0.3",
        "dispersions.lift_to_drag_scale_half_width=0.01",
        "dispersions.entry_speed_distribution=none",
        "dispersions.heading_distribution=none",
        "dispersions.latitude_distribution=none",
        "dispersions.density_bias_distribution=none",
        "dispersions.ballistic_coefficient_scale_distribution=none",
        "dispersions.density_gm_sigma=0",
    ];
    let s = scenario(&sets);
    let r = aerocap::sensitivity::sensitivity(&s, 200, 7).unwrap();
    let rho = |name: &str| {
        r.inputs
            .iter()
            .find(|i| i.input == name)
            .and_then(|i| i.spearman_apoapsis_error_km)
            .unwrap()
            .abs()
    };
    assert!(
        rho("flight_path_angle_deg") > 0.9,
        "{}",
        rho("flight_path_angle_deg")
    );
    assert!(rho("flight_path_angle_deg") > rho("lift_to_drag_scale"));
    let names: Vec<&str> = r.one_at_a_time.iter().map(|o| o.factor.as_str()).collect();
    assert_eq!(names, ["flight_path_angle", "lift_to_drag_scale"]);
    let mut only = sets.to_vec();
    only.push("dispersions.lift_to_drag_scale_distribution=none");
    let (_, alone) = aerocap::sensitivity::campaign(&scenario(&only), 200, 7).unwrap();
    assert_eq!(r.one_at_a_time[0].alone, alone);
    assert_eq!(r.one_at_a_time[1].all_but, alone);
    // report.md states the run's counts and one row per factor.
    let dir = tmpdir("sensitivity-report");
    aerocap::sensitivity::output::write(&dir, &s, &r).unwrap();
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(report.contains(&format!(
        "All dispersions: {} of 200 cases match the target",
        r.all.target_matches
    )));
    for f in &r.one_at_a_time {
        assert!(report.contains(&format!(
            "| {} | {:.2} % |",
            f.factor,
            100.0 * f.alone.target_match_rate
        )));
    }
    let _ = std::fs::remove_dir_all(&dir);
}
