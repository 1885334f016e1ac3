//! One case of a batch: its inertial entry state, vehicle and bank program.

use std::sync::Arc;

/// Open-loop bank program. Bank is held constant over each integration step.
#[derive(Debug, Clone, PartialEq)]
pub enum BankProgram {
    Constant { bank_rad: f64 },
    /// Piecewise-constant: `bank_rad[i]` from `time_s[i]` until `time_s[i + 1]`.
    Schedule { time_s: Arc<[f64]>, bank_rad: Arc<[f64]> },
}

impl BankProgram {
    /// Bank in force at time `t_s` after entry.
    pub fn bank_at_rad(&self, t_s: f64) -> f64 {
        match self {
            BankProgram::Constant { bank_rad } => *bank_rad,
            BankProgram::Schedule { time_s, bank_rad } => {
                let k = time_s.partition_point(|&x| x <= t_s);
                bank_rad[k.max(1) - 1]
            }
        }
    }
    pub fn is_constant(&self) -> bool {
        matches!(self, BankProgram::Constant { .. })
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct CaseSpec {
    /// Inertial position and velocity at entry (t = 0).
    pub r0_km: [f64; 3],
    pub v0_km_s: [f64; 3],
    pub ballistic_coefficient_kg_m2: f64,
    pub lift_to_drag: f64,
    /// Truth density = model density x this factor.
    pub density_scale: f64,
    pub nose_radius_m: f64,
    pub bank: BankProgram,
    /// Keep every step's state for output.
    pub record: bool,
}
