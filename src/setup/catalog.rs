//! The data a scenario names: the thesis COSPAR model, the density tables shipped in
//! `data/atmosphere/` (`builtin:<name>`), and the text of a table file (the kernels' table
//! types parse it: `TabulatedAtmosphere::from_csv`, `WindTable::from_csv`).

use super::error::{SetupError, TableFileError};
use aerocap_kernels::{Cospar, ExponentialBand};
use serde::Deserialize;

/// The thesis's COSPAR coefficients (data file, embedded).
pub const COSPAR_THESIS_TOML: &str = include_str!("../../data/atmosphere/cospar_thesis.toml");

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CosparFile {
    band: Vec<BandFile>,
}
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BandFile {
    min_altitude_km: f64,
    reference_altitude_km: f64,
    reference_density_kg_m3: f64,
    scale_height_coeffs: [f64; 4],
}

/// The thesis COSPAR model with the given interface altitude.
pub fn cospar_thesis(interface_altitude_km: f64) -> Result<Cospar, SetupError> {
    let f: CosparFile = toml::from_str(COSPAR_THESIS_TOML).map_err(SetupError::CosparData)?;
    let bands = f
        .band
        .into_iter()
        .map(|b| ExponentialBand {
            min_altitude_km: b.min_altitude_km,
            reference_altitude_km: b.reference_altitude_km,
            reference_density_kg_m3: b.reference_density_kg_m3,
            scale_height_coeffs: b.scale_height_coeffs,
        })
        .collect();
    Ok(Cospar::try_new(bands, interface_altitude_km)?)
}

/// Density tables shipped in `data/atmosphere/` (one entry per CSV file there), named
/// `builtin:<name>` in `atmosphere.table_file` (the planet files use them).
pub use crate::data_files::BUILTIN_TABLES;

/// The text of a `builtin:<name>` table (None: a file path, or an unknown name).
pub fn builtin_table(path: &str) -> Option<&'static str> {
    let name = path.strip_prefix("builtin:")?;
    BUILTIN_TABLES
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, t)| *t)
}

/// Largest density or wind table file read: 64 MiB (the shipped tables are under 100 KB).
pub const MAX_TABLE_FILE_BYTES: u64 = 64 << 20;

/// The text of a table file: a `builtin:<name>` table or a file path.
pub fn read_table_text(path: &str) -> Result<String, TableFileError> {
    if let Some(text) = builtin_table(path) {
        return Ok(text.to_string());
    }
    if let Some(name) = path.strip_prefix("builtin:") {
        let known: Vec<&str> = BUILTIN_TABLES.iter().map(|(n, _)| *n).collect();
        return Err(TableFileError::UnknownBuiltin {
            name: name.to_string(),
            known: known.join(", "),
        });
    }
    Ok(crate::files::read_text_capped(
        std::path::Path::new(path),
        MAX_TABLE_FILE_BYTES,
    )?)
}
