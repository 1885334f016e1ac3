//! Entry interface state -> inertial Cartesian state, in the three named conventions.

use super::local_basis;
use crate::scenario::{Entry, EntryFrame};
use aerocap_kernels::Planet;
use glam::DVec3;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EntryState {
    pub r_km: DVec3,
    pub v_km_s: DVec3,
}

/// Unit vector of a velocity with flight-path angle `fpa` and heading `psi` (from east
/// towards north) in the local basis at `r`.
fn direction(r: DVec3, fpa: f64, psi: f64) -> DVec3 {
    let (up, east, north) = local_basis(r);
    up * fpa.sin() + east * (fpa.cos() * psi.cos()) + north * (fpa.cos() * psi.sin())
}

/// Thesis eq. 3.2: planet-relative speed from the inertial speed, with the angles of the
/// inertial velocity: |V_i d(gamma, psi) - omega r cos(lat) e_east|.
pub fn thesis_relative_speed_km_s(
    planet: &Planet,
    radius_km: f64,
    lat_rad: f64,
    inertial_speed_km_s: f64,
    fpa_rad: f64,
    heading_rad: f64,
) -> f64 {
    let vi = inertial_speed_km_s;
    let w = planet.omega_rad_s * radius_km * lat_rad.cos();
    let a = vi * fpa_rad.cos() * heading_rad.sin();
    let b = vi * fpa_rad.cos() * heading_rad.cos() - w;
    let c = vi * fpa_rad.sin();
    (a * a + b * b + c * c).sqrt()
}

/// Inertial state at t = 0. The scenario has been validated (speeds present, angles in range).
pub fn entry_state(planet: &Planet, e: &Entry) -> EntryState {
    let lat = e.latitude_deg.to_radians();
    let lon = e.longitude_deg.to_radians();
    let radius = planet.radius_km + e.altitude_km;
    let r = DVec3::new(lat.cos() * lon.cos(), lat.cos() * lon.sin(), lat.sin()) * radius;
    let fpa = e.flight_path_angle_deg.to_radians();
    let psi = e.heading_deg.to_radians();
    let d = direction(r, fpa, psi);
    let corot = DVec3::new(0.0, 0.0, planet.omega_rad_s).cross(r);
    let v = match e.frame {
        EntryFrame::Inertial => d * e.inertial_speed_km_s.unwrap_or(f64::NAN),
        EntryFrame::Relative => d * e.relative_speed_km_s.unwrap_or(f64::NAN) + corot,
        EntryFrame::Thesis => {
            let vrel = thesis_relative_speed_km_s(
                planet,
                radius,
                lat,
                e.inertial_speed_km_s.unwrap_or(f64::NAN),
                fpa,
                psi,
            );
            d * vrel + corot
        }
    };
    EntryState { r_km: r, v_km_s: v }
}
