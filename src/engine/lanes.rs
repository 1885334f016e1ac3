//! SoA storage of one lane group (four SIMD lanes) and the per-lane helpers.

use super::case::CaseSpec;
use super::config::{RunConfig, TruthIntegrator, G0_M_S2};
use super::record::LaneSample;
use crate::guidance::law::{Nav, Telemetry, Via};
use aerocap_kernels::{
    aero, BankState, DensityModel, Diagnostics, Dynamics, F64v, LaneParams, State, LANES, V3,
};
use glam::DVec3;

#[inline]
pub(crate) fn set(v: &mut F64v, lane: usize, x: f64) {
    v.as_mut_array()[lane] = x;
}

#[inline]
pub(crate) fn get(v: F64v, lane: usize) -> f64 {
    v.as_array()[lane]
}

pub(crate) const ALL_BITS: f64 = f64::from_bits(u64::MAX);

pub(crate) fn mask_of(flags: [bool; LANES]) -> F64v {
    F64v::new(flags.map(|f| if f { ALL_BITS } else { 0.0 }))
}

pub(crate) fn lanes_of(mask: F64v) -> impl Iterator<Item = usize> {
    let bits = mask.to_bitmask();
    (0..LANES).filter(move |i| bits & (1 << i) != 0)
}

/// SoA storage for the lanes of one group.
pub(crate) struct Lanes {
    pub y: State,
    pub p: LaneParams,
    pub t: F64v,
    pub inside: [bool; LANES],
    pub min_alt: F64v,
    pub peak_g: F64v,
    pub peak_heat: F64v,
    pub peak_q: F64v,
    /// Actuator: the bank flown, its rate, the command it follows and the way it moves there
    /// ([`Via::code`]).
    pub act: BankState,
    pub bank_cmd: F64v,
    pub via: F64v,
    /// Adaptive truth: the step the error control proposes next, s, and the samples that
    /// bound it near a peak.
    pub h_next: F64v,
    pub samples: super::adaptive::Samples,
}

impl Lanes {
    pub fn idle(cfg: &RunConfig) -> Lanes {
        // A benign parked state (1000 km up, circular-ish) so idle lanes stay finite.
        let r = cfg.planet.radius_km + 1000.0;
        let v = (cfg.planet.mu_km3_s2 / r).sqrt();
        Lanes {
            y: State {
                r: V3::splat([r, 0.0, 0.0]),
                v: V3::splat([0.0, v, 0.0]),
                heat_load_j_cm2: F64v::ZERO,
                time_s: F64v::ZERO,
            },
            p: LaneParams {
                inv_beta_m2_kg: F64v::splat(1e-3),
                lift_to_drag: F64v::ZERO,
                cos_bank: F64v::ONE,
                sin_bank: F64v::ZERO,
                density_scale: F64v::ONE,
                density_gradient_per_km: F64v::ZERO,
                heat_coeff: F64v::ZERO,
                wind_scale: F64v::ZERO,
            },
            t: F64v::ZERO,
            inside: [false; LANES],
            min_alt: F64v::ZERO,
            peak_g: F64v::ZERO,
            peak_heat: F64v::ZERO,
            peak_q: F64v::ZERO,
            act: BankState {
                bank_rad: F64v::ZERO,
                rate_rad_s: F64v::ZERO,
            },
            bank_cmd: F64v::ZERO,
            via: F64v::ZERO,
            h_next: F64v::splat(cfg.step_s),
            samples: super::adaptive::Samples::empty(),
        }
    }

    pub fn load(&mut self, cfg: &RunConfig, lane: usize, c: &CaseSpec, bank_rad: f64) {
        let [x, y, z] = c.r0_km;
        let [vx, vy, vz] = c.v0_km_s;
        set(&mut self.y.r.x, lane, x);
        set(&mut self.y.r.y, lane, y);
        set(&mut self.y.r.z, lane, z);
        set(&mut self.y.v.x, lane, vx);
        set(&mut self.y.v.y, lane, vy);
        set(&mut self.y.v.z, lane, vz);
        set(&mut self.y.heat_load_j_cm2, lane, 0.0);
        set(&mut self.y.time_s, lane, 0.0);
        set(&mut self.p.wind_scale, lane, c.wind_scale);
        set(
            &mut self.p.inv_beta_m2_kg,
            lane,
            1.0 / c.ballistic_coefficient_kg_m2,
        );
        set(&mut self.p.lift_to_drag, lane, c.lift_to_drag);
        set(&mut self.p.density_scale, lane, c.density_scale);
        set(
            &mut self.p.heat_coeff,
            lane,
            cfg.heating.coefficient(c.nose_radius_m),
        );
        // The vehicle enters flying its initial command (the actuator at rest there).
        self.set_bank(lane, bank_rad);
        set(&mut self.act.bank_rad, lane, bank_rad);
        set(&mut self.act.rate_rad_s, lane, 0.0);
        set(&mut self.bank_cmd, lane, bank_rad);
        set(&mut self.via, lane, 0.0);
        set(&mut self.t, lane, 0.0);
        let alt0 = (x * x + y * y + z * z).sqrt() - cfg.planet.radius_km;
        self.inside[lane] = alt0 < cfg.interface_altitude_km();
        set(&mut self.min_alt, lane, f64::INFINITY);
        set(&mut self.peak_g, lane, 0.0);
        set(&mut self.peak_heat, lane, 0.0);
        set(&mut self.peak_q, lane, 0.0);
        self.samples.clear(lane);
        if let TruthIntegrator::Adaptive(a) = cfg.integrator {
            set(&mut self.h_next, lane, cfg.step_s.min(a.max_step_s));
        }
    }

