//! One lane group: four SIMD lanes stepped in lockstep, refilled from a queue of cases.

use super::case::{BankProgram, CaseSpec, GaussMarkov};
use super::config::{RunConfig, G0_M_S2};
use super::events;
use super::record::{LaneSample, Trajectory};
use super::summary::{summarize, LaneEnd, LaneStatus};
use super::CaseOutput;
use crate::guidance::predguid::{predictor, LaneGuidance, Nav, PredGuidParams, Request};
use crate::rng::{CaseRng, STREAM_DENSITY_GM};
use aerocap_kernels::{
    aero, f64x4, rk4, DensityModel, Diagnostics, Dynamics, LaneParams, State, LANES, V3,
};
use glam::DVec3;

/// Counters for throughput reports.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct GroupCounters {
    /// RK4 steps of the whole group (each advances every lane).
    pub group_steps: u64,
    /// Sum over lanes of the steps taken while active.
    pub lane_steps: u64,
    /// Derivative evaluations of the whole group (4 per RK4 step).
    pub group_derivative_evals: u64,
    /// Predictor RK4 steps of the whole group, and summed over the lanes predicting.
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

/// A lane's Gauss-Markov density state.
struct GmLane {
    spec: GaussMarkov,
    delta: f64,
    rng: CaseRng,
    base_scale: f64,
}

impl GmLane {
    fn new(spec: GaussMarkov, base_scale: f64) -> GmLane {
        let mut rng = CaseRng::new(spec.seed, spec.case_id, STREAM_DENSITY_GM);
        let delta = spec.sigma * rng.normal();
        GmLane {
            spec,
            delta,
            rng,
            base_scale,
        }
    }
    fn scale(&self) -> f64 {
        (self.base_scale * (1.0 + self.delta)).max(0.0)
    }
    fn advance(&mut self, path_km: f64) {
        let phi = (-path_km / self.spec.correlation_length_km).exp();
        self.delta =
            phi * self.delta + self.spec.sigma * (1.0 - phi * phi).sqrt() * self.rng.normal();
    }
}

struct Slot {
    gm: Option<GmLane>,
    case: usize,
    steps: u64,
    bank_rad: f64,
    trajectory: Option<Trajectory>,
    guidance: Option<Box<LaneGuidance>>,
}

#[inline]
fn set(v: &mut f64x4, lane: usize, x: f64) {
    let mut a = v.to_array();
    a[lane] = x;
    *v = f64x4::new(a);
}

#[inline]
fn get(v: f64x4, lane: usize) -> f64 {
    v.to_array()[lane]
}

fn mask_of(flags: [bool; LANES]) -> f64x4 {
    let ones = f64::from_bits(u64::MAX);
    f64x4::new(flags.map(|f| if f { ones } else { 0.0 }))
}

fn lanes_of(mask: f64x4) -> impl Iterator<Item = usize> {
    let bits = mask.to_bitmask();
    (0..LANES).filter(move |i| bits & (1 << i) != 0)
}

/// SoA storage for the lanes of one group.
struct Lanes {
    y: State,
    p: LaneParams,
    t: f64x4,
    inside: [bool; LANES],
    min_alt: f64x4,
    peak_g: f64x4,
    peak_heat: f64x4,
    peak_q: f64x4,
}

impl Lanes {
    fn idle(cfg: &RunConfig) -> Lanes {
        // A benign parked state (1000 km up, circular-ish) so idle lanes stay finite.
        let r = cfg.planet.radius_km + 1000.0;
        let v = (cfg.planet.mu_km3_s2 / r).sqrt();
        Lanes {
            y: State {
                r: V3::splat([r, 0.0, 0.0]),
                v: V3::splat([0.0, v, 0.0]),
                heat_load_j_cm2: f64x4::ZERO,
            },
            p: LaneParams {
                inv_beta_m2_kg: f64x4::splat(1e-3),
                lift_to_drag: f64x4::ZERO,
                cos_bank: f64x4::ONE,
                sin_bank: f64x4::ZERO,
                density_scale: f64x4::ONE,
                heat_coeff: f64x4::ZERO,
            },
            t: f64x4::ZERO,
            inside: [false; LANES],
            min_alt: f64x4::ZERO,
            peak_g: f64x4::ZERO,
            peak_heat: f64x4::ZERO,
            peak_q: f64x4::ZERO,
        }
    }

