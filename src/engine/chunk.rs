//! One chunk of a batch: several lane groups stepped in lockstep, each lane refilled from
//! the chunk's queue of cases as soon as its case ends. Closed loop, every lane of every
//! group that reaches a command pass runs its guidance in the same step, and all their
//! prediction requests fly densely packed in the shared predictor ([`super::pass`]).

use super::case::{BankProgram, CaseSpec};
use super::config::{RunConfig, TruthIntegrator};
use super::diagnostics::{CaseDiagnostics, GuidanceDiagnostics, PerturbationDiagnostics};
use super::events;
use super::gauss_markov::{decay, normal_pairs, GmLane};
use super::group::{Group, GroupCounters, Slot};
use super::lanes::{get, lanes_of, mask_of, set, Lanes};
use super::navigation::NavLane;
use super::pass::guidance_pass;
use super::record::Trajectory;
use super::summary::{summarize_all, ExitState, LaneEnd, LaneStatus};
use super::CaseOutput;
use crate::guidance::law::{LaneStart, Via};
use aerocap_kernels::actuator::{slew, BankState};
use aerocap_kernels::{rk4, AtmosphereModel, Diagnostics, Dynamics, F64v, State, LANES};
use glam::DVec3;
use std::sync::atomic::{AtomicU64, Ordering};

/// Lane groups flown together in one chunk (`LANES` cases each): enough lanes at a pass to
/// fill the predictor's vectors. Any value gives the same bits (lanes never mix). Measured
/// (Xeon, default Monte Carlo, 4 lanes): 8 groups fill the predictor's vectors 70 % of the
/// time, 32 groups 91 %, for 10-20 % more cases/s; at 8 lanes 32 groups fill 86 %, 64 groups
/// (512 cases) 93 %, for 0-8 % more cases per CPU-second (PredGuid and FNPAG, alternated)
/// and 6 MB more peak memory on a 100,000-case Monte Carlo (64 against 57 MB).
pub const GROUPS_PER_CHUNK: usize = 64;

/// What every step of a chunk shares.
pub(super) struct StepCtx<'a> {
    pub(super) cfg: &'a RunConfig,
    pub(super) dy: Dynamics<'a, AtmosphereModel>,
    /// Atmosphere on: exits are located (and end the lane when `sim.stop_at_exit`).
    detect_exit: bool,
    iface: f64,
    /// Progress: one more per case that ends.
    done: Option<&'a AtomicU64>,
}

impl Group {
    fn new(cfg: &RunConfig) -> Group {
        Group {
            lanes: Lanes::idle(cfg),
            slots: Default::default(),
            ended: Vec::with_capacity(LANES),
        }
    }

    /// Summarize the ended lanes into `out` (at a full vector of them, or at the end).
    fn flush_ended(&mut self, ctx: &StepCtx, out: &mut [Option<CaseOutput>], at_least: usize) {
        if self.ended.is_empty() || self.ended.len() < at_least {
            return;
        }
        let (lanes, ends): (Vec<_>, Vec<_>) = self
            .ended
            .drain(..)
            .map(|(case, end, trajectory)| ((case, trajectory), end))
            .unzip();
        let summaries = summarize_all(ctx.cfg, ends);
        for ((case, trajectory), summary) in lanes.into_iter().zip(summaries) {
            out[case] = Some(CaseOutput {
                summary,
                trajectory,
            });
            if let Some(d) = ctx.done {
                d.fetch_add(1, Ordering::Relaxed);
            }
        }
    }

    fn active_flags(&self) -> [bool; LANES] {
        std::array::from_fn(|i| self.slots[i].is_some())
    }

