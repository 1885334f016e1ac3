//! Atmosphere models: a point and time ([`AirPoint`]: inertial position, altitude above the
//! reference sphere, time since entry; latitude and body-fixed longitude derive from them)
//! -> density (kg/m^3), and winds relative to the co-rotating atmosphere ([`WindTable`]).
//!
//! Every model is zero above its interface altitude (the thesis's 131.1 km, section 2.3.1):
//! the vehicle is in vacuum there. Models plug into the engine through [`DensityModel`]
//! (a model of altitude alone implements `density_at_altitude_kg_m3`; one that varies with
//! latitude, longitude or time overrides `density_kg_m3`); [`AtmosphereModel`] is the closed
//! set the scenario file can name.

mod cospar;
mod csv;
mod point;
mod table;
mod wind;

pub use cospar::{Cospar, ExponentialBand};
pub use csv::CsvError;
pub use point::AirPoint;
pub use table::TabulatedAtmosphere;
pub use wind::WindTable;

/// Why an atmosphere model could not be built (the field and value are named).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AtmosphereError {
    #[error("atmosphere: at least one band is required")]
    NoBands,
    #[error("atmosphere band {band}: {field} = {value} must be {allowed}")]
    BadBand {
        band: usize,
        field: &'static str,
        value: f64,
        allowed: &'static str,
    },
    #[error("atmosphere: interface_altitude_km = {0} must be finite and > 0")]
    BadInterface(f64),
    #[error("atmosphere table has {0} rows, at least 2 are required")]
    TooFewRows(usize),
    #[error("atmosphere table row {row}: altitude_km = {altitude_km} must be finite and strictly increasing")]
    NotIncreasing { row: usize, altitude_km: f64 },
    #[error("atmosphere table row {row}: density_kg_m3 = {density_kg_m3} must be finite and > 0")]
    BadDensity { row: usize, density_kg_m3: f64 },
    #[error("atmosphere table row {row}: {column} = {value} must be finite, > 0 and on its side of density_kg_m3")]
    BadEnvelope {
        row: usize,
        column: &'static str,
        value: f64,
    },
    #[error("wind table row {row}: {column} = {value} must be finite and within +-10,000 m/s")]
    BadWind {
        row: usize,
        column: &'static str,
        value: f64,
    },
    #[error("atmosphere table: every optional column needs one value per row")]
    LengthMismatch,
}

use crate::F64v;

/// What the dynamics need from an atmosphere.
pub trait DensityModel: Send + Sync {
    /// Density at a point and time for every lane; zero above
    /// [`Self::interface_altitude_km`]. The default reads the altitude only.
    #[inline(always)]
    fn density_kg_m3(&self, at: &AirPoint) -> F64v {
        self.density_at_altitude_kg_m3(at.altitude_km)
    }
    /// Density of the altitude profile (the equatorial profile of a model that varies).
    fn density_at_altitude_kg_m3(&self, altitude_km: F64v) -> F64v;
    /// Top of the sensible atmosphere: entry interface and exit event altitude.
    fn interface_altitude_km(&self) -> f64;
    /// Scalar density of the altitude profile, for output and tests (lane 0 of the vector
    /// call, same bits).
    fn density_scalar_kg_m3(&self, altitude_km: f64) -> f64 {
        self.density_at_altitude_kg_m3(F64v::splat(altitude_km))
            .to_array()[0]
    }
}

/// The atmosphere models a scenario can select (`atmosphere.model`).
#[derive(Clone, Debug)]
pub enum AtmosphereModel {
    Cospar(Cospar),
    Table(TabulatedAtmosphere),
}

impl AtmosphereModel {
    /// Whether the model carries low / high envelope profiles (profile dispersions).
    pub fn has_envelope(&self) -> bool {
        matches!(self, AtmosphereModel::Table(t) if t.has_envelope())
    }
    /// The density factor of profile weight `w` at altitude `h` (1 without an envelope).
    pub fn profile_factor(&self, h: f64, w: f64) -> f64 {
        match self {
            AtmosphereModel::Table(t) => t.profile_factor(h, w),
            AtmosphereModel::Cospar(_) => 1.0,
        }
    }
}

impl DensityModel for AtmosphereModel {
    #[inline(always)]
    fn density_kg_m3(&self, at: &AirPoint) -> F64v {
        match self {
            AtmosphereModel::Cospar(m) => m.density_kg_m3(at),
            AtmosphereModel::Table(m) => m.density_kg_m3(at),
        }
    }
    #[inline(always)]
    fn density_at_altitude_kg_m3(&self, altitude_km: F64v) -> F64v {
        match self {
            AtmosphereModel::Cospar(m) => m.density_at_altitude_kg_m3(altitude_km),
            AtmosphereModel::Table(m) => m.density_at_altitude_kg_m3(altitude_km),
        }
    }
    fn interface_altitude_km(&self) -> f64 {
        match self {
            AtmosphereModel::Cospar(m) => m.interface_altitude_km(),
            AtmosphereModel::Table(m) => m.interface_altitude_km(),
        }
    }
}
