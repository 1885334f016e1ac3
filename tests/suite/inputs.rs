//! Bad input: every case is rejected with the field, its value and the allowed range.

use aerocap::scenario::ScenarioError;
use aerocap::setup::parse_with_overrides;

fn err(user: Option<&str>, sets: &[&str]) -> ScenarioError {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    parse_with_overrides(user, &sets).expect_err("input must be rejected")
}

#[test]
fn validation_bad_inputs_are_named() {
    // (overrides, user file, expected field, text the message must contain)
    let table: &[(&[&str], Option<&str>, &str, &str)] = &[
        (
            &["entry.altitude_m=100"],
            None,
            "entry.altitude_m",
            "unknown key",
        ),
        (&["rocket.thrust_n=5"], None, "rocket", "unknown key"),
        (
            &["entry.altitude_km=\"high\""],
            None,
            "entry.altitude_km",
            "invalid type",
        ),
        (&["entry.altitude_km=nan"], None, "entry.altitude_km", "NaN"),
        (&["vehicle.mass_kg=-5"], None, "vehicle.mass_kg", "(0, inf)"),
        (
            &["vehicle.ballistic_coefficient_kg_m2=-1025"],
            None,
            "vehicle.ballistic_coefficient_kg_m2",
            "(0, inf)",
        ),
        (
            &["entry.flight_path_angle_deg=90"],
            None,
            "entry.flight_path_angle_deg",
            "(-90, 90)",
        ),
        (
            &["entry.flight_path_angle_deg=-95"],
            None,
            "entry.flight_path_angle_deg",
            "(-90, 90)",
        ),
        (
            &["entry.altitude_km=-1"],
            None,
            "entry.altitude_km",
            "above the surface",
        ),
        (
            &["entry.altitude_km=200"],
            None,
            "entry.altitude_km",
            "131.1",
        ),
        (&["sim.step_s=0"], None, "sim.step_s", "(0, 3000]"),
        (
            &["sim.step_s=5000"],
            None,
            "sim.step_s",
            "at most sim.max_time_s",
        ),
        (
            &["sim.lanes_per_group=9"],
            None,
            "sim.lanes_per_group",
            "the SIMD width of this build",
        ),
        (&["entry.heading_deg=inf"], None, "entry.heading_deg", "inf"),
        (
            &["entry.frame=sideways"],
            None,
            "entry.frame",
            "unknown variant",
        ),
        (
            &["entry.frame=relative"],
            None,
            "entry.relative_speed_km_s",
            "required",
        ),
        (
            &["entry.altitude_km"],
            None,
            "entry.altitude_km",
            "section.key=value",
        ),
        (
            &[],
            Some("[entry]\nspeed_km_s = 5.0\n"),
            "entry.speed_km_s",
            "unknown key",
        ),
        (&[], Some("[entry\naltitude_km = 5"), "", "not valid TOML"),
        (
            &["vehicle.lift_to_drag=-0.5"],
            None,
            "vehicle.lift_to_drag",
            "[0, 10]",
        ),
        (
            &["target.apoapsis_altitude_km=300"],
            None,
            "target.apoapsis_altitude_km",
            ">= target.periapsis_altitude_km",
        ),
        (
            &["atmosphere.density_scale=-1"],
            None,
            "atmosphere.density_scale",
            "[0, 100]",
        ),
        (
            &[
                "guidance.mode=bank-schedule",
                "guidance.bank_schedule_deg=[1.0, 2.0]",
            ],
            None,
            "guidance.bank_schedule_deg",
            "one bank per time",
        ),
        (
            &["sim.max_time_s=0"],
            None,
            "sim.max_time_s",
            "(0, 10000000] s",
        ),
        (
            &["entry.latitude_deg=90"],
            None,
            "entry.latitude_deg",
            "(-90, 90)",
        ),
        (&["sim.threads=-1"], None, "sim.threads", "invalid value"),
        (
            &[
                "guidance.mode=fnpag",
                "guidance.fnpag.predictor.floor_altitude_km=131.1",
            ],
            None,
            "guidance.fnpag.predictor.floor_altitude_km",
            "below atmosphere.interface_altitude_km",
        ),
        (
            &["guidance.predguid.predictor.floor_altitude_km=-1"],
            None,
            "guidance.predguid.predictor.floor_altitude_km",
            "[0, 10000]",
        ),
    ];
    for (sets, user, field, text) in table {
        let e = err(*user, sets);
        let msg = e.to_string();
        assert_eq!(
            e.field(),
            *field,
            "{sets:?} {user:?}: wrong field in `{msg}`"
        );
        assert!(msg.contains(text), "{sets:?}: `{msg}` lacks `{text}`");
        assert!(!msg.contains('\n'), "one line: `{msg}`");
    }
    assert!(table.len() >= 12);
}