    /// Put case `index` into the free lane `lane`.
    fn load(&mut self, cfg: &RunConfig, lane: usize, cases: &[CaseSpec], index: usize) {
        let c = &cases[index];
        let (r0, v0) = (DVec3::from(c.r0_km), DVec3::from(c.v0_km_s));
        let target_normal = cfg.target_plane.normal(r0, v0);
        let guidance = match (&c.bank, cfg.guidance.as_ref()) {
            (BankProgram::ClosedLoop, Some(law)) => Some(law.new_lane(&LaneStart {
                r0,
                v0,
                target_plane_normal: target_normal,
                nominal_ballistic_coefficient_kg_m2: c.nominal_ballistic_coefficient_kg_m2,
                nominal_lift_to_drag: c.nominal_lift_to_drag,
            })),
            _ => None,
        };
        let bank = guidance
            .as_ref()
            .map_or_else(|| c.bank.bank_at_rad(0.0), |g| g.initial_bank_rad());
        self.lanes.load(cfg, lane, c, bank);
        let gm = c.density_gm.map(|spec| GmLane::new(spec, c.density_scale));
        let diag = guidance.is_some().then(GuidanceDiagnostics::new);
        let perturbation = gm.is_some().then(PerturbationDiagnostics::default);
        self.slots[lane] = Some(Slot {
            nominal_beta_kg_m2: c.nominal_ballistic_coefficient_kg_m2,
            diag,
            perturbation,
            gm,
            profile_weight: c.density_profile_weight,
            base_density_scale: c.density_scale,
            density_step: c.density_step,
            case: index,
            steps: 0,
            passes: 0,
            trajectory: c
                .record
                .then(|| Trajectory::new(c.r0_km, c.v0_km_s, c.trajectory_sink.clone())),
            guidance,
            predictions: 0,
            predictor_steps: 0,
            exit: None,
            target_normal,
            nav: c.navigation.map(NavLane::new),
        });
        if let Some(k) = self.slots[lane]
            .as_ref()
            .and_then(|s| s.density_scale(cfg, c.r0_km, 0.0))
        {
            set(&mut self.lanes.p.density_scale, lane, k);
        }
    }

    /// Entry samples of lanes that have just been loaded and record a trajectory.
    fn record_entries(&mut self, ctx: &StepCtx) {
        if !self.slots.iter().any(|s| {
            s.as_ref()
                .is_some_and(|s| s.trajectory.is_some() && s.steps == 0)
        }) {
            return;
        }
        let d = ctx.dy.diagnostics(&self.lanes.y, &self.lanes.p);
        for (lane, slot) in self.slots.iter_mut().enumerate() {
            if let Some(s) = slot.as_mut().filter(|s| s.steps == 0) {
                let tel = s.guidance.as_ref().map(|g| g.telemetry());
                let sample = self.lanes.sample(lane, &d, tel, false);
                if let Some(tr) = s.trajectory.as_mut() {
                    tr.push(ctx.cfg, &sample);
                }
            }
        }
    }

    /// Open-loop schedules command the bank in force at the step start.
    fn schedule_commands(&mut self, ctx: &StepCtx, cases: &[CaseSpec]) {
        for (lane, slot) in self.slots.iter_mut().enumerate() {
            if let Some(s) = slot.as_mut() {
                let prog = &cases[s.case].bank;
                if prog.is_schedule() {
                    let b = prog.bank_at_rad(get(self.lanes.t, lane));
                    if b != get(self.lanes.bank_cmd, lane) {
                        self.lanes.command(ctx.cfg, lane, b, Via::Shorter);
                    }
                }
            }
        }
    }

    /// Every active lane's integration to the chunk's next step, with events and lane ends.
    fn step(
        &mut self,
        ctx: &StepCtx,
        cases: &[CaseSpec],
        out: &mut [Option<CaseOutput>],
        counters: &mut GroupCounters,
    ) {
        match ctx.cfg.integrator {
            TruthIntegrator::Rk4 => self.step_rk4(ctx, out, counters),
            TruthIntegrator::Adaptive(a) => self.advance_adaptive(ctx, cases, out, counters, a),
        }
    }

