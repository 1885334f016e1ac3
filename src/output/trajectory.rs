use super::{write_parquet_atomic, Column, OutputError};
use crate::engine::Trajectory;
use std::path::Path;

/// The trajectory as columns, in the documented order (docs/datasets.md).
pub fn trajectory_columns(t: &Trajectory) -> Vec<Column> {
    macro_rules! col {
        ($name:ident) => {
            Column::F64(
                stringify!($name),
                t.rows.iter().map(|r| Some(r.$name)).collect(),
            )
        };
    }
    vec![
        col!(time_s),
        col!(altitude_km),
        col!(radius_km),
        col!(longitude_deg),
        col!(latitude_deg),
        col!(speed_relative_km_s),
        col!(speed_inertial_km_s),
        col!(flight_path_angle_deg),
        col!(heading_deg),
        col!(bank_deg),
        Column::Str(
            "phase",
            t.rows.iter().map(|r| r.phase.to_string()).collect(),
        ),
        col!(desired_bank_deg),
        col!(commanded_bank_deg),
        col!(predicted_apoapsis_km),
        col!(density_bias_estimate),
        col!(density_kg_m3),
        col!(dynamic_pressure_kpa),
        col!(g_load),
        col!(heat_flux_w_cm2),
        col!(heat_load_kj_cm2),
        col!(specific_energy_mj_kg),
        col!(lateral_speed_km_s),
        col!(x_km),
        col!(y_km),
        col!(z_km),
        col!(vx_km_s),
        col!(vy_km_s),
        col!(vz_km_s),
    ]
}

pub fn write_trajectory(
    path: &Path,
    t: &Trajectory,
    metadata: &[(String, String)],
) -> Result<(), OutputError> {
    write_parquet_atomic(path, trajectory_columns(t), metadata)
}
