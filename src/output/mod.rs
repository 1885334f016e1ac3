//! Output: Parquet datasets (atomic: temporary name, then rename) and readable summaries.

mod parquet_file;
mod progress;
mod read;
mod summary_text;
mod trajectory;

pub use parquet_file::{
    columns_to_batch, temporary_path, write_parquet_atomic, writer_properties, Column, OutputError,
    TEMP_MARKER,
};
pub use progress::{Progress, ProgressMode, LINE_PERIOD_S, MIN_LINE_PERIOD_S};
pub use read::{read_f64, read_f64_columns, CaseColumns};
pub use summary_text::render_summary;
pub use trajectory::{rows_columns, trajectory_columns, write_trajectory, TrajectoryWriter};

/// The git commit the binary was built from (embedded by build.rs; "unknown" outside a
/// checkout, "-dirty" with uncommitted changes), whatever directory it runs in.
pub const BUILD_COMMIT: &str = env!("AEROCAP_BUILD_COMMIT");

/// The metadata key of the scenario's `entry.frame`: how every entry-speed column
/// (`entry_speed_km_s`) reads its speed.
pub const ENTRY_FRAME_METADATA_KEY: &str = "aerocap.entry_frame";

/// Key-value metadata every aerocap Parquet file carries.
pub fn standard_metadata(
    scenario_toml: &str,
    entry_frame: &str,
    command_line: &str,
) -> Vec<(String, String)> {
    let mut md = vec![
        ("aerocap.version".into(), env!("CARGO_PKG_VERSION").into()),
        ("aerocap.scenario_toml".into(), scenario_toml.into()),
        (ENTRY_FRAME_METADATA_KEY.into(), entry_frame.into()),
        ("aerocap.command_line".into(), command_line.into()),
    ];
    md.push(("aerocap.build_commit".into(), BUILD_COMMIT.into()));
    md
}

/// Write `text` to `path` atomically (temporary name, then rename).
pub fn write_text_atomic(path: &std::path::Path, text: &str) -> Result<(), OutputError> {
    let io = |e: std::io::Error| OutputError::io(path, e);
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(io)?;
    }
    let tmp = temporary_path(path);
    let result = std::fs::write(&tmp, text).and_then(|_| std::fs::rename(&tmp, path));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(io)
}
