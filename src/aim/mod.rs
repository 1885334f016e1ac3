//! Where to aim (`aerocap aim`): the guided corridor (the entry angles over which the closed
//! loop matches the target on the nominal entry, each edge by bisection on that outcome from
//! the scenario's own angle towards the theoretical corridor's edge), and the aim angle that
//! maximises the Monte Carlo target-match rate under the scenario's dispersions: candidates
//! evenly spread over the guided corridor, each flown on the same draws (one seed: the
//! dispersions are offsets from the nominal), ranked by target match, then its one-sided 90 %
//! lower bound, then delta-V p99. Every candidate's guidance constants are derived for its
//! own aim, as a run aimed there would derive them.

pub mod output;

use crate::campaign::{CampaignError, McStats, MemoryCampaign, Shard};
use crate::corridor::bands::theoretical;
use crate::engine::Outcome;
use crate::scenario::{DistributionKind, Scenario, ScenarioError};
use serde::Serialize;

/// The search's settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AimOptions {
    pub cases: u64,
    pub seed: u64,
    pub candidates: usize,
    /// Bisection tolerance of the guided corridor's edges, deg.
    pub tol_deg: f64,
}

/// How far past the theoretical corridor's edge the guided edge is searched, deg (a
/// closed loop cannot match beyond it: full lift up or down already misses there).
pub const BEYOND_THEORETICAL_DEG: f64 = 0.25;

/// One candidate aim and its Monte Carlo.
#[derive(Debug, Clone, Serialize)]
pub struct Candidate {
    pub flight_path_angle_deg: f64,
    pub target_match_rate: f64,
    pub target_match_rate_lower_90: f64,
    pub dv_total_p99_m_s: Option<f64>,
}

/// What `aerocap aim` found.
#[derive(Debug, Clone, Serialize)]
pub struct AimReport {
    pub theoretical_fpa_steep_deg: Option<f64>,
    pub theoretical_fpa_shallow_deg: Option<f64>,
    pub guided_fpa_steep_deg: f64,
    pub guided_fpa_shallow_deg: f64,
    pub candidates: Vec<Candidate>,
    /// The recommended `entry.flight_path_angle_deg`.
    pub recommended_fpa_deg: f64,
    pub recommended: Candidate,
    /// The delivery error's 3-sigma extent (deg): 3 sigma (normal), the half width (uniform).
    pub delivery_3sigma_deg: f64,
    /// Distance from the aim to each guided edge less the 3-sigma delivery error, deg
    /// (negative: the 3-sigma delivery reaches past that edge).
    pub margin_to_steep_deg: f64,
    pub margin_to_shallow_deg: f64,
    pub cases: u64,
    pub seed: u64,
}

