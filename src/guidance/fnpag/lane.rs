//! One lane's FNPAG state machine (Lu et al. 2015). Every guidance cycle (1 Hz):
//! - phase 1 flies sigma0 and solves the switching time t_s at which to change to sigma_d:
//!   mode 1 puts the predicted exit apoapsis on the target (a root in t_s, increasing: lift
//!   up longer keeps more energy), mode 2 minimises the post-exit periapsis raise + apoapsis
//!   correction (one parabola step per cycle around the cycle's mode-1 root, probes a few
//!   tens of km of apoapsis apart);
//! - once t_s has come, phase 2 flies a constant sigma_d re-solved each cycle on
//!   [bank_min, bank_max] for the target apoapsis, saturating when there is no root;
//! - lateral: corridor bank reversals, or reversals when the final plane predicted with the
//!   other sign is a dead band closer to the target plane than with the current one.
//!
//! Every prediction flies the two-phase profile through the actuator model, so it carries the
//! switch (and a reversal) at the vehicle's bank rate.
//!
//! The corrector re-solves on a stretched period (see `solve_period_s`): each search warm
//! starts from the last cycle's answer, slope and bracket width, and stops at 2 km, at a
//! quarter of the cycle's first miss, or at a bracket narrower than its x tolerance.

use super::params::{FnpagParams, LateralMode};
use super::solve::{parabola_step, RootSearch, SearchSpec, Step, MISS_CLIP_KM};
use crate::guidance::common::lateral::corridor_reversal;
use crate::guidance::common::Estimator;
use crate::guidance::law::{
    BankCommand, LaneGuidance, LaneStart, LawCounters, Nav, Request, Telemetry, Via,
};
use crate::guidance::predictor::{BankProfile, PredictedEnd, Prediction, PredictionRequest};
use crate::orbit::post_capture_dv;
use glam::DVec3;
use std::sync::Arc;

/// The phase-1 search's first probe without a previous bracket, s (the value of the first
/// implementation; later cycles probe by the last bracket).
const FIRST_SWITCH_PROBE_S: f64 = 10.0;
/// Phase 2 solves cos(sigma_d) to this (0.006 deg of bank near 100 deg; choice).
const BANK_COS_TOLERANCE: f64 = 1e-4;
/// Phase 2's first probe in cos(sigma_d) without a slope or a previous bracket: about 2 deg
/// of bank near 100 deg (choice, measured: 0.1 = 6 deg cost 1 % more predictor steps in the
/// 1,000-case default Monte Carlo, 0.01 the same as 0.03).
const FIRST_BANK_COS_PROBE: f64 = 0.03;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Before the load first allows guidance: sigma0.
    Entry,
    One,
    Two,
    Exit,
}

