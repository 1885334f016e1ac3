//! The SoA state of one vector of predictions and how a job is loaded into a slot.

use super::request::Job;
use aerocap_kernels::actuator::BankState;
use aerocap_kernels::{F64v, LaneParams, State, LANES, V3};

/// SoA state of one vector of predictions.
pub(super) struct Lanes {
    pub(super) y: State,
    pub(super) p: LaneParams,
    pub(super) t: F64v,
    /// Next adaptive step, s.
    pub(super) h: F64v,
    /// Adaptive only: the derivative at `y` with the bank (`k_cos`, `k_sin`) of the last
    /// attempt, valid in the lanes of `k_valid` (first same as last: an accepted step's
    /// seventh stage is the next step's first; a rejected one keeps its first).
    pub(super) k: State,
    pub(super) k_cos: F64v,
    pub(super) k_sin: F64v,
    pub(super) k_valid: F64v,
    pub(super) act: BankState,
    pub(super) first: F64v,
    pub(super) second: F64v,
    pub(super) switch: F64v,
    pub(super) via: F64v,
    /// Scalar cos / sin of the profile's banks (ideal actuator: the bits of the truth's).
    pub(super) first_cs: (F64v, F64v),
    pub(super) second_cs: (F64v, F64v),
}

#[inline]
fn put(v: &mut F64v, lane: usize, x: f64) {
    v.as_mut_array()[lane] = x;
}

pub(super) fn mask_of(flags: [bool; LANES]) -> F64v {
    let ones = f64::from_bits(u64::MAX);
    F64v::new(flags.map(|f| if f { ones } else { 0.0 }))
}

impl Lanes {
    pub(super) fn idle() -> Lanes {
        let z = F64v::ZERO;
        Lanes {
            // A benign parked state (far outside the atmosphere) keeps idle slots finite.
            y: State {
                r: V3::splat([1.0e5, 0.0, 0.0]),
                v: V3::splat([0.0, 1.0, 0.0]),
                heat_load_j_cm2: z,
                time_s: z,
            },
            p: LaneParams {
                inv_beta_m2_kg: F64v::splat(1e-3),
                lift_to_drag: z,
                cos_bank: F64v::ONE,
                sin_bank: z,
                density_scale: z,
                density_gradient_per_km: F64v::ZERO,
                heat_coeff: z,
                // The guidance does not know the wind: predictions fly still air.
                wind_scale: z,
            },
            t: z,
            h: F64v::ONE,
            k: State {
                r: V3::splat([0.0; 3]),
                v: V3::splat([0.0; 3]),
                heat_load_j_cm2: z,
                time_s: z,
            },
            k_cos: z,
            k_sin: z,
            k_valid: z,
            act: BankState {
                bank_rad: z,
                rate_rad_s: z,
            },
            first: z,
            second: z,
            switch: F64v::splat(f64::INFINITY),
            via: z,
            first_cs: (F64v::ONE, z),
            second_cs: (F64v::ONE, z),
        }
    }

    pub(super) fn load(&mut self, lane: usize, j: &Job, step_s: f64) {
        let [x, y, z] = j.r_km;
        let [vx, vy, vz] = j.v_km_s;
        put(&mut self.y.r.x, lane, x);
        put(&mut self.y.r.y, lane, y);
        put(&mut self.y.r.z, lane, z);
        put(&mut self.y.v.x, lane, vx);
        put(&mut self.y.v.y, lane, vy);
        put(&mut self.y.v.z, lane, vz);
        put(&mut self.y.heat_load_j_cm2, lane, 0.0);
        put(&mut self.y.time_s, lane, j.t_s);
        let m = &j.request.model;
        put(
            &mut self.p.inv_beta_m2_kg,
            lane,
            1.0 / m.ballistic_coefficient_kg_m2,
        );
        put(&mut self.p.lift_to_drag, lane, m.lift_to_drag);
        put(&mut self.p.density_scale, lane, m.density_scale);
        put(
            &mut self.p.density_gradient_per_km,
            lane,
            m.density_gradient_per_km,
        );
        put(&mut self.t, lane, 0.0);
        put(&mut self.h, lane, step_s);
        put(&mut self.k_valid, lane, 0.0);
        put(&mut self.act.bank_rad, lane, j.bank_rad);
        put(&mut self.act.rate_rad_s, lane, j.bank_rate_rad_s);
        let pr = &j.request.profile;
        put(&mut self.first, lane, pr.first_rad);
        put(&mut self.second, lane, pr.second_rad);
        put(&mut self.switch, lane, pr.switch_after_s);
        put(&mut self.via, lane, pr.via.code());
        let (s1, c1) = pr.first_rad.sin_cos();
        // A constant profile (most requests) needs one sine and cosine.
        let (s2, c2) = if pr.second_rad.to_bits() == pr.first_rad.to_bits() {
            (s1, c1)
        } else {
            pr.second_rad.sin_cos()
        };
        put(&mut self.first_cs.0, lane, c1);
        put(&mut self.first_cs.1, lane, s1);
        put(&mut self.second_cs.0, lane, c2);
        put(&mut self.second_cs.1, lane, s2);
    }
}
