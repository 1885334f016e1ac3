//! The data a scenario names: the thesis COSPAR model, the density tables shipped in
//! `data/atmosphere/` (`builtin:<name>`), and the CSV readers of density and wind tables.

use super::error::SetupError;
use aerocap_kernels::{Cospar, ExponentialBand, TabulatedAtmosphere, WindTable};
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
    let f: CosparFile =
        toml::from_str(COSPAR_THESIS_TOML).map_err(|e| SetupError::CosparData(e.to_string()))?;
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

/// Parse a density table: CSV with a header naming `altitude_km,density_kg_m3` and
/// optionally `temperature_k`, `speed_of_sound_m_s` and the envelope pair
/// `density_low_kg_m3`, `density_high_kg_m3`; `#` starts a comment line.
pub fn parse_table_csv(
    text: &str,
    interface_altitude_km: f64,
) -> Result<TabulatedAtmosphere, String> {
    let mut lines = text
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#'));
    let header: Vec<String> = lines
        .next()
        .ok_or("empty file")?
        .split(',')
        .map(|s| s.trim().to_string())
        .collect();
    let col = |name: &str| header.iter().position(|h| h == name);
    let ia = col("altitude_km").ok_or("header must name altitude_km")?;
    let id = col("density_kg_m3").ok_or("header must name density_kg_m3")?;
    let (it, is) = (col("temperature_k"), col("speed_of_sound_m_s"));
    let (il, ih) = (col("density_low_kg_m3"), col("density_high_kg_m3"));
    if il.is_some() != ih.is_some() {
        return Err("density_low_kg_m3 and density_high_kg_m3 come together".into());
    }
    let (mut alt, mut rho, mut temp, mut sos) = (vec![], vec![], vec![], vec![]);
    let (mut lo, mut hi) = (vec![], vec![]);
    for (n, line) in lines.enumerate() {
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        let get = |i: usize| -> Result<f64, String> {
            cells
                .get(i)
                .ok_or(format!("data row {}: missing column {}", n + 1, header[i]))?
                .parse::<f64>()
                .map_err(|e| format!("data row {}: {}: {e}", n + 1, header[i]))
        };
        alt.push(get(ia)?);
        rho.push(get(id)?);
        if let Some(i) = it {
            temp.push(get(i)?);
        }
        if let Some(i) = is {
            sos.push(get(i)?);
        }
        if let (Some(l), Some(h)) = (il, ih) {
            lo.push(get(l)?);
            hi.push(get(h)?);
        }
    }
    let t = TabulatedAtmosphere::try_new(
        alt,
        rho,
        it.map(|_| temp),
        is.map(|_| sos),
        interface_altitude_km,
    )
    .map_err(|e| e.to_string())?;
    match il {
        Some(_) => t.with_envelope(lo, hi).map_err(|e| e.to_string()),
        None => Ok(t),
    }
}

/// Parse a wind table: CSV with a header naming `altitude_km,east_m_s,north_m_s`.
pub fn parse_wind_csv(text: &str) -> Result<WindTable, String> {
    let mut lines = text
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#'));
    let header: Vec<&str> = lines
        .next()
        .ok_or("empty file")?
        .split(',')
        .map(str::trim)
        .collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .ok_or(format!("header must name {name}"))
    };
    let (ia, ie, inn) = (col("altitude_km")?, col("east_m_s")?, col("north_m_s")?);
    let (mut alt, mut east, mut north) = (vec![], vec![], vec![]);
    for (n, line) in lines.enumerate() {
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        let get = |i: usize| -> Result<f64, String> {
            cells
                .get(i)
                .ok_or(format!("data row {}: missing column {}", n + 1, header[i]))?
                .parse::<f64>()
                .map_err(|e| format!("data row {}: {}: {e}", n + 1, header[i]))
        };
        alt.push(get(ia)?);
        east.push(get(ie)?);
        north.push(get(inn)?);
    }
    WindTable::try_new(alt, east, north).map_err(|e| e.to_string())
}

/// Largest density or wind table file read: 64 MiB (the shipped tables are under 100 KB).
pub const MAX_TABLE_FILE_BYTES: u64 = 64 << 20;

/// The text of a table file: a `builtin:<name>` table or a file path.
pub fn read_table_text(path: &str) -> Result<String, String> {
    builtin_table(path)
        .map(str::to_string)
        .map_or_else(
            || crate::files::read_text_capped(std::path::Path::new(path), MAX_TABLE_FILE_BYTES),
            Ok,
        )
        .map_err(|e| e.to_string())
}
