//! Plan banks with a reserve. A law that plans the rest of its pass at a bank (FNPAG's
//! phase-2 bank sigma_d, PredGuid's phase-check bank) and then corrects it can only correct
//! with the authority that bank leaves: planned at full lift down, a density lower than
//! estimated after the switch can no longer be absorbed and the apoapsis overshoots (the
//! failure of every low-L/D reference under the Gauss-Markov density noise); planned near
//! full lift down on a high-L/D vehicle, the apoapsis moves by tens of thousands of km per
//! second of switch time and no correction lands in the band (the thesis vehicle's FNPAG at
//! 150 deg).
//!
//! The rule flies the law itself on stress cases, one batch per candidate plan bank: the
//! nominal case, with the truth density stepped at its phase switch by the forecast error
//! [`density_uncertainty`] down and up (the density the estimator measured there is not the
//! density of the rest of the pass), the same again where the dynamic pressure of the exit
//! leg has halved (with the error still to come there), and each delivery and vehicle
//! dispersion of `[dispersions]` alone at its 3-sigma (or uniform) extreme on either side
//! (entry speed and flight-path angle, density bias, L/D and ballistic coefficient, which move
//! the switch), and each density step combined with each of those, both at 3 sigma / sqrt 2
//! (a Monte Carlo case combines them). The plan bank is the one closest to the limit the plan
//! approaches (`ReserveSpec::side`) for which every stress case still matches the target:
//! candidates are scanned from the far end of `ReserveSpec::range_deg` in [`SCAN_STEP_DEG`]
//! steps up to the first that fails after a passing run (a run narrower than the backoff
//! between failing banks, a stripe, is passed over), and the plan bank is
//! [`EDGE_BACKOFF_DEG`] back from the last that passed (no further back than the first bank
//! of that passing run).

use super::case_from_scenario;
use super::derive::build;
use super::SetupError;
use crate::engine::{
    run_batch, CaseSpec, DensityStep, Outcome, RowSink, RunConfig, SinkError, SinkHandle, Summary,
    TrajectoryRow,
};
use crate::guidance::derived::Derived;
use crate::guidance::registry::{LawEntry, ReserveSide, ReserveSpec};
use crate::scenario::{arrival, DistributionKind, Scenario, SpeedDispersedAt};
use aerocap_kernels::DensityModel;
use std::sync::{Arc, Mutex};

/// The scan's step, deg.
pub const SCAN_STEP_DEG: f64 = 5.0;
/// The plan bank keeps this far back from the last bank of the scan that passed, deg: the
/// stresses are one or two dispersions at a time, a Monte Carlo case combines all; near full lift
/// down the edge can be a cliff (the thesis vehicle's apoapsis jumps by 27,000 km between
/// 145.9 and 146.0 deg), and with a law's cycles the pass / fail pattern can be striped.
/// Two scan steps: one step back left 0.4 % of the thesis vehicle's FNPAG Monte Carlo cases
/// saturated at full lift down (docs/guidance.md).
pub const EDGE_BACKOFF_DEG: f64 = 2.0 * SCAN_STEP_DEG;
/// Stress levels are taken at this many sigmas (a uniform dispersion at its half-width).
pub const SIGMAS: f64 = 3.0;
/// The second density step falls where the exit leg's dynamic pressure has fallen to this
/// fraction of the switch's.
pub const LATER_Q_FRACTION: f64 = 0.5;
/// A stress case still in the atmosphere this many times the nominal case's pass has
/// failed (a time limit, whatever it would do later): its flight stops there. The 3-sigma
/// stresses of Titan's FNPAG exit within 1.13 times its nominal pass
/// (`AEROCAP_DEBUG_RESERVE=1` prints both).
pub const STRESS_PASS_FACTOR: f64 = 3.0;

