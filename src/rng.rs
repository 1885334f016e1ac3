//! Counter-based random streams: a case's draws depend on (seed, case_id, stream) alone, so
//! any case can be re-run by itself and shards compose. SplitMix64 (Steele, Lea & Flood 2014)
//! for the bits; Box-Muller for normals (std ln/sqrt/cos: bit-reproducible on one platform).

const GOLDEN: u64 = 0x9E37_79B9_7F4A_7C15;

/// The SplitMix64 finaliser.
fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Independent streams per case: 1 = density Gauss-Markov noise; each dispersed input
/// parameter draws from its own stream `STREAM_PARAMETER_BASE + its index` (the order of
/// `DispersionsCfg::parameters`), so a parameter's draw does not depend on which other
/// parameters are dispersed, nor on the guidance law: two campaigns of one seed compare case
/// by case.
pub const STREAM_DENSITY_GM: u64 = 1;
/// Accelerometer noise along a case's flight; its navigation draws use streams 3..=6.
pub const STREAM_NAV_NOISE: u64 = 2;
pub const STREAM_NAV_POSITION: u64 = 3;
pub const STREAM_NAV_VELOCITY: u64 = 4;
pub const STREAM_NAV_BIAS: u64 = 5;
pub const STREAM_NAV_SCALE: u64 = 6;
/// The per-case density profile weight.
pub const STREAM_DENSITY_PROFILE: u64 = 7;
/// The per-case wind scale factor.
pub const STREAM_WIND_SCALE: u64 = 8;
pub const STREAM_PARAMETER_BASE: u64 = 16;

#[derive(Debug, Clone, PartialEq)]
pub struct CaseRng {
    state: u64,
}

impl CaseRng {
    pub fn new(seed: u64, case_id: u64, stream: u64) -> CaseRng {
        let s = mix64(
            seed ^ mix64(case_id.wrapping_add(GOLDEN))
                ^ mix64(
                    stream
                        .wrapping_mul(GOLDEN)
                        .wrapping_add(0x632B_E59B_D9B4_E019),
                ),
        );
        CaseRng { state: s }
    }

    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(GOLDEN);
        mix64(self.state)
    }

    /// Uniform in the open interval (0, 1).
    pub fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
    }

    /// Standard normal (Box-Muller; one value per pair of uniforms).
    pub fn normal(&mut self) -> f64 {
        let (u1, u2) = (self.uniform(), self.uniform());
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }

    /// Two independent standard normals from one pair of uniforms (both Box-Muller halves):
    /// for long sequences, at half the logarithms and cosines of two [`Self::normal`] calls.
    pub fn normal_pair(&mut self) -> (f64, f64) {
        let (u1, u2) = (self.uniform(), self.uniform());
        let radius = (-2.0 * u1.ln()).sqrt();
        let (s, c) = (std::f64::consts::TAU * u2).sin_cos();
        (radius * c, radius * s)
    }

    /// Standard normal truncated to [-k, k] (rejection; k >= 0.1 is validated).
    pub fn truncated_normal(&mut self, k: f64) -> f64 {
        loop {
            let x = self.normal();
            if x.abs() <= k {
                return x;
            }
        }
    }
}
