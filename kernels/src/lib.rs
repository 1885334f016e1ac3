//! Lane math for aerocap: every function works on `LANES` independent cases at once
//! ([`F64v`]: `wide::f64x8` by default, or `wide::f64x4` in a build with `AEROCAP_LANES=4`; see
//! build.rs). Nothing here does I/O or allocates on the hot path.
//!
//! Conventions (all modules):
//! - Frame: Mars-centred inertial (MCI), z along the spin axis, x through the prime
//!   meridian at t = 0. The planet and its atmosphere rotate about +z at `omega_rad_s`.
//! - Units: km, km/s, s; density kg/m^3; heat flux W/cm^2; heat load J/cm^2 inside the
//!   state (reported as kJ/cm^2 by the app).
//! - Lanes never mix: no operation reads another lane, so a case's bits do not depend
//!   on which lane or group it runs in.

pub mod actuator;
pub mod aero;
pub mod atmosphere;
pub mod coast;
pub mod eom;
pub mod fastmath;
pub mod gravity;
pub mod heating;
pub mod planet;
pub mod rk4;
pub mod rk45;
pub mod vec3;

/// The SIMD vector of this build: one f64 per case of a lane group.
#[cfg(not(aerocap_lanes8))]
pub type F64v = wide::f64x4;
/// The SIMD vector of this build: one f64 per case of a lane group.
#[cfg(aerocap_lanes8)]
pub type F64v = wide::f64x8;

/// Number of cases one SIMD group advances per instruction.
pub const LANES: usize = if cfg!(aerocap_lanes8) { 8 } else { 4 };

/// Standard gravity, m/s^2 (CGPM 1901): g-load normalisation and the rocket equation.
pub const G0_M_S2: f64 = 9.80665;

pub use actuator::{BankLimits, BankState};
pub use atmosphere::{
    AirPoint, AtmosphereError, AtmosphereModel, Cospar, CsvError, DensityModel, ExponentialBand,
    TabulatedAtmosphere, WindTable,
};
pub use eom::{Derivative, Diagnostics, Dynamics, LaneParams, State};
pub use heating::HeatingModel;
pub use planet::Planet;
pub use vec3::V3;
