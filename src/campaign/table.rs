//! `aerocap run --cases FILE --out DIR`: fly a table of cases (designs of experiments). One
//! row per case; every column is a scenario key (`entry.flight_path_angle_deg`,
//! `vehicle.lift_to_drag`, `guidance.predguid.lateral_margin`, ...) whose value overrides the
//! scenario for that row, exactly as `--set` would; each row is checked like a scenario file
//! and an error names the row and the key. CSV (a header of keys, `#` comment lines) or
//! Parquet (numeric, string or boolean columns). The outputs and guarantees are the Monte
//! Carlo's: parts, resume, lock, manifest (with the table's SHA-256), `cases.parquet` with
//! the table's columns before the results, `summary.json`. Rows may change the guidance (law,
//! constants), the actuator, the limits and the integration settings: such rows fly in
//! batches of their own, with results identical to one-case runs. The planet, atmosphere
//! model, heating model and target are the scenario's for every row.

use super::error::CampaignError;
use super::runner::{
    run_campaign, CampaignOptions, CampaignReport, CaseGroup, CaseSource, HistorySelection,
    PartCases, Shard,
};
use crate::engine::RunConfig;
use crate::output::{standard_metadata, Column, ProgressMode, BUILD_COMMIT};
use crate::scenario::{apply_override, law_table_of, Scenario, ScenarioError};
use crate::setup::{scenario_from_table, validate};
use crate::simulate::case_from_scenario;
use crate::store::{scenario_sha256, sha256_file, Identity};
use arrow::array::{
    Array, BooleanArray, Float32Array, Float64Array, Int32Array, Int64Array, LargeStringArray,
    StringArray, UInt32Array, UInt64Array,
};
use arrow::record_batch::RecordBatch;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Largest CSV case table read: 256 MiB (about 10^7 cells).
pub const MAX_CASE_TABLE_FILE_BYTES: u64 = 256 << 20;

/// One column of a case table.
#[derive(Debug, Clone, PartialEq)]
pub enum TableValues {
    Number(Vec<Option<f64>>),
    Text(Vec<Option<String>>),
    Flag(Vec<Option<bool>>),
}

/// A table of cases: scenario keys and one value per row.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseTable {
    /// Column names, kept for the life of the process (dataset columns name themselves with
    /// static strings; a table is read once per run).
    pub names: Vec<&'static str>,
    pub columns: Vec<TableValues>,
    pub rows: usize,
}

impl CaseTable {
    pub fn from_record_batches(batches: &[RecordBatch]) -> Result<CaseTable, CampaignError> {
        let Some(first) = batches.first() else {
            return Err(CampaignError::input("cases", "the case table has no rows"));
        };
        let names: Vec<String> = first
            .schema()
            .fields()
            .iter()
            .map(|f| f.name().clone())
            .collect();
        let mut columns: Vec<TableValues> = vec![];
        for (i, name) in names.iter().enumerate() {
            let mut vals: Option<TableValues> = None;
            for b in batches {
                let a = b.column(i);
                let any = a.as_any();
                let num = |f: &dyn Fn(usize) -> f64| -> Vec<Option<f64>> {
                    (0..a.len())
                        .map(|r| (!a.is_null(r)).then(|| f(r)))
                        .collect()
                };
                let part = if let Some(x) = any.downcast_ref::<Float64Array>() {
                    TableValues::Number(num(&|r| x.value(r)))
                } else if let Some(x) = any.downcast_ref::<Float32Array>() {
                    TableValues::Number(num(&|r| x.value(r) as f64))
                } else if let Some(x) = any.downcast_ref::<Int64Array>() {
                    TableValues::Number(num(&|r| x.value(r) as f64))
                } else if let Some(x) = any.downcast_ref::<Int32Array>() {
                    TableValues::Number(num(&|r| x.value(r) as f64))
                } else if let Some(x) = any.downcast_ref::<UInt64Array>() {
                    TableValues::Number(num(&|r| x.value(r) as f64))
                } else if let Some(x) = any.downcast_ref::<UInt32Array>() {
                    TableValues::Number(num(&|r| x.value(r) as f64))
                } else if let Some(x) = any.downcast_ref::<StringArray>() {
                    TableValues::Text(
                        (0..a.len())
                            .map(|r| (!a.is_null(r)).then(|| x.value(r).to_string()))
                            .collect(),
                    )
                } else if let Some(x) = any.downcast_ref::<LargeStringArray>() {
                    TableValues::Text(
                        (0..a.len())
                            .map(|r| (!a.is_null(r)).then(|| x.value(r).to_string()))
                            .collect(),
                    )
                } else if let Some(x) = any.downcast_ref::<BooleanArray>() {
                    TableValues::Flag(
                        (0..a.len())
                            .map(|r| (!a.is_null(r)).then(|| x.value(r)))
                            .collect(),
                    )
                } else {
                    return Err(CampaignError::input(
                        name,
                        format!(
                        "case table column {name}: type {} (allowed: numbers, strings, booleans)",
                        a.data_type()
                    ),
                    ));
                };
                vals = Some(match (vals, part) {
                    (None, p) => p,
                    (Some(TableValues::Number(mut a)), TableValues::Number(b)) => {
                        a.extend(b);
                        TableValues::Number(a)
                    }
                    (Some(TableValues::Text(mut a)), TableValues::Text(b)) => {
                        a.extend(b);
                        TableValues::Text(a)
                    }
                    (Some(TableValues::Flag(mut a)), TableValues::Flag(b)) => {
                        a.extend(b);
                        TableValues::Flag(a)
                    }
                    _ => {
                        return Err(CampaignError::input(
                            name,
                            format!("case table column {name}: mixed types"),
                        ))
                    }
                });
            }
            columns.push(vals.expect("at least one batch"));
        }
        let rows = batches.iter().map(|b| b.num_rows()).sum();
        CaseTable::new(names, columns, rows)
    }