    /// One fixed RK4 step of every active lane.
    fn step_rk4(
        &mut self,
        ctx: &StepCtx,
        out: &mut [Option<CaseOutput>],
        counters: &mut GroupCounters,
    ) {
        let cfg = ctx.cfg;
        let dy = &ctx.dy;
        let active = mask_of(self.active_flags());
        let h = F64v::splat(cfg.step_s).min(F64v::splat(cfg.max_time_s) - self.lanes.t);
        self.advance_density(ctx, h, active);
        let act1 = self.slew_actuator(cfg, active, h);
        dead_reckoning(dy, &self.lanes, &mut self.slots, active, h);
        let (y1, d0) = rk4::step_with_diagnostics(dy, &self.lanes.y, &self.lanes.p, h);
        counters.group_steps += 1;
        counters.group_derivative_evals += 4;
        self.lanes.accumulate(active, &d0);
        // Every fixed step lasts as long (a time limit's last aside): equal weights.
        self.perturbation_step(active, &d0, F64v::ONE);
        let (y0, p) = (self.lanes.y, self.lanes.p);
        let t1 = self.lanes.t + h;
        let located = self.locate_events(ctx, active, h, t1, y1, &d0, counters, |tau| {
            rk4::step(dy, &y0, &p, tau)
        });
        let ev = self.commit(ctx, active, h, act1, located);
        self.finish_step(ctx, active, &ev, out, counters);
    }

    /// The actuator: the bank at mid-step is what the step flies (None: ideal actuator).
    pub(super) fn slew_actuator(
        &mut self,
        cfg: &RunConfig,
        active: F64v,
        h: F64v,
    ) -> Option<BankState> {
        if cfg.actuator.is_ideal() {
            return None;
        }
        let lanes = &mut self.lanes;
        let (a1, mid) = slew(lanes.act, lanes.bank_cmd, lanes.via, h, cfg.actuator);
        let (s, c) = mid.sin_cos();
        lanes.p.cos_bank = active.select(c, lanes.p.cos_bank);
        lanes.p.sin_bank = active.select(s, lanes.p.sin_bank);
        Some(a1)
    }

    /// The perturbation flown over the step by the lanes of `m`, with its weight.
    pub(super) fn perturbation_step(&mut self, m: F64v, d0: &Diagnostics, weight: F64v) {
        for lane in lanes_of(m) {
            if let Some(s) = self.slots[lane].as_mut() {
                if let (Some(p), Some(g)) = (s.perturbation.as_mut(), s.gm.as_ref()) {
                    p.step(
                        g.delta(),
                        get(d0.dynamic_pressure_pa, lane),
                        get(weight, lane),
                    );
                }
            }
        }
    }

    /// Step counts of the lanes that stepped, and the samples and lane ends.
    pub(super) fn finish_step(
        &mut self,
        ctx: &StepCtx,
        stepped: F64v,
        ev: &Events,
        out: &mut [Option<CaseOutput>],
        counters: &mut GroupCounters,
    ) {
        let mut any_record = false;
        for lane in lanes_of(stepped) {
            let s = self.slots[lane].as_mut().expect("active lane has a slot");
            s.steps += 1;
            any_record |= s.trajectory.is_some();
        }
        counters.lane_steps += stepped.to_bitmask().count_ones() as u64;
        if any_record || ev.ended.any() || ev.exit.any() {
            self.end_of_step(ctx, ev, out);
        }
    }

    /// The Gauss-Markov density: advance by this step's planet-relative path length; with the
    /// profile factor at the step's start altitude, held over the step.
    pub(super) fn advance_density(&mut self, ctx: &StepCtx, h: F64v, m: F64v) {
        let lanes = &mut self.lanes;
        let phi = self
            .slots
            .iter()
            .flatten()
            .any(|s| s.gm.is_some())
            .then(|| {
                let inv_l = F64v::new(std::array::from_fn(|i| {
                    self.slots[i]
                        .as_ref()
                        .and_then(|s| s.gm.as_ref())
                        .map_or(0.0, GmLane::inverse_length_per_km)
                }));
                decay(ctx.dy.relative_velocity(&lanes.y).norm() * h, inv_l)
            });
        let pairs = phi.and_then(|_| gm_pairs(&mut self.slots, m));
        for lane in lanes_of(m) {
            let Some(s) = self.slots[lane].as_mut() else {
                continue;
            };
            let first = s.steps == 0;
            if let (Some(g), Some(phi), false) = (s.gm.as_mut(), phi, first) {
                let pair = pairs.map(|(a, b)| (get(a, lane), get(b, lane)));
                g.advance_with(get(phi, lane), pair.filter(|_| g.wants_pair()));
            }
            if let Some(k) = s.density_scale(ctx.cfg, lanes.y.r.lane(lane), get(lanes.t, lane)) {
                set(&mut lanes.p.density_scale, lane, k);
            }
        }
    }

