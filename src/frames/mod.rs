//! Frames and the thesis's spherical quantities.
//!
//! Inertial frame (MCI): z = spin axis, x through the prime meridian at t = 0, so the
//! rotating (planet-fixed) frame coincides with it at entry. Local horizon basis at a point:
//! up, east, north. Flight-path angle is measured from the local horizontal (positive up);
//! heading from east towards north (thesis eq. 2.22-2.23). All angles here in radians
//! unless the name says `_deg`.

mod entry;

pub use entry::{entry_state, thesis_relative_speed_km_s, EntryState};

use aerocap_kernels::Planet;
use glam::DVec3;

/// Local horizon basis (up, east, north) at inertial position `r` and time `t`.
pub fn local_basis(r: DVec3) -> (DVec3, DVec3, DVec3) {
    let up = r.normalize();
    let east = DVec3::new(-r.y, r.x, 0.0);
    let east = if east.length_squared() > 0.0 {
        east.normalize()
    } else {
        DVec3::Y
    };
    let north = up.cross(east);
    (up, east, north)
}

/// Planet-relative velocity v - omega x r.
pub fn relative_velocity(planet: &Planet, r: DVec3, v: DVec3) -> DVec3 {
    v - DVec3::new(0.0, 0.0, planet.omega_rad_s).cross(r)
}

/// The thesis's spherical state, derived from the inertial state for output.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spherical {
    pub radius_km: f64,
    pub altitude_km: f64,
    /// Planet-fixed longitude, wrapped to (-180, 180].
    pub longitude_deg: f64,
    pub latitude_deg: f64,
    pub speed_relative_km_s: f64,
    pub speed_inertial_km_s: f64,
    /// Of the planet-relative velocity.
    pub flight_path_angle_deg: f64,
    /// Of the planet-relative velocity, from east towards north.
    pub heading_deg: f64,
}

pub fn wrap_deg(a: f64) -> f64 {
    let w = (a + 180.0).rem_euclid(360.0) - 180.0;
    if w == -180.0 {
        180.0
    } else {
        w
    }
}

pub fn spherical(planet: &Planet, t_s: f64, r: DVec3, v: DVec3) -> Spherical {
    let radius = r.length();
    let vr = relative_velocity(planet, r, v);
    let (up, east, north) = local_basis(r);
    let lat = (r.z / radius).asin();
    let lon = r.y.atan2(r.x) - planet.omega_rad_s * t_s;
    let vu = vr.dot(up);
    let vh = (vr.dot(east).powi(2) + vr.dot(north).powi(2)).sqrt();
    Spherical {
        radius_km: radius,
        altitude_km: radius - planet.radius_km,
        longitude_deg: wrap_deg(lon.to_degrees()),
        latitude_deg: lat.to_degrees(),
        speed_relative_km_s: vr.length(),
        speed_inertial_km_s: v.length(),
        flight_path_angle_deg: vu.atan2(vh).to_degrees(),
        heading_deg: vr.dot(north).atan2(vr.dot(east)).to_degrees(),
    }
}
