//! The campaign driver shared by `montecarlo` and `run --cases`: cases from a
//! [`CaseSource`] in part files of `batch_cases`, each part the unit of resume, then one
//! published dataset. The directory is locked for the whole run; its manifest fixes the
//! campaign's identity before any result; a part is reused only if its sidecar proves it is
//! this campaign's and intact; ids are generated lazily, so memory is set by the batch size.

use super::error::CampaignError;
use super::publish::Publisher;
use super::stats::McStats;
use crate::engine::{run_batch_observed, CaseOutput, CaseSpec, RunConfig};
use crate::output::{trajectory_columns, write_parquet_atomic, Column, Progress, ProgressMode};
use crate::scenario::Scenario;
use crate::store::{
    histories_path, part_path, remove_stale_temporaries, sha256_file, verify_part, write_sidecar,
    DirLock, Identity, Manifest, PartCheck, PartSidecar, StoreError, MANIFEST_FILE,
};
use arrow::record_batch::RecordBatch;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

/// Where a campaign's cases come from: case ids 0..total; a shard K/M flies the ids
/// congruent to K mod M (strided, so every shard sees the same mix of the id range).
pub trait CaseSource: Sync + Send {
    /// Cases of the whole campaign.
    fn total(&self) -> u64;
    /// The cases of `ids`, grouped by the run settings they fly with (`cfg`, the scenario's,
    /// unless a case sets its own), and their input columns (the first is `case_id`).
    fn build(
        &self,
        cfg: &Arc<RunConfig>,
        ids: &[u64],
        record: &dyn Fn(u64) -> bool,
    ) -> Result<PartCases, CampaignError>;
}

/// Cases that fly with one run configuration, and where they sit in the part.
pub struct CaseGroup {
    pub cfg: Arc<RunConfig>,
    pub positions: Vec<usize>,
    pub cases: Vec<CaseSpec>,
}

/// One part's cases and input columns.
pub struct PartCases {
    pub groups: Vec<CaseGroup>,
    pub columns: Vec<Column>,
}

impl PartCases {
    /// Every case with the same settings.
    pub fn single(cfg: &Arc<RunConfig>, cases: Vec<CaseSpec>, columns: Vec<Column>) -> Self {
        PartCases {
            groups: vec![CaseGroup {
                cfg: cfg.clone(),
                positions: (0..cases.len()).collect(),
                cases,
            }],
            columns,
        }
    }
}

/// Most recorded cases (with their time histories, about 1 MB a case at the 0.5 s step)
/// a part holds in memory: the part flies in windows of consecutive cases with at most this
/// many recorded, each window's histories written before the next flies.
pub const HISTORY_WINDOW_CASES: usize = 128;

/// What receives each window of a part: its first position and its outputs.
type WindowSink<'a> = dyn FnMut(usize, &mut [CaseOutput]) -> Result<(), CampaignError> + 'a;
/// A group's cases still to fly, with their positions in the part.
type PendingCases = std::collections::VecDeque<(usize, CaseSpec)>;

impl PartCases {
    /// Fly the part in windows (see [`HISTORY_WINDOW_CASES`]; one window without recorded
    /// cases); `on_window(first, outputs)` receives each window's outputs in part order with
    /// their trajectories; the outputs returned have none. A case's result does not depend on
    /// its batch (lanes are independent), so windows and groups leave every bit as it was.
    pub(crate) fn fly_windows(
        self,
        recorded: &[bool],
        done: &std::sync::atomic::AtomicU64,
        on_window: &mut WindowSink,
    ) -> Result<Vec<CaseOutput>, CampaignError> {
        let n = recorded.len();
        let mut groups: Vec<(Arc<RunConfig>, PendingCases)> = self
            .groups
            .into_iter()
            .map(|g| (g.cfg, g.positions.into_iter().zip(g.cases).collect()))
            .collect();
        let mut outs = Vec::with_capacity(n);
        let mut first = 0;
        while first < n {
            let mut end = first;
            let mut kept = 0;
            while end < n && (kept < HISTORY_WINDOW_CASES || !recorded[end]) {
                kept += usize::from(recorded[end]);
                end += 1;
            }
            let mut window: Vec<Option<CaseOutput>> = (first..end).map(|_| None).collect();
            for (cfg, cases) in &mut groups {
                let mut pos = vec![];
                let mut specs = vec![];
                while cases.front().is_some_and(|(p, _)| *p < end) {
                    let (p, c) = cases.pop_front().expect("checked");
                    pos.push(p);
                    specs.push(c);
                }
                if specs.is_empty() {
                    continue;
                }
                let (o, _) = run_batch_observed(cfg, &specs, Some(done));
                for (p, out) in pos.into_iter().zip(o) {
                    window[p - first] = Some(out);
                }
            }
            let mut window = window
                .into_iter()
                .enumerate()
                .map(|(i, o)| {
                    o.ok_or_else(|| {
                        CampaignError::Data(format!(
                            "case {} of the part was in no group",
                            first + i
                        ))
                    })
                })
                .collect::<Result<Vec<_>, _>>()?;
            on_window(first, &mut window)?;
            outs.extend(window.into_iter().map(|mut o| {
                o.trajectory = None;
                o
            }));
            first = end;
        }
        Ok(outs)
    }
}

