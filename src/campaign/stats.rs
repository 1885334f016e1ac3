//! Campaign statistics (summary.json), accumulated row by row in case-id order so that memory
//! does not grow with the campaign. Up to `EXACT_LIMIT` values per statistic the percentiles
//! are exact and interpolate linearly between order statistics (numpy's and pandas'
//! default); beyond, a relative-error quantile sketch takes over (DDSketch: Masson, Rim & Lee,
//! "DDSketch: a fast and fully-mergeable quantile sketch with relative-error guarantees",
//! VLDB 2019) with `SKETCH_RELATIVE_ERROR` on every quantile, CVaR99.9 and mean staying a
//! plain sum. CVaR99.9 is the mean of the worst ceil(0.1 % of n) values. Delta-V and
//! apoapsis statistics are over captured cases (an uncaptured case has no post-capture
//! budget). The same rows in the same order give the same bits, so a merge of shards
//! reproduces a one-machine run's summary exactly.

use super::confidence::{RateBounds, Requirement};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Values kept for exact percentiles, per statistic (8 MB each).
pub const EXACT_LIMIT: usize = 1 << 20;
/// Relative accuracy of the sketch's quantiles.
pub const SKETCH_RELATIVE_ERROR: f64 = 1e-3;
/// Values below this magnitude fall in the sketch's zero bin.
const SKETCH_MIN_MAGNITUDE: f64 = 1e-9;

/// Linear-interpolation quantile of sorted data, q in [0, 1].
pub fn percentile(sorted: &[f64], q: f64) -> Option<f64> {
    if sorted.is_empty() {
        return None;
    }
    let pos = q * (sorted.len() - 1) as f64;
    let lo = pos.floor() as usize;
    let hi = (lo + 1).min(sorted.len() - 1);
    Some(sorted[lo] + (sorted[hi] - sorted[lo]) * (pos - lo as f64))
}

#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Percentiles {
    pub count: usize,
    pub mean: Option<f64>,
    pub p1: Option<f64>,
    pub p5: Option<f64>,
    pub p50: Option<f64>,
    pub p95: Option<f64>,
    pub p99: Option<f64>,
    pub cvar99_9: Option<f64>,
    pub max: Option<f64>,
    /// "exact" or "sketch" (relative error `SKETCH_RELATIVE_ERROR`).
    pub method: String,
}

impl Percentiles {
    /// Exact statistics of a set of values (non-finite ones dropped).
    pub fn of(values: Vec<f64>) -> Percentiles {
        let mut q = Quantiles::default();
        for v in values {
            q.push(v);
        }
        q.finish()
    }
}

/// A DDSketch over positive and negative values.
#[derive(Debug, Clone, Default)]
struct Sketch {
    pos: BTreeMap<i32, u64>,
    neg: BTreeMap<i32, u64>,
    zeros: u64,
}

fn ln_gamma() -> f64 {
    let a = SKETCH_RELATIVE_ERROR;
    ((1.0 + a) / (1.0 - a)).ln()
}

impl Sketch {
    fn push(&mut self, x: f64) {
        let m = x.abs();
        if m < SKETCH_MIN_MAGNITUDE {
            self.zeros += 1;
            return;
        }
        let k = (m.ln() / ln_gamma()).ceil() as i32;
        *if x > 0.0 {
            &mut self.pos
        } else {
            &mut self.neg
        }
        .entry(k)
        .or_insert(0) += 1;
    }

    /// The representative value of bin k: within the relative error of every value in it.
    fn value(k: i32) -> f64 {
        let g = ln_gamma().exp();
        2.0 * g.powi(k) / (g + 1.0)
    }

    /// Bins in increasing value order: (value, count).
    fn ascending(&self) -> impl Iterator<Item = (f64, u64)> + '_ {
        let neg = self.neg.iter().rev().map(|(&k, &c)| (-Self::value(k), c));
        let zero = std::iter::once((0.0, self.zeros)).filter(|z| z.1 > 0);
        let pos = self.pos.iter().map(|(&k, &c)| (Self::value(k), c));
        neg.chain(zero).chain(pos)
    }

    /// The value of rank r (0-based).
    fn rank(&self, r: u64) -> f64 {
        let mut seen = 0;
        let mut last = 0.0;
        for (v, c) in self.ascending() {
            last = v;
            seen += c;
            if seen > r {
                return v;
            }
        }
        last
    }
}

/// Running statistics of one quantity.
#[derive(Debug, Clone, Default)]
pub struct Quantiles {
    exact: Vec<f64>,
    sketch: Option<Sketch>,
    count: usize,
    sum: f64,
    max: f64,
}

impl Quantiles {
    pub fn push(&mut self, x: f64) {
        if !x.is_finite() {
            return;
        }
        if self.count == 0 || x > self.max {
            self.max = x;
        }
        self.count += 1;
        self.sum += x;
        match self.sketch.as_mut() {
            Some(s) => s.push(x),
            None if self.exact.len() < EXACT_LIMIT => self.exact.push(x),
            None => {
                let mut s = Sketch::default();
                for v in self.exact.drain(..) {
                    s.push(v);
                }
                s.push(x);
                self.sketch = Some(s);
            }
        }
    }