    fn load(&mut self, cfg: &RunConfig, lane: usize, c: &CaseSpec, bank_rad: f64) {
        let [x, y, z] = c.r0_km;
        let [vx, vy, vz] = c.v0_km_s;
        set(&mut self.y.r.x, lane, x);
        set(&mut self.y.r.y, lane, y);
        set(&mut self.y.r.z, lane, z);
        set(&mut self.y.v.x, lane, vx);
        set(&mut self.y.v.y, lane, vy);
        set(&mut self.y.v.z, lane, vz);
        set(&mut self.y.heat_load_j_cm2, lane, 0.0);
        set(
            &mut self.p.inv_beta_m2_kg,
            lane,
            1.0 / c.ballistic_coefficient_kg_m2,
        );
        set(&mut self.p.lift_to_drag, lane, c.lift_to_drag);
        set(&mut self.p.density_scale, lane, c.density_scale);
        set(
            &mut self.p.heat_coeff,
            lane,
            cfg.heating.coefficient(c.nose_radius_m),
        );
        self.set_bank(lane, bank_rad);
        set(&mut self.t, lane, 0.0);
        let alt0 = (x * x + y * y + z * z).sqrt() - cfg.planet.radius_km;
        self.inside[lane] = alt0 < cfg.interface_altitude_km();
        set(&mut self.min_alt, lane, f64::INFINITY);
        set(&mut self.peak_g, lane, 0.0);
        set(&mut self.peak_heat, lane, 0.0);
        set(&mut self.peak_q, lane, 0.0);
    }

    fn set_bank(&mut self, lane: usize, bank_rad: f64) {
        let (s, c) = bank_rad.sin_cos();
        set(&mut self.p.cos_bank, lane, c);
        set(&mut self.p.sin_bank, lane, s);
    }

    /// Fold the flight quantities `d` of the current states into the peaks (masked).
    #[inline(always)]
    fn accumulate(&mut self, m: f64x4, d: &Diagnostics) {
        let g = aero::g_load(d.drag_accel_m_s2, self.p.lift_to_drag, G0_M_S2);
        self.min_alt = m.select(self.min_alt.min(d.altitude_km), self.min_alt);
        self.peak_g = m.select(self.peak_g.max(g), self.peak_g);
        self.peak_heat = m.select(self.peak_heat.max(d.heat_flux_w_cm2), self.peak_heat);
        self.peak_q = m.select(self.peak_q.max(d.dynamic_pressure_pa), self.peak_q);
    }

    fn nav(&self, dy: &Dynamics<'_, impl DensityModel>, lane: usize, a_aero: &V3) -> Nav {
        let r = DVec3::from(self.y.r.lane(lane));
        let v = DVec3::from(self.y.v.lane(lane));
        Nav {
            t_s: get(self.t, lane),
            r,
            v,
            v_rel: v - DVec3::new(0.0, 0.0, dy.planet.omega_rad_s).cross(r),
            a_aero_km_s2: DVec3::from(a_aero.lane(lane)),
        }
    }

    fn sample(&self, lane: usize, d: &Diagnostics, slot: &Slot, exited: bool) -> LaneSample {
        let bank_rad = slot.bank_rad;
        let g = slot.guidance.as_deref();
        LaneSample {
            t_s: get(self.t, lane),
            r: self.y.r.lane(lane),
            v: self.y.v.lane(lane),
            heat_load_j_cm2: get(self.y.heat_load_j_cm2, lane),
            bank_rad,
            density_kg_m3: get(d.density_kg_m3, lane),
            dynamic_pressure_pa: get(d.dynamic_pressure_pa, lane),
            drag_accel_m_s2: get(d.drag_accel_m_s2, lane),
            lift_to_drag: get(self.p.lift_to_drag, lane),
            heat_flux_w_cm2: get(d.heat_flux_w_cm2, lane),
            phase: g.map_or(if exited { "exit" } else { "entry" }, |g| g.phase.as_str()),
            desired_bank_rad: g.map_or(bank_rad, |g| g.bank_sign * g.desired_bank_rad),
            predicted_apoapsis_km: g.map_or(f64::NAN, |g| g.predicted_apoapsis_km),
            density_bias_estimate: g.map_or(1.0, |g| g.density_bias),
        }
    }
}

