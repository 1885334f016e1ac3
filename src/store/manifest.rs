//! `DIR/manifest.json`: what a campaign is, written before any result. A resumed run must
//! have the same identity, field by field; a finished campaign also records the hash of
//! every file it published.

use super::{sha256_hex, StoreError};
use crate::output::write_text_atomic;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

pub const MANIFEST_FILE: &str = "manifest.json";
/// Bumped when the directory layout changes.
pub const FORMAT: u32 = 1;

/// The fields that make two runs the same campaign.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Identity {
    /// "montecarlo" or "run" (a table of cases).
    pub kind: String,
    pub seed: u64,
    pub cases: u64,
    pub shard_index: u64,
    pub shard_count: u64,
    pub batch_cases: u64,
    /// SHA-256 of the effective scenario TOML.
    pub scenario_sha256: String,
    /// SHA-256 of the case table (`run --cases FILE`), empty otherwise.
    pub input_sha256: String,
    /// Which cases record time histories ("none", "first:N", "every:K").
    pub histories: String,
    pub aerocap_version: String,
    pub build_commit: String,
    /// Every file the scenario reads, by content: scenario key -> path and SHA-256 (a
    /// `builtin:` table by name and the hash of its embedded text). A file edited between
    /// the parts of a campaign, or between its shards, is another campaign.
    #[serde(default)]
    pub input_files: BTreeMap<String, InputFile>,
}

/// A file a scenario reads: where, and what it held.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InputFile {
    pub path: String,
    pub sha256: String,
}

impl Identity {
    /// A short stable id of the campaign (what every part file is tagged with).
    pub fn campaign_id(&self) -> String {
        let json = serde_json::to_string(self).unwrap_or_default();
        sha256_hex(json.as_bytes())[..16].to_string()
    }

    /// The first field where `requested` differs from `self` (the stored one).
    pub fn first_difference(&self, requested: &Identity) -> Option<StoreError> {
        if (self.shard_index, self.shard_count) != (requested.shard_index, requested.shard_count) {
            return Some(StoreError::Mismatch {
                field: "--shard".to_string(),
                stored: format!("{}/{}", self.shard_index, self.shard_count),
                requested: format!("{}/{}", requested.shard_index, requested.shard_count),
            });
        }
        if let Some(e) = input_file_difference(&self.input_files, &requested.input_files) {
            return Some(e);
        }
        let a = serde_json::to_value(self).ok()?;
        let b = serde_json::to_value(requested).ok()?;
        let (a, b) = (a.as_object()?, b.as_object()?);
        for (k, va) in a {
            let vb = b.get(k)?;
            if va != vb {
                let name = match k.as_str() {
                    "batch_cases" => "--batch-cases".to_string(),
                    "cases" => "--cases".to_string(),
                    "seed" => "--seed".to_string(),
                    "histories" => "--histories".to_string(),
                    "scenario_sha256" => "the scenario (its SHA-256)".to_string(),
                    "input_sha256" => "the case table (its SHA-256)".to_string(),
                    other => other.to_string(),
                };
                return Some(StoreError::Mismatch {
                    field: name,
                    stored: va.to_string(),
                    requested: vb.to_string(),
                });
            }
        }
        None
    }
}

/// The first scenario key whose file differs (content, path, or present in one only),
/// named with both hashes.
fn input_file_difference(
    stored: &BTreeMap<String, InputFile>,
    requested: &BTreeMap<String, InputFile>,
) -> Option<StoreError> {
    let show = |f: Option<&InputFile>| match f {
        Some(f) => format!("{} sha256 {}", f.path, f.sha256),
        None => "no file".to_string(),
    };
    let keys: std::collections::BTreeSet<&String> = stored.keys().chain(requested.keys()).collect();
    keys.into_iter().find_map(|k| {
        let (a, b) = (stored.get(k), requested.get(k));
        (a != b).then(|| StoreError::Mismatch {
            field: format!("{k} (the file's content)"),
            stored: show(a),
            requested: show(b),
        })
    })
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    pub format: u32,
    pub identity: Identity,
    pub command_line: String,
    pub scenario_toml: String,
    /// All parts done and the datasets published.
    pub complete: bool,
    /// Published file -> SHA-256 (set when complete).
    pub outputs: BTreeMap<String, String>,
}

impl Manifest {
    pub fn new(identity: Identity, command_line: &str, scenario_toml: &str) -> Manifest {
        Manifest {
            format: FORMAT,
            identity,
            command_line: command_line.to_string(),
            scenario_toml: scenario_toml.to_string(),
            complete: false,
            outputs: BTreeMap::new(),
        }
    }

    pub fn read(dir: &Path) -> Result<Option<Manifest>, StoreError> {
        let path = dir.join(MANIFEST_FILE);
        let text = match std::fs::read_to_string(&path) {
            Ok(t) => t,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
            Err(e) => return Err(StoreError::io(&path, e)),
        };
        let m: Manifest = serde_json::from_str(&text).map_err(|e| StoreError::Corrupt {
            path: path.display().to_string(),
            message: format!("not an aerocap manifest: {e}"),
        })?;
        if m.format != FORMAT {
            return Err(StoreError::Corrupt {
                path: path.display().to_string(),
                message: format!("format {} (this aerocap reads {FORMAT})", m.format),
            });
        }
        Ok(Some(m))
    }

    pub fn write(&self, dir: &Path) -> Result<(), StoreError> {
        let path = dir.join(MANIFEST_FILE);
        let text = serde_json::to_string_pretty(self).map_err(|e| StoreError::io(&path, e))?;
        write_text_atomic(&path, &(text + "\n")).map_err(|e| StoreError::io(&path, e))
    }
}