    fn new(
        names: Vec<String>,
        columns: Vec<TableValues>,
        rows: usize,
    ) -> Result<CaseTable, CampaignError> {
        if rows == 0 {
            return Err(CampaignError::input("cases", "the case table has no rows"));
        }
        for (i, n) in names.iter().enumerate() {
            if let Some(j) = names[..i].iter().position(|m| m == n) {
                return Err(CampaignError::input(
                    n,
                    format!(
                        "case table column {n}: named twice (columns {} and {}); each key once",
                        j + 1,
                        i + 1
                    ),
                ));
            }
            if !n.contains('.') {
                return Err(CampaignError::input(n, format!(
                    "case table column {n}: not a scenario key (section.key, e.g. entry.flight_path_angle_deg)"
                )));
            }
            if n == crate::schema::CASE_ID {
                return Err(CampaignError::input(
                    "case_id",
                    "case table column case_id: reserved (the row index is the case id)",
                ));
            }
        }
        let names = names
            .into_iter()
            .map(|n| &*Box::leak(n.into_boxed_str()))
            .collect();
        Ok(CaseTable {
            names,
            columns,
            rows,
        })
    }

    /// CSV (RFC 4180: quoted fields and headers, a UTF-8 byte-order mark, `#` comment lines)
    /// with a header of scenario keys. A column is typed by its first non-empty cell: a
    /// number, `true` / `false`, or text; a later cell of a number or flag column that is
    /// not one is an error naming its row (the case id), line and column. An empty cell
    /// keeps the scenario's value.
    pub fn from_csv(text: &str) -> Result<CaseTable, CampaignError> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let mut r = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .comment(Some(b'#'))
            .from_reader(text.as_bytes());
        let bad = |e: csv::Error| {
            let at = e
                .position()
                .map(|p| format!(" line {}", p.line()))
                .unwrap_or_default();
            CampaignError::input("cases", format!("case table{at}: {e}"))
        };
        let names: Vec<String> = r
            .headers()
            .map_err(bad)?
            .iter()
            .map(str::to_string)
            .collect();
        if names.is_empty() || names.iter().all(String::is_empty) {
            return Err(CampaignError::input("cases", "the case table is empty"));
        }
        let mut cells: Vec<Vec<(String, u64)>> = vec![vec![]; names.len()];
        let mut rows = 0;
        for rec in r.records() {
            let rec = rec.map_err(bad)?;
            let line = rec.position().map_or(0, |p| p.line());
            for (c, x) in rec.iter().enumerate() {
                cells[c].push((x.to_string(), line));
            }
            rows += 1;
        }
        let columns = cells
            .iter()
            .zip(&names)
            .map(|(col, name)| csv_column(name, col))
            .collect::<Result<Vec<_>, _>>()?;
        CaseTable::new(names, columns, rows)
    }

    /// Read FILE.csv or FILE.parquet.
    pub fn read(path: &Path) -> Result<CaseTable, CampaignError> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .unwrap_or("")
            .to_ascii_lowercase();
        match ext.as_str() {
            "csv" => {
                let text = crate::files::read_text_capped(path, MAX_CASE_TABLE_FILE_BYTES)
                    .map_err(|e| CampaignError::io(path, e))?;
                CaseTable::from_csv(&text)
            }
            "parquet" | "pq" => {
                let f = std::fs::File::open(path).map_err(|e| CampaignError::io(path, e))?;
                let r = parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder::try_new(f)
                    .and_then(|b| b.build())
                    .map_err(|e| CampaignError::io(path, e))?;
                let batches = r
                    .collect::<Result<Vec<_>, _>>()
                    .map_err(|e| CampaignError::io(path, e))?;
                CaseTable::from_record_batches(&batches)
            }
            _ => Err(CampaignError::input(
                "cases",
                format!(
                    "--cases = {}: expected a .csv or .parquet file",
                    path.display()
                ),
            )),
        }
    }

    /// The scenario of row `r`: `base` with the row's values set, checked.
    pub fn scenario(&self, base: &toml::Table, r: usize) -> Result<Scenario, CampaignError> {
        let mut t = base.clone();
        let mut set = vec![];
        for (name, col) in self.names.iter().zip(&self.columns) {
            let value = match col {
                TableValues::Number(v) => v[r].map(toml_number),
                TableValues::Text(v) => v[r].as_ref().map(|x| format!("{x:?}")),
                TableValues::Flag(v) => v[r].map(|x| x.to_string()),
            };
            // An empty cell keeps the scenario's value.
            if let Some(v) = value {
                let v = if v == "NaN" { "nan".to_string() } else { v };
                apply_override(&mut t, &format!("{name}={v}"))
                    .map_err(|e| CampaignError::row(r, e))?;
                set.push(*name);
            }
        }
        let s = scenario_from_table(t).map_err(|e| CampaignError::row(r, e))?;
        validate(&s).map_err(|e| CampaignError::row(r, e))?;
        // A cell of a law's table in a row another law flies could not take effect.
        let flown = s.guidance.mode.law();
        for name in set {
            if let Some(law) = law_table_of(&s, name).filter(|l| Some(*l) != flown) {
                let e = ScenarioError::Type {
                    field: name.to_string(),
                    message: format!(
                        "has no effect in a row that flies guidance.mode = \"{}\": [guidance.{law}] is read only when {law} flies; leave the cell empty or fly {law} in this row",
                        s.guidance.mode.as_str()
                    ),
                };
                return Err(CampaignError::row(r, e));
            }
        }
        Ok(s)
    }

    /// The table's columns for `ids`, as dataset columns.
    pub fn columns_of(&self, ids: &[u64]) -> Vec<Column> {
        let mut cols = vec![Column::U64(crate::schema::CASE_ID, ids.to_vec())];
        for (&name, col) in self.names.iter().zip(&self.columns) {
            cols.push(match col {
                TableValues::Number(v) => {
                    Column::F64(name, ids.iter().map(|&i| v[i as usize]).collect())
                }
                TableValues::Text(v) => Column::Str(
                    name,
                    ids.iter()
                        .map(|&i| v[i as usize].clone().unwrap_or_default())
                        .collect(),
                ),
                TableValues::Flag(v) => Column::Bool(
                    name,
                    ids.iter()
                        .map(|&i| v[i as usize].unwrap_or(false))
                        .collect(),
                ),
            });
        }
        cols
    }
}

