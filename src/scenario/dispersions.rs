//! The physical range of every dispersed input, and the check that a distribution does not
//! put impossible values there. A draw outside the range is redrawn (the distribution is
//! truncated to the range by construction); validation rejects a distribution for which that
//! truncation would remove more than `MAX_TRUNCATED_FRACTION` of the draws, naming the key,
//! so that what is flown is still the distribution the user wrote.

use super::{DistributionKind, Scenario, ScenarioError, SpeedDispersedAt};

/// At most this fraction of a normal distribution may lie outside the physical range (a
/// sigma at most 1 / 2.326 of the distance from the nominal value to the nearest bound).
pub const MAX_TRUNCATED_FRACTION: f64 = 0.01;
/// The standard-normal quantile of 1 - MAX_TRUNCATED_FRACTION (one-sided).
const Z_MAX_TRUNCATED: f64 = 2.326_347_874;

/// Where a parameter's drawn value x (the draw added to the nominal, or the factor 1 + x)
/// may lie: open bounds on the dispersed quantity, and the nominal value it is drawn around.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhysicalRange {
    pub nominal: f64,
    pub lo: f64,
    pub hi: f64,
    /// What the bounds mean, for messages.
    pub what: &'static str,
}

impl PhysicalRange {
    /// The additive draw x is allowed when nominal + x lies strictly inside (lo, hi).
    pub fn allows(&self, x: f64) -> bool {
        let v = self.nominal + x;
        v > self.lo && v < self.hi
    }
}

/// Per parameter, in `DispersionsCfg::parameters` order.
pub fn physical_ranges(s: &Scenario) -> [PhysicalRange; 8] {
    let e = &s.entry;
    let speed = s.entry.speed_km_s();
    let ld = s.vehicle.lift_to_drag;
    let inf = f64::INFINITY;
    let r = |nominal, lo, hi, what| PhysicalRange {
        nominal,
        lo,
        hi,
        what,
    };
    [
        match (s.dispersions.entry_speed_at, e.v_infinity_km_s) {
            (SpeedDispersedAt::VInfinity, Some(v_inf)) => {
                r(v_inf, 0.0, 100.0, "v-infinity in (0, 100) km/s")
            }
            _ => r(speed, 0.0, 100.0, "the entry speed in (0, 100) km/s"),
        },
        // An entry descends: a climbing state at the interface is no aerocapture.
        r(
            e.flight_path_angle_deg,
            -90.0,
            0.0,
            "the entry descending, the flight-path angle in (-90, 0) deg",
        ),
        r(e.heading_deg, -inf, inf, "a finite heading"),
        r(e.latitude_deg, -90.0, 90.0, "the latitude in (-90, 90) deg"),
        r(1.0, 0.0, inf, "the density factor 1 + draw above 0"),
        // The vehicle's L/D stays in the scenario's [0, 10] (an open upper bound just above).
        r(
            1.0,
            0.0,
            if ld > 0.0 { 10.0 / ld + 1e-12 } else { inf },
            "the L/D factor 1 + draw above 0 (and L/D <= 10)",
        ),
        r(
            1.0,
            0.0,
            inf,
            "the ballistic-coefficient factor 1 + draw above 0",
        ),
        r(
            s.vehicle.nose_radius_m,
            0.0,
            inf,
            "the nose radius above 0 m",
        ),
    ]
}