    pub fn finish(mut self) -> Percentiles {
        let n = self.count;
        let k = ((n as f64) * 0.001).ceil().max(1.0) as usize;
        let mean = (n > 0).then(|| self.sum / n as f64);
        let max = (n > 0).then_some(self.max);
        match self.sketch {
            None => {
                let v = &mut self.exact;
                v.sort_by(f64::total_cmp);
                Percentiles {
                    count: n,
                    mean,
                    p1: percentile(v, 0.01),
                    p5: percentile(v, 0.05),
                    p50: percentile(v, 0.50),
                    p95: percentile(v, 0.95),
                    p99: percentile(v, 0.99),
                    cvar99_9: (n > 0)
                        .then(|| v[n - k.min(n)..].iter().sum::<f64>() / k.min(n) as f64),
                    max,
                    method: "exact".into(),
                }
            }
            Some(s) => {
                let q = |p: f64| Some(s.rank((p * (n - 1) as f64).round() as u64));
                // Mean of the top k values from the bins (the largest value exact).
                let mut need = k as u64;
                let mut acc = 0.0;
                let mut bins: Vec<(f64, u64)> = s.ascending().collect();
                bins.reverse();
                for (v, c) in bins {
                    let take = c.min(need);
                    acc += v * take as f64;
                    need -= take;
                    if need == 0 {
                        break;
                    }
                }
                Percentiles {
                    count: n,
                    mean,
                    p1: q(0.01),
                    p5: q(0.05),
                    p50: q(0.50),
                    p95: q(0.95),
                    p99: q(0.99),
                    cvar99_9: Some(acc / k as f64),
                    max,
                    method: format!("ddsketch-{SKETCH_RELATIVE_ERROR}"),
                }
            }
        }
    }

    /// Sorted exact values, or the sketch's bins as (value, count), for CDF plots.
    pub fn cdf_points(&self, max_points: usize) -> Vec<(f64, f64)> {
        let n = self.count.max(1) as f64;
        match &self.sketch {
            None => {
                let mut v = self.exact.clone();
                v.sort_by(f64::total_cmp);
                let k = (v.len() / max_points.max(1)).max(1);
                v.iter()
                    .enumerate()
                    .filter(|(i, _)| i % k == 0 || *i + 1 == v.len())
                    .map(|(i, &x)| (x, (i + 1) as f64 / n))
                    .collect()
            }
            Some(s) => {
                let mut seen = 0u64;
                s.ascending()
                    .map(|(v, c)| {
                        seen += c;
                        (v, seen as f64 / n)
                    })
                    .collect()
            }
        }
    }
}

#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct McStats {
    pub cases: usize,
    pub captured: usize,
    pub capture_rate: f64,
    /// Clopper-Pearson bounds of the capture rate: two-sided 95 %, one-sided 90 % lower.
    #[serde(default)]
    pub capture_rate_lower_95: f64,
    #[serde(default)]
    pub capture_rate_upper_95: f64,
    #[serde(default)]
    pub capture_rate_lower_90: f64,
    pub target_matches: usize,
    pub target_match_rate: f64,
    #[serde(default)]
    pub target_match_rate_lower_95: f64,
    #[serde(default)]
    pub target_match_rate_upper_95: f64,
    #[serde(default)]
    pub target_match_rate_lower_90: f64,
    /// Whether the target matches show 99.73 % at 90 % confidence, and if not, how many
    /// cases would with no more failures.
    #[serde(default)]
    pub target_match_requirement: Option<Requirement>,
    pub outcome_counts: BTreeMap<String, usize>,
    /// Apoapsis altitude minus target, km (captured cases).
    pub apoapsis_error_km: Percentiles,
    /// Post-capture delta-V, m/s (captured cases).
    pub dv_total_m_s: Percentiles,
    pub peak_g_load: Percentiles,
    pub peak_heat_flux_w_cm2: Percentiles,
    pub heat_load_kj_cm2: Percentiles,
    /// Cases per failure signature (`failure_signature` column; matches not counted).
    #[serde(default)]
    pub failure_signatures: BTreeMap<String, usize>,
    /// When the target-match rate is below `LOW_MATCH_RATE`: the most common failure.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub warning: Option<MatchWarning>,
}

impl McStats {
    /// The target-match rate with its bounds, in words: `99.70 % (95 % CI 99.51-99.83 %,
    /// >= 99.55 % at 90 %)`.
    pub fn target_match_text(&self) -> String {
        format!(
            "{:.2} % (95 % CI {:.2}-{:.2} %, >= {:.2} % at 90 %)",
            100.0 * self.target_match_rate,
            100.0 * self.target_match_rate_lower_95,
            100.0 * self.target_match_rate_upper_95,
            100.0 * self.target_match_rate_lower_90
        )
    }

