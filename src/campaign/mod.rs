//! Campaigns: corridor grids, the capturable and theoretical corridors, and the dataset
//! columns shared by every campaign output.

pub mod corridor;
pub mod dataset;
pub mod grid;
pub mod jobs;

pub use grid::{parse_range, Range};