/// A table number as TOML: an integral value as an integer, so that integer keys
/// (`guidance.fnpag.targeting_mode`) take it from a CSV or a float or int Parquet column;
/// a float key reads the integer back to the same bits (exact below 2^53).
fn toml_number(x: f64) -> String {
    const EXACT_INTEGER_LIMIT: f64 = 9_007_199_254_740_992.0; // 2^53
    if x.fract() == 0.0 && x.abs() < EXACT_INTEGER_LIMIT && !(x == 0.0 && x.is_sign_negative()) {
        format!("{}", x as i64)
    } else {
        format!("{x:?}")
    }
}

/// One CSV column, typed by its first non-empty cell (see [`CaseTable::from_csv`]).
fn csv_column(name: &str, col: &[(String, u64)]) -> Result<TableValues, CampaignError> {
    let first = col.iter().map(|c| c.0.as_str()).find(|x| !x.is_empty());
    let is_flag = |x: &str| x == "true" || x == "false";
    let wrong = |row: usize, what: &str| {
        let (x, line) = &col[row];
        CampaignError::input(name, format!(
            "case table row {row} (line {line}), column {name}: {:?} is not {what} (the column's first value is)",
            cut(x)
        ))
    };
    if first.is_some_and(|x| x.parse::<f64>().is_ok()) {
        let mut v = Vec::with_capacity(col.len());
        for (row, (x, _)) in col.iter().enumerate() {
            v.push(match x.as_str() {
                "" => None,
                x => Some(x.parse::<f64>().map_err(|_| wrong(row, "a number"))?),
            });
        }
        return Ok(TableValues::Number(v));
    }
    if first.is_some_and(is_flag) {
        let mut v = Vec::with_capacity(col.len());
        for (row, (x, _)) in col.iter().enumerate() {
            v.push(match x.as_str() {
                "" => None,
                x if is_flag(x) => Some(x == "true"),
                _ => return Err(wrong(row, "true or false")),
            });
        }
        return Ok(TableValues::Flag(v));
    }
    Ok(TableValues::Text(
        col.iter()
            .map(|(x, _)| (!x.is_empty()).then(|| x.clone()))
            .collect(),
    ))
}

