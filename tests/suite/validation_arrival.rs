//! Arrival from the hyperbola (issue 25, item 2): `entry.v_infinity_km_s` gives the
//! interface speed of the frame flown. Checked against the invariant it encodes, by an
//! independent formulation: the inertial state `frames::entry_state` builds (vectors, the
//! frame's own conversion) has the hyperbola's specific energy, v^2 / 2 - mu / r =
//! v_inf^2 / 2, to 1e-12 relative, in the inertial and relative frames, at latitudes and
//! headings where the planet's rotation matters. The thesis frame takes the vis-viva speed
//! as its `inertial_speed_km_s` (its eq. 3.2 then flies a relative speed whose state is not
//! exactly that inertial speed: the convention's own approximation, READING.md). Then the
//! layers: the later one decides.

use crate::common::*;
use aerocap::frames::entry_state;
use aerocap::scenario::ScenarioError;
use aerocap::setup::parse_with_overrides;

fn energy_check(sets: &[&str], v_inf: f64) {
    let v = format!("entry.v_infinity_km_s={v_inf}");
    let mut all: Vec<&str> = sets.to_vec();
    all.push(&v);
    let s = scenario(&all);
    let cfg = config(&s);
    let e = entry_state(&cfg.planet, &s.entry);
    let (r, vel) = (e.r_km.length(), e.v_km_s.length());
    let energy = 0.5 * vel * vel - cfg.planet.mu_km3_s2 / r;
    let want = 0.5 * v_inf * v_inf;
    assert!(
        (energy - want).abs() < 1e-12 * cfg.planet.mu_km3_s2 / r,
        "{sets:?}: energy {energy} km^2/s^2, hyperbola {want}"
    );
}

#[test]
fn validation_v_infinity_gives_the_hyperbola_energy_in_every_frame() {
    for frame in ["inertial", "relative"] {
        let f = format!("entry.frame={frame}");
        for v_inf in [0.0, 2.65, 6.0] {
            energy_check(&[&f], v_inf);
            // Off the equator, heading north-east: the rotation's share differs.
            energy_check(
                &[&f, "entry.latitude_deg=35", "entry.heading_deg=40"],
                v_inf,
            );
            energy_check(
                &[
                    &f,
                    "planet.name=earth",
                    "entry.altitude_km=120",
                    "entry.flight_path_angle_deg=-5.5",
                    "entry.latitude_deg=-20",
                    "entry.heading_deg=120",
                ],
                v_inf,
            );
        }
    }
    // Vis-viva by hand at Mars's interface (thesis Table 2.1: mu 42,828.28 km^3/s^2, R
    // 3,396.2 km, interface 131.1 km): 2.5 km/s -> sqrt(6.25 + 2 mu / 3,527.3) km/s.
    // The thesis frame (the default's) reads the same speed as its inertial speed.
    let s = scenario(&["entry.v_infinity_km_s=2.5"]);
    let want = (6.25f64 + 2.0 * s.planet.mu_km3_s2 / (s.planet.radius_km + 131.1)).sqrt();
    assert!(rel(s.entry.inertial_speed_km_s.unwrap(), want) < 1e-15);
}

#[test]
fn validation_v_infinity_and_interface_speed_the_later_layer_decides() {
    let file = "[entry]\nframe = \"inertial\"\ninertial_speed_km_s = 7.0\n";
    let sets = |a: &[&str]| a.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    // A --set of v_inf over a file's speed: v_inf holds.
    let s = parse_with_overrides(Some(file), &sets(&["entry.v_infinity_km_s=3.0"])).unwrap();
    assert_eq!(s.entry.v_infinity_km_s, Some(3.0));
    assert!((s.entry.inertial_speed_km_s.unwrap() - 7.0).abs() > 0.1);
    // A later --set of the speed replaces the v_inf before it.
    let s = parse_with_overrides(
        Some(file),
        &sets(&["entry.v_infinity_km_s=3.0", "entry.inertial_speed_km_s=6.5"]),
    )
    .unwrap();
    assert_eq!(s.entry.v_infinity_km_s, None);
    assert_eq!(s.entry.inertial_speed_km_s, Some(6.5));
    // Both in one layer and disagreeing: an error naming the speed key.
    let both = "[entry]\nframe = \"inertial\"\ninertial_speed_km_s = 7.0\nv_infinity_km_s = 3.0\n";
    match parse_with_overrides(Some(both), &[]) {
        Err(ScenarioError::Type { field, message }) => {
            assert_eq!(field, "entry.inertial_speed_km_s");
            assert!(message.contains("v_infinity_km_s = 3"), "{message}");
        }
        other => panic!("{other:?}"),
    }
    // A scenario written out (both keys, agreeing) reads back the same.
    let s = scenario(&["entry.v_infinity_km_s=2.5"]);
    let back = parse_with_overrides(Some(&s.to_toml()), &[]).unwrap();
    assert_eq!(back.entry, s.entry);
    // A negative excess speed is refused.
    assert!(parse_with_overrides(None, &sets(&["entry.v_infinity_km_s=-1"])).is_err());
}

/// Issue 25 (v-infinity "in `[dispersions]`"): with `dispersions.entry_speed_at =
/// "v-infinity"` the entry-speed widths are of the arrival. Each case's initial state (the
/// engine's vectors, in the inertial and the relative frame, off the equator) has a
/// hyperbolic energy whose v-infinity, sqrt(2 (v^2 / 2 - mu / r)), is the normal draw:
/// mean 2.65 km/s and sigma 0.1 km/s within 4 standard errors over 20,000 cases. Drawn at
/// the interface instead, the same sigma would spread v-infinity about V / v_inf = 2.4 times
/// wider at Mars, so the sigma check tells the two apart.
#[test]
fn validation_v_infinity_dispersion_draws_the_arrival() {
    use aerocap::campaign::draw_case;
    for frame in ["inertial", "relative"] {
        let s = scenario(&[
            &format!("entry.frame={frame}"),
            "entry.latitude_deg=25",
            "entry.heading_deg=30",
            "entry.v_infinity_km_s=2.65",
            "dispersions.entry_speed_at=v-infinity",
            "dispersions.entry_speed_distribution=normal",
            "dispersions.entry_speed_sigma_km_s=0.1",
        ]);
        let cfg = config(&s);
        let n = 20_000u64;
        let mu = cfg.planet.mu_km3_s2;
        let v_inf: Vec<f64> = (0..n)
            .map(|id| {
                let c = draw_case(&s, &cfg, 7, n, id, false).0;
                let r = glam::DVec3::from_array(c.r0_km).length();
                let v = glam::DVec3::from_array(c.v0_km_s).length();
                (2.0 * (0.5 * v * v - mu / r)).sqrt()
            })
            .collect();
        let m = v_inf.iter().sum::<f64>() / n as f64;
        let sd = (v_inf.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n as f64 - 1.0)).sqrt();
        let (se_mean, se_sd) = (
            0.1 / (n as f64).sqrt(),
            0.1 / (2.0 * (n as f64 - 1.0)).sqrt(),
        );
        println!("{frame}: v_inf mean {m:.5} km/s, sd {sd:.5} km/s");
        assert!((m - 2.65).abs() < 4.0 * se_mean, "{frame}: mean {m}");
        assert!((sd - 0.1).abs() < 4.0 * se_sd, "{frame}: sd {sd}");
    }
    // Without entry.v_infinity_km_s there is no arrival to disperse: an error naming the key.
    let e = parse_with_overrides(None, &["dispersions.entry_speed_at=v-infinity".to_string()])
        .unwrap_err();
    assert_eq!(e.field(), "dispersions.entry_speed_at", "{e}");
}
