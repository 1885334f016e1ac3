//! `aerocap merge --out DIR SHARD_DIR...`: shard directories of one campaign (same identity
//! but the shard index, disjoint shards, every index 0..M-1 present, each finished and
//! intact) into the dataset of the one-machine run: `cases.parquet` with the rows of every
//! case id in order, `histories.parquet`, and `summary.json` computed by the same code from
//! the same rows in the same order, hence equal to the one-machine run's.

use super::error::CampaignError;
use super::publish::Publisher;
use super::runner::{
    read_summary, remove_own_files, verify_outputs, write_summary, Shard, OUTPUT_FILES,
};
use super::stats::McStats;
use crate::output::BUILD_COMMIT;
use crate::scenario::LawsFlown;
use crate::setup::parse_flying;
use crate::store::{
    remove_stale_temporaries, sha256_file, DirLock, Identity, Manifest, StoreError,
};
use arrow::compute::interleave_record_batch;
use arrow::record_batch::RecordBatch;
use parquet::arrow::arrow_reader::{ParquetRecordBatchReader, ParquetRecordBatchReaderBuilder};
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Debug, Clone, Serialize)]
pub struct MergeReport {
    pub out: PathBuf,
    pub shards: u64,
    pub cases: u64,
    pub stats: McStats,
    pub wall_s: f64,
    /// `out` held this merge finished already: verified and left alone.
    pub already_complete: bool,
}

fn open(path: &Path) -> Result<ParquetRecordBatchReader, CampaignError> {
    let f = std::fs::File::open(path).map_err(|e| CampaignError::io(path, e))?;
    ParquetRecordBatchReaderBuilder::try_new(f)
        .and_then(|b| b.with_batch_size(1 << 14).build())
        .map_err(|e| CampaignError::io(path, e))
}

/// Check the shard directories and return their manifests in shard order.
fn check_shards(dirs: &[PathBuf]) -> Result<Vec<(PathBuf, Manifest)>, CampaignError> {
    if dirs.is_empty() {
        return Err(CampaignError::input(
            "shards",
            "merge: name the shard directories",
        ));
    }
    let mut found: Vec<(PathBuf, Manifest)> = vec![];
    for d in dirs {
        let m = Manifest::read(d)?.ok_or_else(|| {
            CampaignError::input(
                "shards",
                format!(
                    "{}: no manifest.json (not a campaign directory)",
                    d.display()
                ),
            )
        })?;
        if !m.complete {
            return Err(CampaignError::input(
                "shards",
                format!(
                    "{}: the shard is not finished (resume it first)",
                    d.display()
                ),
            ));
        }
        for (name, hash) in &m.outputs {
            if &sha256_file(&d.join(name))? != hash {
                return Err(StoreError::Corrupt {
                    path: d.join(name).display().to_string(),
                    message: "changed since the shard finished".into(),
                }
                .into());
            }
        }
        found.push((d.clone(), m));
    }
    let first = found[0].1.identity.clone();
    let count = first.shard_count;
    for (d, m) in &found[1..] {
        let mut a = m.identity.clone();
        a.shard_index = first.shard_index;
        if let Some(diff) = first.first_difference(&a) {
            return Err(CampaignError::input(
                "shards",
                format!(
                    "{}: another campaign than {} ({diff})",
                    d.display(),
                    found[0].0.display()
                ),
            ));
        }
    }
    let mut by_index: Vec<Option<(PathBuf, Manifest)>> = vec![None; count as usize];
    for (d, m) in found {
        let k = m.identity.shard_index as usize;
        if let Some((other, _)) = &by_index[k] {
            return Err(CampaignError::input(
                "shards",
                format!(
                    "shard {k}/{count} given twice: {} and {}",
                    other.display(),
                    d.display()
                ),
            ));
        }
        by_index[k] = Some((d, m));
    }
    if let Some(k) = by_index.iter().position(Option::is_none) {
        return Err(CampaignError::input(
            "shards",
            format!("shard {k}/{count} is missing: the union would not be the whole campaign"),
        ));
    }
    Ok(by_index.into_iter().map(|x| x.expect("checked")).collect())
}