    /// The step's crashes and exits, located on the surface or the interface (`step(tau)`:
    /// the step's kernel from its start over tau; `t1`: each lane's time at the step's end).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn locate_events(
        &self,
        ctx: &StepCtx,
        active: F64v,
        h: F64v,
        mut t1: F64v,
        mut y1: State,
        d0: &Diagnostics,
        counters: &mut GroupCounters,
        step: impl Fn(F64v) -> State,
    ) -> Located {
        let lanes = &self.lanes;
        let radius = F64v::splat(ctx.cfg.planet.radius_km);
        let alt1 = y1.r.norm() - radius;
        let crash = active & alt1.simd_le(F64v::ZERO);
        let inside = mask_of(lanes.inside);
        let exit = if ctx.detect_exit {
            active & inside & !crash & alt1.simd_ge(F64v::splat(ctx.iface))
        } else {
            F64v::ZERO
        };
        let event = crash | exit;
        if event.any() {
            let target = crash.select(F64v::ZERO, F64v::splat(ctx.iface));
            let (ye, tau, evals) = events::locate(
                &ctx.dy,
                &lanes.y,
                h,
                target,
                d0.altitude_km - target,
                alt1 - target,
                event,
                step,
            );
            counters.group_derivative_evals += ctx.cfg.integrator.location_evals() * evals;
            y1 = State::select(event, &ye, &y1);
            t1 = event.select(lanes.t + tau, t1);
        }
        Located {
            y1,
            t1,
            alt1,
            crash,
            exit,
        }
    }

    /// Commit the finite lanes' steps, arm or clear their interface flags, and say which
    /// lanes end.
    pub(super) fn commit(
        &mut self,
        ctx: &StepCtx,
        active: F64v,
        h: F64v,
        act1: Option<BankState>,
        at: Located,
    ) -> Events {
        let cfg = ctx.cfg;
        let lanes = &mut self.lanes;
        let event = at.crash | at.exit;
        let finite = at.y1.finite_mask() & at.t1.is_finite();
        let commit = active & finite;
        let failed = active & !finite;
        lanes.y = State::select(commit, &at.y1, &lanes.y);
        lanes.t = commit.select(at.t1, lanes.t);
        if let Some(a1) = act1 {
            lanes.act.bank_rad = commit.select(a1.bank_rad, lanes.act.bank_rad);
            lanes.act.rate_rad_s = commit.select(a1.rate_rad_s, lanes.act.rate_rad_s);
        }
        let time_up = lanes.t.simd_ge(F64v::splat(cfg.max_time_s));
        let stops = if cfg.stop_at_exit { event } else { at.crash };
        let ended = active & (stops | time_up | failed);
        // Located events moved their lanes' states; without one every committed lane is where
        // its step ended (only committed lanes read this).
        let alt_now = if event.any() {
            lanes.y.r.norm() - F64v::splat(cfg.planet.radius_km)
        } else {
            at.alt1
        };
        let below = alt_now.simd_lt(F64v::splat(ctx.iface)).to_bitmask();
        let exit_bits = at.exit.to_bitmask();
        for lane in lanes_of(commit) {
            // An exit clears the flag, so that only a new descent below the interface arms
            // the next one (the located exit state may sit a hair below it).
            let bit = 1 << lane;
            lanes.inside[lane] = exit_bits & bit == 0 && (lanes.inside[lane] || below & bit != 0);
        }
        Events {
            commit,
            located: event,
            ended,
            failed,
            crash: at.crash,
            exit: at.exit,
            h,
        }
    }

    /// Samples, exit marks and lane ends after a step.
    fn end_of_step(&mut self, ctx: &StepCtx, ev: &Events, out: &mut [Option<CaseOutput>]) {
        let lanes = &mut self.lanes;
        let d1 = ctx.dy.diagnostics(&lanes.y, &lanes.p);
        lanes.accumulate(ev.ended & ev.commit, &d1);
        let crash_bits = ev.crash.to_bitmask();
        let exit_bits = (ev.exit & ev.commit).to_bitmask();
        for lane in lanes_of(ev.commit) {
            let s = self.slots[lane].as_mut().expect("active lane has a slot");
            let exited = exit_bits & (1 << lane) != 0;
            if exited {
                if let Some(g) = s.guidance.as_mut() {
                    g.mark_exit();
                }
                s.exit = s.exit.or(Some(ExitState {
                    t_s: get(lanes.t, lane),
                    r: DVec3::from(lanes.y.r.lane(lane)),
                    v: DVec3::from(lanes.y.v.lane(lane)),
                }));
            }
            let tel = s.guidance.as_ref().map(|g| g.telemetry());
            if let Some(tr) = s.trajectory.as_mut() {
                tr.push(ctx.cfg, &lanes.sample(lane, &d1, tel, exited));
            }
        }
        let failed_bits = ev.failed.to_bitmask();
        for lane in lanes_of(ev.ended) {
            let s = self.slots[lane].take().expect("ended lane has a slot");
            let bit = 1 << lane;
            let (status, reason) = if failed_bits & bit != 0 {
                let t_fail = get(lanes.t, lane) + get(ev.h, lane);
                (
                    LaneStatus::Failed,
                    Some(format!(
                        "non-finite state in the step ending at t = {t_fail} s"
                    )),
                )
            } else if crash_bits & bit != 0 {
                (LaneStatus::Crashed, None)
            } else if exit_bits & bit != 0 && ctx.cfg.stop_at_exit {
                (LaneStatus::Exited, None)
            } else {
                (LaneStatus::TimeLimit, None)
            };
            let law = s
                .guidance
                .as_ref()
                .map(|g| g.counters())
                .unwrap_or_default();
            let end = LaneEnd {
                status,
                failure_reason: reason,
                t_s: get(lanes.t, lane),
                r: lanes.y.r.lane(lane),
                v: lanes.y.v.lane(lane),
                heat_load_j_cm2: get(lanes.y.heat_load_j_cm2, lane),
                min_altitude_km: get(lanes.min_alt, lane),
                peak_g_load: get(lanes.peak_g, lane),
                peak_heat_flux_w_cm2: get(lanes.peak_heat, lane),
                peak_dynamic_pressure_pa: get(lanes.peak_q, lane),
                steps: s.steps,
                phase_change_time_s: law.phase_change_time_s,
                bank_reversals: law.bank_reversals,
                guidance_predictions: s.predictions,
                predictor_steps: s.predictor_steps,
                exit: s.exit,
                target_normal: s.target_normal,
                diagnostics: CaseDiagnostics::new(s.diag.as_ref(), s.perturbation.as_ref()),
            };
            let mut trajectory = s.trajectory;
            if let Some(t) = trajectory.as_mut() {
                t.finish();
            }
            self.ended.push((s.case, end, trajectory));
        }
        self.flush_ended(ctx, out, LANES);
    }
}

