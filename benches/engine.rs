//! Throughput benches (criterion). Figures: derivative evaluations and RK4 steps per second
//! (4 lanes per call), and open-loop entry-to-exit trajectories per second for a batch at
//! 4 and at 1 active lanes per group. Run: `cargo bench --bench engine`.

use aerocap::engine::{run_batch, RunConfig};
use aerocap::kernels::{f64x4, rk4, Dynamics, LaneParams, State, V3};
use aerocap::scenario::Scenario;
use aerocap::simulate::spread_cases;
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use std::hint::black_box;

fn setup() -> (Scenario, RunConfig) {
    let s = Scenario::default_thesis();
    let cfg = RunConfig::from_scenario(&s).unwrap();
    (s, cfg)
}

fn kernels(c: &mut Criterion) {
    let (_, cfg) = setup();
    let dy = Dynamics { planet: cfg.planet, atmosphere: &cfg.atmosphere, atmosphere_enabled: true, heating: cfg.heating };
    let r0 = cfg.planet.radius_km + 60.0;
    let y = State {
        r: V3::new(f64x4::new([r0, r0 - 1.0, r0 - 2.0, r0 - 3.0]), f64x4::splat(10.0), f64x4::splat(-5.0)),
        v: V3::new(f64x4::splat(-0.3), f64x4::splat(5.6), f64x4::splat(0.1)),
        heat_load_j_cm2: f64x4::ZERO,
    };
    let p = LaneParams {
        inv_beta_m2_kg: f64x4::splat(1.0 / 1025.0),
        lift_to_drag: f64x4::splat(1.5),
        cos_bank: f64x4::splat(0.5),
        sin_bank: f64x4::splat(0.866),
        density_scale: f64x4::ONE,
        heat_coeff: f64x4::splat(cfg.heating.coefficient(1.125)),
    };
    let mut g = c.benchmark_group("kernels");
    g.throughput(Throughput::Elements(4)); // lane-evaluations per call
    g.bench_function("derivative_x4", |b| b.iter(|| dy.derivative(black_box(&y), black_box(&p))));
    g.bench_function("rk4_step_x4", |b| b.iter(|| rk4::step(&dy, black_box(&y), black_box(&p), f64x4::splat(0.5))));
    g.finish();
}

fn batch(c: &mut Criterion) {
    let (s, cfg) = setup();
    let n = 2000;
    let cases = spread_cases(&s, &cfg, n, 0.5, 0.05).unwrap();
    let mut g = c.benchmark_group("open_loop_batch");
    g.sample_size(10);
    g.throughput(Throughput::Elements(n as u64));
    for lanes in [4usize, 1] {
        let cfg = RunConfig { lanes_per_group: lanes, ..cfg.clone() };
        g.bench_with_input(BenchmarkId::new("lanes_per_group", lanes), &cfg, |b, cfg| b.iter(|| run_batch(cfg, &cases)));
    }
    g.finish();
}

criterion_group!(benches, kernels, batch);
criterion_main!(benches);