/// Reject a distribution that would put more than the allowed fraction of its draws outside
/// the physical range.
pub fn check_physical(s: &Scenario) -> Result<(), ScenarioError> {
    let d = &s.dispersions;
    if d.entry_speed_at == SpeedDispersedAt::VInfinity && s.entry.v_infinity_km_s.is_none() {
        return Err(ScenarioError::range(
            "dispersions.entry_speed_at",
            "\"v-infinity\"",
            "\"interface\" unless entry.v_infinity_km_s gives the arrival (the widths are of it)",
        ));
    }
    for ((name, unit, dist), range) in d.parameters().into_iter().zip(physical_ranges(s)) {
        let room = (range.nominal - range.lo).min(range.hi - range.nominal);
        let field = |k: &str| format!("dispersions.{name}_{k}{unit}");
        unused_width(&field, dist.kind, dist.sigma, dist.half_width)?;
        if room <= 0.0 {
            // The nominal itself is outside (a climbing entry): nothing to disperse around;
            // `check_nominal` refuses such a campaign.
            continue;
        }
        match dist.kind {
            DistributionKind::None => {}
            DistributionKind::Uniform => {
                if dist.half_width >= room {
                    return Err(ScenarioError::range(
                        &field("half_width"),
                        dist.half_width,
                        &format!("[0, {room}) (the whole interval must keep {})", range.what),
                    ));
                }
            }
            DistributionKind::Normal | DistributionKind::TruncatedNormal => {
                let k = if dist.kind == DistributionKind::TruncatedNormal {
                    d.truncation_sigmas
                } else {
                    f64::INFINITY
                };
                // Every draw inside when the truncation already keeps it there.
                let inside = dist.sigma * k < room;
                let max_sigma = room / Z_MAX_TRUNCATED;
                if !inside && dist.sigma > max_sigma {
                    return Err(ScenarioError::range(
                        &field("sigma"),
                        dist.sigma,
                        &format!(
                            "[0, {max_sigma:.6}] (draws keep {}: they are redrawn there, and at most {} % of them may need it)",
                            range.what,
                            100.0 * MAX_TRUNCATED_FRACTION
                        ),
                    ));
                }
            }
        }
    }
    Ok(())
}

/// A width the chosen distribution does not use would be silently ignored: refuse it
/// ("none" is the off switch and keeps whatever widths are written).
fn unused_width(
    field: &dyn Fn(&str) -> String,
    kind: DistributionKind,
    sigma: f64,
    half_width: f64,
) -> Result<(), ScenarioError> {
    let (unused, value, uses) = match kind {
        DistributionKind::Uniform if sigma != 0.0 => ("sigma", sigma, "uniform (its half_width)"),
        DistributionKind::Normal | DistributionKind::TruncatedNormal if half_width != 0.0 => {
            ("half_width", half_width, "normal (its sigma)")
        }
        _ => return Ok(()),
    };
    let f = field(unused);
    let dist_key = f
        .split(&format!("_{unused}"))
        .next()
        .unwrap_or(&f)
        .to_string()
        + "_distribution";
    Err(ScenarioError::range(
        &f,
        value,
        &format!("0 while {dist_key} is {uses}; set the distribution that uses it"),
    ))
}

/// The density factor's Gauss-Markov sigma: at most `MAX_TRUNCATED_FRACTION` of the path may
/// have its factor 1 + delta floored at 0.
pub const MAX_GM_SIGMA: f64 = 1.0 / Z_MAX_TRUNCATED;

/// Largest sigma of a factor 1 + x, x ~ N(0, sigma), redrawn below 0 (the same 1 % rule).
pub const MAX_FACTOR_SIGMA: f64 = 1.0 / Z_MAX_TRUNCATED;

/// Largest sigma of a weight w ~ N(0, sigma) redrawn outside [-1, 1]: 1 % of the draws, two
/// sided (1 / 2.5758, the 99.5 % quantile).
pub const MAX_PROFILE_SIGMA: f64 = 1.0 / 2.575_829_3;

/// A Monte Carlo needs every dispersed parameter's nominal value inside its physical range.
pub fn check_nominal(s: &Scenario) -> Result<(), ScenarioError> {
    let fields = [
        "entry speed",
        "entry.flight_path_angle_deg",
        "entry.heading_deg",
        "entry.latitude_deg",
        "atmosphere.density_scale",
        "vehicle.lift_to_drag",
        "vehicle.ballistic_coefficient_kg_m2",
        "vehicle.nose_radius_m",
    ];
    for (((_, _, dist), range), field) in s
        .dispersions
        .parameters()
        .into_iter()
        .zip(physical_ranges(s))
        .zip(fields)
    {
        if dist.kind != DistributionKind::None && !range.allows(0.0) {
            return Err(ScenarioError::range(
                field,
                range.nominal,
                &format!("{} to disperse it", range.what),
            ));
        }
    }
    Ok(())
}
