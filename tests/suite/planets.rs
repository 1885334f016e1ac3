//! Planets as data (issue 9, section 4): `planet.name` loads `data/planets/<name>.toml` over
//! the default, under the user's keys.

use crate::common::*;
use aerocap::engine::Outcome;
use aerocap::kernels::DensityModel;
use aerocap::setup::parse_with_overrides;

const VENUS: &str = include_str!("../../data/scenarios/venus_reference.toml");
const EARTH: &str = include_str!("../../data/scenarios/earth_reference.toml");

#[test]
fn regression_mars_file_is_the_default() {
    // data/planets/mars.toml and the embedded default carry the same Mars: loading it by name
    // changes nothing.
    let by_name = scenario(&["planet.name=mars"]);
    assert_eq!(by_name, scenario(&[]));
}

#[test]
fn cli_unknown_planet_is_rejected_with_the_list() {
    let e = parse_with_overrides(None, &["planet.name=pluto".to_string()]).unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("planet.name") && msg.contains("pluto") && msg.contains("\"venus\""),
        "{msg}"
    );
}

#[test]
fn regression_planet_keys_override_the_planet_file() {
    let s = scenario(&["planet.name=venus", "planet.radius_km=6052.0"]);
    assert_eq!(s.planet.radius_km, 6052.0);
    assert_eq!(s.planet.mu_km3_s2, 324858.592); // MGNP180U, from the file
    assert_eq!(s.atmosphere.interface_altitude_km, 150.0);
}

#[test]
fn validation_venus_atmosphere_is_the_venus_gram_table() {
    // Table nodes are Venus-GRAM's mean values (data/atmosphere/venus_gram_mean.csv); between
    // nodes the density is log-linear: at 101 km the geometric mean of 100 and 102 km.
    let s = parse_with_overrides(Some(VENUS), &[]).unwrap();
    let cfg = config(&s);
    let rho = |h: f64| cfg.atmosphere.density_scalar_kg_m3(h);
    assert!(rel(rho(100.0), 7.972e-5) < 1e-12);
    assert!(rel(rho(120.0), 2.481e-7) < 1e-12);
    assert!(rel(rho(101.0), (7.972e-5f64 * 4.775e-5).sqrt()) < 1e-12);
}

