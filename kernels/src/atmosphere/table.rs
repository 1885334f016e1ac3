//! Tabulated atmosphere: density (and optionally temperature, speed of sound) at listed
//! altitudes, interpolated log-linearly in density (exact for an exponential layer) and
//! linearly in the other columns. Below the first row and between the last row and the
//! interface the end segments are extrapolated; above the interface density is zero.
//! The density kernel is vector arithmetic after a per-lane gather of the segment: ln rho =
//! ln rho_i + (h - h_i) x slope_i, then the fast exponential (within 2 ulp of libm's).
//!
//! Optional envelope columns (low and high density profiles, e.g. Titan-GRAM's minimum and
//! maximum models) define the per-case profile dispersion: a weight w in [-1, 1] gives
//! ln rho = ln rho_mean + w ln(rho_high / rho_mean) for w >= 0 and
//! ln rho_mean + |w| ln(rho_low / rho_mean) for w < 0, so w = -1, 0, +1 fly the three profiles
//! and values between interpolate log-linearly (the envelope's spread is what it is; the
//! weight's distribution is the scenario's).

use super::{AtmosphereError as TableError, DensityModel};
use crate::F64v;

#[derive(Clone, Debug, PartialEq)]
pub struct TabulatedAtmosphere {
    altitude_km: Vec<f64>,
    ln_density: Vec<f64>,
    temperature_k: Option<Vec<f64>>,
    speed_of_sound_m_s: Option<Vec<f64>>,
    /// ln(rho_low / rho_mean), ln(rho_high / rho_mean) per row (envelope columns).
    envelope: Option<(Vec<f64>, Vec<f64>)>,
    interface_altitude_km: f64,
    /// Per segment [i, i+1]: its first altitude (km), ln density there and the slope of ln
    /// density (1/km): the density kernel's gather.
    segments: Vec<[f64; 3]>,
    /// The kernel's segment index: altitudes in buckets no wider than the narrowest row
    /// spacing, each holding the segment at its start (evenly spaced rows: the segments
    /// themselves; None: too many buckets).
    buckets: Option<Buckets>,
}

/// Buckets over the rows' span: a lane's segment is its bucket's, or the next one (a bucket
/// holds at most one row), instead of a binary search.
#[derive(Clone, Debug, PartialEq)]
struct Buckets {
    first_altitude_km: f64,
    per_km: f64,
    segment: Vec<u32>,
    /// Evenly spaced rows (the Titan and Neptune tables): a bucket is a segment, no look-up.
    even: bool,
}

/// Spacing deviation, as a fraction of the mean spacing, below which the rows count as evenly
/// spaced (a lane within rounding of a row may then take the neighbouring segment, whose
/// line meets this one's at the row: the same density to rounding).
const EVEN_SPACING_FRACTION: f64 = 1e-9;

/// The most buckets a table gets (8 MB of indices; a finer table takes the binary search).
const MAX_BUCKETS: usize = 1 << 21;

impl Buckets {
    fn new(altitude_km: &[f64]) -> Option<Buckets> {
        let n = altitude_km.len();
        let narrowest = altitude_km
            .windows(2)
            .map(|w| w[1] - w[0])
            .fold(f64::INFINITY, f64::min);
        let span = altitude_km[n - 1] - altitude_km[0];
        let mean = span / (n - 1) as f64;
        let even = altitude_km
            .windows(2)
            .all(|w| ((w[1] - w[0]) - mean).abs() <= EVEN_SPACING_FRACTION * mean);
        if even {
            // A bucket is a segment: nothing to look up.
            return Some(Buckets {
                first_altitude_km: altitude_km[0],
                per_km: 1.0 / mean,
                segment: Vec::new(),
                even,
            });
        }
        let count = (span / narrowest).ceil() + 1.0;
        if !(count.is_finite() && count <= MAX_BUCKETS as f64) {
            return None;
        }
        let per_km = 1.0 / narrowest;
        let segment = (0..count as usize)
            .map(|j| {
                let h = altitude_km[0] + j as f64 * narrowest;
                (altitude_km.partition_point(|&a| a <= h).clamp(1, n - 1) - 1) as u32
            })
            .collect();
        Some(Buckets {
            first_altitude_km: altitude_km[0],
            per_km,
            segment,
            even,
        })
    }
}

/// (first altitude, ln density, slope of ln density) of every segment.
fn segments(altitude_km: &[f64], ln_density: &[f64]) -> Vec<[f64; 3]> {
    (0..altitude_km.len() - 1)
        .map(|i| {
            let slope = (ln_density[i + 1] - ln_density[i]) / (altitude_km[i + 1] - altitude_km[i]);
            [altitude_km[i], ln_density[i], slope]
        })
        .collect()
}

impl TabulatedAtmosphere {
    pub fn try_new(
        altitude_km: Vec<f64>,
        density_kg_m3: Vec<f64>,
        temperature_k: Option<Vec<f64>>,
        speed_of_sound_m_s: Option<Vec<f64>>,
        interface_altitude_km: f64,
    ) -> Result<Self, TableError> {
        let n = altitude_km.len();
        if n < 2 {
            return Err(TableError::TooFewRows(n));
        }
        if density_kg_m3.len() != n
            || temperature_k.as_ref().is_some_and(|t| t.len() != n)
            || speed_of_sound_m_s.as_ref().is_some_and(|t| t.len() != n)
        {
            return Err(TableError::LengthMismatch);
        }
        for i in 0..n {
            let ok = altitude_km[i].is_finite() && (i == 0 || altitude_km[i] > altitude_km[i - 1]);
            if !ok {
                return Err(TableError::NotIncreasing {
                    row: i + 1,
                    altitude_km: altitude_km[i],
                });
            }
            if !(density_kg_m3[i].is_finite() && density_kg_m3[i] > 0.0) {
                return Err(TableError::BadDensity {
                    row: i + 1,
                    density_kg_m3: density_kg_m3[i],
                });
            }
        }
        let ln_density: Vec<f64> = density_kg_m3.iter().map(|d| d.ln()).collect();
        Ok(Self {
            segments: segments(&altitude_km, &ln_density),
            buckets: Buckets::new(&altitude_km),
            altitude_km,
            ln_density,
            temperature_k,
            speed_of_sound_m_s,
            envelope: None,
            interface_altitude_km,
        })
    }