/// The Box-Muller pairs of the Gauss-Markov lanes of `m` that advance this step and want
/// one, in one vector (None: no lane wants one).
fn gm_pairs(slots: &mut [Option<Slot>; LANES], m: F64v) -> Option<(F64v, F64v)> {
    let mut any = false;
    let mut u1 = [0.5; LANES];
    let mut u2 = [0.5; LANES];
    for lane in lanes_of(m) {
        let Some(s) = slots[lane].as_mut().filter(|s| s.steps > 0) else {
            continue;
        };
        if let Some(g) = s.gm.as_mut().filter(|g| g.wants_pair()) {
            (u1[lane], u2[lane]) = g.pair_uniforms();
            any = true;
        }
    }
    any.then(|| normal_pairs(F64v::new(u1), F64v::new(u2)))
}

/// Navigation errors grow over the step with the sensed acceleration at its start (only
/// lanes that carry errors; the others read the truth).
pub(super) fn dead_reckoning(
    dy: &Dynamics<'_, AtmosphereModel>,
    lanes: &Lanes,
    slots: &mut [Option<Slot>; LANES],
    active: F64v,
    h: F64v,
) {
    if !slots.iter().flatten().any(|s| s.nav.is_some()) {
        return;
    }
    let (a_aero, _) = dy.aero_acceleration(&lanes.y, &lanes.p);
    for lane in lanes_of(active) {
        if let Some(nav) = slots[lane].as_mut().and_then(|s| s.nav.as_mut()) {
            nav.advance(DVec3::from(a_aero.lane(lane)), get(h, lane));
        }
    }
}