/// Fly a reference scenario closed loop and check it against its pinned (apoapsis km, peak
/// heat flux W/cm^2, peak g). Re-pinned (issue 21) with the derived guidance constants (the
/// setup layer: plan banks from stress cases, two scan steps back from their edge; the
/// predictive lateral logic), the aim at each corridor's centre, and Uranus's new entry at
/// 28 km/s; again with the predictor's actuator step scaled by V / H; again with the density
/// factor's filter gain from its Kalman rule (1 without navigation noise: where the factor
/// changes along the nominal pass, on an envelope's gradient or the oblate altitude, the
/// estimate follows it without the 10 s lag of the former 0.1); again with the tabulated
/// density as vector arithmetic (changes at rounding level, within 1e-14: Neptune's apoapsis
/// moved 1.7 m, Uranus's 50 km, inside its FNPAG corrector's 400 km miss tolerance; the
/// other references' pins held); again when FNPAG stopped re-solving at 1 Hz a search left
/// bracketed against a no-exit cliff (its phase-2 corrections late in the pass: Neptune's
/// apoapsis moved 62 km, Uranus's 80 km, inside the corrector's 400 km miss tolerance; peak
/// heat flux and g unchanged, the other references' pins held); again when the adaptive
/// predictor began to fly a rate-limited slew exactly (FNPAG's five: apoapses moved 0.45 km
/// at Earth, 1.0 km at Venus, 1.9 km at Titan, 26 km at Uranus and 108 km at Neptune, each
/// inside its corrector's miss tolerance (about 1.5, 2, 5, 440 and 400 km); peak heat flux and
/// g within 3e-6 relative); again with the predictors' coast at first order where the
/// target band allows (`setup::coast`: Venus, Earth and Titan): apoapses moved 0.10 km at
/// Earth, 0.38 km at Venus, 2 m at Titan, inside the miss tolerances; peak heat flux and g
/// within 3e-6 relative; again with the Encke coast (8 steps) where first order does not
/// fit the band (Uranus and Neptune, 64 and 32 RK4 steps before): Uranus's apoapsis moved
/// 61 km, Neptune's 76 km, inside their 400-440 km miss tolerances; heat flux and g within
/// 3e-6 relative; again when setup's stress flights began to combine each density step with
/// each delivery and vehicle stress and its scan to pass over stripes (FNPAG's derived
/// sigma_d: Venus 95 -> 125 deg, Uranus 90 -> 105 deg; the other references' pins held):
/// Venus 2,000.3 -> 1,999.0 km, 205.7 -> 202.4 W/cm^2, 5.27 -> 4.59 g; Uranus 499,832 ->
/// 500,074 km, 786.9 -> 773.1 W/cm^2, 5.96 -> 5.42 g.
fn reference_case(name: &str, text: &str, pinned: (f64, f64, f64)) {
    let s = parse_with_overrides(Some(text), &[]).unwrap();
    let out = run(&s, false).summary;
    println!(
        "{name}: {} at {:?} km, {:?} W/cm^2, {:?} g, delta-V {:.1} m/s",
        out.outcome.as_str(),
        out.apoapsis_altitude_km.unwrap_or(f64::NAN),
        out.peak_heat_flux_w_cm2,
        out.peak_g_load,
        out.dv_total_m_s.unwrap_or(f64::NAN)
    );
    assert_eq!(out.outcome, Outcome::TargetMatch, "{name}");
    assert!(
        rel(out.apoapsis_altitude_km.unwrap(), pinned.0) < 1e-9,
        "{name}: {:?}",
        out.apoapsis_altitude_km
    );
    assert!(
        rel(out.peak_heat_flux_w_cm2, pinned.1) < 1e-9,
        "{name}: {}",
        out.peak_heat_flux_w_cm2
    );
    assert!(
        rel(out.peak_g_load, pinned.2) < 1e-9,
        "{name}: {}",
        out.peak_g_load
    );
}

#[test]
fn regression_venus_reference_case_captures_with_fnpag() {
    // The Venus reference scenario closed loop (FNPAG, 15 deg/s): pinned.
    reference_case(
        "Venus",
        VENUS,
        (1999.045843754595, 202.41449513791218, 4.586891419742066),
    );
}

#[test]
fn validation_earth_atmosphere_and_zonals() {
    // Earth-GRAM mean nodes, and WGS-84 / EGM96 / Vallado constants from data/planets/earth.toml.
    let s = parse_with_overrides(Some(EARTH), &[]).unwrap();
    let cfg = config(&s);
    assert!(rel(cfg.atmosphere.density_scalar_kg_m3(80.0), 1.9203e-5) < 1e-12);
    assert!(rel(cfg.atmosphere.density_scalar_kg_m3(100.0), 6.0943e-7) < 1e-12);
    assert_eq!(
        (cfg.planet.j2, cfg.planet.j3, cfg.planet.j4),
        (1.08262668e-3, -2.5327e-6, -1.6196e-6)
    );
}

#[test]
fn regression_earth_reference_case_captures_with_fnpag() {
    reference_case(
        "Earth",
        EARTH,
        (499.3914631370608, 115.12113739257221, 1.7064722113566289),
    );
}

const TITAN: &str = include_str!("../../data/scenarios/titan_reference.toml");
const URANUS: &str = include_str!("../../data/scenarios/uranus_reference.toml");
const NEPTUNE: &str = include_str!("../../data/scenarios/neptune_reference.toml");

#[test]
fn regression_titan_reference_case_captures_with_fnpag() {
    reference_case(
        "Titan",
        TITAN,
        (1701.8359191371192, 33.42595833503354, 2.31583588390268),
    );
}

#[test]
fn regression_uranus_reference_case_captures_with_fnpag() {
    reference_case(
        "Uranus",
        URANUS,
        (500073.98278583516, 773.0634105025398, 5.422211098407199),
    );
}

