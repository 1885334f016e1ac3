//! Per-step time histories for the lanes that ask for them (`CaseSpec::record`).
//! Thesis quantities (altitude, lat/lon, relative speed, angles) are derived from the
//! inertial state here, off the hot path.

use super::config::{RunConfig, G0_M_S2};
use crate::frames;
use glam::DVec3;
use std::sync::{Arc, Mutex};

#[derive(Debug, Clone, PartialEq, Default)]
pub struct TrajectoryRow {
    pub time_s: f64,
    pub altitude_km: f64,
    pub radius_km: f64,
    pub longitude_deg: f64,
    pub latitude_deg: f64,
    pub speed_relative_km_s: f64,
    pub speed_inertial_km_s: f64,
    pub flight_path_angle_deg: f64,
    pub heading_deg: f64,
    pub bank_deg: f64,
    /// entry | energy_management | targeting | exit (open loop: entry, then exit).
    pub phase: &'static str,
    pub desired_bank_deg: f64,
    pub commanded_bank_deg: f64,
    /// Last predicted apoapsis altitude (NaN before the first prediction, -inf = capture).
    pub predicted_apoapsis_km: f64,
    pub density_bias_estimate: f64,
    pub density_kg_m3: f64,
    pub dynamic_pressure_kpa: f64,
    pub g_load: f64,
    pub heat_flux_w_cm2: f64,
    pub heat_load_kj_cm2: f64,
    pub specific_energy_mj_kg: f64,
    pub lateral_speed_km_s: f64,
    pub x_km: f64,
    pub y_km: f64,
    pub z_km: f64,
    pub vx_km_s: f64,
    pub vy_km_s: f64,
    pub vz_km_s: f64,
}

/// Why a row sink refused rows (the sink's own error, boxed).
pub type SinkError = Box<dyn std::error::Error + Send + Sync>;

/// Where a streamed trajectory's rows go (a Parquet writer, in row groups).
pub trait RowSink: Send {
    fn write(&mut self, rows: &[TrajectoryRow]) -> Result<(), SinkError>;
}

/// A shared row sink; two handles are equal when they are the same sink.
#[derive(Clone)]
pub struct SinkHandle(pub Arc<Mutex<dyn RowSink>>);

impl PartialEq for SinkHandle {
    fn eq(&self, o: &SinkHandle) -> bool {
        Arc::ptr_eq(&self.0, &o.0)
    }
}

impl std::fmt::Debug for SinkHandle {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("SinkHandle")
    }
}

/// Rows kept before a streamed trajectory hands them to its sink (one row group).
pub const STREAM_ROWS: usize = 65_536;

/// Rows of one case. `plane_normal` is the unit normal of the entry orbit plane; the
/// lateral speed is the inertial velocity's component along it. With a sink, rows are handed
/// over every [`STREAM_ROWS`] and at the end, so memory stays bounded whatever the length.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Trajectory {
    pub rows: Vec<TrajectoryRow>,
    pub(crate) plane_normal: [f64; 3],
    sink: Option<SinkHandle>,
    /// Rows already handed to the sink.
    pub streamed_rows: u64,
    /// The first sink error's message (the rows after it are dropped; the sink keeps the
    /// error itself: `crate::output::TrajectoryWriter::take_error`).
    pub sink_error: Option<String>,
}

/// The flight quantities of one lane at one instant, as the kernels computed them.
pub(crate) struct LaneSample {
    pub t_s: f64,
    pub r: [f64; 3],
    pub v: [f64; 3],
    pub heat_load_j_cm2: f64,
    pub bank_rad: f64,
    pub commanded_bank_rad: f64,
    pub density_kg_m3: f64,
    pub dynamic_pressure_pa: f64,
    pub drag_accel_m_s2: f64,
    pub lift_to_drag: f64,
    pub heat_flux_w_cm2: f64,
    pub phase: &'static str,
    pub desired_bank_rad: f64,
    pub predicted_apoapsis_km: f64,
    pub density_bias_estimate: f64,
}

impl Trajectory {
    pub(crate) fn new(r0: [f64; 3], v0: [f64; 3], sink: Option<SinkHandle>) -> Trajectory {
        let n = DVec3::from(r0).cross(DVec3::from(v0)).normalize_or_zero();
        Trajectory {
            rows: Vec::new(),
            plane_normal: n.to_array(),
            sink,
            streamed_rows: 0,
            sink_error: None,
        }
    }

    /// Rows recorded (streamed and held).
    pub fn total_rows(&self) -> u64 {
        self.streamed_rows + self.rows.len() as u64
    }

    /// The case has ended: the last rows to the sink, which is then let go.
    pub(crate) fn finish(&mut self) {
        self.flush();
        self.sink = None;
    }

    /// Hand the held rows to the sink (no-op without one).
    pub(crate) fn flush(&mut self) {
        let Some(sink) = &self.sink else { return };
        if self.rows.is_empty() {
            return;
        }
        if self.sink_error.is_none() {
            let r = match sink.0.lock() {
                Ok(mut s) => s.write(&self.rows).map_err(|e| e.to_string()),
                Err(_) => Err("trajectory sink poisoned".to_string()),
            };
            if let Err(e) = r {
                self.sink_error = Some(e);
            }
        }
        self.streamed_rows += self.rows.len() as u64;
        self.rows.clear();
    }

    pub(crate) fn push(&mut self, cfg: &RunConfig, s: &LaneSample) {
        let r = DVec3::from(s.r);
        let v = DVec3::from(s.v);
        let sph = frames::spherical(&cfg.planet, s.t_s, r, v);
        let g = s.drag_accel_m_s2 * (1.0 + s.lift_to_drag * s.lift_to_drag).sqrt() / G0_M_S2;
        self.rows.push(TrajectoryRow {
            time_s: s.t_s,
            altitude_km: sph.altitude_km,
            radius_km: sph.radius_km,
            longitude_deg: sph.longitude_deg,
            latitude_deg: sph.latitude_deg,
            speed_relative_km_s: sph.speed_relative_km_s,
            speed_inertial_km_s: sph.speed_inertial_km_s,
            flight_path_angle_deg: sph.flight_path_angle_deg,
            heading_deg: sph.heading_deg,
            bank_deg: s.bank_rad.to_degrees(),
            phase: s.phase,
            desired_bank_deg: s.desired_bank_rad.to_degrees(),
            commanded_bank_deg: s.commanded_bank_rad.to_degrees(),
            predicted_apoapsis_km: s.predicted_apoapsis_km,
            density_bias_estimate: s.density_bias_estimate,
            density_kg_m3: s.density_kg_m3,
            dynamic_pressure_kpa: s.dynamic_pressure_pa * 1e-3,
            g_load: g,
            heat_flux_w_cm2: s.heat_flux_w_cm2,
            heat_load_kj_cm2: s.heat_load_j_cm2 * 1e-3,
            specific_energy_mj_kg: 0.5 * v.length_squared() - cfg.planet.mu_km3_s2 / r.length(),
            lateral_speed_km_s: v.dot(DVec3::from(self.plane_normal)),
            x_km: r.x,
            y_km: r.y,
            z_km: r.z,
            vx_km_s: v.x,
            vy_km_s: v.y,
            vz_km_s: v.z,
        });
        if self.sink.is_some() && self.rows.len() >= STREAM_ROWS {
            self.flush();
        }
    }
}
