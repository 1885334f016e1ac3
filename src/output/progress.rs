//! Progress a person and a log can read: on a terminal a bar that moves with every case; when
//! stderr is not a terminal a plain line every 10 s (`--progress-every-s`: cases done,
//! cases/s, ETA); nothing with
//! `--quiet`. The engine adds 1 to the shared counter as each case ends.

use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// How often the plain-line mode reports by default (`--progress-every-s`).
pub const LINE_PERIOD_S: f64 = 10.0;
/// The shortest allowed line period (a log line per case would drown the log).
pub const MIN_LINE_PERIOD_S: f64 = 0.1;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ProgressMode {
    Quiet,
    Bar,
    /// A line every `every_ms` milliseconds.
    Lines {
        every_ms: u64,
    },
}

impl ProgressMode {
    /// Quiet when asked, a bar on a terminal, plain lines every `LINE_PERIOD_S` otherwise.
    pub fn detect(quiet: bool) -> ProgressMode {
        Self::detect_every(quiet, LINE_PERIOD_S)
    }

    /// As `detect`, with the plain-line period in seconds (clamped to `MIN_LINE_PERIOD_S`).
    pub fn detect_every(quiet: bool, every_s: f64) -> ProgressMode {
        if quiet {
            ProgressMode::Quiet
        } else if std::io::stderr().is_terminal() {
            ProgressMode::Bar
        } else {
            ProgressMode::Lines {
                every_ms: (every_s.max(MIN_LINE_PERIOD_S) * 1000.0).round() as u64,
            }
        }
    }
}

pub struct Progress {
    done: Arc<AtomicU64>,
    stop: Arc<AtomicBool>,
    thread: Option<std::thread::JoinHandle<()>>,
}

fn eta(s: f64) -> String {
    if !s.is_finite() {
        return "-".into();
    }
    let s = s.round() as u64;
    format!("{}:{:02}:{:02}", s / 3600, (s / 60) % 60, s % 60)
}

impl Progress {
    /// Start reporting `label` towards `total` cases, `already` of them done before (resumed).
    pub fn start(mode: ProgressMode, label: &str, total: u64, already: u64) -> Progress {
        let done = Arc::new(AtomicU64::new(0));
        let stop = Arc::new(AtomicBool::new(false));
        let thread = (mode != ProgressMode::Quiet).then(|| {
            let (done, stop, label) = (done.clone(), stop.clone(), label.to_string());
            std::thread::spawn(move || report(mode, &label, total, already, &done, &stop))
        });
        Progress { done, stop, thread }
    }

    /// The counter the engine advances.
    pub fn counter(&self) -> &AtomicU64 {
        &self.done
    }

    pub fn finish(mut self) {
        self.stop_thread();
    }

    fn stop_thread(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        self.stop_thread();
    }
}

fn report(
    mode: ProgressMode,
    label: &str,
    total: u64,
    already: u64,
    done: &AtomicU64,
    stop: &AtomicBool,
) {
    let start = Instant::now();
    let bar = (mode == ProgressMode::Bar).then(|| {
        let b = indicatif::ProgressBar::new(total);
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "{prefix} {bar:40} {pos}/{len} cases  {per_sec}  ETA {eta}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b.set_prefix(label.to_string());
        b.set_position(already);
        b
    });
    let every = match mode {
        ProgressMode::Lines { every_ms } => Duration::from_millis(every_ms),
        _ => Duration::from_secs_f64(LINE_PERIOD_S),
    };
    let mut last_line = Instant::now();
    loop {
        let finished = stop.load(Ordering::Relaxed);
        let n = done.load(Ordering::Relaxed);
        if let Some(b) = &bar {
            b.set_position(already + n);
        } else if last_line.elapsed() >= every || (finished && n > 0) {
            let el = start.elapsed().as_secs_f64();
            let rate = n as f64 / el.max(1e-9);
            let left = total.saturating_sub(already + n) as f64 / rate;
            if n == 0 && !finished {
                // Nothing flown yet (the setup derives the guidance constants first): no
                // rate and no ETA to state.
                eprintln!("{label} (setting up the first part): {already} / {total} cases");
            } else {
                eprintln!(
                    "{label}: {} / {total} cases ({:.1} %), {rate:.1} cases/s, ETA {}",
                    already + n,
                    100.0 * (already + n) as f64 / total.max(1) as f64,
                    eta(left)
                );
            }
            last_line = Instant::now();
        }
        if finished {
            if let Some(b) = bar {
                b.finish_and_clear();
            }
            return;
        }
        let nap = if bar.is_some() { 100 } else { 250 };
        std::thread::sleep(Duration::from_millis(nap).min(every));
    }
}
