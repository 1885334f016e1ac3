//! One case of a batch: its inertial entry state, vehicle and bank program.

use std::sync::Arc;

/// Open-loop bank program. Bank is held constant over each integration step.
#[derive(Debug, Clone, PartialEq)]
pub enum BankProgram {
    Constant {
        bank_rad: f64,
    },
    /// Piecewise-constant: `bank_rad[i]` from `time_s[i]` until `time_s[i + 1]`.
    Schedule {
        time_s: Arc<[f64]>,
        bank_rad: Arc<[f64]>,
    },
    /// Closed loop: the run's guidance law (`RunConfig::guidance`).
    ClosedLoop,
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
            BankProgram::ClosedLoop => f64::NAN, // set by the guidance state machine
        }
    }
    /// The first time after `t_s` at which the program's bank changes (infinite: never).
    pub fn next_switch_s(&self, t_s: f64) -> f64 {
        match self {
            BankProgram::Schedule { time_s, .. } => {
                let k = time_s.partition_point(|&x| x <= t_s);
                time_s.get(k).copied().unwrap_or(f64::INFINITY)
            }
            _ => f64::INFINITY,
        }
    }
    /// Open-loop programs that change with time.
    pub fn is_schedule(&self) -> bool {
        matches!(self, BankProgram::Schedule { .. })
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
    /// What guidance believes (the truth above may be dispersed): ballistic coefficient and L/D.
    pub nominal_ballistic_coefficient_kg_m2: f64,
    pub nominal_lift_to_drag: f64,
    /// Keep every step's state for output.
    pub record: bool,
    /// Truth density perturbation along the path (Monte Carlo), on top of `density_scale`.
    pub density_gm: Option<GaussMarkov>,
    /// Truth wind scale (multiplies the run's wind table).
    pub wind_scale: f64,
    /// Truth density profile weight in [-1, 1] between the table's low / mean / high profiles
    /// (`TabulatedAtmosphere::profile_factor`); 0 = the mean profile.
    pub density_profile_weight: f64,
    /// Stream the recorded trajectory to this sink instead of keeping it (`record` only).
    pub trajectory_sink: Option<super::record::SinkHandle>,
    /// Navigation errors of the guidance's state (Monte Carlo); `None`: perfect navigation.
    pub navigation: Option<NavigationErrors>,
    /// A step of the truth density at a time (setup's stress cases, `crate::setup::reserve`):
    /// the factor multiplies the truth density from then on.
    pub density_step: Option<DensityStep>,
}

/// A step change of the truth density: x `factor` from `after_s` after entry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DensityStep {
    pub after_s: f64,
    pub factor: f64,
}

/// One case's navigation errors (`super::navigation`): inertial frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NavigationErrors {
    pub position_error_km: [f64; 3],
    pub velocity_error_km_s: [f64; 3],
    pub accel_bias_m_s2: [f64; 3],
    /// Scale-factor error (fraction).
    pub accel_scale: f64,
    /// Accelerometer white noise as a velocity random walk, 1 sigma per axis: after t the
    /// velocity error from it has sigma = this x sqrt(t), whatever the integration step.
    pub velocity_random_walk_m_s_sqrt_s: f64,
    /// Noise stream: depends on (seed, case_id) only.
    pub seed: u64,
    pub case_id: u64,
}

/// First-order Gauss-Markov density perturbation in path length s:
/// delta(s + ds) = phi delta(s) + sigma sqrt(1 - phi^2) w,  phi = exp(-ds / L),  w ~ N(0, 1),
/// delta(0) ~ N(0, sigma^2) (stationary); truth density x (1 + delta), floored at 0.
/// Updated once per integration step from the step's planet-relative path length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaussMarkov {
    pub sigma: f64,
    pub correlation_length_km: f64,
    /// Stream seed: the noise of a case depends on (seed, case_id) only.
    pub seed: u64,
    pub case_id: u64,
}
