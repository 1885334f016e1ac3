//! Stagnation-point convective heating, W/cm^2, from density (kg/m^3) and planet-relative
//! speed (km/s). Each lane carries a precomputed coefficient (it folds in the nose radius),
//! so the hot path is `coeff * sqrt(rho) * V^n`.

use crate::F64v;

/// Metres per foot (exact, international foot).
pub const M_PER_FT: f64 = 0.3048;
/// 1 Btu/(ft^2 s) in W/cm^2 (thesis section 2.6; 1055.05585 J / 929.0304 cm^2).
pub const BTU_FT2_S_TO_W_CM2: f64 = 1.134893179;
/// Sea-level reference density of the Fuhry correlation, kg/m^3 (thesis eq. 2.44).
pub const FUHRY_RHO_SL_KG_M3: f64 = 1.225;
/// Fuhry's constant, Btu/ft^2/s * sqrt(ft) (thesis eq. 2.44, Fuhry 1988).
pub const FUHRY_K_BTU: f64 = 865.0;
/// Fuhry's speed normalisation, ft/s (thesis eq. 2.44).
pub const FUHRY_V_REF_FT_S: f64 = 10_000.0;
/// Sutton-Graves constant for Mars (CO2) atmosphere, kg^0.5/m (SI: W/m^2 with rho kg/m^3,
/// Rn m, V m/s): Sutton & Graves 1971, the value AMAT uses for Mars.
pub const SUTTON_GRAVES_MARS_K_SI: f64 = 1.9027e-4;

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum HeatingModel {
    /// q = 865 / sqrt(Rn_ft) sqrt(rho/rho_SL) (V_ft_s / 1e4)^3.5  [Btu/ft^2/s]
    Fuhry,
    /// q = k sqrt(rho / Rn) V^3  [W/m^2], k of the planet's gas (kg^0.5/m).
    SuttonGraves { k_si: f64 },
    /// No heating (the guidance predictors, which never read the heat load): q = 0, and none
    /// of the square roots.
    Off,
}

impl HeatingModel {
    /// Per-lane coefficient such that q_w_cm2 = coeff * sqrt(rho) * V_km_s^n.
    pub fn coefficient(self, nose_radius_m: f64) -> f64 {
        match self {
            HeatingModel::Fuhry => {
                let rn_ft = nose_radius_m / M_PER_FT;
                let v_scale = (1000.0 / M_PER_FT / FUHRY_V_REF_FT_S).powf(3.5);
                FUHRY_K_BTU / rn_ft.sqrt() / FUHRY_RHO_SL_KG_M3.sqrt()
                    * v_scale
                    * BTU_FT2_S_TO_W_CM2
            }
            HeatingModel::SuttonGraves { k_si } => k_si / nose_radius_m.sqrt() * 1.0e9 / 1.0e4,
            HeatingModel::Off => 0.0,
        }
    }

    /// Heat flux in W/cm^2.
    #[inline(always)]
    pub fn heat_flux_w_cm2(self, coeff: F64v, rho: F64v, v_km_s: F64v) -> F64v {
        let v3 = v_km_s * v_km_s * v_km_s;
        match self {
            // sqrt(rho) V^3.5 = sqrt(rho V) V^3: one square root.
            HeatingModel::Fuhry => coeff * (rho * v_km_s).sqrt() * v3,
            HeatingModel::SuttonGraves { .. } => coeff * rho.sqrt() * v3,
            HeatingModel::Off => F64v::ZERO,
        }
    }
}