/// The error of the density the estimator measures at a point of the exit leg as a forecast
/// of the rest of it (path `leg_path_km` ahead, from altitude `h0_km`), at [`SIGMAS`], in
/// quadrature:
/// - the Gauss-Markov perturbation (sigma s, correlation length L): over the leg the density
///   wanders from the value measured to one a path S further, a difference of sigma
///   sqrt(2 (1 - e^-x)) s, x = S / L (sqrt(2) s over a long leg). Phase 2 keeps re-solving,
///   but with the bank it has left: the reserve must hold the whole excursion (the MSL-class
///   capsule's misses saturate 100-200 s after the switch, the density 10-15 % below its
///   value there);
/// - the profile envelope (a drawn weight w ~ N(0, sigma_w)): the largest change of the
///   profile factor at +-3 sigma_w between `h0_km` and two scale heights above it;
/// - the accelerometer scale factor (it scales the measured density).
pub fn density_uncertainty(s: &Scenario, cfg: &RunConfig, leg_path_km: f64, h0_km: f64) -> f64 {
    let d = &s.dispersions;
    let gm = if d.density_gm_sigma > 0.0 && d.density_gm_correlation_length_km > 0.0 {
        let x = leg_path_km / d.density_gm_correlation_length_km;
        SIGMAS * d.density_gm_sigma * (2.0 * (1.0 - (-x).exp())).max(0.0).sqrt()
    } else {
        0.0
    };
    let w = SIGMAS * d.density_profile_sigma;
    let mut profile: f64 = 0.0;
    if w > 0.0 {
        let rho = |h: f64| cfg.atmosphere.density_scalar_kg_m3(h);
        let top = h0_km + 2.0 / (rho(h0_km) / rho(h0_km + 1.0)).ln();
        for k in 0..=20 {
            let h = h0_km + (top - h0_km) * k as f64 / 20.0;
            for sign in [-1.0, 1.0] {
                let f = cfg.atmosphere.profile_factor(h, sign * w)
                    / cfg.atmosphere.profile_factor(h0_km, sign * w);
                profile = profile.max((f - 1.0).abs());
            }
        }
    }
    let nav = SIGMAS * d.accel_scale_sigma;
    (gm * gm + profile * profile + nav * nav).sqrt()
}

/// The exit leg of a nominal flight: its switch and the point where the dynamic pressure has
/// fallen to [`LATER_Q_FRACTION`] of the switch's, each with the leg's path still ahead (the
/// leg ends where the dynamic pressure has fallen to e^-2 of the switch's: two scale heights
/// of climb), km.
struct ExitLeg {
    switch: (TrajectoryRow, f64),
    later: Option<(TrajectoryRow, f64)>,
}

fn exit_leg(rows: &[TrajectoryRow], t_switch_s: f64) -> Option<ExitLeg> {
    let i = rows.iter().position(|r| r.time_s >= t_switch_s)?;
    let q0 = rows[i].dynamic_pressure_kpa;
    let mut along = vec![0.0];
    for w in rows[i..].windows(2) {
        if w[0].dynamic_pressure_kpa < q0 * (-2.0f64).exp() {
            break;
        }
        let last = along[along.len() - 1];
        along.push(last + w[0].speed_relative_km_s * (w[1].time_s - w[0].time_s));
    }
    let path = along[along.len() - 1];
    let later = rows[i..i + along.len()]
        .iter()
        .position(|r| r.dynamic_pressure_kpa < LATER_Q_FRACTION * q0)
        .map(|k| (rows[i + k].clone(), path - along[k]));
    Some(ExitLeg {
        switch: (rows[i].clone(), path),
        later,
    })
}

/// The rows of the exit leg only (memory bounded by the leg, whatever the step).
struct LegSink {
    after_s: f64,
    rows: Vec<TrajectoryRow>,
}

impl RowSink for LegSink {
    fn write(&mut self, rows: &[TrajectoryRow]) -> Result<(), SinkError> {
        let q0 = self.rows.first().map(|r| r.dynamic_pressure_kpa);
        for r in rows.iter().filter(|r| r.time_s >= self.after_s) {
            if q0.is_some_and(|q| r.dynamic_pressure_kpa < q * (-2.0f64).exp()) {
                break;
            }
            self.rows.push(r.clone());
        }
        Ok(())
    }
}

