//! One lane's PredGuid state machine (thesis figure 3.2): called once per command pass
//! (1 Hz) with the navigation state, it may ask for predictions, then returns the command.

use super::corrector::{Corrector, Step};
use super::energy::cruise_bank_rad;
use super::estimator;
use super::PredGuidParams;
use crate::engine::G0_M_S2;
use glam::DVec3;
use serde::Serialize;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Phase {
    /// Before the load first allows guidance: initial bank.
    Entry,
    EnergyManagement,
    Targeting,
    /// Above the interface after the pass.
    Exit,
}

impl Phase {
    pub fn as_str(self) -> &'static str {
        match self {
            Phase::Entry => "entry",
            Phase::EnergyManagement => "energy_management",
            Phase::Targeting => "targeting",
            Phase::Exit => "exit",
        }
    }
}

/// What guidance knows at a pass (perfect navigation; sensed = true aerodynamic acceleration).
#[derive(Debug, Clone, Copy)]
pub struct Nav {
    pub t_s: f64,
    pub r: DVec3,
    pub v: DVec3,
    pub v_rel: DVec3,
    pub a_aero_km_s2: DVec3,
}

/// What the lane needs next.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Request {
    Done,
    /// Predict the apoapsis flying this signed bank (rad) from the current state.
    Predict {
        bank_rad: f64,
    },
}

#[derive(Debug, Clone, PartialEq)]
enum Pending {
    None,
    PhaseCheck,
    Targeting(Corrector),
}

#[derive(Debug, Clone, PartialEq)]
pub struct LaneGuidance {
    pub phase: Phase,
    /// Unit normal of the desired orbit plane (the entry orbit plane, thesis 3.3.2).
    pub plane_normal: DVec3,
    pub density_bias: f64,
    pub lift_to_drag: f64,
    nominal_beta_kg_m2: f64,
    /// +1 / -1: lift to the right / left.
    pub bank_sign: f64,
    /// Commanded bank, signed, rad.
    pub commanded_bank_rad: f64,
    /// Desired bank magnitude, rad.
    pub desired_bank_rad: f64,
    pub predicted_apoapsis_km: f64,
    pub reversals: u32,
    pub predictions: u64,
    pub predictor_steps: u64,
    pub phase_change_time_s: Option<f64>,
    pass: u64,
    commanding: bool,
    fresh_desired: bool,
    last_cos: f64,
    pending: Pending,
}

impl LaneGuidance {
    /// Initialization (figure 3.3) from the entry state and the nominal vehicle.
    pub fn new(
        p: &PredGuidParams,
        r0: DVec3,
        v0: DVec3,
        nominal_beta_kg_m2: f64,
        nominal_lift_to_drag: f64,
    ) -> LaneGuidance {
        LaneGuidance {
            phase: Phase::Entry,
            plane_normal: r0.cross(v0).normalize_or_zero(),
            density_bias: 1.0,
            lift_to_drag: nominal_lift_to_drag,
            nominal_beta_kg_m2,
            bank_sign: 1.0,
            commanded_bank_rad: p.initial_bank_rad,
            desired_bank_rad: p.initial_bank_rad,
            predicted_apoapsis_km: f64::NAN,
            reversals: 0,
            predictions: 0,
            predictor_steps: 0,
            phase_change_time_s: None,
            pass: 0,
            commanding: false,
            fresh_desired: false,
            last_cos: p.initial_bank_rad.cos(),
            pending: Pending::None,
        }
    }

    /// Start a command pass. The model density at the lane's altitude (nominal atmosphere)
    /// is passed in so that this stays free of the atmosphere type.
    pub fn begin(&mut self, p: &PredGuidParams, nav: &Nav, model_density_kg_m3: f64) -> Request {
        let pass = self.pass;
        self.pass += 1;
        self.commanding = false;
        self.fresh_desired = false;
        self.pending = Pending::None;
        if self.phase == Phase::Exit {
            return Request::Done;
        }
        let g_load = nav.a_aero_km_s2.length() * 1e3 / G0_M_S2;
        let sensed = estimator::split(nav.a_aero_km_s2, nav.v_rel);
        if g_load >= p.estimation_min_g_load && sensed.drag_km_s2 > 0.0 {
            let rho = estimator::measured_density_kg_m3(
                sensed.drag_km_s2,
                self.nominal_beta_kg_m2,
                nav.v_rel.length(),
            );
            if model_density_kg_m3 > 0.0 {
                self.density_bias = estimator::filter(
                    self.density_bias,
                    rho / model_density_kg_m3,
                    p.density_filter_gain,
                );
            }
            self.lift_to_drag = estimator::filter(
                self.lift_to_drag,
                sensed.lift_km_s2 / sensed.drag_km_s2,
                p.lift_to_drag_filter_gain,
            );
        }
        if g_load < p.guidance_min_g_load {
            return Request::Done; // no new command this pass (figure 3.2)
        }
        if self.phase == Phase::Entry {
            self.phase = Phase::EnergyManagement;
        }
        self.commanding = true;
        match self.phase {
            Phase::EnergyManagement => {
                self.desired_bank_rad = cruise_bank_rad(
                    p,
                    nav.r,
                    nav.v,
                    nav.v_rel,
                    sensed.drag_km_s2,
                    self.lift_to_drag,
                );
                if pass.is_multiple_of(p.phase_check_every_passes) {
                    self.pending = Pending::PhaseCheck;
                    return Request::Predict {
                        bank_rad: self.bank_sign * p.phase_check_bank_rad,
                    };
                }
                Request::Done
            }
            Phase::Targeting if pass.is_multiple_of(p.desired_every_passes) => {
                self.start_targeting(p, nav)
            }
            _ => Request::Done,
        }
    }

