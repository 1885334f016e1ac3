use arrow::array::ArrayRef;
use arrow::datatypes::{Field, Schema};
use arrow::record_batch::RecordBatch;
use parquet::arrow::ArrowWriter;
use parquet::basic::Compression;
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use thiserror::Error;

pub use crate::schema::Column;

/// Why an output file was not written (the file and the cause).
#[derive(Debug, Error)]
pub enum OutputError {
    #[error("{path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
    #[error("{path}: parquet: {source}")]
    Parquet {
        path: String,
        source: parquet::errors::ParquetError,
    },
    #[error("{path}: parquet: {source}")]
    Arrow {
        path: String,
        source: arrow::error::ArrowError,
    },
    /// A dataset read back lacks a column aerocap writes.
    #[error("{path}: no {kind} column {column}")]
    MissingColumn {
        path: String,
        column: String,
        kind: &'static str,
    },
}

impl OutputError {
    pub fn io(path: &Path, source: std::io::Error) -> OutputError {
        OutputError::Io {
            path: path.display().to_string(),
            source,
        }
    }
}

/// What marks a file as one of aerocap's temporaries: `<name>.aerocap-tmp-<pid>` (a user's
/// `*.tmp-123` is never mistaken for one).
pub const TEMP_MARKER: &str = ".aerocap-tmp-";

fn tmp_path(path: &Path) -> PathBuf {
    let mut name = path
        .file_name()
        .map(|n| n.to_os_string())
        .unwrap_or_default();
    name.push(format!("{TEMP_MARKER}{}", std::process::id()));
    path.with_file_name(name)
}

/// Columns as one Arrow record batch.
pub fn columns_to_batch(columns: Vec<Column>) -> Result<RecordBatch, arrow::error::ArrowError> {
    let fields: Vec<Field> = columns.iter().map(Column::field).collect();
    let schema = Arc::new(Schema::new(fields));
    let arrays: Vec<ArrayRef> = columns.into_iter().map(Column::array).collect();
    RecordBatch::try_new(schema, arrays)
}

/// Writer properties of every aerocap file (Snappy, key-value metadata).
pub fn writer_properties(metadata: &[(String, String)]) -> WriterProperties {
    let kv = metadata
        .iter()
        .map(|(k, v)| KeyValue::new(k.clone(), v.clone()))
        .collect();
    WriterProperties::builder()
        .set_compression(Compression::SNAPPY)
        .set_key_value_metadata(Some(kv))
        .build()
}

/// The temporary name a file is written under before its rename.
pub fn temporary_path(path: &Path) -> PathBuf {
    tmp_path(path)
}

/// Write `columns` as one Parquet file with key-value `metadata`, atomically: the data goes
/// to `<path>.aerocap-tmp-<pid>` and is renamed over `path` only once complete.
pub fn write_parquet_atomic(
    path: &Path,
    columns: Vec<Column>,
    metadata: &[(String, String)],
) -> Result<(), OutputError> {
    let p = path.display().to_string();
    let io = |e: std::io::Error| OutputError::io(path, e);
    let pq = |source| OutputError::Parquet {
        path: p.clone(),
        source,
    };
    let arrow = |source| OutputError::Arrow {
        path: p.clone(),
        source,
    };
    let batch = columns_to_batch(columns).map_err(arrow)?;
    // The same key-value pairs go into the Arrow schema, so that Arrow readers
    // (`pyarrow.parquet.read_table(...).schema.metadata`) see them as well.
    let map: std::collections::HashMap<String, String> = metadata.iter().cloned().collect();
    let schema = Arc::new(batch.schema().as_ref().clone().with_metadata(map));
    let batch = batch.with_schema(schema.clone()).map_err(arrow)?;
    let props = writer_properties(metadata);
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(io)?;
    }
    let tmp = tmp_path(path);
    let result = (|| {
        let file = std::fs::File::create(&tmp).map_err(io)?;
        let mut w = ArrowWriter::try_new(file, schema, Some(props)).map_err(pq)?;
        w.write(&batch).map_err(pq)?;
        let file = w.into_inner().map_err(pq)?;
        file.sync_all().map_err(io)?;
        std::fs::rename(&tmp, path).map_err(io)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}
