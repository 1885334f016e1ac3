//! Drawing one case's truth from the scenario's `[dispersions]`.

use super::sampling::{Sampler, DIM_PROFILE_WEIGHT, DIM_WIND_SCALE};
use crate::engine::{BankProgram, CaseSpec, GaussMarkov, NavigationErrors, RunConfig};
use crate::rng::{
    CaseRng, STREAM_DENSITY_PROFILE, STREAM_NAV_BIAS, STREAM_NAV_POSITION, STREAM_NAV_SCALE,
    STREAM_NAV_VELOCITY, STREAM_PARAMETER_BASE, STREAM_WIND_SCALE,
};
use crate::scenario::{
    arrival, DispersionsCfg, Dist, DistributionKind, PhysicalRange, Scenario, SpeedDispersedAt,
};
use crate::setup::case_from_entry;

/// The drawn inputs of a case (what the dataset records).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Drawn {
    pub entry_speed_km_s: f64,
    pub flight_path_angle_deg: f64,
    pub heading_deg: f64,
    pub latitude_deg: f64,
    /// Truth density factor (1 + draw).
    pub density_bias: f64,
    pub lift_to_drag_scale: f64,
    pub ballistic_coefficient_scale: f64,
    pub nose_radius_m: f64,
    /// Navigation draws (0 when not dispersed): initial position and velocity knowledge error
    /// magnitudes, accelerometer bias magnitude and scale-factor error.
    pub nav_position_error_km: f64,
    pub nav_velocity_error_m_s: f64,
    pub accel_bias_m_s2: f64,
    pub accel_scale: f64,
    /// Density profile weight in [-1, 1] (0 when not dispersed).
    pub density_profile_weight: f64,
    /// Truth wind factor on `atmosphere.wind_scale` (1 when not dispersed).
    pub wind_scale_factor: f64,
}

/// Three independent normal draws (one per axis) of `sigma` from stream `stream`.
fn axes(seed: u64, case_id: u64, stream: u64, sigma: f64) -> [f64; 3] {
    let mut rng = CaseRng::new(seed, case_id, stream);
    std::array::from_fn(|_| sigma * rng.normal())
}

/// The case's navigation errors, one stream per quantity (`crate::rng`).
fn navigation(d: &DispersionsCfg, seed: u64, case_id: u64) -> NavigationErrors {
    let mut scale = CaseRng::new(seed, case_id, STREAM_NAV_SCALE);
    NavigationErrors {
        position_error_km: axes(seed, case_id, STREAM_NAV_POSITION, d.nav_position_sigma_km),
        velocity_error_km_s: axes(
            seed,
            case_id,
            STREAM_NAV_VELOCITY,
            d.nav_velocity_sigma_m_s * 1e-3,
        ),
        accel_bias_m_s2: axes(seed, case_id, STREAM_NAV_BIAS, d.accel_bias_sigma_m_s2),
        accel_scale: d.accel_scale_sigma * scale.normal(),
        velocity_random_walk_m_s_sqrt_s: d.velocity_random_walk_m_s_sqrt_s,
        seed,
        case_id,
    }
}

fn sample(rng: &mut CaseRng, d: Dist, truncation_sigmas: f64) -> f64 {
    match d.kind {
        DistributionKind::None => 0.0,
        DistributionKind::Normal => d.sigma * rng.normal(),
        DistributionKind::TruncatedNormal => d.sigma * rng.truncated_normal(truncation_sigmas),
        DistributionKind::Uniform => d.half_width * (2.0 * rng.uniform() - 1.0),
    }
}

/// A draw inside the parameter's physical range: outside draws are redrawn from the same
/// stream (truncation by construction; validation keeps the redrawn fraction under 1 %).
/// After `MAX_REDRAWS` (unreachable at 1 %: probability 1e-2000) the value is put just
/// inside the nearest bound.
fn sample_within(rng: &mut CaseRng, d: Dist, truncation_sigmas: f64, r: &PhysicalRange) -> f64 {
    for _ in 0..MAX_REDRAWS {
        let x = sample(rng, d, truncation_sigmas);
        if r.allows(x) {
            return x;
        }
    }
    let v = (r.nominal + sample(rng, d, truncation_sigmas)).clamp(r.lo, r.hi);
    let eps = 1e-9 * (1.0 + v.abs());
    v.clamp(r.lo + eps, r.hi - eps) - r.nominal
}