/// Which cases keep time histories.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HistorySelection {
    None,
    /// Case ids 0..N.
    First(u64),
    /// Case ids divisible by K.
    Every(u64),
}

impl HistorySelection {
    pub fn parse(s: &str) -> Result<HistorySelection, CampaignError> {
        let bad = || {
            CampaignError::input(
                "histories",
                format!("--histories = {s}: expected first:N or every:K with N, K >= 1"),
            )
        };
        let (kind, n) = s.split_once(':').ok_or_else(bad)?;
        let n: u64 = n.parse().map_err(|_| bad())?;
        match kind {
            "first" if n >= 1 => Ok(HistorySelection::First(n)),
            "every" if n >= 1 => Ok(HistorySelection::Every(n)),
            _ => Err(bad()),
        }
    }
    pub fn wants(self, id: u64) -> bool {
        match self {
            HistorySelection::None => false,
            HistorySelection::First(n) => id < n,
            HistorySelection::Every(k) => id.is_multiple_of(k),
        }
    }
    pub fn label(self) -> String {
        match self {
            HistorySelection::None => "none".into(),
            HistorySelection::First(n) => format!("first:{n}"),
            HistorySelection::Every(k) => format!("every:{k}"),
        }
    }
}

/// `--shard K/M`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub index: u64,
    pub count: u64,
}

impl Shard {
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    pub fn parse(s: &str) -> Result<Shard, CampaignError> {
        let bad = |why: &str| CampaignError::input("shard", format!("--shard = {s}: {why}"));
        let (k, m) = s
            .split_once('/')
            .ok_or_else(|| bad("expected K/M, e.g. 0/4"))?;
        let k: u64 = k.trim().parse().map_err(|_| bad("K must be an integer"))?;
        let m: u64 = m.trim().parse().map_err(|_| bad("M must be an integer"))?;
        if m == 0 || k >= m {
            return Err(bad("allowed 0 <= K < M"));
        }
        Ok(Shard { index: k, count: m })
    }

    /// Cases of a `total`-case campaign in this shard.
    pub fn len(&self, total: u64) -> u64 {
        if total > self.index {
            (total - self.index).div_ceil(self.count)
        } else {
            0
        }
    }

    /// The case id of shard-local index `j`.
    pub fn id(&self, j: u64) -> u64 {
        self.index + j * self.count
    }
}

#[derive(Debug, Clone)]
pub struct CampaignOptions {
    pub out: PathBuf,
    pub resume: bool,
    /// Replace aerocap's own files of an earlier campaign in `out` (nothing else).
    pub overwrite: bool,
    pub batch_cases: u64,
    pub histories: HistorySelection,
    pub progress: ProgressMode,
    pub command_line: String,
    /// Test hook: stop (as if killed) after this many new parts, before publishing.
    pub stop_after_parts: Option<usize>,
    /// Progress label.
    pub label: String,
}