/// The merged dataset's metadata: shard 0's, as a whole-campaign dataset.
fn merged_metadata(
    first: &Path,
    identity: &Identity,
    command_line: &str,
    dirs: &[(PathBuf, Manifest)],
) -> Result<Vec<(String, String)>, CampaignError> {
    let f = std::fs::File::open(first).map_err(|e| CampaignError::io(first, e))?;
    let b = ParquetRecordBatchReaderBuilder::try_new(f).map_err(|e| CampaignError::io(first, e))?;
    let kv = b
        .metadata()
        .file_metadata()
        .key_value_metadata()
        .cloned()
        .unwrap_or_default();
    let mut md: Vec<(String, String)> = kv
        .into_iter()
        .filter_map(|e| Some((e.key, e.value?)))
        .filter(|(k, _)| !k.starts_with("ARROW:"))
        .collect();
    let set = |md: &mut Vec<(String, String)>, k: &str, v: String| {
        md.retain(|(a, _)| a != k);
        md.push((k.to_string(), v));
    };
    set(&mut md, "aerocap.shard", "0/1".into());
    set(&mut md, "aerocap.campaign", identity.campaign_id());
    set(&mut md, "aerocap.command_line", command_line.into());
    set(&mut md, "aerocap.build_commit", BUILD_COMMIT.into());
    set(
        &mut md,
        "aerocap.merged_from",
        dirs.iter()
            .map(|(d, _)| d.display().to_string())
            .collect::<Vec<_>>()
            .join(" "),
    );
    Ok(md)
}

/// Round-robin the shards' rows into case-id order: case j is shard j mod M's row j / M.
fn interleave_cases(
    dirs: &[(PathBuf, Manifest)],
    total: u64,
    rows_per_batch: u64,
    out: &mut Publisher,
) -> Result<(), CampaignError> {
    let m = dirs.len();
    let mut readers: Vec<ParquetRecordBatchReader> = dirs
        .iter()
        .map(|(d, _)| open(&d.join("cases.parquet")))
        .collect::<Result<_, _>>()?;
    let mut current: Vec<Option<(RecordBatch, usize)>> = vec![None; m];
    let mut j = 0u64;
    while j < total {
        let mut pool: Vec<RecordBatch> = vec![];
        let mut at: Vec<Option<usize>> = vec![None; m];
        let mut indices = vec![];
        let end = (j + rows_per_batch).min(total);
        while j < end {
            let k = (j % m as u64) as usize;
            if current[k]
                .as_ref()
                .is_none_or(|(b, pos)| *pos >= b.num_rows())
            {
                let b = readers[k]
                    .next()
                    .ok_or_else(|| {
                        CampaignError::Data(format!(
                            "{}: fewer rows than its shard's cases",
                            dirs[k].0.display()
                        ))
                    })?
                    .map_err(|e| CampaignError::io(&dirs[k].0, e))?;
                current[k] = Some((b, 0));
                at[k] = None;
            }
            let (b, pos) = current[k].as_mut().expect("loaded");
            let slot = *at[k].get_or_insert_with(|| {
                pool.push(b.clone());
                pool.len() - 1
            });
            indices.push((slot, *pos));
            *pos += 1;
            j += 1;
        }
        let refs: Vec<&RecordBatch> = pool.iter().collect();
        let batch = interleave_record_batch(&refs, &indices)?;
        out.push(&batch)?;
    }
    Ok(())
}

/// The shards' histories, all cases in id order (stable within a case).
fn merge_histories(dirs: &[(PathBuf, Manifest)], out: &mut Publisher) -> Result<(), CampaignError> {
    use arrow::array::{Array, UInt64Array};
    let mut pool: Vec<RecordBatch> = vec![];
    let mut keys: Vec<(u64, usize, usize)> = vec![];
    for (d, _) in dirs {
        let p = d.join("histories.parquet");
        if !p.exists() {
            continue;
        }
        for b in open(&p)? {
            let b = b.map_err(|e| CampaignError::io(&p, e))?;
            let ids = b
                .column_by_name(crate::schema::CASE_ID)
                .and_then(|c| c.as_any().downcast_ref::<UInt64Array>())
                .ok_or_else(|| CampaignError::Data(format!("{}: no case_id", p.display())))?;
            for r in 0..ids.len() {
                keys.push((ids.value(r), pool.len(), r));
            }
            pool.push(b);
        }
    }
    if keys.is_empty() {
        return Ok(());
    }
    keys.sort_by_key(|k| (k.0, k.1, k.2));
    let refs: Vec<&RecordBatch> = pool.iter().collect();
    for chunk in keys.chunks(1 << 16) {
        let idx: Vec<(usize, usize)> = chunk.iter().map(|k| (k.1, k.2)).collect();
        let b = interleave_record_batch(&refs, &idx)?;
        out.push(&b)?;
    }
    Ok(())
}

