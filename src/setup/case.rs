//! The per-case specs of a scenario: its entry state, vehicle and bank program.

use crate::engine::{BankProgram, CaseSpec, RunConfig};
use crate::frames::entry_state;
use crate::scenario::{Entry, Scenario, MODE_BANK_SCHEDULE, MODE_CONSTANT_BANK};
use std::sync::Arc;

/// The open-loop bank program of a scenario.
pub fn bank_program(s: &Scenario) -> BankProgram {
    match s.guidance.mode.as_str() {
        MODE_CONSTANT_BANK => BankProgram::Constant {
            bank_rad: s.guidance.constant_bank_deg.to_radians(),
        },
        MODE_BANK_SCHEDULE => BankProgram::Schedule {
            time_s: Arc::from(s.guidance.bank_schedule_time_s.clone()),
            bank_rad: s
                .guidance
                .bank_schedule_deg
                .iter()
                .map(|b| b.to_radians())
                .collect::<Vec<_>>()
                .into(),
        },
        _ => BankProgram::ClosedLoop,
    }
}

/// The case a scenario describes.
pub fn case_from_scenario(s: &Scenario, cfg: &RunConfig, record: bool) -> CaseSpec {
    case_from_entry(
        s,
        &s.entry,
        s.vehicle.nose_radius_m,
        bank_program(s),
        cfg,
        record,
    )
}

/// The case of scenario `s` entering at `entry` with nose radius `nose_radius_m` and flying
/// `bank` (a dispersed case: no copy of the scenario, whose schedule may be long).
pub fn case_from_entry(
    s: &Scenario,
    entry: &Entry,
    nose_radius_m: f64,
    bank: BankProgram,
    cfg: &RunConfig,
    record: bool,
) -> CaseSpec {
    let e = entry_state(&cfg.planet, entry);
    CaseSpec {
        r0_km: e.r_km.to_array(),
        v0_km_s: e.v_km_s.to_array(),
        ballistic_coefficient_kg_m2: s.vehicle.ballistic_coefficient_kg_m2,
        lift_to_drag: s.vehicle.lift_to_drag,
        density_scale: s.atmosphere.density_scale,
        nose_radius_m,
        bank,
        nominal_ballistic_coefficient_kg_m2: s.vehicle.ballistic_coefficient_kg_m2,
        nominal_lift_to_drag: s.vehicle.lift_to_drag,
        record,
        density_gm: None,
        density_profile_weight: 0.0,
        wind_scale: s.atmosphere.wind_scale,
        trajectory_sink: None,
        navigation: None,
        density_step: None,
    }
}