/// The nominal flight again, its rows from the switch at `t_switch_s` to the leg's end.
fn leg_rows(s: &Scenario, cfg: &RunConfig, t_switch_s: f64) -> Vec<TrajectoryRow> {
    let sink = Arc::new(Mutex::new(LegSink {
        after_s: t_switch_s,
        rows: Vec::new(),
    }));
    let mut case = case_from_scenario(s, cfg, true);
    case.trajectory_sink = Some(SinkHandle(sink.clone()));
    drop(run_batch(cfg, &[case]));
    let rows = sink
        .lock()
        .map(|mut g| std::mem::take(&mut g.rows))
        .unwrap_or_default();
    rows
}

/// A dispersion's stress level: its 3-sigma (normal kinds) or half-width (uniform); 0 when
/// it is not dispersed.
fn level(kind: DistributionKind, sigma: f64, half_width: f64) -> f64 {
    match kind {
        DistributionKind::None => 0.0,
        DistributionKind::Uniform => half_width,
        DistributionKind::Normal | DistributionKind::TruncatedNormal => SIGMAS * sigma,
    }
}

/// The stress cases of a candidate (label, case), from its nominal flight `rows`: the
/// nominal, density steps along the exit leg, the entry errors and the factor errors.
fn stresses(
    s: &Scenario,
    cfg: &RunConfig,
    rows: &[TrajectoryRow],
    t_switch_s: f64,
) -> Vec<(String, CaseSpec)> {
    let nominal = case_from_scenario(s, cfg, false);
    let mut out = vec![("nominal".to_string(), nominal.clone())];
    let mut steps = Vec::new();
    if let Some(leg) = exit_leg(rows, t_switch_s) {
        for (row, ahead) in std::iter::once(leg.switch).chain(leg.later) {
            let eps = density_uncertainty(s, cfg, ahead, row.altitude_km);
            if eps > 0.0 {
                steps.push((row.time_s, eps));
            }
        }
    }
    let stepped = |c: &CaseSpec, label: &str, after_s: f64, f: f64| {
        let mut c = c.clone();
        c.density_step = Some(DensityStep { after_s, factor: f });
        (format!("{label}density x{f:.3} from {after_s:.0} s"), c)
    };
    for &(after_s, eps) in &steps {
        for f in [1.0 - eps, 1.0 + eps] {
            out.push(stepped(&nominal, "", after_s, f));
        }
    }
    entry_stresses(s, cfg, 1.0, &mut out);
    factor_stresses(s, &nominal, 1.0, &mut out);
    // A Monte Carlo case combines them: each density step with each delivery and vehicle
    // stress, both at the diagonal of their joint 3-sigma circle (each / sqrt 2).
    let mut singles = Vec::new();
    entry_stresses(s, cfg, std::f64::consts::FRAC_1_SQRT_2, &mut singles);
    factor_stresses(s, &nominal, std::f64::consts::FRAC_1_SQRT_2, &mut singles);
    for &(after_s, eps) in &steps {
        let e = eps * std::f64::consts::FRAC_1_SQRT_2;
        for f in [1.0 - e, 1.0 + e] {
            for (label, c) in &singles {
                out.push(stepped(c, &format!("{label}, "), after_s, f));
            }
        }
    }
    out
}