/// One guidance pass for the lanes in `at_pass`: estimation, bank determination with all
/// requested predictions flown together in the SIMD predictor, lateral control, command.
fn guidance_pass<A: DensityModel>(
    dy: &Dynamics<'_, A>,
    pg: &PredGuidParams,
    lanes: &mut Lanes,
    slots: &mut [Option<Slot>; LANES],
    cases: &[CaseSpec],
    at_pass: [bool; LANES],
    counters: &mut GroupCounters,
) {
    // Sensed aerodynamic acceleration of the truth (what an accelerometer measures).
    let (a_aero, _) = dy.aero_acceleration(&lanes.y, &lanes.p);
    let navs: [Option<Nav>; LANES] =
        std::array::from_fn(|i| at_pass[i].then(|| lanes.nav(dy, i, &a_aero)));
    let mut req: [Request; LANES] = [Request::Done; LANES];
    for lane in 0..LANES {
        if let (Some(nav), Some(s)) = (navs[lane].as_ref(), slots[lane].as_mut()) {
            if let Some(g) = s.guidance.as_mut() {
                let h = nav.r.length() - dy.planet.radius_km;
                let model_rho = dy.atmosphere.density_scalar_kg_m3(h);
                req[lane] = g.begin(pg, nav, model_rho);
            }
        }
    }
    // Prediction rounds: every lane that asks flies in the same masked batch.
    let mut pp = LaneParams {
        heat_coeff: f64x4::ZERO,
        ..lanes.p
    };
    loop {
        let asking: [bool; LANES] =
            std::array::from_fn(|i| matches!(req[i], Request::Predict { .. }));
        if !asking.iter().any(|&a| a) {
            break;
        }
        for lane in 0..LANES {
            if let (Request::Predict { bank_rad }, Some(s)) = (req[lane], slots[lane].as_ref()) {
                let g = s.guidance.as_deref().expect("predicting lane has guidance");
                let c = &cases[s.case];
                let (sb, cb) = bank_rad.sin_cos();
                set(&mut pp.cos_bank, lane, cb);
                set(&mut pp.sin_bank, lane, sb);
                set(
                    &mut pp.inv_beta_m2_kg,
                    lane,
                    1.0 / c.nominal_ballistic_coefficient_kg_m2,
                );
                set(&mut pp.lift_to_drag, lane, g.lift_to_drag);
                set(&mut pp.density_scale, lane, g.density_bias);
            }
        }
        let pred = predictor::predict(
            dy,
            &lanes.y,
            &pp,
            mask_of(asking),
            pg.predictor_step_s,
            pg.predictor_max_time_s,
        );
        counters.predictor_group_steps += pred.group_steps;
        counters.group_derivative_evals += 4 * pred.group_steps;
        for lane in 0..LANES {
            if asking[lane] {
                counters.predictor_lane_steps += pred.steps[lane];
                let s = slots[lane].as_mut().expect("asking lane has a slot");
                let g = s.guidance.as_mut().expect("asking lane has guidance");
                let nav = navs[lane].as_ref().expect("asking lane has nav");
                req[lane] =
                    g.on_prediction(pg, nav, pred.apoapsis_altitude_km[lane], pred.steps[lane]);
            }
        }
    }
    for lane in 0..LANES {
        if let (Some(nav), Some(s)) = (navs[lane].as_ref(), slots[lane].as_mut()) {
            if let Some(b) = s.guidance.as_mut().and_then(|g| g.finish(pg, nav)) {
                s.bank_rad = b;
                lanes.set_bank(lane, b);
            }
        }
    }
}

