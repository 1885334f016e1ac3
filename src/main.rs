//! aerocap command line. Every error prints one line naming the field, flag or file and
//! exits with 2.

mod cli;

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    restore_sigpipe();
    // With --json every outcome is one JSON document on stdout, errors included.
    let json = std::env::args_os().any(|a| a == "--json");
    if let Err(e) = check_utf8_args() {
        return fail(json, &cli::CliError::Usage(e));
    }
    let args = match cli::args::Cli::try_parse() {
        Ok(a) => a,
        Err(e) if json && e.use_stderr() => {
            let text = e.to_string();
            let first = text
                .lines()
                .next()
                .unwrap_or("")
                .trim_start_matches("error: ");
            return fail(json, &cli::CliError::Usage(first.to_string()));
        }
        Err(e) => e.exit(),
    };
    match cli::dispatch(args.cmd) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => fail(json, &e),
    }
}

/// Report `e` (one line on stderr, or one JSON object on stdout with `--json`) and exit 2.
fn fail(json: bool, e: &cli::CliError) -> ExitCode {
    if json {
        println!("{}", e.to_json(set_value));
    } else {
        eprintln!("error: {}", e.to_string().replace('\n', " "));
    }
    ExitCode::from(2)
}

/// The right-hand side of the last `--set FIELD=VALUE` (or `--set=FIELD=VALUE`) for `field`.
fn set_value(field: &str) -> Option<String> {
    let args: Vec<String> = std::env::args().collect();
    let mut last = None;
    for (i, a) in args.iter().enumerate() {
        let kv = match a.strip_prefix("--set=") {
            Some(kv) => Some(kv),
            None if a == "--set" => args.get(i + 1).map(String::as_str),
            None => None,
        };
        if let Some((k, v)) = kv.and_then(|kv| kv.split_once('=')) {
            if k.trim() == field {
                last = Some(v.trim().to_string());
            }
        }
    }
    last
}

/// Rust ignores SIGPIPE, so a write to a closed pipe (`aerocap scenario | head -3`) fails
/// and `println!` panics. A command-line tool conventionally dies of the signal instead
/// (the shell reports 141), as `cat` and `yes` do. Results are files written atomically
/// before anything is printed, so nothing computed is lost.
fn restore_sigpipe() {
    #[cfg(unix)]
    // SAFETY: called first in `main`, before any thread exists; SIG_DFL is a valid handler.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

/// Every argument must be UTF-8 (paths and values are recorded in manifests and metadata,
/// which are UTF-8): the first one that is not is named, not a panic.
fn check_utf8_args() -> Result<(), String> {
    for (i, a) in std::env::args_os().enumerate().skip(1) {
        if a.to_str().is_none() {
            return Err(format!(
                "argument {i} ({}) is not valid UTF-8: aerocap takes UTF-8 paths and values",
                a.to_string_lossy()
            ));
        }
    }
    Ok(())
}
