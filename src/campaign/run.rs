//! The `montecarlo` job: dispersed cases drawn per (seed, case id), run as a campaign
//! (parts, resume, lock, manifest) and published as `cases.parquet` + `summary.json`.

use super::draw::{draw_case_flying, Drawn};
use super::error::CampaignError;
use super::runner::{run_campaign, CampaignOptions, CampaignReport, CaseSource, PartCases};
pub use super::runner::{HistorySelection, Shard};
use crate::engine::RunConfig;
use crate::output::{standard_metadata, Column, ProgressMode, BUILD_COMMIT};
use crate::scenario::Scenario;
use crate::store::{scenario_sha256, sha256_file, sha256_hex, Identity, InputFile};
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::Arc;

#[derive(Debug, Clone)]
pub struct McOptions {
    pub cases: u64,
    pub seed: u64,
    pub shard: Shard,
    pub resume: bool,
    /// Replace aerocap's files of an earlier campaign in `out` (nothing else is touched).
    pub overwrite: bool,
    pub out: PathBuf,
    pub histories: HistorySelection,
    /// Cases per part file / row group (memory is bounded by this, not by `cases`).
    pub batch_cases: usize,
    pub progress: ProgressMode,
    pub command_line: String,
    /// Test hook: stop (as if killed) after this many new parts, before the merge.
    pub stop_after_parts: Option<usize>,
    /// What progress lines start with ("montecarlo"; compare names the law).
    pub label: String,
}

impl McOptions {
    /// Defaults for a quiet, whole-campaign run into `out`.
    pub fn new(out: PathBuf, cases: u64, seed: u64) -> McOptions {
        McOptions {
            cases,
            seed,
            shard: Shard::WHOLE,
            resume: false,
            overwrite: false,
            out,
            histories: HistorySelection::None,
            batch_cases: 16384,
            progress: ProgressMode::Quiet,
            command_line: String::new(),
            stop_after_parts: None,
            label: "montecarlo".into(),
        }
    }
}

/// The drawn cases of a seed.
pub(crate) struct Draws {
    pub(crate) s: Scenario,
    pub(crate) seed: u64,
    pub(crate) cases: u64,
}

fn drawn_columns(ids: &[u64], drawn: &[Drawn]) -> Vec<Column> {
    let cases: Vec<super::columns::CaseRef> =
        ids.iter().copied().zip(drawn.iter().copied()).collect();
    crate::schema::columns(super::columns::DRAWS, &cases)
}

impl CaseSource for Draws {
    fn total(&self) -> u64 {
        self.cases
    }
    fn build(
        &self,
        cfg: &Arc<RunConfig>,
        ids: &[u64],
        record: &dyn Fn(u64) -> bool,
    ) -> Result<PartCases, CampaignError> {
        // The dispersions leave the bank program alone: one copy of it serves the part (a
        // 20,000-point schedule was 320 KB a case).
        let bank = crate::setup::bank_program(&self.s);
        let sampler = super::draw::sampler_of(&self.s, self.seed, self.cases);
        let (specs, drawn): (Vec<_>, Vec<_>) = ids
            .iter()
            .map(|&id| draw_case_flying(&self.s, bank.clone(), cfg, &sampler, id, record(id)))
            .unzip();
        Ok(PartCases::single(cfg, specs, drawn_columns(ids, &drawn)))
    }
}

/// The metadata of every file of a Monte Carlo campaign.
pub fn campaign_metadata(s: &Scenario, o: &McOptions) -> Vec<(String, String)> {
    let mut md = standard_metadata(&s.to_toml(), s.entry.frame.name(), &o.command_line);
    md.push(("aerocap.seed".into(), o.seed.to_string()));
    md.push(("aerocap.cases".into(), o.cases.to_string()));
    md.push((
        "aerocap.shard".into(),
        format!("{}/{}", o.shard.index, o.shard.count),
    ));
    md
}

/// The identity recorded in a Monte Carlo directory's manifest.
/// Every file `s` reads, by content (the campaign identity's `input_files`): the density
/// and wind tables (a `builtin:` table by the hash of its embedded text).
pub fn input_files(s: &Scenario) -> Result<BTreeMap<String, InputFile>, CampaignError> {
    let mut files = BTreeMap::new();
    for (key, path) in [
        ("atmosphere.table_file", &s.atmosphere.table_file),
        ("atmosphere.wind_table_file", &s.atmosphere.wind_table_file),
    ] {
        if path.is_empty() {
            continue;
        }
        let sha256 = match crate::setup::catalog::builtin_table(path) {
            Some(text) => sha256_hex(text.as_bytes()),
            None => sha256_file(std::path::Path::new(path))?,
        };
        files.insert(
            key.to_string(),
            InputFile {
                path: path.clone(),
                sha256,
            },
        );
    }
    Ok(files)
}

pub fn identity(s: &Scenario, o: &McOptions) -> Result<Identity, CampaignError> {
    Ok(Identity {
        kind: "montecarlo".into(),
        seed: o.seed,
        cases: o.cases,
        shard_index: o.shard.index,
        shard_count: o.shard.count,
        batch_cases: o.batch_cases as u64,
        scenario_sha256: scenario_sha256(s),
        input_sha256: String::new(),
        histories: o.histories.label(),
        aerocap_version: env!("CARGO_PKG_VERSION").into(),
        build_commit: BUILD_COMMIT.into(),
        input_files: input_files(s)?,
    })
}

pub fn run(s: &Scenario, o: &McOptions) -> Result<CampaignReport, CampaignError> {
    if o.cases == 0 {
        return Err(CampaignError::input(
            "cases",
            "--cases = 0: allowed range 1 or more",
        ));
    }
    if o.batch_cases == 0 {
        return Err(CampaignError::input(
            "batch_cases",
            "--batch-cases = 0: allowed range 1 or more",
        ));
    }
    super::sampling::check_cases(s.dispersions.sampling, o.cases, "--cases")?;
    crate::scenario::check_nominal(s)?;
    let src = Draws {
        s: s.clone(),
        seed: o.seed,
        cases: o.cases,
    };
    let opts = CampaignOptions {
        out: o.out.clone(),
        resume: o.resume,
        overwrite: o.overwrite,
        batch_cases: o.batch_cases as u64,
        histories: o.histories,
        progress: o.progress,
        command_line: o.command_line.clone(),
        stop_after_parts: o.stop_after_parts,
        label: o.label.clone(),
    };
    run_campaign(s, &src, identity(s, o)?, campaign_metadata(s, o), &opts)
}