#[test]
fn regression_neptune_reference_case_captures_with_fnpag() {
    reference_case(
        "Neptune",
        NEPTUNE,
        (430104.1731461258, 1343.0238313197347, 7.516389270505594),
    );
}

#[test]
fn validation_titan_envelope_is_yelle_min_max() {
    // Nodes of data/atmosphere/titan_gram_envelope.csv (Titan-GRAM Fminmax 0 / -1 / +1): the
    // profile factor at w = +-1 is high / mean and low / mean there, w = 0.5 their square
    // root, and between nodes everything is log-linear.
    let s = parse_with_overrides(Some(TITAN), &[]).unwrap();
    let cfg = config(&s);
    let a = &cfg.atmosphere;
    assert!(a.has_envelope());
    assert!(rel(a.density_scalar_kg_m3(500.0), 2.642e-6) < 1e-12);
    assert!(rel(a.profile_factor(500.0, 1.0), 4.119e-6 / 2.642e-6) < 1e-12);
    assert!(rel(a.profile_factor(500.0, -1.0), 1.546e-6 / 2.642e-6) < 1e-12);
    assert!(
        rel(
            a.profile_factor(500.0, 0.5),
            (4.119e-6f64 / 2.642e-6).sqrt()
        ) < 1e-12
    );
    assert_eq!(a.profile_factor(500.0, 0.0), 1.0);
    let high_510 = (4.119e-6f64 * 2.739e-6).sqrt();
    let mean_510 = (2.642e-6f64 * 1.710e-6).sqrt();
    assert!(rel(a.profile_factor(510.0, 1.0), high_510 / mean_510) < 1e-12);
}

/// The Titan table with its high (or low) column as the mean: the profile an envelope weight
/// of +1 (-1) should fly.
fn titan_with_profile_as_mean(high: bool) -> (ScratchDir, std::path::PathBuf) {
    let text = include_str!("../../data/atmosphere/titan_gram_envelope.csv");
    let col = if high { 3 } else { 2 };
    let mut out = String::from("altitude_km,density_kg_m3\n");
    for line in text.lines().filter(|l| !l.starts_with('#')).skip(1) {
        let c: Vec<&str> = line.split(',').collect();
        out.push_str(&format!("{},{}\n", c[0], c[col]));
    }
    let dir = ScratchDir::new(if high { "titan-high" } else { "titan-low" });
    let p = dir.0.join("table.csv");
    std::fs::write(&p, out).unwrap();
    (dir, p)
}

#[test]
fn validation_profile_weight_flies_the_envelope_profile() {
    // A case with weight +1 (-1) against the same case flown on a table whose mean column is
    // the high (low) profile: independent construction of the same atmosphere. The engine
    // holds the factor over each 0.5 s step (at the step's start altitude), so agreement is
    // to the step's altitude change, not to the bit: apoapsis within 0.1 %, exit within 1 s.
    // Entry angles chosen for apoapses of 1,000-3,000 km on each profile.
    for (w, high, fpa) in [(1.0, true, -37.6), (-1.0, false, -38.1)] {
        let base = parse_with_overrides(
            Some(TITAN),
            &[
                "guidance.mode=constant-bank".into(),
                "guidance.constant_bank_deg=0".into(),
                format!("entry.flight_path_angle_deg={fpa}"),
            ],
        )
        .unwrap();
        let cfg = config(&base);
        let mut case = aerocap::simulate::case_from_scenario(&base, &cfg, false);
        case.density_profile_weight = w;
        let by_weight = aerocap::engine::run_batch(&cfg, &[case]).remove(0).summary;
        let mut s2 = base.clone();
        let (_dir, table) = titan_with_profile_as_mean(high);
        s2.atmosphere.table_file = table.display().to_string();
        // That table has no envelope to disperse (the Titan reference's profile sigma).
        s2.dispersions.density_profile_sigma = 0.0;
        let direct = run(&s2, false).summary;
        let (a, b) = (
            by_weight.apoapsis_altitude_km.unwrap(),
            direct.apoapsis_altitude_km.unwrap(),
        );
        let (ta, tb) = (by_weight.exit_time_s.unwrap(), direct.exit_time_s.unwrap());
        println!("w = {w}: apoapsis {a:.3} vs {b:.3} km, exit {ta:.2} vs {tb:.2} s");
        assert!(rel(a, b) < 1e-3, "w = {w}: {a} vs {b}");
        assert!((ta - tb).abs() < 1.0, "w = {w}: {ta} vs {tb}");
    }
}

