use super::{
    columns_to_batch, temporary_path, write_parquet_atomic, writer_properties, Column, OutputError,
};
use crate::engine::{RowSink, SinkError, Trajectory, TrajectoryRow};
use parquet::arrow::ArrowWriter;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The trajectory as columns (`schema::TRAJECTORY`).
pub fn trajectory_columns(t: &Trajectory) -> Vec<Column> {
    rows_columns(&t.rows)
}

/// Trajectory rows as columns (`schema::TRAJECTORY`).
pub fn rows_columns(rows: &[TrajectoryRow]) -> Vec<Column> {
    crate::schema::columns(crate::schema::TRAJECTORY, rows)
}

pub fn write_trajectory(
    path: &Path,
    t: &Trajectory,
    metadata: &[(String, String)],
) -> Result<(), OutputError> {
    write_parquet_atomic(path, trajectory_columns(t), metadata)
}

/// A trajectory streamed to Parquet: each `write` is one row group; the file appears under
/// its name only when `finish` closes it (temporary name until then, removed if abandoned).
pub struct TrajectoryWriter {
    path: PathBuf,
    tmp: PathBuf,
    metadata: Vec<(String, String)>,
    writer: Option<ArrowWriter<std::fs::File>>,
    /// The error of a `write` the engine was told of by its message.
    failed: Option<OutputError>,
}

impl TrajectoryWriter {
    pub fn create(
        path: &Path,
        metadata: &[(String, String)],
    ) -> Result<TrajectoryWriter, OutputError> {
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|e| OutputError::io(dir, e))?;
        }
        Ok(TrajectoryWriter {
            path: path.to_path_buf(),
            tmp: temporary_path(path),
            metadata: metadata.to_vec(),
            writer: None,
            failed: None,
        })
    }

    fn parquet(&self, source: parquet::errors::ParquetError) -> OutputError {
        OutputError::Parquet {
            path: self.path.display().to_string(),
            source,
        }
    }

    /// The error of the `write` that failed, when one did.
    pub fn take_error(&mut self) -> Option<OutputError> {
        self.failed.take()
    }

    pub fn finish(mut self) -> Result<(), OutputError> {
        let w = match self.writer.take() {
            Some(w) => w,
            None => {
                // No rows: an empty file of the documented schema.
                self.write_rows(&[])?;
                self.writer.take().expect("created")
            }
        };
        let f = w.into_inner().map_err(|e| self.parquet(e))?;
        f.sync_all().map_err(|e| OutputError::io(&self.tmp, e))?;
        std::fs::rename(&self.tmp, &self.path).map_err(|e| OutputError::io(&self.path, e))
    }

    /// Append `rows` as one row group.
    fn write_rows(&mut self, rows: &[TrajectoryRow]) -> Result<(), OutputError> {
        let arrow = |source| OutputError::Arrow {
            path: self.path.display().to_string(),
            source,
        };
        let batch = columns_to_batch(rows_columns(rows)).map_err(arrow)?;
        let map: std::collections::HashMap<String, String> =
            self.metadata.iter().cloned().collect();
        let schema = Arc::new(batch.schema().as_ref().clone().with_metadata(map));
        let batch = batch.with_schema(schema.clone()).map_err(arrow)?;
        if self.writer.is_none() {
            let f = std::fs::File::create(&self.tmp).map_err(|e| OutputError::io(&self.tmp, e))?;
            let props = Some(writer_properties(&self.metadata));
            let w = ArrowWriter::try_new(f, schema, props).map_err(|e| self.parquet(e))?;
            self.writer = Some(w);
        }
        let w = self.writer.as_mut().expect("created");
        let r = w.write(&batch).and_then(|_| w.flush());
        r.map_err(|e| self.parquet(e))
    }
}

impl RowSink for TrajectoryWriter {
    fn write(&mut self, rows: &[TrajectoryRow]) -> Result<(), SinkError> {
        self.write_rows(rows).map_err(|e| {
            let message = e.to_string();
            self.failed = Some(e);
            message.into()
        })
    }
}

impl Drop for TrajectoryWriter {
    fn drop(&mut self) {
        if self.writer.take().is_some() {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}
