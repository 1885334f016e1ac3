//! FNPAG's "auto" keys that need no flight (the plan bank sigma_d is searched by setup on
//! the nominal flight: `LAW.reserve`).

use super::params::reference;
use crate::guidance::derived::Derived;
use crate::guidance::similarity::{density_fit, horizon_s, predictor_steps, DeriveInputs};

pub fn derive(inp: &DeriveInputs) -> Derived {
    let (f, r) = (&inp.flown, &inp.reference);
    let mut d = Derived::new("fnpag");
    let ld = f.scenario.vehicle.lift_to_drag / r.scenario.vehicle.lift_to_drag;
    d.insert(
        "lateral_margin",
        reference::LATERAL_MARGIN * ld,
        format!(
            "the thesis's {} x {ld:.4}, the vehicle's L/D over the thesis vehicle's (lateral speed builds up in proportion to L/D)",
            reference::LATERAL_MARGIN
        ),
    );
    let band = f.scenario.target.apoapsis_tolerance_km / r.scenario.target.apoapsis_tolerance_km;
    d.insert(
        "miss_tolerance_km",
        reference::MISS_TOLERANCE_KM * band,
        format!(
            "{} km x {band:.4}, the target band over the thesis's 50 km",
            reference::MISS_TOLERANCE_KM
        ),
    );
    for (k, v, why) in density_fit(f, &inp.estimator) {
        d.insert(k, v, why);
    }
    for (k, v, why) in predictor_steps(inp, &reference::PREDICTOR) {
        d.insert(k, v, why);
    }
    let (h, why) = horizon_s(inp, reference::PREDICTOR_MAX_TIME_S);
    d.insert("predictor.max_time_s", h, why);
    d
}
