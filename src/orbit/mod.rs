//! Two-body orbit quantities (point mass; J2 is ignored after exit, a documented
//! approximation) and the post-capture manoeuvre budget.

mod dv;
mod kepler;

pub use dv::{plane_change_dv_km_s, post_capture_dv, PostCaptureDv};
pub use kepler::Elements;
