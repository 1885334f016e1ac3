//! A lane's truth density perturbation along its path (Monte Carlo): the first-order
//! Gauss-Markov process of [`GaussMarkov`], advanced once per integration step: over a path
//! ds, delta <- phi delta + sigma sqrt(1 - phi^2) n, phi = exp(-ds / L), n ~ N(0, 1) (the
//! exact discretisation of the exponentially correlated process). The normals come in
//! Box-Muller pairs (stream [`STREAM_DENSITY_GM`]); phi is computed for a whole lane group
//! at once ([`decay`]).

use super::case::GaussMarkov;
use crate::rng::{CaseRng, STREAM_DENSITY_GM};
use aerocap_kernels::F64v;

#[derive(Clone)]
pub(crate) struct GmLane {
    spec: GaussMarkov,
    delta: f64,
    rng: CaseRng,
    /// The second normal of the last Box-Muller pair.
    spare: Option<f64>,
    base_scale: f64,
}

impl GmLane {
    pub fn new(spec: GaussMarkov, base_scale: f64) -> GmLane {
        let rng = CaseRng::new(spec.seed, spec.case_id, STREAM_DENSITY_GM);
        let mut lane = GmLane {
            spec,
            delta: 0.0,
            rng,
            spare: None,
            base_scale,
        };
        lane.delta = spec.sigma * lane.next_normal();
        lane
    }
    fn next_normal(&mut self) -> f64 {
        self.spare.take().unwrap_or_else(|| {
            let (a, b) = self.rng.normal_pair();
            self.spare = Some(b);
            a
        })
    }
    /// Whether the next [`Self::advance_with`] needs a new pair of normals.
    pub fn wants_pair(&self) -> bool {
        self.spare.is_none()
    }
    /// The two uniforms of the lane's next Box-Muller pair (see [`normal_pairs`]).
    pub fn pair_uniforms(&mut self) -> (f64, f64) {
        (self.rng.uniform(), self.rng.uniform())
    }
    /// Advance over a path of decay `phi`, with the pair made from this lane's
    /// [`Self::pair_uniforms`] when it [`Self::wants_pair`].
    pub fn advance_with(&mut self, phi: f64, pair: Option<(f64, f64)>) {
        let n = match self.spare.take() {
            Some(x) => x,
            None => {
                let (a, b) = pair.expect("a Gauss-Markov lane that wants a pair gets one");
                self.spare = Some(b);
                a
            }
        };
        self.delta = phi * self.delta + self.spec.sigma * (1.0 - phi * phi).sqrt() * n;
    }
    /// 1 / correlation length, 1/km.
    pub fn inverse_length_per_km(&self) -> f64 {
        1.0 / self.spec.correlation_length_km
    }
    /// The perturbation fraction now.
    pub fn delta(&self) -> f64 {
        self.delta
    }
    /// Truth density factor now: base x (1 + delta), floored at 0.
    pub fn scale(&self) -> f64 {
        (self.base_scale * (1.0 + self.delta)).max(0.0)
    }
}

/// Box-Muller pairs of every lane from its uniforms (u1, u2): sqrt(-2 ln u1) (cos, sin)(2 pi
/// u2), lane by lane (a lane's pair depends on its own uniforms only).
pub(crate) fn normal_pairs(u1: F64v, u2: F64v) -> (F64v, F64v) {
    let radius = (F64v::splat(-2.0) * u1.ln()).sqrt();
    let (s, c) = (F64v::splat(std::f64::consts::TAU) * u2).sin_cos();
    (radius * c, radius * s)
}

/// exp(-ds / L) of every lane, ds = path length (km), `inv_l` = 1 / L (1/km).
pub(crate) fn decay(path_km: F64v, inv_l: F64v) -> F64v {
    aerocap_kernels::fastmath::exp(-(path_km * inv_l))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validation_gauss_markov_statistics() {
        // The exact discretisation of an exponentially correlated process: stationary mean 0
        // and standard deviation sigma, correlation exp(-s / L) at path lag s. 2e6 steps of
        // 2.5 km with L = 500 km hold about N ds / 2L = 5,000 independent samples: standard
        // errors 0.0007 (mean), 1 % (sd), 0.014 (correlation); bounds about 4 of them.
        let spec = GaussMarkov {
            sigma: 0.05,
            correlation_length_km: 500.0,
            seed: 7,
            case_id: 3,
        };
        let mut g = GmLane::new(spec, 1.0);
        let ds_km = 2.5;
        let phi = decay(F64v::splat(ds_km), F64v::splat(g.inverse_length_per_km())).to_array()[0];
        assert!((phi - (-ds_km / 500.0f64).exp()).abs() < 1e-15);
        let n = 2_000_000;
        let x: Vec<f64> = (0..n)
            .map(|_| {
                // The engine's path: pairs from the vector Box-Muller.
                let pair = g.wants_pair().then(|| {
                    let (u1, u2) = g.pair_uniforms();
                    let (a, b) = normal_pairs(F64v::splat(u1), F64v::splat(u2));
                    (a.to_array()[0], b.to_array()[0])
                });
                g.advance_with(phi, pair);
                g.delta
            })
            .collect();
        let mean = x.iter().sum::<f64>() / n as f64;
        let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n as f64;
        let lag = 200; // 500 km = L
        let cov = (0..n - lag)
            .map(|i| (x[i] - mean) * (x[i + lag] - mean))
            .sum::<f64>()
            / (n - lag) as f64;
        let corr = cov / var;
        println!(
            "Gauss-Markov: mean {mean:.5}, sd {:.5}, correlation at L {corr:.4}",
            var.sqrt()
        );
        assert!(mean.abs() < 3e-3, "mean {mean}");
        assert!((var.sqrt() / 0.05 - 1.0).abs() < 0.04, "sd {}", var.sqrt());
        assert!((corr - (-1.0f64).exp()).abs() < 0.06, "corr {corr}");
    }
}
