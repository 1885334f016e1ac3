//! One lane's PredGuid state machine (thesis figure 3.2): called once per command pass
//! (1 Hz) with the navigation state, it may ask for predictions, then returns the command.

use super::corrector::{Corrector, Step};
use super::energy::cruise_bank_rad;
use super::PredGuidParams;
use crate::guidance::common::lateral::corridor_reversal;
use crate::guidance::common::Estimator;
use crate::guidance::law::{
    BankCommand, LaneGuidance, LaneStart, LawCounters, Nav, Request, Telemetry, Via,
};
use crate::guidance::predictor::{BankProfile, Prediction, PredictionRequest};
use glam::DVec3;
use std::sync::Arc;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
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

#[derive(Debug, Clone, PartialEq)]
enum Pending {
    None,
    /// Energy management, at a reversal: the phase-check prediction flown with the reversal
    /// through lift down. If that still leaves the apoapsis above the switch criterion the
    /// reversal goes through lift down (no pop-out risk); otherwise through lift up (no
    /// energy it cannot spare is lost). With a 10-20 deg/s actuator a reversal spends 10 s or
    /// more on one side, and at the bottom of the pull-up either side can decide the pass.
    ReversalWay,
    PhaseCheck,
    Targeting(Corrector),
}

#[derive(Debug, Clone)]
pub struct PredGuidLane {
    p: Arc<PredGuidParams>,
    pub phase: Phase,
    /// Unit normal of the desired orbit plane (the scenario's target plane; the thesis 3.3.2
    /// flies to the entry plane, which is the default target plane's equator here).
    pub plane_normal: DVec3,
    pub est: Estimator,
    /// +1 / -1: lift to the right / left.
    pub bank_sign: f64,
    /// Commanded bank, signed, rad.
    pub commanded_bank_rad: f64,
    /// Desired bank magnitude, rad.
    pub desired_bank_rad: f64,
    pub predicted_apoapsis_km: f64,
    pub reversals: u32,
    pub phase_change_time_s: Option<f64>,
    /// The way the actuator goes to the commanded bank (set by a reversal).
    via: Via,
    /// Pass index of the next phase check, and the last check's (time, apoapsis).
    next_check_pass: u64,
    last_check: Option<(f64, f64)>,
    /// The trend of the last two checks: (the midpoint of their times, km/s of fall).
    last_trend: Option<(f64, f64)>,
    pass: u64,
    commanding: bool,
    fresh_desired: bool,
    last_cos: f64,
    pending: Pending,
}

impl PredGuidLane {
    /// Initialization (figure 3.3) from the entry state and the nominal vehicle.
    pub fn new(p: Arc<PredGuidParams>, start: &LaneStart) -> PredGuidLane {
        let initial = p.initial_bank_rad;
        PredGuidLane {
            phase: Phase::Entry,
            plane_normal: start.target_plane_normal,
            est: Estimator::new(
                start.nominal_ballistic_coefficient_kg_m2,
                start.nominal_lift_to_drag,
            ),
            bank_sign: 1.0,
            commanded_bank_rad: initial,
            desired_bank_rad: initial,
            predicted_apoapsis_km: f64::NAN,
            reversals: 0,
            phase_change_time_s: None,
            via: Via::Shorter,
            next_check_pass: 0,
            last_check: None,
            last_trend: None,
            pass: 0,
            commanding: false,
            fresh_desired: false,
            last_cos: initial.cos(),
            pending: Pending::None,
            p,
        }
    }

    fn predict(&self, bank_magnitude_rad: f64) -> Request {
        let mut profile = BankProfile::constant(self.bank_sign * bank_magnitude_rad);
        profile.via = self.via;
        Request::Predict(PredictionRequest {
            profile,
            model: self.est.model(),
        })
    }