#[derive(Debug, Clone, Serialize)]
pub struct CampaignReport {
    pub dir: PathBuf,
    pub stats: Option<McStats>,
    pub cases_in_shard: u64,
    pub cases_run: u64,
    pub cases_resumed: u64,
    /// Parts found but not usable, with the reason; they were recomputed.
    pub parts_recomputed: Vec<String>,
    /// Stale temporary files of an interrupted earlier run, removed.
    pub temporaries_removed: usize,
    pub wall_s: f64,
    pub cases_per_s: f64,
    pub complete: bool,
    /// The directory already held this campaign, finished and intact.
    pub already_complete: bool,
}

impl CampaignReport {
    /// A report of a campaign of `n` cases in `dir` that has flown nothing yet.
    fn started(dir: &Path, n: u64, temporaries_removed: usize) -> CampaignReport {
        CampaignReport {
            dir: dir.to_path_buf(),
            stats: None,
            cases_in_shard: n,
            cases_run: 0,
            cases_resumed: 0,
            parts_recomputed: vec![],
            temporaries_removed,
            wall_s: 0.0,
            cases_per_s: 0.0,
            complete: false,
            already_complete: false,
        }
    }
}

/// aerocap's published files in a campaign directory (besides parts/).
pub const OUTPUT_FILES: [&str; 3] = ["cases.parquet", "summary.json", "histories.parquet"];
const PLOT_STEMS: [&str; 3] = ["dv_cdf", "apoapsis_hist", "fpa_vs_apoapsis"];

/// Remove aerocap's own files of an earlier campaign (manifest, outputs, plots, parts).
pub(super) fn remove_own_files(dir: &Path) {
    // The parts of the campaign this directory's manifest names (none without one).
    if let Ok(Some(m)) = Manifest::read(dir) {
        remove_parts(&dir.join("parts"), &m.identity.campaign_id());
    }
    let mut names: Vec<String> = OUTPUT_FILES.iter().map(|s| s.to_string()).collect();
    names.push(MANIFEST_FILE.into());
    names.push(super::report::REPORT_FILE.into());
    for stem in PLOT_STEMS {
        names.push(format!("{stem}.svg"));
        names.push(format!("{stem}.png"));
    }
    for n in names {
        let _ = std::fs::remove_file(dir.join(n));
    }
}

/// Remove the parts of campaign `campaign`: each part, its histories and its sidecar where
/// the sidecar says this campaign wrote them (a file that only looks like a part is left);
/// the folder only if then empty.
fn remove_parts(parts: &Path, campaign: &str) {
    let Ok(entries) = std::fs::read_dir(parts) else {
        return;
    };
    for e in entries.flatten() {
        let n = e.file_name().to_string_lossy().to_string();
        let Some(k) = n
            .strip_prefix("part-")
            .and_then(|r| r.strip_suffix(".json"))
            .filter(|d| d.len() == 6)
            .and_then(|d| d.parse::<u64>().ok())
        else {
            continue;
        };
        let side = std::fs::read_to_string(e.path())
            .ok()
            .and_then(|t| serde_json::from_str::<crate::store::PartSidecar>(&t).ok());
        if side.is_some_and(|s| s.campaign == campaign && s.part == k) {
            let _ = std::fs::remove_file(part_path(parts, k));
            let _ = std::fs::remove_file(histories_path(parts, k));
            let _ = std::fs::remove_file(e.path());
        }
    }
    let _ = std::fs::remove_dir(parts); // fails (and keeps it) when the user left files there
}

/// Fly part `k` and write it: its histories streamed window by window (at most
/// [`HISTORY_WINDOW_CASES`] recorded cases in memory), then the part file. Returns the
/// histories' SHA-256 when the part has any.
fn fly_part(
    mut part: PartCases,
    ids: &[u64],
    recorded: &[bool],
    parts_dir: &Path,
    k: u64,
    part_md: &[(String, String)],
    done: &std::sync::atomic::AtomicU64,
) -> Result<Option<String>, CampaignError> {
    let mut cols = std::mem::take(&mut part.columns);
    let hp = histories_path(parts_dir, k);
    let mut hist = Publisher::new(&hp, part_md.to_vec(), 0, Box::new(|j| j), (0.0, 0.0), true);
    let outs = part.fly_windows(recorded, done, &mut |first, window| {
        if let Some(h) = history_columns(&ids[first..first + window.len()], window) {
            hist.push(&crate::output::columns_to_batch(h)?)?;
        }
        Ok(())
    })?;
    hist.finish(None)?;
    let sums: Vec<_> = outs.iter().map(|x| &x.summary).collect();
    cols.extend(crate::schema::summary_columns(&sums));
    write_parquet_atomic(&part_path(parts_dir, k), cols, part_md)?;
    Ok(if hp.exists() {
        Some(sha256_file(&hp)?)
    } else {
        None
    })
}