#[test]
fn validation_range_errors_name_the_value() {
    let e = err(None, &["entry.flight_path_angle_deg=95"]);
    assert_eq!(
        e.to_string(),
        "entry.flight_path_angle_deg = 95: allowed range (-90, 90) deg"
    );
    let e = err(None, &["vehicle.mass_kg=-5"]);
    assert_eq!(
        e.to_string(),
        "vehicle.mass_kg = -5: allowed range (0, inf) kg"
    );
}

#[test]
fn validation_bad_dispersions_are_named() {
    for (set, field) in [
        (
            "dispersions.heading_sigma_deg=-1",
            "dispersions.heading_sigma_deg",
        ),
        (
            "dispersions.density_bias_half_width=1.5",
            "dispersions.density_bias_half_width",
        ),
        (
            "dispersions.entry_speed_distribution=gamma",
            "dispersions.entry_speed_distribution",
        ),
        (
            "dispersions.density_gm_correlation_length_km=0",
            "dispersions.density_gm_correlation_length_km",
        ),
    ] {
        let e = err(None, &[set]);
        assert_eq!(e.field(), field, "{set}: {e}");
    }
}

/// Keys whose range depends on another key: checked in the validator's cross-field checks.
const CROSS_CHECKED: &[&str] = &["entry.altitude_km", "sim.step_s"];

#[test]
fn validation_every_numeric_key_has_one_rule() {
    // The validator is data: every numeric key of the default scenario (outside the law
    // tables, which carry their own rules) has exactly one rule in SECTION_RULES, or is a
    // cross-field key; and no rule names a key the scenario does not have.
    use aerocap::scenario::validate::SECTION_RULES;
    let t: toml::Table = toml::Table::try_from(crate::common::scenario(&[])).unwrap();
    for (section, rules) in SECTION_RULES {
        let table = t[*section].as_table().unwrap();
        for r in rules.iter() {
            assert!(
                table.contains_key(r.key) || r.key.ends_with("speed_km_s"),
                "{section}.{}",
                r.key
            );
            let n = rules.iter().filter(|o| o.key == r.key).count();
            assert_eq!(n, 1, "{section}.{} has {n} rules", r.key);
        }
        for (k, v) in table {
            let numeric = match v {
                toml::Value::Float(_) | toml::Value::Integer(_) => true,
                toml::Value::Array(a) => a.first().is_some_and(|x| x.is_float() || x.is_integer()),
                _ => false,
            };
            let field = format!("{section}.{k}");
            if numeric && !CROSS_CHECKED.contains(&field.as_str()) {
                assert!(rules.iter().any(|r| r.key == k), "{field} has no rule");
            }
        }
    }
}

#[test]
fn validation_nan_is_rejected_in_every_float_key_whatever_the_mode() {
    // Each float key (and each float array) of every table, the law tables under
    // [guidance.<law>] included, set to NaN under the default PredGuid mode that reads few of
    // them: rejected, the message names the key.
    fn floats(prefix: &str, t: &toml::Table, out: &mut Vec<(String, &'static str)>) {
        for (k, v) in t {
            let field = if prefix.is_empty() {
                k.clone()
            } else {
                format!("{prefix}.{k}")
            };
            match v {
                toml::Value::Table(sub) => floats(&field, sub, out),
                toml::Value::Float(_) => out.push((field, "nan")),
                toml::Value::Array(a) if a.first().is_some_and(|x| x.is_float()) => {
                    out.push((field, "[nan]"))
                }
                _ => {}
            }
        }
    }
    let t: toml::Table = toml::Table::try_from(crate::common::scenario(&[])).unwrap();
    let mut keys = vec![];
    floats("", &t, &mut keys);
    for (field, value) in &keys {
        let e = aerocap::setup::parse_with_overrides(None, &[format!("{field}={value}")])
            .expect_err(field)
            .to_string();
        assert!(e.contains(field.as_str()), "{field}: {e}");
    }
    println!("{} float keys rejected as NaN", keys.len());
    assert!(keys.len() > 100, "{}", keys.len());
}