#[test]
fn validation_profile_weights_are_normal_within_the_envelope() {
    // 4,000 draws of sigma = 1/3: all in [-1, 1], sample standard deviation within 5 % of
    // sigma (its sampling error is 1.1 %; the truncation at 3 sigma removes 0.27 % of the
    // mass and 1.4 % of the variance), mean within 4 standard errors of 0.
    let s = parse_with_overrides(
        Some(TITAN),
        &[
            "dispersions.density_profile_sigma=0.3333333333".into(),
            // The draws only: no closed-loop law to set up (FNPAG's derivation at Titan
            // took a minute of CI).
            "guidance.mode=constant-bank".into(),
        ],
    )
    .unwrap();
    let cfg = config(&s);
    let w: Vec<f64> = (0..4000)
        .map(|i| {
            aerocap::campaign::draw_case(&s, &cfg, 7, 4000, i, false)
                .1
                .density_profile_weight
        })
        .collect();
    assert!(w.iter().all(|x| x.abs() <= 1.0));
    let n = w.len() as f64;
    let mean = w.iter().sum::<f64>() / n;
    let sd = (w.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    println!("profile weights: mean {mean:.4}, sd {sd:.4}");
    assert!(mean.abs() < 4.0 * (1.0 / 3.0) / n.sqrt(), "{mean}");
    assert!(rel(sd, 1.0 / 3.0) < 0.05, "{sd}");
}

#[test]
fn cli_profile_dispersion_without_an_envelope_is_rejected() {
    // Mars's COSPAR model has no envelope: the run config names the key and says why.
    let s = scenario(&["dispersions.density_profile_sigma=0.2"]);
    let e = aerocap::setup::run_config(&s).unwrap_err().to_string();
    assert!(
        e.contains("dispersions.density_profile_sigma") && e.contains("density_low_kg_m3"),
        "{e}"
    );
    let e = parse_with_overrides(None, &["dispersions.density_profile_sigma=0.5".into()])
        .unwrap_err()
        .to_string();
    assert!(e.contains("dispersions.density_profile_sigma"), "{e}");
}

/// The theoretical corridor of a reference scenario at its entry speed (pinned), with the
/// bisection checked by flying both sides of each edge (0.01 deg away).
fn corridor_case(text: &str, speed: f64, bracket: (f64, f64), pinned: (f64, f64)) {
    let s = parse_with_overrides(Some(text), &[]).unwrap();
    let c = aerocap::corridor::bands::theoretical(&s, &[speed], bracket.0, bracket.1, 1e-4)
        .unwrap()
        .remove(0);
    let (up, down) = (c.fpa_undershoot_deg.unwrap(), c.fpa_overshoot_deg.unwrap());
    println!(
        "{speed} km/s: corridor {up:.4} .. {down:.4} deg, width {:.4}",
        down - up
    );
    assert!(
        (up - pinned.0).abs() < 1e-3 && (down - pinned.1).abs() < 1e-3,
        "{up} {down}"
    );
    let target = s.target.apoapsis_altitude_km;
    for (edge, bank) in [(up, 0.0), (down, 180.0)] {
        let fly = |fpa: f64| {
            let mut c = s.clone();
            c.guidance.mode = "constant-bank".into();
            c.guidance.constant_bank_deg = bank;
            c.entry.flight_path_angle_deg = fpa;
            run(&c, false).summary.apoapsis_altitude_km
        };
        // Steeper: below the target or trapped / crashed; shallower: above it or hyperbolic.
        assert!(fly(edge - 0.01).is_none_or(|a| a < target), "bank {bank}");
        assert!(fly(edge + 0.01).is_none_or(|a| a > target), "bank {bank}");
    }
}

#[test]
fn validation_titan_corridor_edges_bracket_the_target() {
    // Full lift down below -34.4 deg stays in Titan's extended atmosphere (time_limit): the
    // steep side of the overshoot edge, not a hyperbolic exit.
    corridor_case(TITAN, 6.5, (-45.0, -30.0), (-37.847, -34.369));
}

#[test]
fn validation_uranus_and_neptune_corridor_edges_bracket_the_target() {
    corridor_case(URANUS, 22.0, (-14.0, -9.0), (-10.817, -10.512));
    corridor_case(NEPTUNE, 29.0, (-16.0, -9.0), (-13.892, -11.603));
}

#[test]
fn regression_fnpag_matches_across_the_titan_corridor() {
    // Every 0.25 deg entry angle inside Titan's theoretical corridor (-37.847 .. -34.369 deg,
    // validation_titan_corridor_edges_bracket_the_target), flown closed loop by FNPAG with the
    // reference scenario's sigma_d referred to its L/D, matches the target.
    let s = parse_with_overrides(Some(TITAN), &[]).unwrap();
    let cfg = config(&s);
    let fpas: Vec<f64> = (0..14).map(|i| -37.75 + 0.25 * i as f64).collect();
    let cases: Vec<_> = fpas
        .iter()
        .map(|&g| {
            let mut c = s.clone();
            c.entry.flight_path_angle_deg = g;
            aerocap::simulate::case_from_scenario(&c, &cfg, false)
        })
        .collect();
    let out = aerocap::engine::run_batch(&cfg, &cases);
    for (g, o) in fpas.iter().zip(&out) {
        assert_eq!(
            o.summary.outcome,
            Outcome::TargetMatch,
            "{g} deg: {:?}",
            o.summary.apoapsis_altitude_km
        );
    }
}

/// Issue 24 ("Planets carry their entry"): `planet.name=X` alone flies X's default arrival,
/// not the Mars entry below X's interface. The planet file's entry is its reference
/// mission's (kept equal here), starts at X's interface, lies inside the default vehicle's
/// theoretical corridor as the feasibility bisection computes it (full lift up reaching the
/// target at the steep edge, full lift down at the shallow one: none in the bracket means
/// the shallow edge is shallower than -0.5 deg), aims at an orbit above the interface, and
/// the default law flies it to a captured orbit.
#[test]
fn validation_planet_name_alone_flies_the_planets_arrival() {
    use aerocap::corridor::feasibility::{feasibility, FeasibilityAxes, Speeds};
    let references = [
        ("venus", VENUS),
        ("earth", EARTH),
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
    ];
    for (name, reference) in references {
        let s = scenario(&[&format!("planet.name={name}")]);
        let r = parse_with_overrides(Some(reference), &[]).unwrap();
        assert_eq!(s.entry, r.entry, "{name}: the reference mission's entry");
        assert_eq!(s.target, r.target, "{name}: the reference mission's orbit");
        let interface_km = s.atmosphere.interface_altitude_km;
        assert_eq!(s.entry.altitude_km, interface_km, "{name}");
        assert!(s.target.periapsis_altitude_km > interface_km, "{name}");
        let v = s.entry.inertial_speed_km_s.unwrap();
        let axes = FeasibilityAxes::new(
            &s,
            Speeds::Interface(vec![v]),
            vec![s.vehicle.lift_to_drag],
            vec![s.vehicle.ballistic_coefficient_kg_m2],
        );
        let c = &feasibility(&s, &axes, (-89.0, -0.5), 0.01).unwrap()[0].corridor;
        let fpa = s.entry.flight_path_angle_deg;
        let steep = c.fpa_undershoot_deg.expect("a steep edge in the bracket");
        assert!(
            fpa > steep,
            "{name}: {fpa} deg steeper than the corridor's {steep}"
        );
        if let Some(shallow) = c.fpa_overshoot_deg {
            assert!(fpa < shallow, "{name}: {fpa} deg shallower than {shallow}");
        }
        let out = run(&s, false).summary;
        assert!(out.captured, "{name}: {:?}", out.outcome);
        assert!(out.apoapsis_altitude_km.unwrap() > interface_km, "{name}");
    }
}