    /// The same table with low / high envelope profiles (one value per row, each > 0, low <=
    /// mean <= high).
    pub fn with_envelope(
        mut self,
        low_kg_m3: Vec<f64>,
        high_kg_m3: Vec<f64>,
    ) -> Result<Self, TableError> {
        let n = self.altitude_km.len();
        if low_kg_m3.len() != n || high_kg_m3.len() != n {
            return Err(TableError::LengthMismatch);
        }
        let mut ln_lo = Vec::with_capacity(n);
        let mut ln_hi = Vec::with_capacity(n);
        for i in 0..n {
            let mean = self.ln_density[i];
            for (v, below) in [(low_kg_m3[i], true), (high_kg_m3[i], false)] {
                let ok = v.is_finite() && v > 0.0 && ((v.ln() <= mean) == below || v.ln() == mean);
                if !ok {
                    return Err(TableError::BadEnvelope {
                        row: i + 1,
                        column: if below {
                            "density_low_kg_m3"
                        } else {
                            "density_high_kg_m3"
                        },
                        value: v,
                    });
                }
            }
            ln_lo.push(low_kg_m3[i].ln() - mean);
            ln_hi.push(high_kg_m3[i].ln() - mean);
        }
        self.envelope = Some((ln_lo, ln_hi));
        Ok(self)
    }

    pub fn has_envelope(&self) -> bool {
        self.envelope.is_some()
    }

    /// The density factor of profile weight `w` (see the module doc) at altitude `h`; 1 without
    /// an envelope or for w = 0.
    pub fn profile_factor(&self, h: f64, w: f64) -> f64 {
        match &self.envelope {
            Some((lo, hi)) if w != 0.0 && h.is_finite() => {
                let col = if w > 0.0 { hi } else { lo };
                (w.abs() * self.lerp(col, h)).exp()
            }
            _ => 1.0,
        }
    }

    /// Index of the segment [i, i+1] used for `h` (end segments extrapolate).
    fn segment(&self, h: f64) -> usize {
        let n = self.altitude_km.len();
        // partition_point: number of rows with altitude <= h.
        let k = self.altitude_km.partition_point(|&a| a <= h);
        k.clamp(1, n - 1) - 1
    }

    fn lerp(&self, col: &[f64], h: f64) -> f64 {
        let i = self.segment(h);
        let (a0, a1) = (self.altitude_km[i], self.altitude_km[i + 1]);
        let w = (h - a0) / (a1 - a0);
        col[i] + w * (col[i + 1] - col[i])
    }

    /// Density at altitude `h`, kg/m^3 (lane 0 of the vector kernel, same bits).
    pub fn density_at(&self, h: f64) -> f64 {
        self.density_at_altitude_kg_m3(F64v::splat(h)).to_array()[0]
    }

    /// The segment a lane at `h` interpolates on (the rows' segment holding h, the end
    /// segments beyond them; NaN: the first): on evenly spaced rows its bucket; otherwise its
    /// bucket's, moved to the row h has passed (rounding of the bucket's index can put h one
    /// bucket off); a binary search where the buckets would be too many.
    #[inline(always)]
    fn kernel_segment(&self, h: f64) -> usize {
        let Some(b) = &self.buckets else {
            return self.segment(h);
        };
        let (a, last) = (&self.altitude_km, self.segments.len() - 1);
        let j = ((h - b.first_altitude_km) * b.per_km).floor();
        if b.even {
            return j.clamp(0.0, last as f64) as usize;
        }
        let j = j.clamp(0.0, (b.segment.len() - 1) as f64) as usize;
        let mut k = b.segment[j] as usize;
        while k < last && a[k + 1] <= h {
            k += 1;
        }
        while k > 0 && a[k] > h {
            k -= 1;
        }
        k
    }

    pub fn temperature_k(&self, h: f64) -> Option<f64> {
        self.temperature_k.as_ref().map(|c| self.lerp(c, h))
    }

    pub fn speed_of_sound_m_s(&self, h: f64) -> Option<f64> {
        self.speed_of_sound_m_s.as_ref().map(|c| self.lerp(c, h))
    }

    pub fn rows(&self) -> usize {
        self.altitude_km.len()
    }
}

impl DensityModel for TabulatedAtmosphere {
    #[inline]
    fn density_at_altitude_kg_m3(&self, h: F64v) -> F64v {
        // The segment look-up is a gather, lane by lane (each lane independent); the
        // interpolation and its exponential are vector arithmetic.
        let rows = h
            .to_array()
            .map(|hi| self.segments[self.kernel_segment(hi)]);
        let a0 = F64v::new(rows.map(|r| r[0]));
        let ln0 = F64v::new(rows.map(|r| r[1]));
        let slope = F64v::new(rows.map(|r| r[2]));
        let rho = crate::fastmath::exp((h - a0).mul_add(slope, ln0));
        let above = h.simd_gt(F64v::splat(self.interface_altitude_km));
        let nan = h.simd_ne(h);
        nan.select(h, above.select(F64v::ZERO, rho))
    }
    fn interface_altitude_km(&self) -> f64 {
        self.interface_altitude_km
    }
}