/// The Arrow schema of a Parquet file.
fn parquet_schema(path: &Path) -> Result<arrow::datatypes::SchemaRef, CampaignError> {
    let f = std::fs::File::open(path).map_err(|e| CampaignError::io(path, e))?;
    ParquetRecordBatchReaderBuilder::try_new(f)
        // The fields only: the file's key-value metadata is the publisher's to write.
        .map(|b| std::sync::Arc::new(arrow::datatypes::Schema::new(b.schema().fields().clone())))
        .map_err(|e| CampaignError::io(path, e))
}

/// Rows per batch read back from a part (one published row group per batch).
const READ_BATCH_ROWS: usize = 1 << 16;

/// The batches of a Parquet file, read as they are consumed.
fn batch_reader(
    path: &Path,
) -> Result<parquet::arrow::arrow_reader::ParquetRecordBatchReader, CampaignError> {
    let f = std::fs::File::open(path).map_err(|e| CampaignError::io(path, e))?;
    ParquetRecordBatchReaderBuilder::try_new(f)
        .and_then(|b| b.with_batch_size(READ_BATCH_ROWS).build())
        .map_err(|e| CampaignError::io(path, e))
}

fn read_batches(path: &Path) -> Result<Vec<RecordBatch>, CampaignError> {
    batch_reader(path)?
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| CampaignError::io(path, e))
}

fn history_columns(ids: &[u64], outs: &[CaseOutput]) -> Option<Vec<Column>> {
    let mut all: Option<Vec<Column>> = None;
    let mut case_col: Vec<u64> = vec![];
    for (id, o) in ids.iter().zip(outs) {
        let Some(tr) = &o.trajectory else { continue };
        case_col.extend(std::iter::repeat_n(*id, tr.rows.len()));
        let cols = trajectory_columns(tr);
        all = Some(match all {
            None => cols,
            Some(prev) => prev
                .into_iter()
                .zip(cols)
                .map(|(a, b)| a.append(b))
                .collect(),
        });
    }
    all.map(|mut c| {
        c.insert(0, Column::U64(crate::schema::CASE_ID, case_col));
        c
    })
}

/// Open the directory for this campaign: lock, stale temporaries, manifest.
fn open_dir(
    s: &Scenario,
    identity: &Identity,
    o: &CampaignOptions,
) -> Result<(DirLock, Manifest, usize), CampaignError> {
    let lock = DirLock::acquire(&o.out, &o.command_line)?;
    let temps = remove_stale_temporaries(&o.out) + remove_stale_temporaries(&o.out.join("parts"));
    if o.overwrite {
        remove_own_files(&o.out);
    }
    let dir = o.out.display().to_string();
    match Manifest::read(&o.out)? {
        Some(m) if !o.resume => Err(StoreError::Exists {
            path: dir,
            what: format!(
                "{} of {} cases, seed {}, shard {}/{}",
                m.identity.kind,
                m.identity.cases,
                m.identity.seed,
                m.identity.shard_index,
                m.identity.shard_count
            ),
        }
        .into()),
        Some(m) => match m.identity.first_difference(identity) {
            Some(diff) => Err(diff.into()),
            None => Ok((lock, m, temps)),
        },
        None => {
            if OUTPUT_FILES.iter().any(|f| o.out.join(f).exists()) {
                return Err(StoreError::Exists {
                    path: dir,
                    what: "datasets without a manifest (an older aerocap or another tool)".into(),
                }
                .into());
            }
            let m = Manifest::new(identity.clone(), &o.command_line, &s.to_toml());
            m.write(&o.out)?;
            Ok((lock, m, temps))
        }
    }
}

