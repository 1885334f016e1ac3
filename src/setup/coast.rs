//! How finely the predictors coast to apoapsis. A prediction's apoapsis comes from a zonal
//! coast of [`PREDICTOR_COAST_STEPS`] RK4 steps over the half orbit: metres off near a Mars
//! target, but its error grows with the orbit, and on the outer planets' 500,000 km
//! apoapses it reached 3,000-4,000 km (every Uranus and Neptune prediction high by that
//! much: the laws steered the truth that far above their aim). The rule: the fewest steps,
//! doubling from [`PREDICTOR_COAST_STEPS`], whose coast of a test exit state on the target
//! orbit lands within [`COAST_BAND_FRACTION`] of the target band of a reference coast of
//! [`REFERENCE_COAST_STEPS`].

use crate::engine::RunConfig;
use crate::scenario::{CoastKind, Scenario};
use aerocap_kernels::coast::{to_apoapsis, PREDICTOR_COAST_STEPS};
use aerocap_kernels::{DensityModel, F64v, V3};

/// The predictors' coast error allowed, as a fraction of the target band.
pub const COAST_BAND_FRACTION: f64 = 0.02;
/// The reference coast's steps (four times the results' `COAST_STEPS`).
pub const REFERENCE_COAST_STEPS: usize = 256;
/// The most steps the rule gives.
pub const MAX_PREDICTOR_COAST_STEPS: usize = 128;

/// The test exit state: at the interface radius, climbing, on the orbit from a periapsis at
/// the surface to the target apoapsis (an aerocapture exit orbit dips below the surface:
/// the thesis's reaches -163 km), in the equator (where the zonal field bends it most).
pub(crate) fn exit_state(s: &Scenario, cfg: &RunConfig) -> Option<(V3, V3)> {
    let mu = cfg.planet.mu_km3_s2;
    let rp = cfg.planet.radius_km;
    let ra = rp + s.target.apoapsis_altitude_km;
    let ri = rp + cfg.atmosphere.interface_altitude_km();
    let a = 0.5 * (rp + ra);
    let h = (2.0 * mu * rp * ra / (rp + ra)).sqrt();
    let v2 = mu * (2.0 / ri - 1.0 / a);
    let vt = h / ri;
    let vr2 = v2 - vt * vt;
    if vr2.is_nan() || vr2 <= 0.0 {
        return None;
    }
    Some((V3::splat([ri, 0.0, 0.0]), V3::splat([vr2.sqrt(), vt, 0.0])))
}

fn apoapsis_km(cfg: &RunConfig, r: V3, v: V3, steps: usize) -> f64 {
    let apo = to_apoapsis(&cfg.planet, r, v, steps);
    let x: F64v = apo.radius_km;
    x.to_array()[0]
}

/// The predictors' coast steps for scenario `s` (see the module doc).
pub fn predictor_steps(s: &Scenario, cfg: &RunConfig) -> usize {
    if s.sim.coast != CoastKind::Zonal {
        return PREDICTOR_COAST_STEPS;
    }
    let Some((r, v)) = exit_state(s, cfg) else {
        return PREDICTOR_COAST_STEPS;
    };
    let reference = apoapsis_km(cfg, r, v, REFERENCE_COAST_STEPS);
    let tol = COAST_BAND_FRACTION * s.target.apoapsis_tolerance_km;
    let mut steps = PREDICTOR_COAST_STEPS;
    while steps < MAX_PREDICTOR_COAST_STEPS
        && (apoapsis_km(cfg, r, v, steps) - reference).abs() > tol
    {
        steps *= 2;
    }
    steps
}