/// The entry-angle and entry-speed errors at their stress levels, each sign.
fn entry_stresses(s: &Scenario, cfg: &RunConfig, scale: f64, out: &mut Vec<(String, CaseSpec)>) {
    let d = &s.dispersions;
    let mut entry = |name: &str, dx: f64, apply: &dyn Fn(&mut Scenario, f64)| {
        for sign in [-1.0, 1.0] {
            let mut t = s.clone();
            apply(&mut t, sign * dx);
            out.push((
                format!("{name} {:+}", sign * dx),
                case_from_scenario(&t, cfg, false),
            ));
        }
    };
    let fpa = scale
        * level(
            d.flight_path_angle_distribution,
            d.flight_path_angle_sigma_deg,
            d.flight_path_angle_half_width_deg,
        );
    if fpa > 0.0 {
        entry("flight-path angle (deg)", fpa, &|t, x| {
            t.entry.flight_path_angle_deg += x
        });
    }
    let speed = scale
        * level(
            d.entry_speed_distribution,
            d.entry_speed_sigma_km_s,
            d.entry_speed_half_width_km_s,
        );
    let v_infinity = match d.entry_speed_at {
        SpeedDispersedAt::VInfinity => s.entry.v_infinity_km_s,
        SpeedDispersedAt::Interface => None,
    };
    if let (true, Some(v_inf)) = (speed > 0.0, v_infinity) {
        // The widths are of the arrival: the interface speed of v_inf +- the level.
        entry("v-infinity (km/s)", speed, &|t, x| {
            let v = arrival::interface_speed_km_s(&t.entry, &t.planet, v_inf + x);
            t.entry.set_speed_km_s(v);
        });
    } else if speed > 0.0 {
        entry("entry speed (km/s)", speed, &|t, x| {
            for v in [
                &mut t.entry.inertial_speed_km_s,
                &mut t.entry.relative_speed_km_s,
            ] {
                if let Some(v) = v.as_mut() {
                    *v += x;
                }
            }
        });
    }
}

/// The density-bias, L/D and ballistic-coefficient factors at their stress levels.
fn factor_stresses(
    s: &Scenario,
    nominal: &CaseSpec,
    scale: f64,
    out: &mut Vec<(String, CaseSpec)>,
) {
    let d = &s.dispersions;
    let factors = [
        (
            "density bias",
            level(
                d.density_bias_distribution,
                d.density_bias_sigma,
                d.density_bias_half_width,
            ),
        ),
        (
            "L/D",
            level(
                d.lift_to_drag_scale_distribution,
                d.lift_to_drag_scale_sigma,
                d.lift_to_drag_scale_half_width,
            ),
        ),
        (
            "ballistic coefficient",
            level(
                d.ballistic_coefficient_scale_distribution,
                d.ballistic_coefficient_scale_sigma,
                d.ballistic_coefficient_scale_half_width,
            ),
        ),
    ];
    for (k, (name, x)) in factors.into_iter().enumerate() {
        let x = scale * x;
        if x <= 0.0 {
            continue;
        }
        for sign in [-1.0, 1.0] {
            let mut c = nominal.clone();
            let f = 1.0 + sign * x;
            match k {
                0 => c.density_scale *= f,
                1 => c.lift_to_drag *= f,
                _ => c.ballistic_coefficient_kg_m2 *= f,
            }
            out.push((format!("{name} x{f:.3}"), c));
        }
    }
}

/// One candidate's verdict: stress cases matched, of how many, and the first that did not.
#[derive(Debug, Clone)]
pub struct Verdict {
    pub matched: usize,
    pub cases: usize,
    pub first_miss: Option<String>,
    pub switch_s: Option<f64>,
    /// The stress cases flew (false: the nominal case failed first and was the only flight).
    pub stresses_flown: bool,
}

impl Verdict {
    pub fn passes(&self) -> bool {
        self.switch_s.is_some() && self.matched == self.cases
    }
    /// "m of n stress cases match", or that the nominal case missed (its stresses unflown).
    pub fn tally(&self) -> String {
        match (self.stresses_flown, self.switch_s) {
            (true, _) => format!("{} of {} stress cases match", self.matched, self.cases),
            (false, None) => {
                "none: the nominal case never switches phase (its stress cases not flown)".into()
            }
            (false, Some(_)) => "none: the nominal case misses (its stress cases not flown)".into(),
        }
    }
}

