//! The adaptive truth (`sim.integrator = "adaptive"`): Dormand-Prince 5(4) steps
//! (`aerocap_kernels::rk45`), each lane on its own error-controlled step sequence in the
//! lockstep group (a lane that has arrived waits masked, a rejected step is retried shorter).
//!
//! What the fixed step does on its grid stays on it: a lane's step ends on its next guidance
//! pass (a pass every `pass_every_steps` fixed steps of time, so that the law sees the same
//! cadence), on a bank schedule's switch, on the density step of a stress case and on the
//! time limit; while the bank moves the step is at most the fixed step (the mid-step bank the
//! actuator flies is the fixed step's approximation); a Gauss-Markov density, held over a
//! step, is advanced at least every [`GM_MAX_PATH_PER_CORRELATION_LENGTH`] of its correlation
//! length. Closed loop, a chunk step advances every lane to its next pass, so that the
//! lanes of a chunk still reach their passes, and predict, together.

use super::case::CaseSpec;
use super::chunk::{dead_reckoning, StepCtx};
use super::config::{AdaptiveTruth, RunConfig, G0_M_S2};
use super::gauss_markov::GmLane;
use super::group::{Group, GroupCounters, Slot};
use super::lanes::{get, lanes_of, mask_of, set};
use super::CaseOutput;
use aerocap_kernels::actuator::moving;
use aerocap_kernels::{aero, rk45, F64v, LANES};

/// Longest path between two updates of a held Gauss-Markov density, in correlation lengths
/// L: holding delta over a path ds misses its change, rms sigma sqrt(2 ds / L) for ds << L
/// (0.2 sigma here), and the density the flight integrates over a path S >> L differs from
/// the continuous process's in variance by about ds / L (2 %). The fixed 0.5 s step holds
/// it over 1/200 (Mars, 5 km/s, L = 500 km) to 1/40 (Neptune, 25 km/s) of L.
pub const GM_MAX_PATH_PER_CORRELATION_LENGTH: f64 = 1.0 / 50.0;

/// Relative error allowed in a sampled peak (g-load, heat flux) from the spacing of the
/// samples around it: a quarter of the 1e-3 the adaptive truth is validated to.
pub const PEAK_SAMPLING_TOLERANCE: f64 = 2.5e-4;

/// Derivative evaluations of one Dormand-Prince attempt (k1 with the diagnostics, k2..k7).
const ATTEMPT_EVALS: u64 = 7;

impl Group {
    /// Closed loop: every lane steps until its next guidance pass; open loop: one step each.
    pub(super) fn advance_adaptive(
        &mut self,
        ctx: &StepCtx,
        cases: &[CaseSpec],
        out: &mut [Option<CaseOutput>],
        counters: &mut GroupCounters,
        a: AdaptiveTruth,
    ) {
        let mut first = true;
        loop {
            let stepping = self.stepping(ctx, first);
            if !stepping.any() {
                return;
            }
            self.step_adaptive(ctx, cases, out, counters, a, stepping);
            first = false;
        }
    }

    /// The lanes still short of their next pass (closed loop), or all on the first attempt.
    fn stepping(&self, ctx: &StepCtx, first: bool) -> F64v {
        mask_of(std::array::from_fn(|lane| {
            self.slots[lane].as_ref().is_some_and(|s| {
                let pass = next_pass_s(ctx.cfg, s);
                first || (pass.is_finite() && get(self.lanes.t, lane) < pass)
            })
        }))
    }

