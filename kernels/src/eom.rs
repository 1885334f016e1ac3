//! 3-DOF equations of motion in the inertial frame over a rotating, oblate planet.
//!
//! State: inertial position r (km), inertial velocity v (km/s), heat load Q (J/cm^2), time
//! since entry t (s, for atmospheres that depend on it).
//! dr/dt = v;  dv/dt = g_J2(r) + a_aero(r, v - omega x r - s w);  dQ/dt = q_dot (W/cm^2);
//! dt/dt = 1. The atmosphere co-rotates and blows with the wind w of the scenario's table
//! (east / north components at the lane's altitude, scaled per lane by s), so aerodynamics
//! and heating see the air-relative velocity v - omega x r - s w. An inertial
//! Cartesian state has no singularity and needs no trigonometry per evaluation; the
//! spherical (Vinh) form of the thesis lives in the tests as the independent check.

use crate::aero;
use crate::atmosphere::{AirPoint, DensityModel, WindTable};
use crate::gravity;
use crate::heating::HeatingModel;
use crate::planet::Planet;
use crate::vec3::V3;
use crate::F64v;

/// Four lanes of state.
#[derive(Clone, Copy, Debug)]
pub struct State {
    pub r: V3,
    pub v: V3,
    pub heat_load_j_cm2: F64v,
    /// Time since entry, s (its derivative is 1).
    pub time_s: F64v,
}

/// Time derivative of [`State`].
pub type Derivative = State;

impl State {
    #[inline(always)]
    pub fn add_scaled(self, d: &Derivative, h: F64v) -> State {
        State {
            r: self.r.add_scaled(d.r, h),
            v: self.v.add_scaled(d.v, h),
            heat_load_j_cm2: d.heat_load_j_cm2.mul_add(h, self.heat_load_j_cm2),
            time_s: d.time_s.mul_add(h, self.time_s),
        }
    }
    #[inline(always)]
    pub fn select(mask: F64v, a: &State, b: &State) -> State {
        State {
            r: V3::select(mask, a.r, b.r),
            v: V3::select(mask, a.v, b.v),
            heat_load_j_cm2: mask.select(a.heat_load_j_cm2, b.heat_load_j_cm2),
            time_s: mask.select(a.time_s, b.time_s),
        }
    }
    /// Lanes whose seven components are all finite.
    #[inline(always)]
    pub fn finite_mask(&self) -> F64v {
        self.r.x.is_finite()
            & self.r.y.is_finite()
            & self.r.z.is_finite()
            & self.v.x.is_finite()
            & self.v.y.is_finite()
            & self.v.z.is_finite()
            & self.heat_load_j_cm2.is_finite()
    }
}

/// Per-lane vehicle and command parameters (constant over one integration step).
#[derive(Clone, Copy, Debug)]
pub struct LaneParams {
    /// 1 / ballistic coefficient, m^2/kg.
    pub inv_beta_m2_kg: F64v,
    pub lift_to_drag: F64v,
    pub cos_bank: F64v,
    pub sin_bank: F64v,
    /// Multiplies the model density (truth dispersions, robustness cases).
    pub density_scale: F64v,
    /// A further factor exp(this x altitude), 1/km: the predictors' estimate of how the
    /// density factor changes with altitude (0 for the truth, which carries its profile in
    /// `density_scale`; with every lane 0 the factor is skipped).
    pub density_gradient_per_km: F64v,
    /// See [`HeatingModel::coefficient`].
    pub heat_coeff: F64v,
    /// Multiplies the wind table (truth: the case's wind scale; predictors: 0, the guidance
    /// does not know the wind).
    pub wind_scale: F64v,
}

/// Everything shared by all lanes of a run.
#[derive(Clone, Copy, Debug)]
pub struct Dynamics<'a, A: DensityModel> {
    pub planet: Planet,
    pub atmosphere: &'a A,
    /// `false` = vacuum: no density, no aerodynamics, no heating.
    pub atmosphere_enabled: bool,
    pub heating: HeatingModel,
    /// Winds relative to the co-rotating atmosphere (None: still air).
    pub winds: Option<&'a WindTable>,
}

/// Flight quantities at a state, for events, peaks and output.
#[derive(Clone, Copy, Debug)]
pub struct Diagnostics {
    pub radius_km: F64v,
    pub altitude_km: F64v,
    /// Speed relative to the air (the planet-relative speed in still air).
    pub speed_relative_km_s: F64v,
    pub density_kg_m3: F64v,
    pub dynamic_pressure_pa: F64v,
    /// q / beta, m/s^2
    pub drag_accel_m_s2: F64v,
    pub heat_flux_w_cm2: F64v,
}

