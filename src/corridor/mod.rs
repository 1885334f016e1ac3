//! Campaigns: corridor grids, the capturable and theoretical corridors, and the dataset
//! columns shared by every campaign output.

pub mod bands;
pub mod columns;
pub mod feasibility;
pub mod feasibility_output;
mod feasibility_report;
pub mod grid;
pub mod jobs;
pub mod map;

pub use grid::{
    check_tolerance, grid_axes, parse_range, Range, MAX_AXIS_VALUES, MAX_GRID_CASES,
    MIN_TOLERANCE_DEG,
};
