//! A lane group's types: its SIMD lanes, the case each lane flies and the step counters
//! (the chunk steps groups, [`super::chunk`]; guidance passes run over them, [`super::pass`]).

use super::config::RunConfig;
use super::diagnostics::{GuidanceDiagnostics, PerturbationDiagnostics};
use super::gauss_markov::GmLane;
use super::lanes::Lanes;
use super::navigation::NavLane;
use super::record::Trajectory;
use super::summary::{ExitState, LaneEnd};
use crate::guidance::law::LaneGuidance;
use aerocap_kernels::LANES;
use glam::DVec3;

/// Counters for throughput reports.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct GroupCounters {
    /// RK4 steps of whole groups (each advances every lane of its group).
    pub group_steps: u64,
    /// Sum over lanes of the steps taken while active.
    pub lane_steps: u64,
    /// Derivative evaluations of whole groups (4 per RK4 step).
    pub group_derivative_evals: u64,
    /// Predictor vector RK4 steps, and summed over the slots predicting.
    pub predictor_group_steps: u64,
    pub predictor_lane_steps: u64,
    /// Group steps in which a lane slot waited for the refill alignment.
    pub idle_lane_steps: u64,
}

impl GroupCounters {
    pub fn add(&mut self, o: &GroupCounters) {
        self.group_steps += o.group_steps;
        self.lane_steps += o.lane_steps;
        self.group_derivative_evals += o.group_derivative_evals;
        self.predictor_group_steps += o.predictor_group_steps;
        self.predictor_lane_steps += o.predictor_lane_steps;
        self.idle_lane_steps += o.idle_lane_steps;
    }
}

/// The case a lane flies.
pub(crate) struct Slot {
    pub gm: Option<GmLane>,
    /// The case's density profile weight (0: mean profile) and its base density factor.
    pub profile_weight: f64,
    pub base_density_scale: f64,
    pub density_step: Option<crate::engine::DensityStep>,
    pub case: usize,
    pub steps: u64,
    /// Guidance passes run (the adaptive truth's pass clock: the next at `passes` periods).
    pub passes: u64,
    pub trajectory: Option<Trajectory>,
    pub guidance: Option<Box<dyn LaneGuidance>>,
    pub predictions: u64,
    pub predictor_steps: u64,
    /// The first located exit.
    pub exit: Option<ExitState>,
    /// Navigation errors (None: the guidance reads the truth).
    pub nav: Option<NavLane>,
    pub target_normal: DVec3,
    /// The ballistic coefficient the guidance believes, kg/m^2.
    pub nominal_beta_kg_m2: f64,
    /// Closed loop: what the passes saw; Gauss-Markov: the perturbation flown.
    pub diag: Option<GuidanceDiagnostics>,
    pub perturbation: Option<PerturbationDiagnostics>,
}

impl Slot {
    /// The truth density factor now (None: constant, the case's `density_scale` as loaded):
    /// base x Gauss-Markov (1 + delta) x the profile factor at the lane's altitude x the
    /// density step once its time has come.
    pub(crate) fn density_scale(&self, cfg: &RunConfig, r_km: [f64; 3], t_s: f64) -> Option<f64> {
        let step = self
            .density_step
            .filter(|d| t_s >= d.after_s)
            .map_or(1.0, |d| d.factor);
        if self.gm.is_none() && self.profile_weight == 0.0 && self.density_step.is_none() {
            return None;
        }
        let base = self
            .gm
            .as_ref()
            .map_or(self.base_density_scale, GmLane::scale);
        if self.profile_weight == 0.0 {
            return Some(base * step);
        }
        let h = DVec3::from(r_km).length() - cfg.planet.radius_km;
        Some(base * cfg.atmosphere.profile_factor(h, self.profile_weight) * step)
    }
}

/// One group: its SIMD lanes and the cases in them.
pub(crate) struct Group {
    pub lanes: Lanes,
    pub slots: [Option<Slot>; LANES],
    /// Ended lanes (case, end, trajectory) waiting for a vector of them to be summarized
    /// (their coasts to apoapsis fly together).
    pub ended: Vec<(usize, LaneEnd, Option<Trajectory>)>,
}
