//! The fixed predictor step by altitude, tiered on the nominal density profile.

use aerocap_kernels::{DensityModel, F64v};

/// The fixed step's rule with its "auto" keys resolved (see [`StepTiers`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepRule {
    pub step_s: f64,
    pub thin_density_kg_m3: f64,
    pub thin_step_s: f64,
    pub density_step_exponent: f64,
}

/// Most tiers of a density-scaled fixed step (up to 8 below the base step, 8 above).
pub const MAX_STEP_TIERS: usize = 16;
/// Smallest ratio of one tier's step to the one below (fewer, coarser tiers beyond that).
const MIN_TIER_RATIO: f64 = 1.189_207_115_002_721; // 2^(1/4)
/// The shortest step, as a fraction of the base step `step_s`: the rule continues below the
/// base density down to it (a density 4^5 = 1,024 times the base's at p = 1/5, deeper than a
/// capture pass dives: the thesis vehicle's base density is at 23 km on COSPAR).
pub const MIN_STEP_FRACTION: f64 = 0.25;

/// The fixed step of a prediction by altitude: RK4's local error grows as h^5 times the drag
/// (proportional to the density), so the step follows the density as
/// h(rho) = thin_step_s (thin_density / rho)^p, held within [MIN_STEP_FRACTION x step_s,
/// thin_step_s]: longer than the base `step_s` where the air is thinner than the base
/// density (the density at which the rule gives step_s), shorter where a prediction dives
/// into denser air (a lift-down prediction below the pull-up the base step was sized for).
/// The rule is applied in tiers: tier k flies h_k from the altitude where the nominal model's
/// density falls to the density at which the rule reaches h_k (a lane in a tier flies no
/// longer a step than the rule at its density), steps growing by at least 2^(1/4) per tier;
/// below every tier, the shortest step. p = 0: one tier, `thin_step_s` above the thin
/// density, `step_s` below it. Altitude profile of the nominal model (the estimated density
/// factor moves the rule by its p-th root: ignored).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepTiers {
    /// Floor altitude of each tier, increasing, km.
    pub floor_altitude_km: [f64; MAX_STEP_TIERS],
    pub step_s: [f64; MAX_STEP_TIERS],
    pub len: usize,
    /// The step below every tier, s (None: the base `step_s`).
    pub below_s: Option<f64>,
}

/// Steps from `from_s` (exclusive) to `to_s` (inclusive), growing by the same ratio of at
/// least [`MIN_TIER_RATIO`], at most `max` of them.
fn ladder(from_s: f64, to_s: f64, max: usize) -> Vec<f64> {
    let span = to_s / from_s;
    let n = (span.ln() / MIN_TIER_RATIO.ln())
        .floor()
        .clamp(1.0, max as f64) as i32;
    let ratio = span.powf(1.0 / n as f64);
    let mut steps: Vec<f64> = (1..=n).map(|k| from_s * ratio.powi(k)).collect();
    steps[n as usize - 1] = to_s;
    steps
}

impl StepTiers {
    pub const NONE: StepTiers = StepTiers {
        floor_altitude_km: [f64::INFINITY; MAX_STEP_TIERS],
        step_s: [0.0; MAX_STEP_TIERS],
        len: 0,
        below_s: None,
    };

    pub fn new<A: DensityModel>(t: &StepRule, atmosphere: &A) -> StepTiers {
        let mut tiers = StepTiers::NONE;
        if t.thin_density_kg_m3 <= 0.0 || t.thin_step_s <= t.step_s {
            return tiers;
        }
        let p = t.density_step_exponent;
        let half = MAX_STEP_TIERS / 2;
        let mut steps = vec![t.thin_step_s];
        if p > 0.0 {
            let shortest = MIN_STEP_FRACTION * t.step_s;
            steps = ladder(shortest, t.step_s, half);
            steps.extend(ladder(t.step_s, t.thin_step_s, half));
            tiers.below_s = Some(shortest);
        }
        for h in steps {
            // Density at which the rule reaches h (p = 0: the thin density).
            let rho = if p > 0.0 {
                t.thin_density_kg_m3 * (t.thin_step_s / h).powf(1.0 / p)
            } else {
                t.thin_density_kg_m3
            };
            if let Some(alt) = altitude_below_density_km(atmosphere, rho) {
                // Shorter steps whose density the air never reaches above the surface share
                // its floor (-inf): the longest of them rules there.
                if tiers.len > 0 && alt <= tiers.floor_altitude_km[tiers.len - 1] {
                    tiers.len -= 1;
                }
                tiers.floor_altitude_km[tiers.len] = alt;
                tiers.step_s[tiers.len] = h;
                tiers.len += 1;
            }
        }
        tiers
    }

    /// Each lane's step at altitude `altitude_km` (`base_s` below every tier when the tiers
    /// have no shorter step of their own).
    #[inline(always)]
    pub fn step_s(&self, altitude_km: F64v, base_s: f64) -> F64v {
        let mut h = F64v::splat(self.below_s.unwrap_or(base_s));
        for k in 0..self.len {
            let above = altitude_km.simd_ge(F64v::splat(self.floor_altitude_km[k]));
            h = above.select(F64v::splat(self.step_s[k]), h);
        }
        h
    }
}

/// Altitude above which the nominal model's density stays below `rho_kg_m3`, km (bisection
/// to 1 m; density falls with altitude): None when never reached below the interface, -inf
/// when already below it at the surface.
fn altitude_below_density_km<A: DensityModel>(atmosphere: &A, rho_kg_m3: f64) -> Option<f64> {
    let top = atmosphere.interface_altitude_km();
    let rho = |h: f64| atmosphere.density_scalar_kg_m3(h);
    if rho(top) >= rho_kg_m3 {
        return None;
    }
    if rho(0.0) < rho_kg_m3 {
        return Some(f64::NEG_INFINITY); // below it everywhere: from any depth
    }
    let (mut lo, mut hi) = (0.0, top);
    while hi - lo > 1e-3 {
        let mid = 0.5 * (lo + hi);
        if rho(mid) < rho_kg_m3 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Some(hi)
}