const MAX_REDRAWS: usize = 1000;

/// The dispersed case `case_id` of a campaign of `cases` cases of `seed`. The guidance's
/// nominal vehicle stays the scenario's.
pub fn draw_case(
    s: &Scenario,
    cfg: &RunConfig,
    seed: u64,
    cases: u64,
    case_id: u64,
    record: bool,
) -> (CaseSpec, Drawn) {
    let sampler = sampler_of(s, seed, cases);
    let bank = crate::setup::bank_program(s);
    draw_case_flying(s, bank, cfg, &sampler, case_id, record)
}

/// The sampler of a campaign of `cases` cases of `seed` over the scenario's dispersions.
pub fn sampler_of(s: &Scenario, seed: u64, cases: u64) -> Sampler {
    let d = &s.dispersions;
    Sampler::new(d.sampling, seed, cases, d.truncation_sigmas)
}

/// The draw of an input `dim`: the sampler's point through the inverse CDF when it lies in
/// the physical range, else (and for random sampling) draws from the input's stream.
fn sampled(
    sampler: &Sampler,
    case_id: u64,
    dim: usize,
    rng: &mut CaseRng,
    (d, truncation_sigmas): (Dist, f64),
    r: &PhysicalRange,
) -> f64 {
    if let Some(u) = sampler.uniform(case_id, dim, rng) {
        let x = sampler.quantile(d, u);
        if r.allows(x) {
            return x;
        }
    }
    sample_within(rng, d, truncation_sigmas, r)
}