    /// The next phase check: every `phase_check_period_s` (thesis 3.3.6), but at the next
    /// pass when the trend of the last two checks puts the switch criterion within
    /// `phase_check_lookahead_periods` periods (the trend steepens as the loop banks down).
    /// Without this a fast-decelerating vehicle (a low-L/D capsule loses some 200 km of
    /// apoapsis per 6 s) switches up to a period late, with too little energy left to reach
    /// the target even at full lift up; which entries are late depends on where the 6 s grid
    /// falls, so a corridor sweep comes out striped.
    fn schedule_phase_check(&mut self, t_s: f64, apoapsis_km: f64) {
        let p = &self.p;
        let period = p.phase_check_every_passes;
        let mut next = self.pass - 1 + period;
        let trend = self.check_trend(t_s, apoapsis_km);
        let rate = trend.map_or(0.0, |(_, r)| r);
        let margin = apoapsis_km - p.target_apoapsis_altitude_km - p.phase_check_tolerance_km;
        let period_s = period as f64 * p.command_period_s;
        let window_s = p.phase_check_lookahead_periods * period_s;
        // The fall steepens as the loop banks down: over the window the trend's own change
        // (between the last two trends) adds r' W^2 / 2.
        let steepening = match (self.last_trend, trend) {
            (Some((tm0, r0)), Some((tm1, r1))) if tm1 > tm0 => ((r1 - r0) / (tm1 - tm0)).max(0.0),
            _ => 0.0,
        };
        let fall = rate * window_s + 0.5 * steepening * window_s * window_s;
        if apoapsis_km.is_finite() && rate > 0.0 && margin < fall {
            next = self.pass;
        }
        if apoapsis_km.is_finite() {
            self.last_check = Some((t_s, apoapsis_km));
            self.last_trend = trend;
        }
        self.next_check_pass = next;
    }

    /// How fast the phase-check apoapsis falls since the last check: (the midpoint of the
    /// two checks' times, km/s); None when unknown.
    fn check_trend(&self, t_s: f64, apoapsis_km: f64) -> Option<(f64, f64)> {
        match self.last_check {
            Some((t0, a0)) if apoapsis_km.is_finite() && t_s > t0 => {
                Some((0.5 * (t0 + t_s), (a0 - apoapsis_km) / (t_s - t0)))
            }
            _ => None,
        }
    }

    /// The fall rate of [`Self::check_trend`], km/s (0 when unknown).
    fn check_trend_km_s(&self, t_s: f64, apoapsis_km: f64) -> f64 {
        self.check_trend(t_s, apoapsis_km).map_or(0.0, |(_, r)| r)
    }

    /// Lateral control (figure 3.13), before this pass's predictions so that they fly the
    /// reversal about to be commanded (with a rate-limited actuator it takes seconds). In
    /// energy management a reversal goes round through the side the altitude loop asks for
    /// (lift down when it wants less vertical lift than the bank flown now gives): the
    /// shorter way through full lift up during the pull-up can pop the vehicle out of the
    /// atmosphere. The way holds until the flown bank has crossed to its new side.
    fn lateral(&mut self, nav: &Nav) -> bool {
        if corridor_reversal(
            nav,
            self.plane_normal,
            self.bank_sign,
            self.p.lateral_margin,
        ) {
            self.bank_sign = -self.bank_sign;
            self.reversals += 1;
            self.via = self.reversal_way(nav);
            return true;
        }
        if nav.bank_rad * self.bank_sign > 0.0 {
            self.via = Via::Shorter;
        }
        false
    }

    /// The way round for a reversal: the side of the desired bank (through lift up below
    /// 90 deg, through lift down above), which for a symmetric reversal is the shorter way.
    /// In energy management [`Pending::ReversalWay`] may overrule it from a prediction.
    fn reversal_way(&self, nav: &Nav) -> Via {
        let _ = nav;
        if self.desired_bank_rad > std::f64::consts::FRAC_PI_2 {
            Via::LiftDown
        } else {
            Via::LiftUp
        }
    }