/// A step's end states with its crashes and exits located.
pub(super) struct Located {
    y1: State,
    t1: F64v,
    /// Altitude at the unlocated step end, km.
    alt1: F64v,
    crash: F64v,
    exit: F64v,
}

/// The masks of one step's outcome.
pub(super) struct Events {
    pub(super) commit: F64v,
    ended: F64v,
    failed: F64v,
    crash: F64v,
    exit: F64v,
    /// Lanes whose step's end a crash or exit moved.
    pub(super) located: F64v,
    h: F64v,
}

/// Fly every case of `cases` to its end; results in input order.
pub(crate) fn run_chunk(
    cfg: &RunConfig,
    cases: &[CaseSpec],
    counters: &mut GroupCounters,
    done: Option<&AtomicU64>,
) -> Vec<CaseOutput> {
    let k = cfg.lanes_per_group.clamp(1, LANES);
    let ctx = StepCtx {
        cfg,
        dy: Dynamics {
            planet: cfg.planet,
            atmosphere: &cfg.atmosphere,
            atmosphere_enabled: cfg.atmosphere_enabled,
            heating: cfg.heating,
            winds: cfg.winds.as_ref(),
        },
        detect_exit: cfg.atmosphere_enabled,
        iface: cfg.interface_altitude_km(),
        done,
    };
    let n_groups = GROUPS_PER_CHUNK.min(cases.len().div_ceil(k)).max(1);
    let mut groups: Vec<Group> = (0..n_groups).map(|_| Group::new(cfg)).collect();
    let mut out: Vec<Option<CaseOutput>> = (0..cases.len()).map(|_| None).collect();
    let mut next = 0usize;
    let law = cfg.guidance.as_deref();
    // Closed loop: refill only every `align` steps so that the lanes of a chunk reach their
    // guidance passes, and predict, in the same step.
    let align = law.map_or(1, |l| l.refill_alignment_steps());
    // Open-loop schedules are read at every step: skipped where the chunk flies none.
    let schedules = cases.iter().any(|c| c.bank.is_schedule());
    let mut step: u64 = 0;
    loop {
        if step.is_multiple_of(align) {
            for g in groups.iter_mut() {
                for lane in 0..k {
                    if g.slots[lane].is_none() && next < cases.len() {
                        g.load(cfg, lane, cases, next);
                        next += 1;
                    }
                }
            }
        }
        step += 1;
        let any_active = groups.iter().any(|g| g.slots.iter().any(Option::is_some));
        if !any_active {
            if next < cases.len() {
                counters.idle_lane_steps += (k * groups.len()) as u64;
                continue; // waiting for the refill alignment
            }
            break;
        }
        if next < cases.len() {
            for g in &groups {
                counters.idle_lane_steps +=
                    g.active_flags().iter().take(k).filter(|a| !**a).count() as u64;
            }
        }
        for g in groups.iter_mut() {
            g.record_entries(&ctx);
        }
        if let Some(law) = law {
            guidance_pass(&ctx.dy, cfg, law, k, &mut groups, counters);
        }
        for g in groups.iter_mut() {
            if g.slots.iter().any(Option::is_some) {
                if schedules {
                    g.schedule_commands(&ctx, cases);
                }
                g.step(&ctx, cases, &mut out, counters);
            }
        }
    }
    for g in groups.iter_mut() {
        g.flush_ended(&ctx, &mut out, 1);
    }
    out.into_iter()
        .map(|o| o.expect("every case ran"))
        .collect()
}
