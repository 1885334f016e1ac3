//! Reading aerocap's own Parquet datasets back (merges, comparisons, history plots).

use super::OutputError;
use arrow::array::{Array, BooleanArray, Float64Array};
use arrow::record_batch::RecordBatch;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use std::path::Path;

/// The `captured` column and the named Float64 columns (nulls as `None`), in file order.
pub struct CaseColumns {
    pub captured: Vec<bool>,
    pub values: Vec<Vec<Option<f64>>>,
}

/// Every record batch of the Parquet file at `path`, in file order, to `each`.
fn for_each_batch(
    path: &Path,
    mut each: impl FnMut(&RecordBatch) -> Result<(), OutputError>,
) -> Result<(), OutputError> {
    let f = std::fs::File::open(path).map_err(|e| OutputError::io(path, e))?;
    let reader = ParquetRecordBatchReaderBuilder::try_new(f)
        .and_then(|b| b.with_batch_size(1 << 16).build())
        .map_err(|source| OutputError::Parquet {
            path: path.display().to_string(),
            source,
        })?;
    for batch in reader {
        let b = batch.map_err(|source| OutputError::Arrow {
            path: path.display().to_string(),
            source,
        })?;
        each(&b)?;
    }
    Ok(())
}

fn missing(path: &Path, column: &str, kind: &'static str) -> OutputError {
    OutputError::MissingColumn {
        path: path.display().to_string(),
        column: column.to_string(),
        kind,
    }
}

/// Append batch `b`'s Float64 columns `names` to `values` (nulls as `None`).
fn push_f64(
    path: &Path,
    b: &RecordBatch,
    names: &[&str],
    values: &mut [Vec<Option<f64>>],
) -> Result<(), OutputError> {
    for (k, name) in names.iter().enumerate() {
        let col = b
            .column_by_name(name)
            .and_then(|c| c.as_any().downcast_ref::<Float64Array>())
            .ok_or_else(|| missing(path, name, "Float64"))?;
        values[k].extend((0..b.num_rows()).map(|i| (!col.is_null(i)).then(|| col.value(i))));
    }
    Ok(())
}

/// The named Float64 columns of any of aerocap's Parquet files (nulls as `None`).
pub fn read_f64(path: &Path, names: &[&str]) -> Result<Vec<Vec<Option<f64>>>, OutputError> {
    let mut values = vec![vec![]; names.len()];
    for_each_batch(path, |b| push_f64(path, b, names, &mut values))?;
    Ok(values)
}

/// A cases file's `captured` column and its named Float64 columns.
pub fn read_f64_columns(path: &Path, names: &[&str]) -> Result<CaseColumns, OutputError> {
    let mut out = CaseColumns {
        captured: vec![],
        values: vec![vec![]; names.len()],
    };
    for_each_batch(path, |b| {
        let cap = b
            .column_by_name("captured")
            .and_then(|c| c.as_any().downcast_ref::<BooleanArray>())
            .ok_or_else(|| missing(path, "captured", "Boolean"))?;
        out.captured.extend((0..b.num_rows()).map(|i| cap.value(i)));
        push_f64(path, b, names, &mut out.values)
    })?;
    Ok(out)
}