    /// The rest of a pass after lateral control: a phase check when due (energy management),
    /// a targeting cycle every `desired_bank_period_s` (targeting).
    fn continue_pass(&mut self, nav: &Nav, pass: u64) -> Request {
        // Plain reads of the shared parameters: an Arc clone per pass and lane is an atomic
        // on a cache line every thread shares.
        match self.phase {
            Phase::EnergyManagement if pass >= self.next_check_pass => {
                self.pending = Pending::PhaseCheck;
                self.predict(self.p.phase_check_bank_rad)
            }
            Phase::Targeting if pass.is_multiple_of(self.p.desired_every_passes) => {
                self.start_targeting(nav)
            }
            _ => Request::Done,
        }
    }

    /// The phase-check criterion (thesis 3.3.7): negative energy, and the check bank's
    /// apoapsis within the tolerance above the target (or below it). A capture (-inf) is not
    /// "within criteria": the vehicle is still diving. The criterion is anticipated by one
    /// command period along the trend of the checks: switching a pass early leaves lift-down
    /// authority to spend, a pass late (deep in the pull-up the apoapsis can fall by hundreds
    /// of km per second) can leave too little energy even for full lift up.
    fn switch_due(&self, nav: &Nav, apoapsis_km: f64) -> bool {
        let p = &self.p;
        let energy = 0.5 * nav.v.length_squared() - p.mu_km3_s2 / nav.r.length();
        let slack = self.check_trend_km_s(nav.t_s, apoapsis_km).max(0.0) * p.command_period_s;
        energy < 0.0
            && apoapsis_km.is_finite()
            && apoapsis_km - p.target_apoapsis_altitude_km <= p.phase_check_tolerance_km + slack
    }

    fn switch_to_targeting(&mut self, nav: &Nav) -> Request {
        self.phase = Phase::Targeting;
        self.phase_change_time_s = Some(nav.t_s);
        self.last_cos = self.desired_bank_rad.cos();
        // A reversal still under way continues on targeting's side.
        if self.via != Via::Shorter {
            self.via = self.reversal_way(nav);
        }
        self.start_targeting(nav)
    }

    fn start_targeting(&mut self, nav: &Nav) -> Request {
        let (c, step) = Corrector::new(&self.p, nav.v.length(), self.last_cos);
        self.pending = Pending::Targeting(c);
        self.fresh_desired = true;
        self.step_request(step)
    }

    fn step_request(&mut self, step: Step) -> Request {
        match step {
            Step::Predict(c) => self.predict(c.clamp(-1.0, 1.0).acos()),
            Step::Done(c) => {
                self.last_cos = c;
                self.desired_bank_rad = c.clamp(-1.0, 1.0).acos();
                self.pending = Pending::None;
                Request::Done
            }
        }
    }
}

impl LaneGuidance for PredGuidLane {
    fn initial_bank_rad(&self) -> f64 {
        self.p.initial_bank_rad
    }

    /// Start a command pass: estimation, then energy management (with a phase check every
    /// 6 s) or targeting (every 2 s).
    fn begin(&mut self, nav: &Nav) -> Request {
        let pass = self.pass;
        self.pass += 1;
        self.commanding = false;
        self.fresh_desired = false;
        self.pending = Pending::None;
        if self.phase == Phase::Exit {
            return Request::Done;
        }
        let sensed = self.est.update(nav, &self.p.estimator);
        // Guidance starts once the load allows it (figure 3.2); on the way out it keeps
        // commanding below that load until exit only where the rest of the pass still has
        // drag worth steering (`command_to_exit`: Titan's climb from 0.1 g lasts 30 minutes).
        let below = sensed.g_load < self.p.guidance_min_g_load;
        if below && (self.phase == Phase::Entry || !self.p.command_to_exit) {
            return Request::Done;
        }
        if self.phase == Phase::Entry {
            if self.p.cruise {
                self.phase = Phase::EnergyManagement;
            } else {
                // No cruise (the vehicle cannot hold one): targeting from the first command,
                // starting from the bank flown.
                self.phase = Phase::Targeting;
                self.phase_change_time_s = Some(nav.t_s);
                self.last_cos = self.desired_bank_rad.cos();
            }
        }
        self.commanding = true;
        if self.phase == Phase::EnergyManagement {
            self.desired_bank_rad = cruise_bank_rad(
                &self.p,
                nav.r,
                nav.v,
                nav.v_rel,
                sensed.drag_km_s2,
                self.est.lift_to_drag,
            );
        }
        let reversed = self.lateral(nav);
        if reversed && self.phase == Phase::EnergyManagement && self.p.actuator_limited {
            self.via = Via::LiftDown;
            self.pending = Pending::ReversalWay;
            return self.predict(self.p.phase_check_bank_rad);
        }
        self.continue_pass(nav, pass)
    }