impl Phase {
    pub fn as_str(self) -> &'static str {
        match self {
            Phase::Entry => "entry",
            Phase::One => "phase_1",
            Phase::Two => "phase_2",
            Phase::Exit => "exit",
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
enum Pending {
    None,
    /// The first cycle's sigma0-only prediction: the pass length and the saturation check.
    PassLength,
    /// Mode 1: the root in t_s (absolute time after entry).
    Switch(RootSearch),
    /// Mode 2: costs at t_s - d, t_s, t_s + d around the cycle's mode-1 root.
    Parabola {
        center: f64,
        d: f64,
        costs: [f64; 3],
        next: usize,
    },
    /// Phase 2: the root in cos(sigma_d).
    Bank(RootSearch),
}

#[derive(Debug, Clone)]
pub struct FnpagLane {
    p: Arc<FnpagParams>,
    pub phase: Phase,
    /// Unit normal of the desired orbit plane (the entry orbit plane).
    plane_normal: DVec3,
    est: Estimator,
    bank_sign: f64,
    /// Switching time after entry, s (`INFINITY`: stay on sigma0 to exit).
    switch_time_s: Option<f64>,
    /// Predicted exit time after entry, s (the upper end of the t_s search).
    pass_end_s: f64,
    switch_slope: Option<f64>,
    /// The last switch search's final bracket width, s: the next one's probe.
    switch_probe_s: Option<f64>,
    /// The phase-2 bank of this vehicle (phase 1's second bank), rad.
    sigma_d_rad: f64,
    /// Phase 2: cos(sigma_d) and its warm slope.
    cos_d: f64,
    /// acos(cos_d), rad (kept with it: the 1 Hz commands read it every cycle).
    bank_d_rad: f64,
    bank_slope: Option<f64>,
    /// The last bank search's final bracket width: the next one's probe.
    bank_probe: Option<f64>,
    /// The last switch / bank search's step when all its points were clipped on one side
    /// (no exit): the next one goes on from it (see `SearchSpec::carried_step`).
    switch_clip_step: Option<f64>,
    bank_clip_step: Option<f64>,
    predicted_apoapsis_km: f64,
    reversals: u32,
    phase_change_time_s: Option<f64>,
    commanding: bool,
    reverse_next: bool,
    /// Predictive lateral logic: this cycle's mirror prediction (the command flown with the
    /// other sign, as the cycle began), until the cycle's first prediction arrives; flown
    /// only when that one ends beyond the dead band ([`Self::reverses`]).
    mirror: Option<Request>,
    /// The cycle's first prediction and its plane error (rad), held while its mirror flies.
    held: Option<(Prediction, f64)>,
    /// The way the actuator goes round during a reversal.
    via: Via,
    pending: Pending,
    /// When the corrector last re-solved (None: not yet), and whether that solve ended
    /// outside the miss tolerance without bracketing the root (then the next cycle
    /// re-solves, as at 1 Hz).
    last_solve_s: Option<f64>,
    unconverged: bool,
    /// The last solve ran out of predictions with the root bracketed against a clipped end
    /// (a cliff: no exit on one side): its answer is the bracket's exit side, and re-solving
    /// at 1 Hz does not narrow it (on the default's phase-2 cliff, exit at 1,000-1,700 km
    /// against no exit within 0.002 of cos(sigma_d), the cliff moves 0.002-0.005 a second
    /// with the density estimate), so the next solve waits for its period; the 1 Hz cycles
    /// between still decide on a reversal ([`Self::lateral_request`]).
    open_bracket: bool,
    /// The corrector's period now, s: doubles after each solve its first prediction
    /// already met (up to `max_corrector_period_s`), back to `corrector_period_s` after
    /// any other.
    period_s: f64,
}

/// Signed miss of a prediction, km (hyperbolic = far above, no exit = far below: clipped).
fn miss(p: &FnpagParams, pred: &Prediction) -> f64 {
    match pred.end {
        PredictedEnd::Exited => pred.apoapsis_altitude_km - p.target_apoapsis_altitude_km,
        _ => -MISS_CLIP_KM,
    }
}

/// The miss a prediction that does not exit is known to be below: the one of an apoapsis
/// at the interface (any exit has its apoapsis above it), km.
fn no_exit_bound_km(p: &FnpagParams) -> f64 {
    p.interface_altitude_km - p.target_apoapsis_altitude_km
}

/// Post-exit delta-V of periapsis raise + apoapsis correction, m/s (large when the
/// prediction does not give a captured orbit).
fn cost_m_s(p: &FnpagParams, pred: &Prediction) -> f64 {
    let penalty = 1.0e6;
    if pred.end != PredictedEnd::Exited || !pred.apoapsis_altitude_km.is_finite() {
        return penalty;
    }
    let r = p.radius_km;
    let dv = post_capture_dv(
        p.mu_km3_s2,
        r + pred.periapsis_altitude_km,
        r + pred.apoapsis_altitude_km,
        r + p.target_periapsis_altitude_km,
        r + p.target_apoapsis_altitude_km,
        0.0,
    );
    (dv.periapsis_raise_km_s + dv.apoapsis_correction_km_s) * 1e3
}

impl FnpagLane {
    pub fn new(p: Arc<FnpagParams>, start: &LaneStart) -> FnpagLane {
        FnpagLane {
            plane_normal: start.target_plane_normal,
            est: Estimator::new(
                start.nominal_ballistic_coefficient_kg_m2,
                start.nominal_lift_to_drag,
            ),
            phase: Phase::Entry,
            bank_sign: 1.0,
            switch_time_s: None,
            pass_end_s: f64::INFINITY,
            switch_slope: None,
            switch_probe_s: None,
            sigma_d_rad: p.sigma_d_rad,
            cos_d: p.sigma_d_rad.cos(),
            bank_d_rad: p.sigma_d_rad.cos().acos(),
            bank_slope: None,
            bank_probe: None,
            switch_clip_step: None,
            bank_clip_step: None,
            predicted_apoapsis_km: f64::NAN,
            reversals: 0,
            phase_change_time_s: None,
            commanding: false,
            reverse_next: false,
            last_solve_s: None,
            unconverged: false,
            open_bracket: false,
            period_s: p.corrector_period_s,
            mirror: None,
            held: None,
            via: Via::Shorter,
            pending: Pending::None,
            p,
        }
    }

    /// A search of this law on [x_min, x_max].
    fn spec(
        &self,
        x_min: f64,
        x_max: f64,
        tol_x: f64,
        warm: Option<f64>,
        probe: f64,
    ) -> SearchSpec {
        let p = &self.p;
        SearchSpec {
            x_min,
            x_max,
            tol_f: p.miss_tolerance_km,
            rel_tol_f: p.relative_miss_tolerance,
            tol_x,
            max_iter: p.max_predictions_per_cycle,
            warm_slope: warm,
            probe,
            clip_bound: no_exit_bound_km(p),
            carried_step: None,
        }
    }

    fn request(&self, mut profile: BankProfile) -> Request {
        profile.via = self.via;
        Request::Predict(PredictionRequest {
            profile,
            model: self.est.model(),
        })
    }

    /// Phase 1 profile: sigma0 until `t_s` (after entry), then sigma_d.
    fn switch_profile(&self, nav: &Nav, t_s: f64) -> Request {
        let s = self.bank_sign;
        self.request(BankProfile::two_phase(
            s * self.p.sigma0_rad,
            (t_s - nav.t_s).max(0.0),
            s * self.sigma_d_rad,
        ))
    }

    /// Phase 2 profile: constant sigma_d = acos(c).
    fn bank_profile(&self, c: f64) -> Request {
        self.request(BankProfile::constant(
            self.bank_sign * c.clamp(-1.0, 1.0).acos(),
        ))
    }

    fn start_phase_one(&mut self, nav: &Nav) -> Request {
        let p = Arc::clone(&self.p);
        let Some(t_s) = self.switch_time_s else {
            self.pending = Pending::PassLength;
            return self.request(BankProfile::constant(self.bank_sign * p.sigma0_rad));
        };
        if !t_s.is_finite() {
            // Even sigma0 to exit did not reach the target: look again each cycle.
            self.pending = Pending::PassLength;
            return self.request(BankProfile::constant(self.bank_sign * p.sigma0_rad));
        }
        let x_max = self.pass_end_s.max(nav.t_s + p.guidance_period_s);
        // The probe: the last search's bracket (the root moves little in a cycle).
        let probe = self
            .switch_probe_s
            .unwrap_or(FIRST_SWITCH_PROBE_S)
            .max(p.switch_time_tolerance_s);
        let spec = SearchSpec {
            carried_step: self.switch_clip_step,
            ..self.spec(
                nav.t_s,
                x_max,
                p.switch_time_tolerance_s,
                self.switch_slope,
                probe,
            )
        };
        let (rs, step) = RootSearch::new(t_s, spec);
        self.pending = Pending::Switch(rs);
        self.step_switch(nav, step)
    }

    fn step_switch(&mut self, nav: &Nav, step: Step) -> Request {
        match step {
            Step::Predict(t) => self.switch_profile(nav, t),
            Step::Done(t) => {
                if let Pending::Switch(rs) = &self.pending {
                    self.switch_slope = rs.slope().or(self.switch_slope);
                    self.switch_probe_s = rs.bracket_width().or(self.switch_probe_s);
                    self.switch_clip_step = rs.clipped_step();
                    self.open_bracket = rs.unfinished() && rs.on_a_cliff();
                    self.unconverged = rs.unfinished() && !self.open_bracket;
                }
                self.switch_time_s = Some(t);
                self.pending = Pending::None;
                match self.switch_slope {
                    Some(slope_km_s) if self.p.minimum_dv => {
                        self.start_parabola(nav, t, self.p.mode2_probe_km / slope_km_s)
                    }
                    _ => Request::Done,
                }
            }
        }
    }

    /// Mode 2: probe J at `center` -+ `d` (`d` is the switch-time offset that moves the
    /// apoapsis by `mode2_probe_km`, from the root's slope: the apoapsis is so sensitive to
    /// t_s that a fixed probe in seconds lands in a crash or a hyperbola).
    fn start_parabola(&mut self, nav: &Nav, center: f64, d: f64) -> Request {
        self.pending = Pending::Parabola {
            center,
            d,
            costs: [f64::NAN; 3],
            next: 0,
        };
        self.switch_profile(nav, center - d)
    }

    fn start_phase_two(&mut self) -> Request {
        let p = &self.p;
        let spec = SearchSpec {
            carried_step: self.bank_clip_step,
            ..self.spec(
                p.bank_max_rad.cos(),
                p.bank_min_rad.cos(),
                BANK_COS_TOLERANCE,
                self.bank_slope,
                self.bank_probe
                    .unwrap_or(FIRST_BANK_COS_PROBE)
                    .max(BANK_COS_TOLERANCE),
            )
        };
        let (rs, step) = RootSearch::new(self.cos_d, spec);
        self.pending = Pending::Bank(rs);
        self.step_bank(step)
    }

    fn step_bank(&mut self, step: Step) -> Request {
        match step {
            Step::Predict(c) => self.bank_profile(c),
            Step::Done(c) => {
                if let Pending::Bank(rs) = &self.pending {
                    self.bank_slope = rs.slope().or(self.bank_slope);
                    self.bank_probe = rs.bracket_width().or(self.bank_probe);
                    self.bank_clip_step = rs.clipped_step();
                    self.open_bracket = rs.unfinished() && rs.on_a_cliff();
                    self.unconverged = rs.unfinished() && !self.open_bracket;
                    self.period_s = if rs.met_at_first() {
                        (2.0 * self.period_s).min(self.p.max_corrector_period_s)
                    } else {
                        self.p.corrector_period_s
                    };
                }
                self.cos_d = c;
                self.bank_d_rad = c.clamp(-1.0, 1.0).acos();
                self.pending = Pending::None;
                Request::Done
            }
        }
    }

    /// The bank magnitude commanded in the current phase, rad.
    fn current_magnitude_rad(&self) -> f64 {
        match self.phase {
            Phase::Two => self.bank_d_rad,
            _ => self.p.sigma0_rad,
        }
    }

    /// A prediction's final orbit normal (NaN when it does not exit).
    fn predicted_normal(pred: &Prediction) -> DVec3 {
        if pred.end != PredictedEnd::Exited {
            return DVec3::NAN;
        }
        DVec3::from(pred.orbit_normal)
    }

    /// The way round for a reversal from the bank flown now: through the side of that bank
    /// (lift down through 180 deg in phase 2, lift up through 0 in phase 1): with a
    /// rate-limited actuator the shorter way from a bank near 90 deg can cross to the other
    /// side of the lift for seconds, and deep in the pull-up that decides the pass.
    fn reversal_via(&self) -> Via {
        if self.current_magnitude_rad() > std::f64::consts::FRAC_PI_2 {
            Via::LiftDown
        } else {
            Via::LiftUp
        }
    }

    /// The command of this phase held to exit with the sign `s` (phase 2: its bank; phase 1:
    /// sigma0, then sigma_d from the planned switch).
    fn held_profile(&self, nav: &Nav, s: f64) -> BankProfile {
        match (self.phase, self.switch_time_s) {
            (Phase::Two, _) => BankProfile::constant(s * self.current_magnitude_rad()),
            (_, Some(t)) if t.is_finite() => BankProfile::two_phase(
                s * self.p.sigma0_rad,
                (t - nav.t_s).max(0.0),
                s * self.sigma_d_rad,
            ),
            _ => BankProfile::constant(s * self.p.sigma0_rad),
        }
    }

    /// The command of this phase flown with the other sign to exit (through the reversal):
    /// one extra prediction per cycle in predictive lateral mode.
    fn mirror_request(&self, nav: &Nav) -> Request {
        let mut profile = self.held_profile(nav, -self.bank_sign);
        // Through lift up: the question is the final plane, and the lift-down way round from
        // a phase-2 bank near 100 deg at 15 deg/s often predicts no exit at all (the phase-2
        // re-solve that would follow is not part of the mirror), which left the logic blind
        // for 160 s of a thesis-vehicle pass and 23 deg off the plane.
        profile.via = Via::LiftUp;
        Request::Predict(PredictionRequest {
            profile,
            model: self.est.model(),
        })
    }

    /// A cycle between solves while the last one left its bracket open: in predictive
    /// lateral mode the reversal decision still runs at 1 Hz (the command flown, then its
    /// mirror when needed, as a solving cycle's first predictions: the decision's cadence
    /// is what keeps the plane), without the solve.
    fn lateral_request(&mut self, nav: &Nav) -> Request {
        if !self.open_bracket || self.p.lateral_mode != LateralMode::Predictive {
            return Request::Done;
        }
        self.mirror = Some(self.mirror_request(nav));
        self.pending = Pending::None;
        self.request(self.held_profile(nav, self.bank_sign))
    }

    /// Predictive lateral logic (after Zucchelli & Mooij's predictive lateral guidance):
    /// with e the final plane error predicted along the way the current lift pushes the
    /// orbit normal, reverse (next cycle) when the current sign held to exit ends beyond the
    /// dead band (e_current > tol) and the other sign would not carry it past the target
    /// plane (e_mirror >= 0). Early in the pass either sign held to exit overshoots by
    /// degrees, so the second condition waits until one reversal can land between the target
    /// and the current side: one reversal where a single-prediction threshold reverses every
    /// cycle, and after it the new sign's error is on the far side of its push, so it holds
    /// (landing on the dead band's far edge instead makes a limit cycle near exit, where a
    /// reversal costs a little more than predicted). A reversal must also move the final
    /// error by a dead band (e_mirror < e_current - tol), or it only costs lift.
    ///
    /// The mirror is flown only when the first condition holds: otherwise the decision is
    /// "hold" whatever it would say (the same commands, one prediction fewer).
    fn reverses(&self, e_current: f64, e_mirror: f64) -> bool {
        let tol = self.p.lateral_inclination_tolerance_rad;
        e_current > tol && e_mirror >= 0.0 && e_mirror < e_current - tol
    }

    /// A predicted final orbit normal's error from the target plane, along the way the
    /// current lift pushes the normal, rad (NaN when the prediction did not exit).
    fn plane_error_rad(&self, nav: &Nav, normal: DVec3) -> f64 {
        // Lift towards `right` moves the orbit normal along r x right.
        let right = nav.v_rel.cross(nav.r).normalize_or_zero() * self.bank_sign;
        let push = nav.r.cross(right).normalize_or_zero();
        (normal - self.plane_normal).dot(push)
    }

    /// The corrector period now: phase 1 re-solves after a fraction of the time left to
    /// the switch, phase 2 after the doubling period (both within [corrector_period_s,
    /// max_corrector_period_s]).
    fn solve_period_s(&self, nav: &Nav) -> f64 {
        let p = &self.p;
        let period = match (self.phase, self.switch_time_s) {
            (Phase::One, Some(t)) if t.is_finite() => (p.switch_solve_fraction * (t - nav.t_s))
                .clamp(p.corrector_period_s, p.max_corrector_period_s),
            _ => self.period_s,
        };
        match p.lateral_mode {
            // The reversal decision needs the final plane this often.
            LateralMode::Predictive => period.min(p.predictive_lateral_period_s),
            LateralMode::Corridor => period,
        }
    }

    /// A prediction of the cycle's solve: the search it belongs to takes its next step.
    fn on_solve_prediction(&mut self, nav: &Nav, pred: &Prediction) -> Request {
        self.predicted_apoapsis_km = pred.apoapsis_altitude_km;
        let p = Arc::clone(&self.p);
        match std::mem::replace(&mut self.pending, Pending::None) {
            Pending::PassLength => {
                self.pass_end_s = nav.t_s + pred.duration_s;
                if miss(&p, pred) <= 0.0 {
                    // sigma0 to exit does not overshoot: never switch (yet); look again
                    // next cycle.
                    self.switch_time_s = Some(f64::INFINITY);
                    self.unconverged = true;
                    return Request::Done;
                }
                // The first bracket, as fractions of the pass from entry.
                let [a, b] = p.switch_bracket_fraction;
                let (lo, hi) = (
                    (a * self.pass_end_s).max(nav.t_s),
                    (b * self.pass_end_s).max(nav.t_s),
                );
                let mut spec = self.spec(
                    nav.t_s,
                    self.pass_end_s,
                    p.switch_time_tolerance_s,
                    None,
                    (hi - lo).max(p.guidance_period_s),
                );
                spec.max_iter += 1;
                let (rs, step) = RootSearch::new(lo, spec);
                self.pending = Pending::Switch(rs);
                self.step_switch(nav, step)
            }
            Pending::Switch(mut rs) => {
                if pred.end == PredictedEnd::Exited {
                    self.pass_end_s = self.pass_end_s.max(nav.t_s + pred.duration_s);
                }
                let step = rs.feed(miss(&p, pred));
                self.pending = Pending::Switch(rs);
                self.step_switch(nav, step)
            }
            Pending::Parabola {
                center,
                d,
                mut costs,
                next,
            } => {
                costs[next] = cost_m_s(&p, pred);
                if next < 2 {
                    self.pending = Pending::Parabola {
                        center,
                        d,
                        costs,
                        next: next + 1,
                    };
                    let t = center + d * next as f64;
                    return self.switch_profile(nav, t);
                }
                let t = parabola_step(
                    center,
                    d,
                    costs[0],
                    costs[1],
                    costs[2],
                    p.mode2_max_step_probes * d,
                );
                self.switch_time_s = Some(t.max(nav.t_s));
                Request::Done
            }
            Pending::Bank(mut rs) => {
                let step = rs.feed(miss(&p, pred));
                self.pending = Pending::Bank(rs);
                self.step_bank(step)
            }
            Pending::None => Request::Done,
        }
    }

    fn start_cycle(&mut self, nav: &Nav) -> Request {
        match self.phase {
            Phase::One => self.start_phase_one(nav),
            _ => self.start_phase_two(),
        }
    }
}

impl LaneGuidance for FnpagLane {
    fn initial_bank_rad(&self) -> f64 {
        self.p.sigma0_rad
    }

    fn begin(&mut self, nav: &Nav) -> Request {
        self.commanding = false;
        self.pending = Pending::None;
        self.mirror = None;
        self.held = None;
        if self.phase == Phase::Exit {
            return Request::Done;
        }
        let sensed = self.est.update(nav, &self.p.estimator);
        if self.phase == Phase::Entry {
            if sensed.g_load < self.p.guidance_min_g_load {
                return Request::Done;
            }
            self.phase = Phase::One;
        }
        self.commanding = true;
        let reverse = match self.p.lateral_mode {
            LateralMode::Corridor => corridor_reversal(
                nav,
                self.plane_normal,
                self.bank_sign,
                self.p.lateral_margin,
            ),
            LateralMode::Predictive => std::mem::take(&mut self.reverse_next),
        };
        if reverse {
            self.bank_sign = -self.bank_sign;
            self.reversals += 1;
            self.via = self.reversal_via();
        } else if nav.bank_rad * self.bank_sign > 0.0 {
            self.via = Via::Shorter; // the reversal is over
        }
        // The switch time has come (to the nearest cycle): phase 2.
        let half = 0.5 * self.p.guidance_period_s;
        let mut switched = false;
        if self.phase == Phase::One && self.switch_time_s.is_some_and(|t| t <= nav.t_s + half) {
            self.phase = Phase::Two;
            self.phase_change_time_s = Some(nav.t_s);
            switched = true;
        }
        // Between corrector cycles the last solution holds (a new phase or a reversal
        // re-solves at once).
        let due = self
            .last_solve_s
            .is_none_or(|t| nav.t_s - t >= self.solve_period_s(nav) - half);
        if !(due || switched || reverse || self.unconverged) {
            return self.lateral_request(nav);
        }
        self.last_solve_s = Some(nav.t_s);
        if self.p.lateral_mode == LateralMode::Predictive {
            // Built as the cycle begins (its profile reads the state before this cycle's
            // solve), flown after the first prediction when that says it is needed.
            self.mirror = Some(self.mirror_request(nav));
        }
        self.start_cycle(nav)
    }

    fn on_prediction(&mut self, nav: &Nav, pred: &Prediction) -> Request {
        if let Some((first, e_current)) = self.held.take() {
            // `pred` is the mirror; the held first prediction goes on to the solve.
            let e_mirror = self.plane_error_rad(nav, Self::predicted_normal(pred));
            self.reverse_next |= self.reverses(e_current, e_mirror);
            return self.on_solve_prediction(nav, &first);
        }
        // The cycle's first prediction (the current sign held to exit).
        if let Some(mirror) = self.mirror.take() {
            let e_current = self.plane_error_rad(nav, Self::predicted_normal(pred));
            if e_current > self.p.lateral_inclination_tolerance_rad {
                self.held = Some((*pred, e_current));
                return mirror;
            }
        }
        self.on_solve_prediction(nav, pred)
    }

    fn finish(&mut self, nav: &Nav) -> Option<BankCommand> {
        if !self.commanding {
            return None;
        }
        // A solution that puts the switch at this cycle takes effect now.
        let half = 0.5 * self.p.guidance_period_s;
        if self.phase == Phase::One && self.switch_time_s.is_some_and(|t| t <= nav.t_s + half) {
            self.phase = Phase::Two;
            self.phase_change_time_s = Some(nav.t_s);
        }
        let magnitude = match self.phase {
            Phase::Two => self.bank_d_rad,
            _ => self.p.sigma0_rad,
        };
        Some(BankCommand {
            bank_rad: self.bank_sign * magnitude,
            via: self.via,
        })
    }

    fn mark_exit(&mut self) {
        self.phase = Phase::Exit;
    }

    fn telemetry(&self) -> Telemetry {
        let desired = match self.phase {
            Phase::Two => self.bank_d_rad,
            _ => self.p.sigma0_rad,
        };
        Telemetry {
            phase: self.phase.as_str(),
            desired_bank_rad: self.bank_sign * desired,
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
