//! Reading aerocap's own Parquet datasets back (merges, comparisons).

use arrow::array::{Array, BooleanArray, Float64Array};
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use super::OutputError;
use std::path::Path;

/// The `captured` column and the named Float64 columns (nulls as `None`), in file order.
pub struct CaseColumns {
    pub captured: Vec<bool>,
    pub values: Vec<Vec<Option<f64>>>,
}

pub fn read_f64_columns(path: &Path, names: &[&str]) -> Result<CaseColumns, OutputError> {
    let pq = |source| OutputError::Parquet {
        path: path.display().to_string(),
        source,
    };
    let missing = |column: &str, kind| OutputError::MissingColumn {
        path: path.display().to_string(),
        column: column.to_string(),
        kind,
    };
    let f = std::fs::File::open(path).map_err(|e| OutputError::io(path, e))?;
    let reader = ParquetRecordBatchReaderBuilder::try_new(f)
        .and_then(|b| b.with_batch_size(1 << 16).build())
        .map_err(pq)?;
    let mut out = CaseColumns {
        captured: vec![],
        values: vec![vec![]; names.len()],
    };
    for batch in reader {
        let b = batch.map_err(|source| OutputError::Arrow {
            path: path.display().to_string(),
            source,
        })?;
        let cap = b
            .column_by_name("captured")
            .and_then(|c| c.as_any().downcast_ref::<BooleanArray>())
            .ok_or_else(|| missing("captured", "Boolean"))?;
        out.captured.extend((0..b.num_rows()).map(|i| cap.value(i)));
        for (k, name) in names.iter().enumerate() {
            let col = b
                .column_by_name(name)
                .and_then(|c| c.as_any().downcast_ref::<Float64Array>())
                .ok_or_else(|| missing(name, "Float64"))?;
            out.values[k]
                .extend((0..b.num_rows()).map(|i| (!col.is_null(i)).then(|| col.value(i))));
        }
    }
    Ok(out)
}
