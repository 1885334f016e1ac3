//! Planets as data (issue 9, section 4): `planet.name` loads `data/planets/<name>.toml` over
//! the default, under the user's keys.

use crate::common::*;
use aerocap::engine::Outcome;
use aerocap::kernels::DensityModel;
use aerocap::scenario::parse_with_overrides;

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
/// heat flux W/cm^2, peak g).
fn reference_case(name: &str, text: &str, pinned: (f64, f64, f64)) {
    let s = parse_with_overrides(Some(text), &[]).unwrap();
    let out = run(&s, false).summary;
    println!(
        "{name}: {} at {:.1} km, {:.2} g, {:.1} W/cm^2, delta-V {:.1} m/s",
        out.outcome.as_str(),
        out.apoapsis_altitude_km.unwrap_or(f64::NAN),
        out.peak_g_load,
        out.peak_heat_flux_w_cm2,
        out.dv_total_m_s.unwrap_or(f64::NAN)
    );
    assert_eq!(out.outcome, Outcome::TargetMatch, "{name}");
    assert!(
        rel(out.apoapsis_altitude_km.unwrap(), pinned.0) < 1e-9,
        "{name}"
    );
    assert!(rel(out.peak_heat_flux_w_cm2, pinned.1) < 1e-9, "{name}");
    assert!(rel(out.peak_g_load, pinned.2) < 1e-9, "{name}");
}

#[test]
fn regression_venus_reference_case_captures_with_fnpag() {
    // The Venus reference scenario closed loop (FNPAG, 15 deg/s): pinned.
    reference_case(
        "Venus",
        VENUS,
        (2000.7062168942803, 214.7608145650031, 5.307016121553146),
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
        (499.88625838035387, 123.22830867398915, 2.0067405446003757),
    );
}
