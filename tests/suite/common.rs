#![allow(dead_code)]
use aerocap::engine::{CaseOutput, RunConfig};
use aerocap::scenario::Scenario;
use aerocap::setup::parse_with_overrides;
use arrow::record_batch::RecordBatch;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use std::path::{Path, PathBuf};

pub fn scenario(sets: &[&str]) -> Scenario {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    parse_with_overrides(None, &sets).unwrap_or_else(|e| panic!("test scenario rejected: {e}"))
}

pub fn run(s: &Scenario, record: bool) -> CaseOutput {
    aerocap::simulate::simulate(s, record)
        .expect("run config")
        .0
}

pub fn config(s: &Scenario) -> RunConfig {
    aerocap::setup::run_config(s).expect("run config")
}

pub fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

pub const MU: f64 = 4.28282804e4;
pub const R_MARS: f64 = 3396.2;
pub const OMEGA: f64 = 7.088218127e-5;

/// A fresh directory for one test (removed first if a previous run left it).
pub fn tmpdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("aerocap-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// A scratch directory made for one test and removed when dropped (on success and on panic).
pub struct ScratchDir(pub PathBuf);

impl ScratchDir {
    pub fn new(name: &str) -> ScratchDir {
        let d = tmpdir(name);
        std::fs::create_dir_all(&d).unwrap();
        ScratchDir(d)
    }
}

impl Drop for ScratchDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Every record batch of a Parquet file.
pub fn read_batches(path: &Path) -> Vec<RecordBatch> {
    let f = std::fs::File::open(path).unwrap();
    let r = ParquetRecordBatchReaderBuilder::try_new(f)
        .unwrap()
        .build()
        .unwrap();
    r.map(|b| b.unwrap()).collect()
}

/// Every row of cases.parquet as (case_id, debug text of the row): Debug of f64 round-trips,
/// so equal text = equal bits.
pub fn rows(path: &Path) -> Vec<(u64, String)> {
    let batches = read_batches(path);
    let mut out = vec![];
    for b in &batches {
        let ids = b
            .column_by_name("case_id")
            .unwrap()
            .as_any()
            .downcast_ref::<arrow::array::UInt64Array>()
            .unwrap()
            .clone();
        for i in 0..b.num_rows() {
            let cells: Vec<String> = b
                .columns()
                .iter()
                .map(|c| format!("{:?}", c.slice(i, 1)))
                .collect();
            out.push((ids.value(i), cells.join("|")));
        }
    }
    out
}
