//! PredGuid (thesis section 3.3, figures 3.2-3.14) as per-lane state machines.
//!
//! Each lane owns a [`LaneGuidance`]: initialization (desired plane from the entry state),
//! aerodynamic property estimation (density bias and L/D from the sensed acceleration),
//! energy management (Fuhry constant-altitude cruise), phase check, targeting with the
//! seven-case corrector, lateral control (bank reversals) and command incorporation.
//! Predictions are not run here: a lane returns [`Request::Predict`] and the engine flies
//! every lane that asked, together, in the SIMD [`predictor`], then feeds each its apoapsis.
//!
//! Frames and units as in the engine: inertial km, km/s; banks in radians inside, signed
//! (positive = lift to the right of the relative velocity).

mod corrector;
mod energy;
mod estimator;
mod lane;
mod params;
pub mod predictor;

pub use corrector::{Corrector, Step};
pub use lane::{LaneGuidance, Nav, Phase, Request};
pub use params::PredGuidParams;