/// Fly every case of `cases` to its end; results in input order.
pub(crate) fn run_chunk(
    cfg: &RunConfig,
    cases: &[CaseSpec],
    counters: &mut GroupCounters,
) -> Vec<CaseOutput> {
    let k = cfg.lanes_per_group.clamp(1, LANES);
    let dy = Dynamics {
        planet: cfg.planet,
        atmosphere: &cfg.atmosphere,
        atmosphere_enabled: cfg.atmosphere_enabled,
        heating: cfg.heating,
    };
    let iface = cfg.interface_altitude_km();
    let detect_exit = cfg.atmosphere_enabled && cfg.stop_at_exit;
    let radius = f64x4::splat(cfg.planet.radius_km);
    let dt = f64x4::splat(cfg.step_s);
    let t_max = f64x4::splat(cfg.max_time_s);

    let mut out: Vec<Option<CaseOutput>> = (0..cases.len()).map(|_| None).collect();
    let mut slots: [Option<Slot>; LANES] = Default::default();
    let mut lanes = Lanes::idle(cfg);
    let mut next = 0usize;
    let pg = cfg.predguid.as_ref();
    // Closed loop: refill only every `align` group steps so that the lanes of a group reach
    // their guidance passes, and predict, in the same group steps.
    let align = pg.map_or(1, |p| p.refill_alignment_steps());
    let mut group_step: u64 = 0;

    loop {
        // Refill free lanes; a newly loaded lane records its entry sample.
        let mut loaded = false;
        let can_load = group_step.is_multiple_of(align);
        for (lane, slot) in slots.iter_mut().enumerate().take(k) {
            if slot.is_none() && next < cases.len() && can_load {
                let c = &cases[next];
                let guidance = match (&c.bank, pg) {
                    (BankProgram::PredGuid, Some(p)) => Some(Box::new(LaneGuidance::new(
                        p,
                        DVec3::from(c.r0_km),
                        DVec3::from(c.v0_km_s),
                        c.nominal_ballistic_coefficient_kg_m2,
                        c.nominal_lift_to_drag,
                    ))),
                    _ => None,
                };
                let bank = guidance
                    .as_ref()
                    .map_or_else(|| c.bank.bank_at_rad(0.0), |g| g.commanded_bank_rad);
                lanes.load(cfg, lane, c, bank);
                let gm = c.density_gm.map(|spec| GmLane::new(spec, c.density_scale));
                if let Some(g) = gm.as_ref() {
                    set(&mut lanes.p.density_scale, lane, g.scale());
                }
                *slot = Some(Slot {
                    gm,
                    case: next,
                    steps: 0,
                    bank_rad: bank,
                    trajectory: c.record.then(|| Trajectory::new(c.r0_km, c.v0_km_s)),
                    guidance,
                });
                next += 1;
                loaded = true;
            }
        }
        group_step += 1;
        let active_flags: [bool; LANES] = std::array::from_fn(|i| slots[i].is_some());
        if !active_flags.iter().any(|&a| a) {
            if next < cases.len() {
                counters.idle_lane_steps += k as u64;
                continue; // waiting for the refill alignment
            }
            break;
        }
        if next < cases.len() {
            counters.idle_lane_steps += active_flags.iter().take(k).filter(|a| !**a).count() as u64;
        }
        let active = mask_of(active_flags);
        if loaded
            && slots.iter().any(|s| {
                s.as_ref()
                    .is_some_and(|s| s.trajectory.is_some() && s.steps == 0)
            })
        {
            let d = dy.diagnostics(&lanes.y, &lanes.p);
            for (lane, slot) in slots.iter_mut().enumerate() {
                if let Some(s) = slot.as_mut().filter(|s| s.steps == 0) {
                    let sample = lanes.sample(lane, &d, s, false);
                    if let Some(tr) = s.trajectory.as_mut() {
                        tr.push(cfg, &sample);
                    }
                }
            }
        }

        // Closed loop: lanes at a command pass run PredGuid.
        if let Some(p) = pg {
            let at_pass: [bool; LANES] = std::array::from_fn(|i| {
                slots[i]
                    .as_ref()
                    .is_some_and(|s| s.guidance.is_some() && s.steps % p.command_every_steps == 0)
            });
            if at_pass.iter().any(|&a| a) {
                guidance_pass(&dy, p, &mut lanes, &mut slots, cases, at_pass, counters);
            }
        }
        // Open-loop bank programs: the bank in force at the step start.
        for (lane, slot) in slots.iter_mut().enumerate() {
            if let Some(s) = slot.as_mut() {
                let prog = &cases[s.case].bank;
                if prog.is_schedule() {
                    let b = prog.bank_at_rad(get(lanes.t, lane));
                    if b != s.bank_rad {
                        s.bank_rad = b;
                        lanes.set_bank(lane, b);
                    }
                }
            }
        }

        let h = dt.min(t_max - lanes.t);
        // Gauss-Markov density: advance by this step's path length, hold over the step.
        for (lane, slot) in slots.iter_mut().enumerate() {
            let Some(s) = slot.as_mut() else { continue };
            let first = s.steps == 0;
            if let Some(g) = s.gm.as_mut() {
                if !first {
                    let v = DVec3::from(lanes.y.v.lane(lane));
                    let r = DVec3::from(lanes.y.r.lane(lane));
                    let v_rel = v - DVec3::new(0.0, 0.0, cfg.planet.omega_rad_s).cross(r);
                    g.advance(v_rel.length() * get(h, lane));
                }
                set(&mut lanes.p.density_scale, lane, g.scale());
            }
        }
        let (mut y1, d0) = rk4::step_with_diagnostics(&dy, &lanes.y, &lanes.p, h);
        counters.group_steps += 1;
        counters.group_derivative_evals += 4;
        lanes.accumulate(active, &d0);

        let alt1 = y1.r.norm() - radius;
        let crash = active & alt1.simd_le(f64x4::ZERO);
        let inside = mask_of(lanes.inside);
        let exit = if detect_exit {
            active & inside & !crash & alt1.simd_ge(f64x4::splat(iface))
        } else {
            f64x4::ZERO
        };
        let event = crash | exit;
        let mut t1 = lanes.t + h;
        if event.any() {
            let target = crash.select(f64x4::ZERO, f64x4::splat(iface));
            let (ye, tau, evals) = events::locate(
                &dy,
                &lanes.y,
                &lanes.p,
                h,
                target,
                d0.altitude_km - target,
                alt1 - target,
                event,
            );
            counters.group_derivative_evals += 4 * evals;
            y1 = State::select(event, &ye, &y1);
            t1 = event.select(lanes.t + tau, t1);
        }
        let finite = y1.finite_mask() & t1.is_finite();
        let commit = active & finite;
        let failed = active & !finite;
        lanes.y = State::select(commit, &y1, &lanes.y);
        lanes.t = commit.select(t1, lanes.t);
        let time_up = lanes.t.simd_ge(t_max);
        let ended = active & (event | time_up | failed);

        let alt_now = lanes.y.r.norm() - radius;
        let below = alt_now.simd_lt(f64x4::splat(iface)).to_bitmask();
        for lane in lanes_of(commit) {
            lanes.inside[lane] |= below & (1 << lane) != 0;
        }
        let mut any_record = false;
        for lane in lanes_of(active) {
            let s = slots[lane].as_mut().expect("active lane has a slot");
            s.steps += 1;
            any_record |= s.trajectory.is_some();
        }
        counters.lane_steps += active.to_bitmask().count_ones() as u64;

        if any_record || ended.any() {
            let d1 = dy.diagnostics(&lanes.y, &lanes.p);
            lanes.accumulate(ended & commit, &d1);
            let crash_bits = crash.to_bitmask();
            let exit_bits = exit.to_bitmask();
            for lane in lanes_of(commit) {
                let s = slots[lane].as_mut().expect("active lane has a slot");
                if exit_bits & (1 << lane) != 0 {
                    if let Some(g) = s.guidance.as_mut() {
                        g.mark_exit();
                    }
                }
                if s.trajectory.is_some() {
                    let sample = lanes.sample(lane, &d1, s, exit_bits & (1 << lane) != 0);
                    s.trajectory.as_mut().expect("checked").push(cfg, &sample);
                }
            }
            let failed_bits = failed.to_bitmask();
            for lane in lanes_of(ended) {
                let s = slots[lane].take().expect("ended lane has a slot");
                let bit = 1 << lane;
                let (status, reason) = if failed_bits & bit != 0 {
                    let t_fail = get(lanes.t, lane) + get(h, lane);
                    (
                        LaneStatus::Failed,
                        Some(format!(
                            "non-finite state in the step ending at t = {t_fail} s"
                        )),
                    )
                } else if crash_bits & bit != 0 {
                    (LaneStatus::Crashed, None)
                } else if exit_bits & bit != 0 {
                    (LaneStatus::Exited, None)
                } else {
                    (LaneStatus::TimeLimit, None)
                };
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
                    phase_change_time_s: s.guidance.as_ref().and_then(|g| g.phase_change_time_s),
                    bank_reversals: s.guidance.as_ref().map_or(0, |g| g.reversals),
                    guidance_predictions: s.guidance.as_ref().map_or(0, |g| g.predictions),
                    predictor_steps: s.guidance.as_ref().map_or(0, |g| g.predictor_steps),
                };
                out[s.case] = Some(CaseOutput {
                    summary: summarize(cfg, end),
                    trajectory: s.trajectory,
                });
            }
        }
    }
    out.into_iter()
        .map(|o| o.expect("every case ran"))
        .collect()
}