/// The case's navigation errors into its spec, their magnitudes into its drawn inputs.
fn with_navigation(
    d: &DispersionsCfg,
    seed: u64,
    case_id: u64,
    drawn: &mut Drawn,
    spec: &mut CaseSpec,
) {
    let n = navigation(d, seed, case_id);
    let norm = |x: [f64; 3]| (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt();
    drawn.nav_position_error_km = norm(n.position_error_km);
    drawn.nav_velocity_error_m_s = norm(n.velocity_error_km_s) * 1e3;
    drawn.accel_bias_m_s2 = norm(n.accel_bias_m_s2);
    drawn.accel_scale = n.accel_scale;
    spec.navigation = Some(n);
}

/// A normal input of sigma `sigma` drawn from its own stream and sampled in dimension `dim`
/// (the density profile weight, the wind factor), inside `range`.
fn normal_input(
    sampler: &Sampler,
    case_id: u64,
    (stream, dim, sigma): (u64, usize, f64),
    range: &PhysicalRange,
) -> f64 {
    let mut rng = CaseRng::new(sampler.seed(), case_id, stream);
    let dist = Dist {
        kind: DistributionKind::Normal,
        sigma,
        half_width: 0.0,
    };
    sampled(sampler, case_id, dim, &mut rng, (dist, 0.0), range)
}

/// The scenario's scalar inputs drawn for `case_id`, in `DispersionsCfg::parameters` order.
fn scalar_draws(s: &Scenario, sampler: &Sampler, case_id: u64) -> [f64; 8] {
    let d = &s.dispersions;
    let ranges = crate::scenario::physical_ranges(s);
    let mut x = [0.0; 8];
    for (i, (_, _, dist)) in d.parameters().iter().enumerate() {
        let mut rng = CaseRng::new(sampler.seed(), case_id, STREAM_PARAMETER_BASE + i as u64);
        x[i] = sampled(
            sampler,
            case_id,
            i,
            &mut rng,
            (*dist, d.truncation_sigmas),
            &ranges[i],
        );
    }
    x
}

/// The entry of the draws `x`: angles, then the speed (at the interface, or of the drawn
/// arrival: in the relative frame at the drawn heading and latitude, so the case's state has
/// the drawn hyperbola's energy).
fn drawn_entry(s: &Scenario, x: &[f64; 8]) -> crate::scenario::Entry {
    let mut entry = s.entry.clone();
    entry.flight_path_angle_deg += x[1];
    entry.heading_deg += x[2];
    entry.latitude_deg += x[3];
    let speed_km_s = match (s.dispersions.entry_speed_at, s.entry.v_infinity_km_s) {
        (SpeedDispersedAt::VInfinity, Some(v_inf)) => {
            arrival::interface_speed_km_s(&entry, &s.planet, v_inf + x[0])
        }
        _ => s.entry.speed_km_s() + x[0],
    };
    entry.set_speed_km_s(speed_km_s);
    entry
}

/// [`draw_case`] with the campaign's sampler and the scenario's bank program given (shared
/// by a part's cases).
pub fn draw_case_flying(
    s: &Scenario,
    bank: BankProgram,
    cfg: &RunConfig,
    sampler: &Sampler,
    case_id: u64,
    record: bool,
) -> (CaseSpec, Drawn) {
    let seed = sampler.seed();
    let d = &s.dispersions;
    let x = scalar_draws(s, sampler, case_id);
    // The drawn entry and nose radius only: no copy of the scenario (its bank schedule may
    // hold 10^6 points).
    let entry = drawn_entry(s, &x);
    let nose_radius_m = s.vehicle.nose_radius_m + x[7];
    let mut drawn = Drawn {
        entry_speed_km_s: entry.speed_km_s(),
        flight_path_angle_deg: entry.flight_path_angle_deg,
        heading_deg: entry.heading_deg,
        latitude_deg: entry.latitude_deg,
        density_bias: 1.0 + x[4],
        lift_to_drag_scale: 1.0 + x[5],
        ballistic_coefficient_scale: 1.0 + x[6],
        nose_radius_m,
        wind_scale_factor: 1.0,
        ..Drawn::default()
    };
    let mut spec = case_from_entry(s, &entry, nose_radius_m, bank, cfg, record);
    spec.density_scale = s.atmosphere.density_scale * drawn.density_bias;
    spec.lift_to_drag = s.vehicle.lift_to_drag * drawn.lift_to_drag_scale;
    spec.ballistic_coefficient_kg_m2 =
        s.vehicle.ballistic_coefficient_kg_m2 * drawn.ballistic_coefficient_scale;
    // The guidance believes the nominal vehicle.
    spec.nominal_ballistic_coefficient_kg_m2 = s.vehicle.ballistic_coefficient_kg_m2;
    spec.nominal_lift_to_drag = s.vehicle.lift_to_drag;
    if d.density_gm_sigma > 0.0 {
        spec.density_gm = Some(GaussMarkov {
            sigma: d.density_gm_sigma,
            correlation_length_km: d.density_gm_correlation_length_km,
            seed,
            case_id,
        });
    }
    if d.density_profile_sigma > 0.0 {
        let range = PhysicalRange {
            nominal: 0.0,
            lo: -1.0 - 1e-12,
            hi: 1.0 + 1e-12,
            what: "the profile weight in [-1, 1]",
        };
        let input = (
            STREAM_DENSITY_PROFILE,
            DIM_PROFILE_WEIGHT,
            d.density_profile_sigma,
        );
        drawn.density_profile_weight = normal_input(sampler, case_id, input, &range);
        spec.density_profile_weight = drawn.density_profile_weight;
    }
    if d.wind_scale_sigma > 0.0 {
        let range = PhysicalRange {
            nominal: 1.0,
            lo: 0.0,
            hi: f64::INFINITY,
            what: "the wind factor 1 + draw above 0",
        };
        let input = (STREAM_WIND_SCALE, DIM_WIND_SCALE, d.wind_scale_sigma);
        drawn.wind_scale_factor = 1.0 + normal_input(sampler, case_id, input, &range);
        spec.wind_scale = s.atmosphere.wind_scale * drawn.wind_scale_factor;
    }
    if d.navigation_dispersed() {
        with_navigation(d, seed, case_id, &mut drawn, &mut spec);
    }
    (spec, drawn)
}
