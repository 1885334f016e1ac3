//! Piecewise-exponential COSPAR model (thesis eq. 2.6-2.7, Table 2.2):
//! rho = rho0 exp(-(h - h0) / H(h)),  H(h) = C0 + C1 h + C2 h^2 + C3 h^3, h absolute in km.
//! Coefficients are data (`data/atmosphere/cospar_thesis.toml`); see READING.md for the
//! sign recovery of the 50-131.1 km band.

use super::{AtmosphereError, DensityModel};
use crate::F64v;

/// One altitude band, valid from `min_altitude_km` up to the next band.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExponentialBand {
    pub min_altitude_km: f64,
    pub reference_altitude_km: f64,
    pub reference_density_kg_m3: f64,
    /// Scale-height polynomial C0..C3 (km, -, 1/km, 1/km^2).
    pub scale_height_coeffs: [f64; 4],
}

impl ExponentialBand {
    pub fn scale_height_km(&self, h_km: f64) -> f64 {
        let c = self.scale_height_coeffs;
        c[0] + h_km * (c[1] + h_km * (c[2] + h_km * c[3]))
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Cospar {
    bands: Vec<ExponentialBand>,
    interface_altitude_km: f64,
}

impl Cospar {
    /// Bands must be sorted by `min_altitude_km`; the first covers everything below the
    /// second (including negative altitudes, which only occur inside a crash step).
    pub fn try_new(
        bands: Vec<ExponentialBand>,
        interface_altitude_km: f64,
    ) -> Result<Self, AtmosphereError> {
        if bands.is_empty() {
            return Err(AtmosphereError::NoBands);
        }
        for (i, b) in bands.iter().enumerate() {
            let bad = |field, value, allowed| AtmosphereError::BadBand {
                band: i + 1,
                field,
                value,
                allowed,
            };
            if i > 0
                && (b.min_altitude_km.is_nan() || b.min_altitude_km <= bands[i - 1].min_altitude_km)
            {
                return Err(bad(
                    "min_altitude_km",
                    b.min_altitude_km,
                    "above the previous band's",
                ));
            }
            if !(b.reference_density_kg_m3.is_finite() && b.reference_density_kg_m3 > 0.0) {
                return Err(bad(
                    "reference_density_kg_m3",
                    b.reference_density_kg_m3,
                    "finite and > 0",
                ));
            }
            if !b.reference_altitude_km.is_finite() {
                return Err(bad(
                    "reference_altitude_km",
                    b.reference_altitude_km,
                    "finite",
                ));
            }
            if let Some(c) = b.scale_height_coeffs.iter().find(|c| !c.is_finite()) {
                return Err(bad("scale_height_coeffs", *c, "finite"));
            }
        }
        if !(interface_altitude_km.is_finite() && interface_altitude_km > 0.0) {
            return Err(AtmosphereError::BadInterface(interface_altitude_km));
        }
        Ok(Self {
            bands,
            interface_altitude_km,
        })
    }

    pub fn bands(&self) -> &[ExponentialBand] {
        &self.bands
    }
}

impl DensityModel for Cospar {
    #[inline(always)]
    fn density_at_altitude_kg_m3(&self, h: F64v) -> F64v {
        // Pick each lane's band coefficients with masks, then evaluate one exponential.
        let b0 = &self.bands[0];
        let mut h0 = F64v::splat(b0.reference_altitude_km);
        let mut rho0 = F64v::splat(b0.reference_density_kg_m3);
        let mut c = b0.scale_height_coeffs.map(F64v::splat);
        for b in &self.bands[1..] {
            let m = h.simd_ge(F64v::splat(b.min_altitude_km));
            h0 = m.select(F64v::splat(b.reference_altitude_km), h0);
            rho0 = m.select(F64v::splat(b.reference_density_kg_m3), rho0);
            for (ck, bk) in c.iter_mut().zip(b.scale_height_coeffs) {
                *ck = m.select(F64v::splat(bk), *ck);
            }
        }
        let hs = h.mul_add(h.mul_add(h.mul_add(c[3], c[2]), c[1]), c[0]);
        let rho = rho0 * crate::fastmath::exp(-(h - h0) / hs);
        let above = h.simd_gt(F64v::splat(self.interface_altitude_km));
        above.select(F64v::ZERO, rho)
    }

    fn interface_altitude_km(&self) -> f64 {
        self.interface_altitude_km
    }
}