    /// One Dormand-Prince attempt of the lanes of `active`: accepted lanes commit (events
    /// located with the same fifth-order solution), rejected ones keep their state.
    fn step_adaptive(
        &mut self,
        ctx: &StepCtx,
        cases: &[CaseSpec],
        out: &mut [Option<CaseOutput>],
        counters: &mut GroupCounters,
        a: AdaptiveTruth,
        active: F64v,
    ) {
        let cfg = ctx.cfg;
        let dy = &ctx.dy;
        let bound = self.bound_to_atmosphere(ctx);
        let (h, t1, cut) = self.step_sizes(ctx, cases, a, active, bound);
        let stepping = active.to_bitmask();
        let saved: [Option<GmLane>; LANES] = std::array::from_fn(|i| {
            let s = self.slots[i].as_ref().filter(|_| stepping & (1 << i) != 0);
            s.and_then(|s| s.gm.clone())
        });
        self.advance_density(ctx, h, active);
        let act1 = self.slew_actuator(cfg, active, h);
        let (y0, p) = (self.lanes.y, self.lanes.p);
        let rk45::TruthStep {
            y: y1,
            error: e,
            k1,
            start: d0,
            end: d1,
        } = rk45::step_with_diagnostics(dy, &y0, &p, h);
        counters.group_steps += 1;
        counters.group_derivative_evals += ATTEMPT_EVALS;
        let (er, ev) = (rk45::max_abs(e.r), rk45::max_abs(e.v));
        // The heat load is a state too: its error, in velocity tolerances.
        let eq = e.heat_load_j_cm2.abs()
            * F64v::splat(a.tolerance.velocity_km_s / a.heat_load_tolerance_j_cm2);
        // A lane bound to the atmosphere controls its heat load only (at most fixed steps).
        let (er_c, ev_c) = (bound.select(F64v::ZERO, er), bound.select(F64v::ZERO, ev));
        let (ok, next) = rk45::control(h, er_c, ev_c.max(eq), a.tolerance);
        // A non-finite error is accepted: the commit then fails the lane.
        let ok = ok | !(er.is_finite() & ev.is_finite() & eq.is_finite());
        let accepted = active & ok;
        for lane in lanes_of(active & !ok) {
            if let Some(s) = self.slots[lane].as_mut() {
                s.gm = saved[lane].clone();
            }
        }
        // After an accepted step cut short by a boundary, the next one starts from the step
        // the control wanted before the cut.
        let grown = (cut & ok).select(self.lanes.h_next.max(next), next);
        self.lanes.h_next = active.select(grown, self.lanes.h_next);
        // Peaks from the start of accepted steps only (a rejected one restarts from there).
        self.lanes.accumulate(accepted, &d0);
        dead_reckoning(dy, &self.lanes, &mut self.slots, accepted, h);
        self.perturbation_step(accepted, &d0, h);
        let located = self.locate_events(ctx, accepted, h, t1, y1, &d0, counters, |tau| {
            rk45::step_solution(dy, &y0, &k1, &p, tau)
        });
        let events = self.commit(ctx, accepted, h, act1, located);
        let g1 = aero::g_load(d1.drag_accel_m_s2, p.lift_to_drag, G0_M_S2);
        let pushed = events.commit & !events.located;
        let lanes = &mut self.lanes;
        lanes
            .samples
            .push(pushed, t1, [g1, d1.heat_flux_w_cm2, d1.dynamic_pressure_pa]);
        let peaks = [lanes.peak_g, lanes.peak_heat, lanes.peak_q];
        [lanes.peak_g, lanes.peak_heat, lanes.peak_q] = lanes.samples.refined_peaks(pushed, peaks);
        self.finish_step(ctx, accepted, &events, out, counters);
    }