/// A finished campaign's published files are still the ones it wrote.
pub(super) fn verify_outputs(dir: &Path, m: &Manifest) -> Result<(), CampaignError> {
    for (name, hash) in &m.outputs {
        let p = dir.join(name);
        if !p.exists() {
            return Err(StoreError::Corrupt {
                path: p.display().to_string(),
                message: "missing: the finished campaign wrote it (manifest.json lists it); rerun with --overwrite to fly the campaign again".into(),
            }
            .into());
        }
        if &sha256_file(&p)? != hash {
            return Err(StoreError::Corrupt {
                path: p.display().to_string(),
                message: "changed since the campaign finished (its SHA-256 differs from the manifest's); rerun with --overwrite".into(),
            }
            .into());
        }
    }
    Ok(())
}

pub fn run_campaign(
    s: &Scenario,
    source: &dyn CaseSource,
    identity: Identity,
    metadata: Vec<(String, String)>,
    o: &CampaignOptions,
) -> Result<CampaignReport, CampaignError> {
    let start = Instant::now();
    let shard = Shard {
        index: identity.shard_index,
        count: identity.shard_count,
    };
    // A shard can hold no case (`--cases 2 --shard 2/3`): a valid campaign of one empty
    // part, whose datasets have the schema and no rows, so that every shard merges.
    let n = shard.len(source.total());
    let cfg = Arc::new(crate::setup::run_config(s)?);
    let (lock, mut manifest, temps) = open_dir(s, &identity, o)?;
    let mut report = CampaignReport::started(&o.out, n, temps);
    if manifest.complete {
        verify_outputs(&o.out, &manifest)?;
        report.complete = true;
        report.already_complete = true;
        report.cases_resumed = n;
        return Ok(finish_report(report, start));
    }
    let campaign = identity.campaign_id();
    let mut md = metadata;
    md.push(("aerocap.campaign".into(), campaign.clone()));
    let parts_dir = o.out.join("parts");
    std::fs::create_dir_all(&parts_dir).map_err(|e| CampaignError::io(&parts_dir, e))?;
    let batch = o.batch_cases.max(1);
    let n_parts = n.div_ceil(batch).max(1);
    let progress = Progress::start(o.progress, &o.label, n, 0);
    let mut new_parts = 0usize;
    for k in 0..n_parts {
        let (a, b) = (k * batch, ((k + 1) * batch).min(n));
        let expect = PartSidecar {
            campaign: campaign.clone(),
            part: k,
            case_first: shard.id(a),
            case_last: shard.id(b.max(a + 1) - 1),
            cases: b - a,
            sha256: String::new(),
            histories_sha256: None,
        };
        match verify_part(&parts_dir, &expect) {
            PartCheck::Done => {
                report.cases_resumed += b - a;
                progress
                    .counter()
                    .fetch_add(b - a, std::sync::atomic::Ordering::Relaxed);
                continue;
            }
            PartCheck::Missing => {}
            PartCheck::Bad(reason) => report.parts_recomputed.push(format!("part {k}: {reason}")),
        }
        if o.stop_after_parts.is_some_and(|m| new_parts >= m) {
            progress.finish();
            return Ok(finish_report(report, start));
        }
        let ids: Vec<u64> = (a..b).map(|j| shard.id(j)).collect();
        let part = NewPart {
            parts_dir: &parts_dir,
            md: &md,
            side: expect,
        };
        part.fly(source, &cfg, o, &ids, progress.counter())?;
        report.cases_run += b - a;
        new_parts += 1;
    }
    progress.finish();
    let stats = publish(s, shard, n, &o.out, &parts_dir, n_parts, &md)?;
    write_summary(&o.out, &stats)?;
    seal(&o.out, &mut manifest)?;
    remove_parts(&parts_dir, &campaign);
    drop(lock);
    report.stats = Some(stats);
    report.complete = true;
    Ok(finish_report(report, start))
}

/// A part that is not on disk yet: where it goes, the campaign's metadata and the sidecar it
/// will carry.
struct NewPart<'a> {
    parts_dir: &'a Path,
    md: &'a [(String, String)],
    side: PartSidecar,
}

