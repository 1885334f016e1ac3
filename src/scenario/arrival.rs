//! Arrival from the hyperbola: `entry.v_infinity_km_s` as an alternative to the interface
//! speed. The inertial speed at the interface follows from the energy of the hyperbola
//! (vis-viva, V^2 = v_inf^2 + 2 mu / r at the interface radius); in the relative frame the
//! planet-relative speed is the one whose inertial velocity has that magnitude.
//!
//! Layers decide which key holds: a layer (the planet file, the user file, a `--set`, a
//! case-table cell) that sets `v_infinity_km_s` replaces the interface speeds of the layers
//! below it, and one that sets an interface speed replaces their `v_infinity_km_s`. Within
//! one layer both may stand only when they agree (a scenario written out and read back).

use super::{Entry, EntryFrame, PlanetCfg, ScenarioError};

/// The dotted keys an arrival speed can be given by.
pub const V_INFINITY_KEY: &str = "v_infinity_km_s";
const SPEED_KEYS: [&str; 2] = ["inertial_speed_km_s", "relative_speed_km_s"];

/// Relative agreement of an interface speed written beside `v_infinity_km_s` with the one it
/// gives (the round trip of a scenario through its TOML is exact to a few ulp).
pub const ARRIVAL_SPEED_AGREEMENT: f64 = 1e-12;

/// `entry` keys of one layer `layer` about to be merged over `below`: the speed keys of the
/// other kind are removed from `below` (see the module documentation).
pub fn replace_below(below: &mut toml::Table, layer: &toml::Table) {
    let (Some(toml::Value::Table(dst)), Some(toml::Value::Table(src))) =
        (below.get_mut("entry"), layer.get("entry"))
    else {
        return;
    };
    replace_keys(dst, src.keys().map(String::as_str));
}

/// As [`replace_below`], for the keys of the `entry` table `set` names.
pub fn replace_keys<'a>(entry: &mut toml::Table, set: impl Iterator<Item = &'a str>) {
    let set: Vec<&str> = set.collect();
    if set.contains(&V_INFINITY_KEY) {
        for k in SPEED_KEYS.iter().filter(|k| !set.contains(k)) {
            entry.remove(*k);
        }
    } else if set.iter().any(|k| SPEED_KEYS.contains(k)) {
        entry.remove(V_INFINITY_KEY);
    }
}

/// The interface speed of the frame flown from `v_infinity_km_s`, km/s.
pub fn interface_speed_km_s(e: &Entry, p: &PlanetCfg, v_infinity_km_s: f64) -> f64 {
    let r = p.radius_km + e.altitude_km;
    let inertial = (v_infinity_km_s * v_infinity_km_s + 2.0 * p.mu_km3_s2 / r).sqrt();
    match e.frame {
        EntryFrame::Inertial | EntryFrame::Thesis => inertial,
        EntryFrame::Relative => {
            // |s d + c| = V with c = omega r cos(lat) e_east and d the relative velocity's
            // direction: s = -(d.c) + sqrt((d.c)^2 - |c|^2 + V^2).
            let c = p.rotation_rate_rad_s * r * e.latitude_deg.to_radians().cos();
            let dc =
                c * e.flight_path_angle_deg.to_radians().cos() * e.heading_deg.to_radians().cos();
            -dc + (dc * dc - c * c + inertial * inertial).sqrt()
        }
    }
}

/// Fill the interface speed of the frame flown from `v_infinity_km_s` when it is set; an
/// interface speed beside it must agree.
pub fn resolve(e: &mut Entry, p: &PlanetCfg) -> Result<(), ScenarioError> {
    let Some(v_inf) = e.v_infinity_km_s else {
        return Ok(());
    };
    if !(v_inf.is_finite() && v_inf >= 0.0) {
        return Err(ScenarioError::range(
            "entry.v_infinity_km_s",
            v_inf,
            "[0, inf) km/s (the hyperbolic excess speed)",
        ));
    }
    let speed = interface_speed_km_s(e, p, v_inf);
    let (key, slot) = match e.frame {
        EntryFrame::Relative => ("entry.relative_speed_km_s", &mut e.relative_speed_km_s),
        _ => ("entry.inertial_speed_km_s", &mut e.inertial_speed_km_s),
    };
    match *slot {
        Some(given) if (given - speed).abs() > ARRIVAL_SPEED_AGREEMENT * speed => {
            Err(ScenarioError::Type {
                field: key.to_string(),
                message: format!(
                    "{given} beside entry.v_infinity_km_s = {v_inf}, which gives {speed} km/s at the interface: set one of them"
                ),
            })
        }
        _ => {
            *slot = Some(speed);
            Ok(())
        }
    }
}