/// A value as a message shows it: at most 40 characters.
fn cut(x: &str) -> String {
    match x.char_indices().nth(40) {
        Some((i, _)) => format!("{}...", &x[..i]),
        None => x.to_string(),
    }
}

/// The base scenario as a table (rows are set on a copy of it).
pub fn base_table(s: &Scenario) -> Result<toml::Table, CampaignError> {
    s.to_toml()
        .parse::<toml::Table>()
        .map_err(|e| CampaignError::input("scenario", format!("scenario: {e}")))
}

pub(crate) struct TableSource {
    table: CaseTable,
    base: toml::Table,
    /// Each row's run settings: an index into `configs` (None: the scenario's own).
    row_config: Vec<Option<u32>>,
    configs: Vec<Arc<RunConfig>>,
    /// The scenario's open-loop bank program, shared by every row that keeps it (a long
    /// schedule is held once, not once per case).
    base_bank: crate::engine::BankProgram,
}

impl TableSource {
    /// The cases of `table` over the scenario `base` (rows checked, run settings grouped).
    pub(crate) fn new(base: &Scenario, table: CaseTable) -> Result<TableSource, CampaignError> {
        let bt = base_table(base)?;
        let (row_config, configs) = row_configs(base, &table, &bt)?;
        Ok(TableSource {
            table,
            base: bt,
            row_config,
            configs,
            base_bank: crate::setup::bank_program(base),
        })
    }
}

impl CaseSource for TableSource {
    fn total(&self) -> u64 {
        self.table.rows as u64
    }
    fn build(
        &self,
        cfg: &Arc<RunConfig>,
        ids: &[u64],
        record: &dyn Fn(u64) -> bool,
    ) -> Result<PartCases, CampaignError> {
        // Groups in order of first appearance: the scenario's settings, then the rows' own.
        let mut groups: Vec<(Option<u32>, CaseGroup)> = vec![];
        for (pos, &id) in ids.iter().enumerate() {
            let s = self.table.scenario(&self.base, id as usize)?;
            let key = self.row_config[id as usize];
            let g = match groups.iter().position(|(k, _)| *k == key) {
                Some(g) => g,
                None => {
                    let c = key.map_or_else(|| cfg.clone(), |k| self.configs[k as usize].clone());
                    groups.push((
                        key,
                        CaseGroup {
                            cfg: c,
                            positions: vec![],
                            cases: vec![],
                        },
                    ));
                    groups.len() - 1
                }
            };
            let group = &mut groups[g].1;
            let mut case = case_from_scenario(&s, &group.cfg, record(id));
            if case.bank == self.base_bank {
                case.bank = self.base_bank.clone();
            }
            group.cases.push(case);
            group.positions.push(pos);
        }
        Ok(PartCases {
            groups: groups.into_iter().map(|(_, g)| g).collect(),
            columns: self.table.columns_of(ids),
        })
    }
}

#[derive(Debug, Clone)]
pub struct TableOptions {
    pub file: PathBuf,
    pub out: PathBuf,
    pub shard: Shard,
    pub resume: bool,
    pub overwrite: bool,
    pub batch_cases: usize,
    pub histories: HistorySelection,
    pub progress: ProgressMode,
    pub command_line: String,
}

/// The settings a row may change and that then fly it in a batch of its own: the guidance
/// (mode, law constants, bank program), the bank actuator, the limits and the integration.
fn run_settings_key(s: &Scenario) -> String {
    let t = |x: &dyn erased::ToToml| x.toml();
    format!(
        "{}|{} {}|{}|{}",
        t(&s.guidance),
        s.vehicle.max_bank_rate_deg_s,
        s.vehicle.max_bank_accel_deg_s2,
        t(&s.constraints),
        t(&s.sim)
    )
}

