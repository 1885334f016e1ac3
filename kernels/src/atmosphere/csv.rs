//! The CSV forms of the tables: a density table (header naming `altitude_km,density_kg_m3`,
//! optionally `temperature_k`, `speed_of_sound_m_s` and the envelope pair
//! `density_low_kg_m3`, `density_high_kg_m3`) and a wind table (`altitude_km,east_m_s,
//! north_m_s`); `#` starts a comment line, blank lines are skipped.

use super::{AtmosphereError, TabulatedAtmosphere, WindTable};
use std::num::ParseFloatError;

/// Why a table's text could not be read as a table (the row and column are named; a value
/// the model refuses keeps the model's error).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CsvError {
    #[error("empty file")]
    Empty,
    #[error("header must name {0}")]
    MissingColumn(&'static str),
    #[error("density_low_kg_m3 and density_high_kg_m3 come together")]
    UnpairedEnvelope,
    #[error("data row {row}: missing column {column}")]
    MissingCell { row: usize, column: String },
    #[error("data row {row}: {column}: {source}")]
    BadNumber {
        row: usize,
        column: String,
        source: ParseFloatError,
    },
    #[error("{0}")]
    Model(#[from] AtmosphereError),
}

/// The header's cells and the data rows' cells of `text`.
fn cells(text: &str) -> Result<(Vec<&str>, Vec<Vec<&str>>), CsvError> {
    let mut lines = text
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#'));
    let header = lines
        .next()
        .ok_or(CsvError::Empty)?
        .split(',')
        .map(str::trim)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(str::trim).collect())
        .collect();
    Ok((header, rows))
}

/// The position of column `name` in `header`.
fn column(header: &[&str], name: &str) -> Option<usize> {
    header.iter().position(|h| *h == name)
}

/// Column `i` of data row `n` (from 0; named from 1) as a number.
fn number(header: &[&str], row: &[&str], n: usize, i: usize) -> Result<f64, CsvError> {
    let column = header[i].to_string();
    row.get(i)
        .ok_or_else(|| CsvError::MissingCell {
            row: n + 1,
            column: column.clone(),
        })?
        .parse::<f64>()
        .map_err(|source| CsvError::BadNumber {
            row: n + 1,
            column,
            source,
        })
}

/// Every data row's value of the columns `index` (None: a column the header lacks, no values).
fn columns<const N: usize>(
    header: &[&str],
    rows: &[Vec<&str>],
    index: [Option<usize>; N],
) -> Result<[Vec<f64>; N], CsvError> {
    let mut out: [Vec<f64>; N] = std::array::from_fn(|_| Vec::with_capacity(rows.len()));
    for (n, row) in rows.iter().enumerate() {
        for (k, i) in index.iter().enumerate() {
            if let Some(i) = *i {
                out[k].push(number(header, row, n, i)?);
            }
        }
    }
    Ok(out)
}

impl TabulatedAtmosphere {
    /// A density table from its CSV text, zero above `interface_altitude_km`.
    pub fn from_csv(text: &str, interface_altitude_km: f64) -> Result<Self, CsvError> {
        let (header, rows) = cells(text)?;
        let col = |name| column(&header, name);
        let ia = col("altitude_km").ok_or(CsvError::MissingColumn("altitude_km"))?;
        let id = col("density_kg_m3").ok_or(CsvError::MissingColumn("density_kg_m3"))?;
        let (it, is) = (col("temperature_k"), col("speed_of_sound_m_s"));
        let (il, ih) = (col("density_low_kg_m3"), col("density_high_kg_m3"));
        if il.is_some() != ih.is_some() {
            return Err(CsvError::UnpairedEnvelope);
        }
        let [alt, rho, temp, sos, lo, hi] =
            columns(&header, &rows, [Some(ia), Some(id), it, is, il, ih])?;
        let t = TabulatedAtmosphere::try_new(
            alt,
            rho,
            it.map(|_| temp),
            is.map(|_| sos),
            interface_altitude_km,
        )?;
        Ok(match il {
            Some(_) => t.with_envelope(lo, hi)?,
            None => t,
        })
    }
}

impl WindTable {
    /// A wind table from its CSV text.
    pub fn from_csv(text: &str) -> Result<Self, CsvError> {
        let (header, rows) = cells(text)?;
        let col = |name: &'static str| column(&header, name).ok_or(CsvError::MissingColumn(name));
        let index = [col("altitude_km")?, col("east_m_s")?, col("north_m_s")?];
        let [alt, east, north] = columns(&header, &rows, index.map(Some))?;
        Ok(WindTable::try_new(alt, east, north)?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn regression_csv_errors_name_the_row_and_column() {
        let e = TabulatedAtmosphere::from_csv("altitude_km,density_kg_m3\n0,1\n10,x\n", 100.0);
        assert_eq!(
            e.unwrap_err().to_string(),
            "data row 2: density_kg_m3: invalid float literal"
        );
        let e = WindTable::from_csv("altitude_km,east_m_s\n0,1\n").unwrap_err();
        assert_eq!(e, CsvError::MissingColumn("north_m_s"));
        let e = TabulatedAtmosphere::from_csv("altitude_km,density_kg_m3\n0\n", 100.0);
        assert!(
            matches!(e, Err(CsvError::MissingCell { row: 1, .. })),
            "{e:?}"
        );
        assert!(matches!(
            TabulatedAtmosphere::from_csv("# only\n", 100.0),
            Err(CsvError::Empty)
        ));
    }

    #[test]
    fn validation_csv_table_interpolates_its_nodes() {
        // Log-linear between nodes: at 5 km the geometric mean of the 0 and 10 km densities.
        let t = TabulatedAtmosphere::from_csv(
            "# comment\naltitude_km, density_kg_m3\n0, 1.0\n10, 0.01\n",
            100.0,
        )
        .unwrap();
        use crate::DensityModel;
        let rho = t.density_scalar_kg_m3(5.0);
        assert!((rho / 0.1 - 1.0).abs() < 1e-12, "{rho}");
    }
}