    /// The lanes that can no longer leave the atmosphere: their outcome is a crash or the
    /// time limit, their orbit no longer matters, and a slow descent through thick air
    /// would take steps far below the fixed step to hold its velocity to the tolerance.
    /// They control only their heat load (and their peaks), in steps no longer than the
    /// fixed step (the step the study flies, stable there).
    ///
    /// In the rotating frame the Jacobi constant J = v_rel^2 / 2 - w^2 (x^2 + y^2) / 2 + U
    /// changes only by the work of the aerodynamic force on v_rel: drag takes it down, lift
    /// does none (still air: with a wind table no lane is bound). The zonal potential U is
    /// within mu / r sum |J_n| of the point mass's -mu / r, so a lane with
    /// v_rel^2 / 2 - w^2 (x^2 + y^2) / 2 - mu / r + mu / r sum |J_n| below
    /// -w^2 r_i^2 / 2 - mu / r_i (1 + sum |J_n|) never reaches the interface radius r_i.
    fn bound_to_atmosphere(&self, ctx: &StepCtx) -> F64v {
        if ctx.cfg.winds.is_some() || !ctx.cfg.atmosphere_enabled {
            return F64v::ZERO;
        }
        let planet = ctx.dy.planet;
        let zonal = planet.j2.abs() + planet.j3.abs() + planet.j4.abs();
        let y = &self.lanes.y;
        let w = F64v::splat(planet.omega_rad_s);
        let mu = F64v::splat(planet.mu_km3_s2);
        let v_rel = ctx.dy.relative_velocity(y).norm2();
        let axial = y.r.x * y.r.x + y.r.y * y.r.y;
        let jacobi_most =
            F64v::HALF * (v_rel - w * w * axial) - mu / y.r.norm() * F64v::splat(1.0 - zonal);
        let r_i = planet.radius_km + ctx.cfg.interface_altitude_km();
        let w2r2 = planet.omega_rad_s * planet.omega_rad_s * r_i * r_i;
        let level_least = -0.5 * w2r2 - planet.mu_km3_s2 / r_i * (1.0 + zonal);
        jacobi_most.simd_lt(F64v::splat(level_least))
    }

    /// Each lane's step, its end time (exactly on the boundary it was cut to) and the cut
    /// lanes; `bound`: the lanes bound to the atmosphere.
    fn step_sizes(
        &self,
        ctx: &StepCtx,
        cases: &[CaseSpec],
        a: AdaptiveTruth,
        active: F64v,
        bound: F64v,
    ) -> (F64v, F64v, F64v) {
        let cfg = ctx.cfg;
        let lanes = &self.lanes;
        let mut h = lanes.h_next.min(F64v::splat(a.max_step_s));
        h = bound.select(h.min(F64v::splat(cfg.step_s)), h);
        if !cfg.actuator.is_ideal() {
            let m = moving(lanes.act, lanes.bank_cmd);
            h = m.select(h.min(F64v::splat(cfg.step_s)), h);
        }
        h = h.min(lanes.samples.peak_cap(lanes.peak_g, lanes.peak_heat));
        let speed = ctx.dy.relative_velocity(&lanes.y).norm();
        let gm_path = F64v::new(std::array::from_fn(|i| {
            self.slots[i]
                .as_ref()
                .and_then(|s| s.gm.as_ref())
                .map_or(f64::INFINITY, |g| {
                    GM_MAX_PATH_PER_CORRELATION_LENGTH / g.inverse_length_per_km()
                })
        }));
        h = h.min(gm_path / speed.max(F64v::splat(1e-9)));
        let t_end = F64v::new(std::array::from_fn(|i| {
            let t = get(lanes.t, i);
            self.slots[i].as_ref().map_or(cfg.max_time_s, |s| {
                let step = s.density_step.map_or(f64::INFINITY, |d| {
                    if t < d.after_s {
                        d.after_s
                    } else {
                        f64::INFINITY
                    }
                });
                let pass = next_pass_s(ctx.cfg, s);
                let pass = if pass > t { pass } else { f64::INFINITY };
                cfg.max_time_s
                    .min(cases[s.case].bank.next_switch_s(t))
                    .min(step)
                    .min(pass)
            })
        }));
        let to_end = t_end - lanes.t;
        let cut = active & to_end.simd_le(h);
        let h = cut.select(to_end, h);
        let t1 = cut.select(t_end, lanes.t + h);
        (h, t1, cut)
    }
}

/// A lane's next guidance pass, s (infinite: none). Passes come every `pass_every_steps`
/// fixed steps of time from entry, the fixed step's cadence.
pub(super) fn next_pass_s(cfg: &RunConfig, s: &Slot) -> f64 {
    match (s.guidance.as_ref(), cfg.guidance.as_deref()) {
        (Some(_), Some(law)) => s.passes as f64 * law.pass_every_steps() as f64 * cfg.step_s,
        _ => f64::INFINITY,
    }
}

