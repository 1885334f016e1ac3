//! Tabulated atmosphere: density (and optionally temperature, speed of sound) at listed
//! altitudes, interpolated log-linearly in density (exact for an exponential layer) and
//! linearly in the other columns. Below the first row and between the last row and the
//! interface the end segments are extrapolated; above the interface density is zero.

use super::{AtmosphereError as TableError, DensityModel};
use crate::F64v;

#[derive(Clone, Debug, PartialEq)]
pub struct TabulatedAtmosphere {
    altitude_km: Vec<f64>,
    ln_density: Vec<f64>,
    temperature_k: Option<Vec<f64>>,
    speed_of_sound_m_s: Option<Vec<f64>>,
    interface_altitude_km: f64,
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
        let ln_density = density_kg_m3.iter().map(|d| d.ln()).collect();
        Ok(Self {
            altitude_km,
            ln_density,
            temperature_k,
            speed_of_sound_m_s,
            interface_altitude_km,
        })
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

    pub fn density_at(&self, h: f64) -> f64 {
        if h > self.interface_altitude_km || h.is_nan() {
            return if h.is_nan() { f64::NAN } else { 0.0 };
        }
        self.lerp(&self.ln_density, h).exp()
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
    fn density_kg_m3(&self, h: F64v) -> F64v {
        // Table look-up is a gather: done lane by lane, each lane independent.
        F64v::new(h.to_array().map(|hi| self.density_at(hi)))
    }
    fn interface_altitude_km(&self) -> f64 {
        self.interface_altitude_km
    }
}