pub(crate) fn check(
    entry: &LawEntry,
    s: &Scenario,
    cfg: &RunConfig,
    table: &toml::Table,
    derived: &Derived,
    spec: &ReserveSpec,
    x_deg: f64,
) -> Result<Verdict, SetupError> {
    let mut d = derived.clone();
    d.insert(spec.key, x_deg, "candidate");
    let law = build(entry, s, cfg, table, Some(&d))?;
    let cfg = RunConfig {
        guidance: Some(law),
        ..cfg.clone()
    };
    let out = run_batch(&cfg, &[case_from_scenario(s, &cfg, false)]).remove(0);
    let Some(t) = out.summary.phase_change_time_s else {
        return Ok(Verdict {
            matched: 0,
            cases: 1,
            first_miss: Some("the nominal case never switches phase".into()),
            switch_s: None,
            stresses_flown: false,
        });
    };
    if out.summary.outcome != Outcome::TargetMatch {
        // A candidate that misses its nominal case fails whatever its stress cases do: they
        // are not flown (a scan where no bank matches costs one flight a bank, not 16).
        return Ok(Verdict {
            matched: 0,
            cases: 1,
            first_miss: Some(miss_text("nominal", &out.summary)),
            switch_s: Some(t),
            stresses_flown: false,
        });
    }
    let rows = leg_rows(s, &cfg, t);
    let cases = stresses(s, &cfg, &rows, t);
    let specs: Vec<CaseSpec> = cases.iter().map(|(_, c)| c.clone()).collect();
    let pass_s = out.summary.exit_time_s.unwrap_or(cfg.max_time_s);
    let stress_cfg = RunConfig {
        max_time_s: cfg.max_time_s.min(STRESS_PASS_FACTOR * pass_s),
        ..cfg.clone()
    };
    let outs = run_batch(&stress_cfg, &specs);
    let mut v = Verdict {
        matched: 0,
        cases: cases.len(),
        first_miss: None,
        switch_s: Some(t),
        stresses_flown: true,
    };
    for ((label, _), o) in cases.iter().zip(&outs) {
        if o.summary.outcome == Outcome::TargetMatch {
            v.matched += 1;
        } else if v.first_miss.is_none() {
            v.first_miss = Some(miss_text(label, &o.summary));
        }
    }
    if std::env::var_os("AEROCAP_DEBUG_RESERVE").is_some() {
        let longest = outs
            .iter()
            .map(|o| o.summary.final_time_s)
            .fold(0.0, f64::max);
        eprintln!(
            "{} = {x_deg}: {v:?}, nominal pass {pass_s:.0} s, longest stress {longest:.0} s",
            spec.key
        );
    }
    Ok(v)
}

/// The caution of a derived law whose stress verdict `v` fails (none when it passes): what
/// it flies (`flown`), the tally and the first miss.
pub fn caution(flown: &str, v: &Verdict) -> Option<String> {
    (!v.passes()).then(|| {
        format!(
            "{flown}: {} (first miss: {}): its dispersed cases may miss the target (a Monte Carlo says how many; docs/guidance.md, stress flights)",
            v.tally(),
            v.first_miss.clone().unwrap_or_default()
        )
    })
}

/// The caution of the plan bank `x_deg` the scan chose, when its verdict `v` fails.
pub fn plan_caution(spec: &ReserveSpec, x_deg: f64, v: &Verdict) -> Option<String> {
    let (a, b) = spec.range_deg;
    let flown = format!(
        "no {} in [{a}, {b}] deg passes every stress flight of this scenario's dispersions; {x_deg} deg, flown",
        spec.key
    );
    caution(&flown, v)
}

/// "label: outcome at apoapsis km" of a case that did not match.
fn miss_text(label: &str, summary: &Summary) -> String {
    format!(
        "{label}: {}{}",
        summary.outcome.as_str(),
        summary
            .apoapsis_altitude_km
            .map_or(String::new(), |a| format!(" at {a:.1} km"))
    )
}

/// What a scan has seen, in scan order.
#[derive(Default)]
struct Scan {
    /// The last bank of the first run of passing banks that is not a stripe.
    last_pass: Option<(f64, Verdict)>,
    /// The first bank of the run of passing banks that `last_pass` ends.
    run_start: Option<f64>,
    /// The bank that matched the largest share of its cases.
    best: Option<(f64, Verdict)>,
    /// The first bank after that run that fails.
    first_fail: Option<(f64, Verdict)>,
    /// A bank before the current run failed.
    failed_before: bool,
    /// The first stripe passed over: the plan's run when no other run passes.
    stripe: Option<Stripe>,
}

