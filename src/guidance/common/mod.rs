//! Pieces every closed-loop law may use: aerodynamic estimation, corridor bank reversals and
//! the parsing of the keys every law has.

pub mod estimator;
pub mod lateral;

pub use estimator::{Estimator, EstimatorGains, Sensed};
pub mod keys;