/// What a row may not change: the planet, the atmosphere model (its density factor is per
/// case), the heating model and the target, which define the mission the statistics are
/// about (apoapsis errors are measured against the scenario's target).
fn check_row_mission(base: &Scenario, s: &Scenario, r: usize) -> Result<(), CampaignError> {
    let same = |a: String, b: String, what: &str| {
        if a == b {
            Ok(())
        } else {
            Err(CampaignError::input("cases", format!(
                "case table row {r}: {what} differs from the scenario's; the rows of one run share the planet, atmosphere model, heating model and target (split the table by it)"
            )))
        }
    };
    let t = |x: &dyn erased::ToToml| x.toml();
    same(t(&s.planet), t(&base.planet), "[planet]")?;
    let mut atm = s.atmosphere.clone();
    atm.density_scale = base.atmosphere.density_scale;
    atm.wind_scale = base.atmosphere.wind_scale;
    same(
        t(&atm),
        t(&base.atmosphere),
        "[atmosphere] (but density_scale, wind_scale)",
    )?;
    same(t(&s.heating), t(&base.heating), "[heating]")?;
    same(t(&s.target), t(&base.target), "[target]")?;
    Ok(())
}

/// Per row an index into the configurations (None: the scenario's), and the configurations.
type RowConfigs = (Vec<Option<u32>>, Vec<Arc<RunConfig>>);

/// Check every row before flying any (an error names the row and the key) and give each row
/// whose run settings differ from the scenario's the configuration it flies with.
fn row_configs(
    base: &Scenario,
    table: &CaseTable,
    bt: &toml::Table,
) -> Result<RowConfigs, CampaignError> {
    let base_key = run_settings_key(base);
    let mut keys: std::collections::HashMap<String, u32> = Default::default();
    let mut configs = vec![];
    let mut rows = Vec::with_capacity(table.rows);
    for r in 0..table.rows {
        let s = table.scenario(bt, r)?;
        check_row_mission(base, &s, r)?;
        let key = run_settings_key(&s);
        if key == base_key {
            rows.push(None);
            continue;
        }
        let k = match keys.get(&key) {
            Some(&k) => k,
            None => {
                let cfg = crate::setup::run_config(&s).map_err(|e| CampaignError::row(r, e))?;
                configs.push(Arc::new(cfg));
                keys.insert(key, configs.len() as u32 - 1);
                configs.len() as u32 - 1
            }
        };
        rows.push(Some(k));
    }
    Ok((rows, configs))
}

mod erased {
    pub trait ToToml {
        fn toml(&self) -> String;
    }
    impl<T: serde::Serialize> ToToml for T {
        fn toml(&self) -> String {
            toml::to_string(self).unwrap_or_default()
        }
    }
}

pub fn run_table(base: &Scenario, o: &TableOptions) -> Result<CampaignReport, CampaignError> {
    let table = CaseTable::read(&o.file)?;
    let rows = table.rows;
    let src = TableSource::new(base, table)?;
    let identity = Identity {
        kind: "run".into(),
        seed: 0,
        cases: rows as u64,
        shard_index: o.shard.index,
        shard_count: o.shard.count,
        batch_cases: o.batch_cases as u64,
        scenario_sha256: scenario_sha256(base),
        input_sha256: sha256_file(&o.file)?,
        histories: o.histories.label(),
        aerocap_version: env!("CARGO_PKG_VERSION").into(),
        build_commit: BUILD_COMMIT.into(),
        input_files: super::run::input_files(base)?,
    };
    let mut md = standard_metadata(&base.to_toml(), base.entry.frame.name(), &o.command_line);
    md.push(("aerocap.case_table".into(), o.file.display().to_string()));
    md.push((
        "aerocap.case_table_sha256".into(),
        identity.input_sha256.clone(),
    ));
    md.push(("aerocap.cases".into(), rows.to_string()));
    md.push((
        "aerocap.shard".into(),
        format!("{}/{}", o.shard.index, o.shard.count),
    ));
    let opts = CampaignOptions {
        out: o.out.clone(),
        resume: o.resume,
        overwrite: o.overwrite,
        batch_cases: o.batch_cases.max(1) as u64,
        histories: o.histories,
        progress: o.progress,
        command_line: o.command_line.clone(),
        stop_after_parts: None,
        label: "run".into(),
    };
    run_campaign(base, &src, identity, md, &opts)
}