/// A passing run the scan went on past: its last pass, its start and the failing bank after.
struct Stripe {
    last_pass: (f64, Verdict),
    run_start: f64,
    first_fail: (f64, Verdict),
}

impl Scan {
    /// Take the next bank's verdict; true when the scan stops there. A run of passing banks
    /// with failing banks on both sides and narrower than [`EDGE_BACKOFF_DEG`] is a stripe
    /// (every bank of it within the backoff of a failing one on either side: no margin
    /// inside it): the scan goes on past it.
    fn record(&mut self, x: f64, v: Verdict) -> bool {
        if self
            .best
            .as_ref()
            .is_none_or(|(_, bv)| v.matched * bv.cases > bv.matched * v.cases)
        {
            self.best = Some((x, v.clone()));
        }
        if v.passes() && self.first_fail.is_none() {
            self.run_start.get_or_insert(x);
            self.last_pass = Some((x, v));
        } else if let Some((last, _)) = &self.last_pass {
            let start = self.run_start.unwrap_or(*last);
            if self.failed_before && (last - start).abs() < EDGE_BACKOFF_DEG {
                let run = (self.last_pass.take(), self.run_start.take());
                if let (None, (Some(last_pass), Some(run_start))) = (&self.stripe, run) {
                    self.stripe = Some(Stripe {
                        last_pass,
                        run_start,
                        first_fail: (x, v),
                    });
                }
                return false;
            }
            self.first_fail = Some((x, v));
            return true;
        } else {
            self.failed_before = true;
        }
        false
    }

    /// The scan's run: the first that is not a stripe, else the first stripe.
    fn run(&mut self) {
        if self.last_pass.is_none() {
            if let Some(st) = self.stripe.take() {
                self.last_pass = Some(st.last_pass);
                self.run_start = Some(st.run_start);
                self.first_fail = Some(st.first_fail);
            }
        }
    }
}

