//! One writer per directory: `DIR/.aerocap.lock`, created exclusively, holding the owner
//! (host, pid, the process's start time in clock ticks since boot from `/proc/PID/stat`,
//! wall-clock start, command). A lock of this host whose pid is gone, or now runs another
//! process (another start time: the pid was reused, or the container restarted), is stale
//! and is taken over; a live one, or one from another host, refuses the second writer.

use super::StoreError;
use std::io::Write;
use std::path::{Path, PathBuf};

pub const LOCK_FILE: &str = ".aerocap.lock";

#[derive(Debug)]
pub struct DirLock {
    path: PathBuf,
}

fn hostname() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .or_else(|_| std::fs::read_to_string("/etc/hostname"))
        .map(|s| s.trim().to_string())
        .unwrap_or_else(|_| "unknown-host".into())
}

/// Is process `pid` alive on this host?
fn alive(pid: u32) -> bool {
    Path::new(&format!("/proc/{pid}")).exists()
}

/// When process `pid` started, clock ticks after boot (`/proc/PID/stat` field 22): with the
/// pid, it names one process. None where it cannot be read.
pub fn process_start_ticks(pid: u32) -> Option<u64> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    // Field 2 is the command in parentheses (it may hold spaces): count after its ')'.
    let rest = &stat[stat.rfind(')')? + 1..];
    const START_TIME_AFTER_COMMAND: usize = 22 - 3;
    rest.split_whitespace()
        .nth(START_TIME_AFTER_COMMAND)?
        .parse()
        .ok()
}

impl DirLock {
    /// Take the lock of `dir` (created if needed).
    pub fn acquire(dir: &Path, command_line: &str) -> Result<DirLock, StoreError> {
        std::fs::create_dir_all(dir).map_err(|e| StoreError::io(dir, e))?;
        let path = dir.join(LOCK_FILE);
        let me = format!(
            "host={} pid={} proc_start_ticks={} started_unix_s={} command={}",
            hostname(),
            std::process::id(),
            process_start_ticks(std::process::id()).unwrap_or(0),
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map(|d| d.as_secs())
                .unwrap_or(0),
            command_line.replace('\n', " ")
        );
        for _ in 0..2 {
            match std::fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(&path)
            {
                Ok(mut f) => {
                    f.write_all(me.as_bytes())
                        .and_then(|_| f.sync_all())
                        .map_err(|e| StoreError::io(&path, e))?;
                    return Ok(DirLock { path });
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                    let owner = std::fs::read_to_string(&path).unwrap_or_default();
                    if Self::stale(&owner) {
                        let _ = std::fs::remove_file(&path);
                        continue;
                    }
                    return Err(StoreError::Locked {
                        path: path.display().to_string(),
                        owner: if owner.is_empty() {
                            "an unknown writer".into()
                        } else {
                            owner
                        },
                    });
                }
                Err(e) => return Err(StoreError::io(&path, e)),
            }
        }
        Err(StoreError::Locked {
            path: path.display().to_string(),
            owner: "a writer that keeps taking it".into(),
        })
    }

    /// A lock written by a process of this host that no longer runs: its pid is gone, or
    /// the pid now belongs to a process with another start time.
    fn stale(owner: &str) -> bool {
        let field = |k: &str| {
            owner
                .split_whitespace()
                .find_map(|w| w.strip_prefix(k))
                .map(str::to_string)
        };
        let same_host = field("host=").is_some_and(|h| h == hostname());
        let pid = field("pid=").and_then(|p| p.parse::<u32>().ok());
        let start = field("proc_start_ticks=").and_then(|t| t.parse::<u64>().ok());
        let reused = |p: u32| match (start, process_start_ticks(p)) {
            (Some(a), Some(b)) => a != 0 && a != b,
            _ => false,
        };
        same_host && pid.is_some_and(|p| p != std::process::id() && (!alive(p) || reused(p)))
    }
}

impl Drop for DirLock {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.path);
    }
}