    /// Command a new bank. The ideal actuator flies it from now on; a limited one slews.
    pub fn command(&mut self, cfg: &RunConfig, lane: usize, bank_rad: f64, via: Via) {
        set(&mut self.bank_cmd, lane, bank_rad);
        set(&mut self.via, lane, via.code());
        if cfg.actuator.is_ideal() {
            set(&mut self.act.bank_rad, lane, bank_rad);
            self.set_bank(lane, bank_rad);
        }
    }

    /// Fly `bank_rad` from now on (scalar sin/cos: the ideal actuator's bits).
    pub fn set_bank(&mut self, lane: usize, bank_rad: f64) {
        let (s, c) = bank_rad.sin_cos();
        set(&mut self.p.cos_bank, lane, c);
        set(&mut self.p.sin_bank, lane, s);
    }

    /// Fold the flight quantities `d` of the current states into the peaks (masked).
    #[inline(always)]
    pub fn accumulate(&mut self, m: F64v, d: &Diagnostics) {
        let g = aero::g_load(d.drag_accel_m_s2, self.p.lift_to_drag, G0_M_S2);
        self.min_alt = m.select(self.min_alt.min(d.altitude_km), self.min_alt);
        self.peak_g = m.select(self.peak_g.max(g), self.peak_g);
        self.peak_heat = m.select(self.peak_heat.max(d.heat_flux_w_cm2), self.peak_heat);
        self.peak_q = m.select(self.peak_q.max(d.dynamic_pressure_pa), self.peak_q);
    }

    /// What the lane's guidance reads at a pass (perfect navigation for now; the sensed
    /// acceleration is the truth's aerodynamic acceleration).
    pub fn nav(&self, dy: &Dynamics<'_, impl DensityModel>, lane: usize, a_aero: &V3) -> Nav {
        let r = DVec3::from(self.y.r.lane(lane));
        let v = DVec3::from(self.y.v.lane(lane));
        Nav {
            t_s: get(self.t, lane),
            r,
            v,
            v_rel: v - DVec3::new(0.0, 0.0, dy.planet.omega_rad_s).cross(r),
            a_aero_km_s2: DVec3::from(a_aero.lane(lane)),
            // Filled for a whole group at once (`pass::fill_model_density`).
            model_density_kg_m3: f64::NAN,
            bank_rad: get(self.act.bank_rad, lane),
        }
    }

    pub fn sample(
        &self,
        lane: usize,
        d: &Diagnostics,
        telemetry: Option<Telemetry>,
        exited: bool,
    ) -> LaneSample {
        let bank_rad = get(self.act.bank_rad, lane);
        let cmd = get(self.bank_cmd, lane);
        LaneSample {
            t_s: get(self.t, lane),
            r: self.y.r.lane(lane),
            v: self.y.v.lane(lane),
            heat_load_j_cm2: get(self.y.heat_load_j_cm2, lane),
            bank_rad,
            commanded_bank_rad: cmd,
            density_kg_m3: get(d.density_kg_m3, lane),
            dynamic_pressure_pa: get(d.dynamic_pressure_pa, lane),
            drag_accel_m_s2: get(d.drag_accel_m_s2, lane),
            lift_to_drag: get(self.p.lift_to_drag, lane),
            heat_flux_w_cm2: get(d.heat_flux_w_cm2, lane),
            phase: telemetry.map_or(if exited { "exit" } else { "entry" }, |g| g.phase),
            desired_bank_rad: telemetry.map_or(cmd, |g| g.desired_bank_rad),
            predicted_apoapsis_km: telemetry.map_or(f64::NAN, |g| g.predicted_apoapsis_km),
            density_bias_estimate: telemetry.map_or(1.0, |g| g.density_bias),
        }
    }
}