impl NewPart<'_> {
    /// Build the cases `ids`, fly them to the part's Parquet file, hash it and write the
    /// sidecar last: a part without one was interrupted and is recomputed.
    fn fly(
        mut self,
        source: &dyn CaseSource,
        cfg: &Arc<RunConfig>,
        o: &CampaignOptions,
        ids: &[u64],
        done: &std::sync::atomic::AtomicU64,
    ) -> Result<(), CampaignError> {
        let k = self.side.part;
        let mut part_md = self.md.to_vec();
        part_md.push(("aerocap.part".into(), k.to_string()));
        let part = source.build(cfg, ids, &|id| o.histories.wants(id))?;
        let recorded: Vec<bool> = ids.iter().map(|&id| o.histories.wants(id)).collect();
        self.side.histories_sha256 =
            fly_part(part, ids, &recorded, self.parts_dir, k, &part_md, done)?;
        self.side.sha256 = sha256_file(&part_path(self.parts_dir, k))?;
        Ok(write_sidecar(self.parts_dir, &self.side)?)
    }
}

/// Record the published outputs' hashes in the manifest and mark the campaign complete.
fn seal(dir: &Path, manifest: &mut Manifest) -> Result<(), CampaignError> {
    for f in OUTPUT_FILES {
        let p = dir.join(f);
        if p.exists() {
            manifest.outputs.insert(f.to_string(), sha256_file(&p)?);
        }
    }
    manifest.complete = true;
    manifest.write(dir)?;
    Ok(())
}

fn finish_report(mut r: CampaignReport, start: Instant) -> CampaignReport {
    r.wall_s = start.elapsed().as_secs_f64();
    r.cases_per_s = r.cases_run as f64 / r.wall_s.max(1e-9);
    r
}

/// Parts, in order, into `cases.parquet` (ids checked, statistics, plots) and
/// `histories.parquet`.
fn publish(
    s: &Scenario,
    shard: Shard,
    n: u64,
    dir: &Path,
    parts_dir: &Path,
    n_parts: u64,
    md: &[(String, String)],
) -> Result<McStats, CampaignError> {
    let exp: Box<dyn Fn(u64) -> u64 + Send> = Box::new(move |j| shard.id(j));
    let target = (
        s.target.apoapsis_altitude_km,
        s.target.apoapsis_tolerance_km,
    );
    let mut cases = Publisher::new(
        &dir.join("cases.parquet"),
        md.to_vec(),
        n,
        exp,
        target,
        false,
    )
    .with_caption(super::publish::plot_caption(s));
    let mut hist = Publisher::new(
        &dir.join("histories.parquet"),
        md.to_vec(),
        0,
        Box::new(|j| j),
        target,
        true,
    );
    for k in 0..n_parts {
        for b in read_batches(&part_path(parts_dir, k))? {
            cases.push(&b)?;
        }
        if n == 0 {
            // The empty part: no batch to read, its schema still names the columns.
            cases.push(&RecordBatch::new_empty(parquet_schema(&part_path(
                parts_dir, k,
            ))?))?;
        }
        let hp = histories_path(parts_dir, k);
        if hp.exists() {
            // Streamed: a part's histories can be far larger than its cases.
            for b in batch_reader(&hp)? {
                hist.push(&b.map_err(|e| CampaignError::io(&hp, e))?)?;
            }
        }
    }
    hist.finish(None)?;
    Ok(cases
        .finish(Some(dir))?
        .expect("a cases dataset has statistics"))
}

/// A finished campaign's statistics, from its `summary.json`.
pub(super) fn read_summary(dir: &Path) -> Result<McStats, CampaignError> {
    let p = dir.join("summary.json");
    let text = std::fs::read_to_string(&p).map_err(|e| CampaignError::io(&p, e))?;
    serde_json::from_str(&text).map_err(|e| CampaignError::io(&p, e))
}

pub fn write_summary(dir: &Path, stats: &McStats) -> Result<(), CampaignError> {
    let path = dir.join("summary.json");
    let text = serde_json::to_string_pretty(stats).map_err(|e| CampaignError::io(&path, e))?;
    crate::output::write_text_atomic(&path, &(text + "\n"))?;
    Ok(())
}
