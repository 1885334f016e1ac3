//! The stepping-alone limit of a batch (issue 26): the cost of one lane-step of the truth's
//! kernel (RK4, or the adaptive truth's Dormand-Prince attempt) and of the predictor's kernel (RK4 for fixed or tiered predictions, the
//! Dormand-Prince 5(4) pair for adaptive ones), timed on full SIMD groups in one thread, and
//! the rate a batch would reach if each of its lane-steps cost only that: the rest of a step
//! (guidance passes, serving, events, coasts, refills) is what separates the two.

use super::batch::BatchStats;
use super::config::{RunConfig, TruthIntegrator};
use aerocap_kernels::{rk4, rk45, Dynamics, F64v, HeatingModel, LaneParams, State, LANES, V3};
use std::hint::black_box;
use std::time::Instant;

/// The kernel a batch's predictor steps with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PredictorKernel {
    /// Open loop: no predictor.
    None,
    /// Fixed or density-tiered RK4 steps.
    Rk4,
    /// The adaptive Dormand-Prince 5(4) pair.
    Rk45,
}

impl PredictorKernel {
    pub fn as_str(self) -> &'static str {
        match self {
            PredictorKernel::None => "none",
            PredictorKernel::Rk4 => "rk4",
            PredictorKernel::Rk45 => "rk45",
        }
    }
}

/// Measured cost of one lane-step (one case advanced one step), ns.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepCost {
    /// An accepted step of the truth's integrator (`sim.integrator`: RK4, or one
    /// Dormand-Prince attempt with its end diagnostics).
    pub truth_ns_per_lane_step: f64,
    /// Its kernel's name (`TruthIntegrator::kernel_name`).
    pub truth_kernel: &'static str,
    /// 0 when there is no predictor.
    pub predictor_ns_per_lane_step: f64,
    pub predictor_kernel: PredictorKernel,
}

/// Group steps per timing sample, and samples per kernel (the fastest counts: the others
/// carry interruptions; with 5 samples of 20,000 one run in four read 30 % slow on a shared
/// 2-core EPYC). About 50 ms per kernel at 40 ns a lane-step and 8 lanes.
const STEPS_PER_SAMPLE: usize = 10_000;
const SAMPLES: usize = 15;

/// Time the truth's and the predictor's step kernels on this machine (one thread).
pub fn measure_step_cost(cfg: &RunConfig) -> StepCost {
    let (y, p, h) = sample_lanes(cfg);
    let truth = Dynamics {
        planet: cfg.planet,
        atmosphere: &cfg.atmosphere,
        atmosphere_enabled: cfg.atmosphere_enabled,
        heating: cfg.heating,
        winds: cfg.winds.as_ref(),
    };
    let truth_ns = match cfg.integrator {
        TruthIntegrator::Rk4 => fastest_ns(|| {
            black_box(rk4::step(&truth, black_box(&y), &p, h));
        }),
        TruthIntegrator::Adaptive(_) => fastest_ns(|| {
            black_box(rk45::step_with_diagnostics(&truth, black_box(&y), &p, h).y);
        }),
    };
    // The predictor flies still air (docs/physics.md, winds) and no heating, as it does in
    // guidance::predictor::serve.
    let predictor = Dynamics {
        winds: None,
        heating: HeatingModel::Off,
        ..truth
    };
    let adaptive = cfg
        .guidance
        .as_ref()
        .map(|law| law.predictor().adaptive.is_some());
    let (kernel, predictor_ns) = match adaptive {
        None => (PredictorKernel::None, 0.0),
        Some(false) => (
            PredictorKernel::Rk4,
            fastest_ns(|| {
                black_box(rk4::step(&predictor, black_box(&y), &p, h));
            }),
        ),
        Some(true) => {
            // First-same-as-last: an accepted step's k7 is the next step's k1, so a step
            // costs the six evaluations rk45::step makes.
            let k1 = predictor.derivative(&y, &p);
            (
                PredictorKernel::Rk45,
                fastest_ns(|| {
                    black_box(rk45::step(&predictor, black_box(&y), &k1, &p, h));
                }),
            )
        }
    };
    StepCost {
        truth_ns_per_lane_step: truth_ns / LANES as f64,
        truth_kernel: cfg.integrator.kernel_name(),
        predictor_ns_per_lane_step: predictor_ns / LANES as f64,
        predictor_kernel: kernel,
    }
}

/// The rate `stats`' batch would reach on its threads if every lane-step cost `cost`.
pub fn stepping_alone_cases_per_s(stats: &BatchStats, cost: &StepCost) -> f64 {
    let ns = stats.lane_steps as f64 * cost.truth_ns_per_lane_step
        + stats.predictor_lane_steps as f64 * cost.predictor_ns_per_lane_step;
    stats.threads as f64 * stats.cases as f64 / (ns * 1e-9)
}

/// Lanes of a pass at mid-interface altitude, horizontal at the circular speed there (an
/// atmosphere, aerodynamics and heating evaluated like in flight), lanes 1 m apart.
fn sample_lanes(cfg: &RunConfig) -> (State, LaneParams, F64v) {
    let altitude_km = 0.5 * cfg.interface_altitude_km();
    let r0 = cfg.planet.radius_km + altitude_km;
    let speed = (cfg.planet.mu_km3_s2 / r0).sqrt();
    let y = State {
        r: V3::new(
            F64v::new(std::array::from_fn(|i| r0 + 1e-3 * i as f64)),
            F64v::ZERO,
            F64v::ZERO,
        ),
        v: V3::new(F64v::ZERO, F64v::splat(speed), F64v::ZERO),
        heat_load_j_cm2: F64v::ZERO,
        time_s: F64v::ZERO,
    };
    let p = LaneParams {
        inv_beta_m2_kg: F64v::splat(1.0 / 300.0),
        lift_to_drag: F64v::splat(0.3),
        cos_bank: F64v::splat(0.5),
        sin_bank: F64v::splat(0.866),
        density_scale: F64v::ONE,
        density_gradient_per_km: F64v::ZERO,
        heat_coeff: F64v::splat(cfg.heating.coefficient(1.0)),
        wind_scale: F64v::ONE,
    };
    (y, p, F64v::splat(cfg.step_s))
}

/// Fastest of SAMPLES timings of STEPS_PER_SAMPLE calls, ns per call.
fn fastest_ns(mut call: impl FnMut()) -> f64 {
    (0..SAMPLES)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..STEPS_PER_SAMPLE {
                call();
            }
            t.elapsed().as_secs_f64() * 1e9 / STEPS_PER_SAMPLE as f64
        })
        .fold(f64::INFINITY, f64::min)
}