    fn start_targeting(&mut self, p: &PredGuidParams, nav: &Nav) -> Request {
        let (c, step) = Corrector::new(p, nav.v.length(), self.last_cos);
        self.pending = Pending::Targeting(c);
        self.fresh_desired = true;
        self.step_request(step)
    }

    fn step_request(&mut self, step: Step) -> Request {
        match step {
            Step::Predict(c) => Request::Predict {
                bank_rad: self.bank_sign * c.clamp(-1.0, 1.0).acos(),
            },
            Step::Done(c) => {
                self.last_cos = c;
                self.desired_bank_rad = c.clamp(-1.0, 1.0).acos();
                self.pending = Pending::None;
                Request::Done
            }
        }
    }

    /// Feed the apoapsis altitude (km) predicted for the last request.
    pub fn on_prediction(
        &mut self,
        p: &PredGuidParams,
        nav: &Nav,
        apoapsis_km: f64,
        steps: u64,
    ) -> Request {
        self.predictions += 1;
        self.predictor_steps += steps;
        self.predicted_apoapsis_km = apoapsis_km;
        match std::mem::replace(&mut self.pending, Pending::None) {
            Pending::PhaseCheck => {
                let energy = 0.5 * nav.v.length_squared() - p.mu_km3_s2 / nav.r.length();
                // A capture (-inf) is not "within criteria": the vehicle is still diving.
                if energy < 0.0
                    && apoapsis_km.is_finite()
                    && apoapsis_km - p.target_apoapsis_altitude_km <= p.phase_check_tolerance_km
                {
                    self.phase = Phase::Targeting;
                    self.phase_change_time_s = Some(nav.t_s);
                    self.last_cos = self.desired_bank_rad.cos();
                    return self.start_targeting(p, nav);
                }
                Request::Done
            }
            Pending::Targeting(mut c) => {
                let step = c.feed(p, apoapsis_km);
                self.pending = Pending::Targeting(c);
                self.step_request(step)
            }
            Pending::None => Request::Done,
        }
    }

    /// Lateral control and command incorporation (figures 3.13-3.14). Returns the new
    /// commanded signed bank (rad), or `None` when this pass gives no new command.
    pub fn finish(&mut self, p: &PredGuidParams, nav: &Nav) -> Option<f64> {
        if !self.commanding {
            return None;
        }
        let desired = self.desired_bank_rad;
        let magnitude = if self.phase == Phase::Targeting && self.fresh_desired {
            0.5 * (self.commanded_bank_rad.abs() + desired) // midpoint, then desired next pass
        } else {
            desired
        };
        // Lateral control: reverse when outside the corridor and lift pushes further out.
        let v_lat = nav.v.dot(self.plane_normal);
        let corridor = p.lateral_margin * nav.v.length();
        let right = nav.v_rel.cross(nav.r).normalize_or_zero();
        let push = right.dot(self.plane_normal) * self.bank_sign;
        if v_lat.abs() > corridor && push * v_lat > 0.0 {
            self.bank_sign = -self.bank_sign;
            self.reversals += 1;
        }
        let magnitude = magnitude.clamp(p.bank_min_rad, p.bank_max_rad);
        let mut cmd = self.bank_sign * magnitude;
        if p.max_bank_rate_rad_s > 0.0 {
            let max_step = p.max_bank_rate_rad_s * p.command_period_s;
            cmd = self.commanded_bank_rad
                + (cmd - self.commanded_bank_rad).clamp(-max_step, max_step);
        }
        self.commanded_bank_rad = cmd;
        Some(cmd)
    }

    /// The lane has left the atmosphere.
    pub fn mark_exit(&mut self) {
        self.phase = Phase::Exit;
    }
}