    /// Feed the apoapsis altitude predicted for the last request.
    fn on_prediction(&mut self, nav: &Nav, pred: &Prediction) -> Request {
        let apoapsis_km = pred.apoapsis_altitude_km;
        self.predicted_apoapsis_km = apoapsis_km;
        match std::mem::replace(&mut self.pending, Pending::None) {
            Pending::ReversalWay => {
                // The probe is a phase check of this pass with the reversal through lift
                // down: if it meets the switch criterion, targeting starts now.
                if self.switch_due(nav, apoapsis_km) {
                    return self.switch_to_targeting(nav);
                }
                let p = &self.p;
                let keep_down = apoapsis_km.is_finite()
                    && apoapsis_km - p.target_apoapsis_altitude_km > p.phase_check_tolerance_km;
                if !keep_down {
                    self.via = Via::LiftUp;
                }
                self.continue_pass(nav, self.pass - 1)
            }
            Pending::PhaseCheck => {
                if self.switch_due(nav, apoapsis_km) {
                    return self.switch_to_targeting(nav);
                }
                self.schedule_phase_check(nav.t_s, apoapsis_km);
                Request::Done
            }
            Pending::Targeting(mut c) => {
                let step = c.feed(&self.p, apoapsis_km);
                self.pending = Pending::Targeting(c);
                self.step_request(step)
            }
            Pending::None => Request::Done,
        }
    }

    /// Command incorporation (figure 3.14); the sign was set by lateral control in `begin`.
    fn finish(&mut self, nav: &Nav) -> Option<BankCommand> {
        if !self.commanding {
            return None;
        }
        let p = &self.p;
        let desired = self.desired_bank_rad;
        let magnitude = if self.phase == Phase::Targeting && self.fresh_desired {
            0.5 * (self.commanded_bank_rad.abs() + desired) // midpoint, then desired next pass
        } else {
            desired
        };
        let magnitude = magnitude.clamp(p.bank_min_rad, p.bank_max_rad);
        // Targeting: a reversal still under way crosses on the side of the bank it now
        // commands (the corrector may have moved it across 90 deg since the reversal began).
        if self.phase == Phase::Targeting
            && self.via != Via::Shorter
            && nav.bank_rad * self.bank_sign <= 0.0
        {
            self.via = if magnitude > std::f64::consts::FRAC_PI_2 {
                Via::LiftDown
            } else {
                Via::LiftUp
            };
        }
        let cmd = self.bank_sign * magnitude;
        self.commanded_bank_rad = cmd;
        Some(BankCommand {
            bank_rad: cmd,
            via: self.via,
        })
    }

    fn mark_exit(&mut self) {
        self.phase = Phase::Exit;
    }

    fn telemetry(&self) -> Telemetry {
        Telemetry {
            phase: self.phase.as_str(),
            desired_bank_rad: self.bank_sign * self.desired_bank_rad,
            predicted_apoapsis_km: self.predicted_apoapsis_km,
            density_bias: self.est.density_bias,
            lift_to_drag: self.est.lift_to_drag,
        }
    }

    fn counters(&self) -> LawCounters {
        LawCounters {
            bank_reversals: self.reversals,
            phase_change_time_s: self.phase_change_time_s,
        }
    }
}
