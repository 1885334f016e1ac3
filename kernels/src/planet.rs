//! Planet constants as the kernels need them. Values come from the scenario
//! (`[planet]`, defaults: thesis Table 2.1); nothing is hard-coded here.

/// A rotating planet with zonal gravity (J2, J3, J4) and a spherical reference surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Planet {
    /// Reference (equatorial) radius; also the surface for altitude and crash.
    pub radius_km: f64,
    /// Gravitational parameter.
    pub mu_km3_s2: f64,
    /// Spin rate about +z; the atmosphere co-rotates.
    pub omega_rad_s: f64,
    /// Zonal harmonics (unnormalised, referred to `radius_km`).
    pub j2: f64,
    pub j3: f64,
    pub j4: f64,
}

impl Planet {
    /// Speed of the co-rotating atmosphere at radius `r_km` and latitude `lat_rad`.
    pub fn corotation_speed_km_s(&self, r_km: f64, lat_rad: f64) -> f64 {
        self.omega_rad_s * r_km * lat_rad.cos()
    }
}