    /// The requirement line: whether 99.73 % at 90 % is shown, and the cases that would.
    pub fn requirement_text(&self) -> Option<String> {
        let r = self.target_match_requirement?;
        Some(match r.cases_needed {
            None => format!(
                "shows {:.2} % target match at {:.0} % confidence",
                100.0 * r.rate,
                100.0 * r.confidence
            ),
            Some(n) => {
                let failures = self.cases - self.target_matches;
                format!(
                    "does not show {:.2} % target match at {:.0} % confidence: {n} cases would, {}",
                    100.0 * r.rate,
                    100.0 * r.confidence,
                    if failures == 0 {
                        "none failing".to_string()
                    } else {
                        format!("with no more than these {failures} failing")
                    }
                )
            }
        })
    }
}

/// Below this target-match rate a campaign says so, with its most common failure.
pub const LOW_MATCH_RATE: f64 = 0.99;

/// A campaign's warning when its target-match rate is below [`LOW_MATCH_RATE`].
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct MatchWarning {
    pub message: String,
    pub most_common_failure: String,
    pub most_common_failure_cases: usize,
    pub failures: usize,
}

impl MatchWarning {
    fn of(n: usize, matches: usize, signatures: &BTreeMap<String, usize>) -> Option<Self> {
        let rate = matches as f64 / n.max(1) as f64;
        if n == 0 || rate >= LOW_MATCH_RATE {
            return None;
        }
        let failures: usize = signatures.values().sum();
        // The largest count; ties go to the first name (the map is ordered).
        let (name, count) = signatures
            .iter()
            .fold(None::<(&String, usize)>, |best, (k, &c)| match best {
                Some((_, b)) if b >= c => best,
                _ => Some((k, c)),
            })?;
        let meaning = crate::engine::FailureSignature::parse(name).map_or("", |f| f.meaning());
        Some(MatchWarning {
            message: format!(
                "target match {:.2} % is below {:.0} %: most common failure {name} ({count} of {failures} failures: {meaning})",
                100.0 * rate,
                100.0 * LOW_MATCH_RATE
            ),
            most_common_failure: name.clone(),
            most_common_failure_cases: count,
            failures,
        })
    }
}

/// One case as the statistics see it.
#[derive(Debug, Clone, Copy)]
pub struct StatRow<'a> {
    pub outcome: &'a str,
    pub captured: bool,
    pub apoapsis_altitude_km: Option<f64>,
    pub dv_total_m_s: Option<f64>,
    pub peak_g_load: f64,
    pub peak_heat_flux_w_cm2: f64,
    pub heat_load_kj_cm2: f64,
    /// Empty for a target match.
    pub failure_signature: &'a str,
}

/// Statistics accumulated row by row.
#[derive(Debug, Clone, Default)]
pub struct StatsAccumulator {
    cases: usize,
    captured: usize,
    counts: BTreeMap<String, usize>,
    pub apoapsis_error_km: Quantiles,
    pub dv_total_m_s: Quantiles,
    peak_g_load: Quantiles,
    peak_heat_flux_w_cm2: Quantiles,
    heat_load_kj_cm2: Quantiles,
    signatures: BTreeMap<String, usize>,
}

impl StatsAccumulator {
    pub fn push(&mut self, r: &StatRow, target_apoapsis_km: f64) {
        self.cases += 1;
        *self.counts.entry(r.outcome.to_string()).or_insert(0) += 1;
        if !r.failure_signature.is_empty() {
            *self
                .signatures
                .entry(r.failure_signature.to_string())
                .or_insert(0) += 1;
        }
        if r.captured {
            self.captured += 1;
            if let Some(a) = r.apoapsis_altitude_km {
                self.apoapsis_error_km.push(a - target_apoapsis_km);
            }
            if let Some(d) = r.dv_total_m_s {
                self.dv_total_m_s.push(d);
            }
        }
        self.peak_g_load.push(r.peak_g_load);
        self.peak_heat_flux_w_cm2.push(r.peak_heat_flux_w_cm2);
        self.heat_load_kj_cm2.push(r.heat_load_kj_cm2);
    }

    pub fn finish(self) -> McStats {
        let n = self.cases;
        let matches = self.counts.get("target_match").copied().unwrap_or(0);
        let (cap, hit) = (RateBounds::of(self.captured, n), RateBounds::of(matches, n));
        McStats {
            cases: n,
            captured: self.captured,
            capture_rate: self.captured as f64 / n.max(1) as f64,
            capture_rate_lower_95: cap.lower_95,
            capture_rate_upper_95: cap.upper_95,
            capture_rate_lower_90: cap.lower_90,
            target_matches: matches,
            target_match_rate: matches as f64 / n.max(1) as f64,
            target_match_rate_lower_95: hit.lower_95,
            target_match_rate_upper_95: hit.upper_95,
            target_match_rate_lower_90: hit.lower_90,
            target_match_requirement: Some(Requirement::of(matches, n)),
            outcome_counts: self.counts,
            apoapsis_error_km: self.apoapsis_error_km.finish(),
            dv_total_m_s: self.dv_total_m_s.finish(),
            peak_g_load: self.peak_g_load.finish(),
            peak_heat_flux_w_cm2: self.peak_heat_flux_w_cm2.finish(),
            heat_load_kj_cm2: self.heat_load_kj_cm2.finish(),
            warning: MatchWarning::of(n, matches, &self.signatures),
            failure_signatures: self.signatures,
        }
    }
}