/// The verdicts of the candidate banks `xs`, in their order, each checked on its own
/// thread (its flights on that thread alone: a verdict does not depend on threads). The
/// scan reads them in order and stops where a one-at-a-time scan would: a wave costs at
/// most `xs.len() - 1` checks the scan did not need, and divides its wall time by the
/// threads.
fn check_wave(
    entry: &LawEntry,
    s: &Scenario,
    cfg: &RunConfig,
    table: &toml::Table,
    derived: &Derived,
    spec: &ReserveSpec,
    xs: &[f64],
) -> Vec<Result<Verdict, SetupError>> {
    let one = RunConfig {
        threads: 1,
        ..cfg.clone()
    };
    let c = |x: f64| check(entry, s, &one, table, derived, spec, x);
    if xs.len() == 1 {
        return vec![c(xs[0])];
    }
    std::thread::scope(|scope| {
        let jobs: Vec<_> = xs.iter().map(|&x| scope.spawn(move || c(x))).collect();
        jobs.into_iter()
            .map(|j| j.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
            .collect()
    })
}

/// The plan bank of `spec` for scenario `s`, the rule's account of it, and the stress
/// verdict at the bank chosen.
pub fn search(
    entry: &LawEntry,
    s: &Scenario,
    cfg: &RunConfig,
    table: &toml::Table,
    derived: &Derived,
    spec: &ReserveSpec,
) -> Result<(f64, String, Verdict), SetupError> {
    let (a, b) = spec.range_deg;
    // From the far end (most reserve) towards the limit the plan approaches.
    let (far, near) = match spec.side {
        ReserveSide::LiftDown => (a, b),
        ReserveSide::LiftUp => (b, a),
    };
    let towards = (near - far).signum();
    let n = ((near - far).abs() / SCAN_STEP_DEG).round() as usize;
    let banks: Vec<f64> = (0..=n)
        .map(|k| (far + towards * SCAN_STEP_DEG * k as f64).clamp(a.min(b), a.max(b)))
        .collect();
    let mut scan = Scan::default();
    let wave = crate::engine::resolve_threads(cfg.threads);
    'scan: for xs in banks.chunks(wave) {
        let verdicts = check_wave(entry, s, cfg, table, derived, spec, xs);
        for (&x, v) in xs.iter().zip(verdicts) {
            if scan.record(x, v?) {
                break 'scan;
            }
        }
    }
    scan.run();
    let Scan {
        last_pass,
        run_start,
        best,
        first_fail,
        ..
    } = scan;
    let side = match spec.side {
        ReserveSide::LiftDown => "lift-down",
        ReserveSide::LiftUp => "lift-up",
    };
    let Some((good, good_v)) = last_pass else {
        let (x, v) = best.expect("scanned");
        let text = format!(
            "no plan bank in [{a}, {b}] deg matches every stress case; {x} deg matches the most ({}; first miss: {})",
            v.tally(),
            v.first_miss.clone().unwrap_or_default()
        );
        return Ok((x, text, v));
    };
    let Some((bad, bad_v)) = first_fail else {
        let text = format!(
            "{good} deg, at the {side} end of the range: all {} stress cases match",
            good_v.cases
        );
        return Ok((good, text, good_v));
    };
    // Back from the last bank that passed before the first that failed, but not out of the
    // run of passing banks it ends (the banks before a run that starts past the far end
    // failed a stress case: a margin is taken inside what passed, never into what failed).
    let start = run_start.unwrap_or(good);
    let x = (good - towards * EDGE_BACKOFF_DEG).clamp(start.min(good), start.max(good));
    // The bank backed off to passed the scan (it lies in the passing run).
    let verdict = good_v.clone();
    let back = (x - good).abs();
    let within = if back < EDGE_BACKOFF_DEG {
        format!(" (not {EDGE_BACKOFF_DEG}: the passing run starts at {start} deg)")
    } else {
        String::new()
    };
    Ok((
        x,
        format!(
            "{back} deg back from {good} deg{within}, the last bank of the scan from {far} deg at which all {} stress cases match (nominal switch at {:.0} s; {bad} deg misses: {})",
            good_v.cases,
            good_v.switch_s.unwrap_or(f64::NAN),
            bad_v.first_miss.unwrap_or_default()
        ),
        verdict,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn verdict(pass: bool) -> Verdict {
        Verdict {
            matched: if pass { 55 } else { 54 },
            cases: 55,
            first_miss: (!pass).then(|| "a stress".to_string()),
            switch_s: Some(100.0),
            stresses_flown: true,
        }
    }

    /// Scan `pattern` from 90 deg down in 5 deg steps; (last pass, run start, first fail).
    fn scan(pattern: &[bool]) -> (Option<f64>, Option<f64>, Option<f64>) {
        let mut s = Scan::default();
        for (k, &p) in pattern.iter().enumerate() {
            if s.record(90.0 - 5.0 * k as f64, verdict(p)) {
                break;
            }
        }
        s.run();
        (
            s.last_pass.map(|(x, _)| x),
            s.run_start,
            s.first_fail.map(|(x, _)| x),
        )
    }

    /// A passing run between failing banks narrower than the backoff is passed over (the
    /// Venus L/D 1.03 mission's PredGuid scan: 90 fails, 85 passes, 80 fails, 75..45 pass);
    /// a run from the far end is not a stripe however narrow; with stripes alone the first
    /// is the plan's run.
    #[test]
    fn the_scan_passes_over_stripes() {
        let (t, f) = (true, false);
        assert_eq!(
            scan(&[f, t, f, t, t, t, t, t, t, t, f]),
            (Some(45.0), Some(75.0), Some(40.0))
        );
        assert_eq!(scan(&[t, f, t, t, t]), (Some(90.0), Some(90.0), Some(85.0)));
        assert_eq!(
            scan(&[f, t, f, f, t, f]),
            (Some(85.0), Some(85.0), Some(80.0))
        );
        // A run as wide as the backoff (three banks: 10 deg) is a run.
        assert_eq!(
            scan(&[f, t, t, t, f, t, t, t, t]),
            (Some(75.0), Some(85.0), Some(70.0))
        );
    }
}