/// What `out` holds before a merge writes into it.
enum OutState {
    /// Nothing of a campaign (or an interrupted run of this same merge): write it.
    Write,
    /// This merge, finished and intact.
    Done,
}

/// Check `out` for the merge of `identity`: the same merge finished is left alone, the same
/// merge interrupted is redone (its stale temporaries removed), anything else is refused
/// unless `overwrite` (which removes aerocap's files only).
fn check_out(out: &Path, identity: &Identity, overwrite: bool) -> Result<OutState, CampaignError> {
    remove_stale_temporaries(out);
    if overwrite {
        remove_own_files(out);
    }
    let refuse = |what: String| {
        CampaignError::input("out", format!(
            "{}: holds {what}; merge into another --out, or replace aerocap's files there with --overwrite",
            out.display()
        ))
    };
    match Manifest::read(out)? {
        Some(m) => match m.identity.first_difference(identity) {
            None if m.complete => {
                verify_outputs(out, &m)?;
                Ok(OutState::Done)
            }
            None => Ok(OutState::Write),
            Some(diff) => Err(refuse(format!(
                "another campaign ({})",
                mismatch_text(diff)
            ))),
        },
        None if OUTPUT_FILES.iter().any(|f| out.join(f).exists()) => {
            Err(refuse("datasets without a manifest".into()))
        }
        None => Ok(OutState::Write),
    }
}

/// A mismatch in merge's words (the store's message speaks of --resume).
fn mismatch_text(e: StoreError) -> String {
    match e {
        StoreError::Mismatch {
            field,
            stored,
            requested,
        } => format!("{field}: {stored} there, {requested} in these shards"),
        other => other.to_string(),
    }
}

pub fn merge(
    out: &Path,
    shard_dirs: &[PathBuf],
    command_line: &str,
    overwrite: bool,
) -> Result<MergeReport, CampaignError> {
    let start = Instant::now();
    let dirs = check_shards(shard_dirs)?;
    let mut identity = dirs[0].1.identity.clone();
    identity.shard_index = 0;
    identity.shard_count = 1;
    identity.build_commit = BUILD_COMMIT.into();
    let lock = DirLock::acquire(out, command_line)?;
    let report = |stats, already_complete| MergeReport {
        out: out.to_path_buf(),
        shards: dirs.len() as u64,
        cases: identity.cases,
        stats,
        wall_s: start.elapsed().as_secs_f64(),
        already_complete,
    };
    if let OutState::Done = check_out(out, &identity, overwrite)? {
        return Ok(report(read_summary(out)?, true));
    }
    let stats = write_merged(out, &dirs, &identity, command_line)?;
    drop(lock);
    Ok(report(stats, false))
}

/// The merged datasets, summary and manifest (complete last).
fn write_merged(
    out: &Path,
    dirs: &[(PathBuf, Manifest)],
    identity: &Identity,
    command_line: &str,
) -> Result<McStats, CampaignError> {
    let scenario_toml = dirs[0].1.scenario_toml.clone();
    let s = parse_flying(Some(&scenario_toml), &[], LawsFlown::Recorded)?;
    let mut manifest = Manifest::new(identity.clone(), command_line, &scenario_toml);
    manifest.write(out)?;
    let md = merged_metadata(
        &dirs[0].0.join("cases.parquet"),
        identity,
        command_line,
        dirs,
    )?;
    let total = identity.cases;
    let target = (
        s.target.apoapsis_altitude_km,
        s.target.apoapsis_tolerance_km,
    );
    let whole = Shard::WHOLE;
    let mut cases = Publisher::new(
        &out.join("cases.parquet"),
        md.clone(),
        total,
        Box::new(move |j| whole.id(j)),
        target,
        false,
    )
    .with_caption(super::publish::plot_caption(&s));
    interleave_cases(dirs, total, identity.batch_cases.max(1), &mut cases)?;
    let stats = cases
        .finish(Some(out))?
        .expect("a cases dataset has statistics");
    let mut hist = Publisher::new(
        &out.join("histories.parquet"),
        md,
        0,
        Box::new(|j| j),
        target,
        true,
    );
    merge_histories(dirs, &mut hist)?;
    hist.finish(None)?;
    write_summary(out, &stats)?;
    for f in OUTPUT_FILES {
        let p = out.join(f);
        if p.exists() {
            manifest.outputs.insert(f.to_string(), sha256_file(&p)?);
        }
    }
    manifest.complete = true;
    manifest.write(out)?;
    Ok(stats)
}