#[derive(Debug, thiserror::Error)]
pub enum AimError {
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    #[error(transparent)]
    Campaign(#[from] CampaignError),
    #[error(transparent)]
    Setup(#[from] crate::setup::SetupError),
    #[error("entry.flight_path_angle_deg = {0}: the closed loop misses the target there on the nominal entry; aim needs a matching angle to search from (the theoretical corridor's centre missed too)")]
    NoMatch(f64),
    #[error("guidance.mode = \"{0}\": aim needs a closed-loop law")]
    OpenLoop(String),
    #[error("--candidates = {0}: allowed range 2 to 101")]
    Candidates(usize),
}

fn matches(s: &Scenario, fpa: f64) -> Result<bool, AimError> {
    let mut c = s.clone();
    c.entry.flight_path_angle_deg = fpa;
    crate::setup::validate(&c)?;
    let (out, _) = crate::simulate::simulate(&c, false)?;
    Ok(out.summary.outcome == Outcome::TargetMatch)
}

/// Bisect between a matching `inner` and a missing `outer` angle to `tol_deg`; the last
/// matching angle.
fn edge(s: &Scenario, inner: f64, outer: f64, tol_deg: f64) -> Result<f64, AimError> {
    let (mut a, mut b) = (inner, outer);
    if matches(s, b)? {
        return Ok(b);
    }
    while (b - a).abs() > tol_deg {
        let mid = 0.5 * (a + b);
        if matches(s, mid)? {
            a = mid;
        } else {
            b = mid;
        }
    }
    Ok(a)
}

/// The 3-sigma extent of the delivery flight-path-angle error, deg.
pub fn delivery_3sigma_deg(s: &Scenario) -> f64 {
    let d = &s.dispersions;
    match d.flight_path_angle_distribution {
        DistributionKind::None => 0.0,
        DistributionKind::Uniform => d.flight_path_angle_half_width_deg,
        DistributionKind::Normal | DistributionKind::TruncatedNormal => {
            (3.0f64).min(d.truncation_sigmas.max(0.0)) * d.flight_path_angle_sigma_deg
        }
    }
}

fn candidate(s: &Scenario, fpa: f64, o: &AimOptions) -> Result<Candidate, AimError> {
    let mut c = s.clone();
    c.entry.flight_path_angle_deg = fpa;
    let mut mc = MemoryCampaign::montecarlo(&c, o.cases, o.seed, Shard::WHOLE, 4096, "aim")?;
    while mc.step()? {}
    let (_, st): (_, McStats) = mc.finish()?;
    Ok(Candidate {
        flight_path_angle_deg: fpa,
        target_match_rate: st.target_match_rate,
        target_match_rate_lower_90: st.target_match_rate_lower_90,
        dv_total_p99_m_s: st.dv_total_m_s.p99,
    })
}

/// The guided corridor, the candidates' Monte Carlos and the recommended aim.
pub fn aim(s: &Scenario, o: &AimOptions) -> Result<AimReport, AimError> {
    if !s.guidance.is_closed_loop() {
        return Err(AimError::OpenLoop(s.guidance.mode.to_string()));
    }
    if !(2..=101).contains(&o.candidates) {
        return Err(AimError::Candidates(o.candidates));
    }
    let t = theoretical(s, &[s.entry.speed_km_s()], -89.0, -0.5, 1e-3)?.remove(0);
    let steep_t = t.fpa_constrained_steep_deg.or(t.fpa_undershoot_deg);
    let shallow_t = t.fpa_overshoot_deg;
    let own = s.entry.flight_path_angle_deg;
    let centre = steep_t.zip(shallow_t).map(|(a, b)| 0.5 * (a + b));
    let inner = if matches(s, own)? {
        own
    } else {
        match centre {
            Some(c) if matches(s, c)? => c,
            _ => return Err(AimError::NoMatch(own)),
        }
    };
    let outer_steep = (steep_t.unwrap_or(inner - 5.0) - BEYOND_THEORETICAL_DEG).max(-89.0);
    let outer_shallow = (shallow_t.unwrap_or(inner + 5.0) + BEYOND_THEORETICAL_DEG).min(-0.5);
    let steep = edge(s, inner, outer_steep, o.tol_deg)?;
    let shallow = edge(s, inner, outer_shallow, o.tol_deg)?;
    let n = o.candidates;
    let mut candidates = vec![];
    for k in 0..n {
        let fpa = steep + (shallow - steep) * (k as f64 + 0.5) / n as f64;
        candidates.push(candidate(s, fpa, o)?);
    }
    let mid = 0.5 * (steep + shallow);
    let best = candidates
        .iter()
        .max_by(|a, b| {
            let dv = |c: &Candidate| c.dv_total_p99_m_s.unwrap_or(f64::INFINITY);
            let off = |c: &Candidate| (c.flight_path_angle_deg - mid).abs();
            a.target_match_rate
                .total_cmp(&b.target_match_rate)
                .then(
                    a.target_match_rate_lower_90
                        .total_cmp(&b.target_match_rate_lower_90),
                )
                .then(dv(b).total_cmp(&dv(a)))
                // Equal in all: the one nearer the guided corridor's centre.
                .then(off(b).total_cmp(&off(a)))
        })
        .cloned()
        .expect("two or more candidates");
    let aim = best.flight_path_angle_deg;
    let d3 = delivery_3sigma_deg(s);
    Ok(AimReport {
        theoretical_fpa_steep_deg: steep_t,
        theoretical_fpa_shallow_deg: shallow_t,
        guided_fpa_steep_deg: steep,
        guided_fpa_shallow_deg: shallow,
        recommended_fpa_deg: aim,
        margin_to_steep_deg: aim - steep - d3,
        margin_to_shallow_deg: shallow - aim - d3,
        delivery_3sigma_deg: d3,
        recommended: best,
        candidates,
        cases: o.cases,
        seed: o.seed,
    })
}