/// The g-load, heat flux and dynamic pressure at the ends of a lane's last three accepted
/// steps (newest first; NaN: none yet): the steps near a peak are bounded by them, and the
/// peak between them is read from the parabola through them.
#[derive(Debug, Clone, Copy)]
pub(super) struct Samples {
    t: [F64v; 3],
    /// [g-load, heat flux, dynamic pressure][newest first].
    x: [[F64v; 3]; 3],
}

impl Samples {
    pub fn empty() -> Samples {
        let nan = [F64v::splat(f64::NAN); 3];
        Samples {
            t: nan,
            x: [nan; 3],
        }
    }

    /// Forget lane `lane`'s samples (a new case).
    pub fn clear(&mut self, lane: usize) {
        for k in 0..3 {
            set(&mut self.t[k], lane, f64::NAN);
            for q in 0..3 {
                set(&mut self.x[q][k], lane, f64::NAN);
            }
        }
    }

    /// Add the end samples of the lanes of `m` (a step whose end an event moved adds none).
    fn push(&mut self, m: F64v, t: F64v, x: [F64v; 3]) {
        let shift = |hist: &mut [F64v; 3], new: F64v| {
            hist[2] = m.select(hist[1], hist[2]);
            hist[1] = m.select(hist[0], hist[1]);
            hist[0] = m.select(new, hist[0]);
        };
        shift(&mut self.t, t);
        for (hist, new) in self.x.iter_mut().zip(x) {
            shift(hist, new);
        }
    }

    /// The second divided difference of quantity `q` over the three samples.
    fn curvature(&self, q: usize) -> F64v {
        let (t, x) = (&self.t, &self.x[q]);
        F64v::splat(2.0) * ((x[0] - x[1]) / (t[0] - t[1]) - (x[1] - x[2]) / (t[1] - t[2]))
            / (t[0] - t[2])
    }

    /// The longest next step that samples a peak within [`PEAK_SAMPLING_TOLERANCE`]: where
    /// g-load or heat flux is at its highest so far and concave (second divided difference
    /// c < 0), a peak may lie within the step, and the nearest sample to it is within h/2:
    /// x_peak - x_sample <= |c| h^2 / 8 <= tol x gives h <= sqrt(8 tol x / |c|). Elsewhere
    /// infinite.
    fn peak_cap(&self, peak_g: F64v, peak_heat: F64v) -> F64v {
        let cap = |q: usize, peak: F64v| {
            let (c, x0) = (self.curvature(q), self.x[q][0]);
            let at_peak = c.simd_lt(F64v::ZERO) & x0.simd_ge(peak);
            let h = (F64v::splat(8.0 * PEAK_SAMPLING_TOLERANCE) * x0 / -c).sqrt();
            at_peak.select(h, F64v::splat(f64::INFINITY))
        };
        cap(0, peak_g).min(cap(1, peak_heat))
    }

    /// The peaks of the lanes of `m` whose middle sample is a local maximum, read from the
    /// parabola through the three samples: in Newton form x(t) = x1 + s (t - t1) +
    /// c/2 (t - t1)(t - t0), s the divided difference over (t1, t0), its maximum is
    /// x1 - x'(t1)^2 / (2 c), x'(t1) = s + c/2 (t1 - t0) (c < 0). The vertex lies between
    /// the outer samples: an interpolated, not an extrapolated, peak.
    fn refined_peaks(&self, m: F64v, peaks: [F64v; 3]) -> [F64v; 3] {
        let t = &self.t;
        std::array::from_fn(|q| {
            let x = &self.x[q];
            let local_max = m & x[1].simd_ge(x[0]) & x[1].simd_ge(x[2]);
            if !local_max.any() {
                return peaks[q];
            }
            let c = self.curvature(q);
            let s = (x[0] - x[1]) / (t[0] - t[1]);
            let slope_at_t1 = s - F64v::splat(0.5) * c * (t[0] - t[1]);
            let vertex = x[1] - slope_at_t1 * slope_at_t1 / (F64v::splat(2.0) * c);
            let ok = local_max & c.simd_lt(F64v::ZERO) & vertex.is_finite();
            ok.select(peaks[q].max(vertex), peaks[q])
        })
    }
}
