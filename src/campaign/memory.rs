//! Campaigns held in memory (the Python package): the cases, parts, id checks, schema
//! metadata and statistics of a campaign directory, without files. One part flies per
//! [`MemoryCampaign::step`], so a caller can stop between parts (Ctrl-C in Python); the rows
//! are those of the CLI's `cases.parquet` for the same inputs (a case's result depends only
//! on its own inputs, never on the part it flies in).

use super::error::CampaignError;
use super::publish::Publisher;
use super::run::{campaign_metadata, Draws, McOptions};
use super::runner::{CaseSource, Shard};
use super::stats::McStats;
use super::table::{CaseTable, TableSource};
use crate::engine::RunConfig;
use crate::output::standard_metadata;
use crate::scenario::Scenario;
use arrow::record_batch::RecordBatch;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

pub struct MemoryCampaign {
    source: Box<dyn CaseSource>,
    cfg: Arc<RunConfig>,
    shard: Shard,
    /// Cases in this shard, and per part.
    n: u64,
    batch: u64,
    next_part: u64,
    publisher: Publisher,
    done: AtomicU64,
}

fn check_counts(cases: u64, batch_cases: u64) -> Result<(), CampaignError> {
    if cases == 0 {
        return Err(CampaignError::input(
            "cases",
            "cases = 0: allowed range 1 or more",
        ));
    }
    if batch_cases == 0 {
        return Err(CampaignError::input(
            "batch_cases",
            "batch_cases = 0: allowed range 1 or more",
        ));
    }
    Ok(())
}

impl MemoryCampaign {
    /// A Monte Carlo of `cases` dispersed cases (the rows of `montecarlo --cases --seed
    /// --shard`).
    pub fn montecarlo(
        s: &Scenario,
        cases: u64,
        seed: u64,
        shard: Shard,
        batch_cases: u64,
        command_line: &str,
    ) -> Result<MemoryCampaign, CampaignError> {
        check_counts(cases, batch_cases)?;
        crate::scenario::check_nominal(s)?;
        let mut o = McOptions::new(std::path::PathBuf::new(), cases, seed);
        o.shard = shard;
        o.command_line = command_line.to_string();
        let md = campaign_metadata(s, &o);
        super::sampling::check_cases(s.dispersions.sampling, cases, "cases")?;
        let source = Draws {
            s: s.clone(),
            seed,
            cases,
        };
        Self::start(s, Box::new(source), shard, batch_cases, md)
    }

    /// The cases of a table (the rows of `run --cases FILE`), one case per row.
    pub fn table(
        base: &Scenario,
        batches: &[RecordBatch],
        shard: Shard,
        batch_cases: u64,
        command_line: &str,
    ) -> Result<MemoryCampaign, CampaignError> {
        let table = CaseTable::from_record_batches(batches)?;
        check_counts(table.rows as u64, batch_cases)?;
        let mut md = standard_metadata(&base.to_toml(), base.entry.frame.name(), command_line);
        md.push(("aerocap.cases".into(), table.rows.to_string()));
        md.push((
            "aerocap.shard".into(),
            format!("{}/{}", shard.index, shard.count),
        ));
        let source = TableSource::new(base, table)?;
        Self::start(base, Box::new(source), shard, batch_cases, md)
    }

    fn start(
        s: &Scenario,
        source: Box<dyn CaseSource>,
        shard: Shard,
        batch_cases: u64,
        metadata: Vec<(String, String)>,
    ) -> Result<MemoryCampaign, CampaignError> {
        let n = shard.len(source.total());
        if n == 0 {
            return Err(CampaignError::input(
                "cases",
                "no cases in this shard (cases must exceed the shard index)",
            ));
        }
        let target = (
            s.target.apoapsis_altitude_km,
            s.target.apoapsis_tolerance_km,
        );
        Ok(MemoryCampaign {
            cfg: Arc::new(crate::setup::run_config(s)?),
            publisher: Publisher::in_memory(metadata, n, Box::new(move |j| shard.id(j)), target),
            source,
            shard,
            n,
            batch: batch_cases,
            next_part: 0,
            done: AtomicU64::new(0),
        })
    }

    /// Cases in this shard.
    pub fn cases(&self) -> u64 {
        self.n
    }

    /// Cases flown so far.
    pub fn cases_done(&self) -> u64 {
        self.done.load(Ordering::Relaxed)
    }

    /// Fly the next part; false once every part has flown.
    pub fn step(&mut self) -> Result<bool, CampaignError> {
        let k = self.next_part;
        let (a, b) = (k * self.batch, ((k + 1) * self.batch).min(self.n));
        if a >= b {
            return Ok(false);
        }
        let ids: Vec<u64> = (a..b).map(|j| self.shard.id(j)).collect();
        let mut part = self.source.build(&self.cfg, &ids, &|_| false)?;
        let mut cols = std::mem::take(&mut part.columns);
        let outs = part.fly_windows(&vec![false; ids.len()], &self.done, &mut |_, _| Ok(()))?;
        let sums: Vec<_> = outs.iter().map(|x| &x.summary).collect();
        cols.extend(crate::schema::summary_columns(&sums));
        let batch = crate::output::columns_to_batch(cols)?;
        self.publisher.push(&batch)?;
        self.next_part += 1;
        Ok(b < self.n)
    }

    /// The dataset (one record batch per part) and its statistics (`summary.json`).
    pub fn finish(self) -> Result<(Vec<RecordBatch>, McStats), CampaignError> {
        self.publisher.finish_in_memory()
    }
}