impl<A: DensityModel> Dynamics<'_, A> {
    #[inline(always)]
    fn omega(&self) -> F64v {
        F64v::splat(self.planet.omega_rad_s)
    }

    /// Planet-relative velocity v - omega x r (omega along +z).
    #[inline(always)]
    pub fn relative_velocity(&self, s: &State) -> V3 {
        let w = self.omega();
        V3::new(w.mul_add(s.r.y, s.v.x), (-w).mul_add(s.r.x, s.v.y), s.v.z)
    }

    /// Where the atmosphere is sampled for state `s`.
    #[inline(always)]
    fn point(&self, s: &State, radius_km: F64v) -> AirPoint {
        AirPoint {
            r_km: s.r,
            radius_km,
            altitude_km: radius_km - F64v::splat(self.planet.radius_km),
            time_s: s.time_s,
        }
    }

    /// The velocity relative to the air: planet-relative minus the scaled wind.
    #[inline(always)]
    fn air_velocity(&self, s: &State, p: &LaneParams, at: &AirPoint) -> V3 {
        let v_rel = self.relative_velocity(s);
        match self.winds {
            Some(w) if self.atmosphere_enabled => v_rel.add_scaled(w.wind_km_s(at), -p.wind_scale),
            _ => v_rel,
        }
    }

    #[inline(always)]
    fn air(&self, p: &LaneParams, at: &AirPoint, v_air: V3) -> (F64v, Diagnostics) {
        let (radius_km, altitude_km) = (at.radius_km, at.altitude_km);
        let speed = v_air.norm();
        let rho = if self.atmosphere_enabled {
            let rho = self.atmosphere.density_kg_m3(at) * p.density_scale;
            if p.density_gradient_per_km.simd_ne(F64v::ZERO).any() {
                rho * crate::fastmath::exp(p.density_gradient_per_km * altitude_km)
            } else {
                rho
            }
        } else {
            F64v::ZERO
        };
        let v_m_s = speed * F64v::splat(1000.0);
        let q_pa = F64v::HALF * rho * v_m_s * v_m_s;
        let drag = q_pa * p.inv_beta_m2_kg;
        let heat = self.heating.heat_flux_w_cm2(p.heat_coeff, rho, speed);
        (
            speed,
            Diagnostics {
                radius_km,
                altitude_km,
                speed_relative_km_s: speed,
                density_kg_m3: rho,
                dynamic_pressure_pa: q_pa,
                drag_accel_m_s2: drag,
                heat_flux_w_cm2: heat,
            },
        )
    }

    /// The state derivative for four lanes.
    #[inline(always)]
    pub fn derivative(&self, s: &State, p: &LaneParams) -> Derivative {
        self.derivative_with_diagnostics(s, p).0
    }

    /// The derivative and the flight quantities at `s` (shared arithmetic, no extra cost).
    #[inline(always)]
    pub fn derivative_with_diagnostics(
        &self,
        s: &State,
        p: &LaneParams,
    ) -> (Derivative, Diagnostics) {
        let r2 = s.r.norm2();
        let radius = r2.sqrt();
        let inv_r = F64v::ONE / radius;
        let g = gravity::acceleration(&self.planet, s.r, inv_r);
        let (a, d) = self.aero_at(s, p, radius);
        (
            Derivative {
                r: s.v,
                v: g + a,
                heat_load_j_cm2: d.heat_flux_w_cm2,
                time_s: F64v::ONE,
            },
            d,
        )
    }

    /// The aerodynamic acceleration alone (what an accelerometer senses), km/s^2.
    #[inline(always)]
    pub fn aero_acceleration(&self, s: &State, p: &LaneParams) -> (V3, Diagnostics) {
        self.aero_at(s, p, s.r.norm2().sqrt())
    }

    #[inline(always)]
    fn aero_at(&self, s: &State, p: &LaneParams, radius: F64v) -> (V3, Diagnostics) {
        let at = self.point(s, radius);
        let v_air = self.air_velocity(s, p, &at);
        let (speed, d) = self.air(p, &at, v_air);
        let a = aero::acceleration(
            s.r,
            v_air,
            speed,
            d.drag_accel_m_s2,
            p.lift_to_drag,
            p.cos_bank,
            p.sin_bank,
        );
        (a, d)
    }

    /// Flight quantities (no derivative), same arithmetic as [`Self::derivative`].
    #[inline(always)]
    pub fn diagnostics(&self, s: &State, p: &LaneParams) -> Diagnostics {
        let at = self.point(s, s.r.norm2().sqrt());
        let v_air = self.air_velocity(s, p, &at);
        self.air(p, &at, v_air).1
    }
}
