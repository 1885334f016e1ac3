//! The command line (clap). One handler per command in the sibling modules.

use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "aerocap",
    version,
    about = "Lockstep SoA aerocapture engine: PredGuid and FNPAG guidance, corridors and Monte Carlo"
)]
pub struct Cli {
    #[command(subcommand)]
    pub cmd: Cmd,
}

#[derive(Args, Clone)]
pub struct ScenarioArgs {
    /// Scenario TOML merged over the embedded default (thesis baseline).
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    /// Override one key, `section.key=value` (or `guidance.<law>.key=value`); repeatable.
    #[arg(long = "set", value_name = "K=V")]
    pub sets: Vec<String>,
}

/// How a campaign reports: progress on stderr, one JSON document or text on stdout.
#[derive(Args, Clone, Copy)]
pub struct ReportArgs {
    /// No progress on stderr.
    #[arg(long)]
    pub quiet: bool,
    /// Print exactly one JSON document on stdout.
    #[arg(long)]
    pub json: bool,
    /// Seconds between progress lines when stderr is not a terminal (logs, Slurm).
    #[arg(long, default_value_t = aerocap::output::LINE_PERIOD_S)]
    pub progress_every_s: f64,
}

impl ReportArgs {
    pub fn progress(&self) -> Result<aerocap::output::ProgressMode, String> {
        let (v, lo) = (self.progress_every_s, aerocap::output::MIN_LINE_PERIOD_S);
        if !(v.is_finite() && v >= lo) {
            return Err(format!(
                "--progress-every-s = {v}: allowed range [{lo}, inf) s"
            ));
        }
        Ok(aerocap::output::ProgressMode::detect_every(self.quiet, v))
    }
}

/// A campaign directory's run options.
#[derive(Args, Clone)]
pub struct CampaignArgs {
    #[arg(long)]
    pub out: PathBuf,
    /// Run the case ids congruent to K mod M.
    #[arg(long, default_value = "0/1")]
    pub shard: String,
    /// Continue an interrupted run from its verified parts (the same campaign only).
    #[arg(long)]
    pub resume: bool,
    /// Replace aerocap's own files of an earlier campaign in --out (nothing else).
    #[arg(long, conflicts_with = "resume")]
    pub overwrite: bool,
    /// Time histories for `first:N` or `every:K` case ids -> DIR/histories.parquet.
    #[arg(long)]
    pub histories: Option<String>,
    /// Cases per part file and row group (bounds memory).
    #[arg(long, default_value_t = 16384)]
    pub batch_cases: usize,
}

#[derive(Subcommand)]
pub enum Cmd {
    /// Print the effective scenario as TOML (the embedded default unless overridden).
    Scenario {
        #[command(flatten)]
        sc: ScenarioArgs,
        /// Print the embedded default file verbatim, with its comments and sources.
        #[arg(long)]
        raw: bool,
    },
    /// Fly the scenario's case and print its summary.
    Simulate {
        #[command(flatten)]
        sc: ScenarioArgs,
        /// Write DIR/trajectory.parquet (every step, streamed in row groups).
        #[arg(long)]
        out: Option<PathBuf>,
        /// With --out: also draw DIR/{altitude,speed,bank,g_load,heat_flux,lateral_speed}
        /// (.svg, .png) against time.
        #[arg(long)]
        plots: bool,
        /// Print exactly one JSON object on stdout.
        #[arg(long)]
        json: bool,
    },
    /// The thesis's propulsive comparison (sections 4.6-4.7) from scenario inputs.
    Budget {
        #[command(flatten)]
        sc: ScenarioArgs,
        #[arg(long)]
        json: bool,
    },
    /// Corridor map: every (speed, flight-path angle) case of the grid in one batch.
    Corridor {
        #[command(flatten)]
        sc: ScenarioArgs,
        /// Entry speeds, start:stop:step, km/s (thesis 3.4: 5:7:0.25).
        #[arg(long, default_value = "5:7:0.25")]
        speeds: String,
        /// Entry flight-path angles, start:stop:step, deg (thesis 3.4: -30:-5:0.5).
        #[arg(long, default_value = "-30:-5:0.5", allow_hyphen_values = true)]
        fpas: String,
        #[arg(long)]
        out: PathBuf,
        /// Bisection tolerance of the theoretical corridor, deg.
        #[arg(long, default_value_t = 0.001)]
        theoretical_tol_deg: f64,
        #[command(flatten)]
        report: ReportArgs,
    },
    /// Feasibility chart: the theoretical corridor width over speed x L/D (x ballistic
    /// coefficient), with the limiting trajectories' loads -> DIR/feasibility.parquet, charts.
    Feasibility(FeasibilityCmd),
    /// Where to aim: the guided corridor and the entry angle that maximises the Monte Carlo
    /// target match -> DIR/aim.json, DIR/aim_success plot.
    Aim(AimCmd),
    /// What drives failure and the delta-V tail: rank correlations, failure rate by decile
    /// and one-at-a-time campaigns -> DIR/sensitivity.json, DIR/tornado_dv_p99 plot.
    Sensitivity {
        #[command(flatten)]
        sc: ScenarioArgs,
        #[arg(long, default_value_t = 1000)]
        cases: u64,
        #[arg(long, default_value_t = 1)]
        seed: u64,
        #[arg(long)]
        out: PathBuf,
        #[command(flatten)]
        report: ReportArgs,
    },
    /// Whole studies: `study thesis --out DIR` runs the thesis's chapter 4 and writes DIR/report.md.
    Study {
        /// Which study (only `thesis` for now).
        name: String,
        #[command(flatten)]
        sc: ScenarioArgs,
        #[arg(long, default_value = "out/thesis")]
        out: PathBuf,
    },
    /// Monte Carlo dispersion campaign (scenario [dispersions]) -> DIR/cases.parquet, summary.json.
    Montecarlo {
        #[command(flatten)]
        sc: ScenarioArgs,
        #[arg(long, default_value_t = 1000)]
        cases: u64,
        #[arg(long, default_value_t = 1)]
        seed: u64,
        #[command(flatten)]
        campaign: CampaignArgs,
        #[command(flatten)]
        report: ReportArgs,
    },
    /// Fly a table of cases (FILE.parquet or FILE.csv; columns = scenario keys).
    Run {
        #[command(flatten)]
        sc: ScenarioArgs,
        /// The case table: one row per case, one column per scenario key.
        #[arg(long = "cases")]
        file: PathBuf,
        #[command(flatten)]
        campaign: CampaignArgs,
        #[command(flatten)]
        report: ReportArgs,
    },
    /// Combine the shard directories of one campaign into DIR (the one-machine dataset).
    Merge {
        #[arg(long)]
        out: PathBuf,
        /// The shard directories (every shard K/M of one campaign, each finished).
        #[arg(required = true)]
        shards: Vec<PathBuf>,
        /// Replace aerocap's files of another campaign in --out (nothing else is touched). The
        /// same merge finished is left alone; interrupted, it is redone.
        #[arg(long)]
        overwrite: bool,
        #[command(flatten)]
        report: ReportArgs,
    },
    /// The same Monte Carlo flown by several guidance laws, compared case by case.
    Compare(CompareCmd),
    /// Search the law's constants on a Monte Carlo of the scenario's dispersions ->
    /// DIR/<law>.toml (a [guidance.<law>] table), DIR/search.parquet, DIR/tune.json.
    Tune {
        #[command(flatten)]
        sc: ScenarioArgs,
        /// The law to tune (its guidance.mode); default: the scenario's.
        #[arg(long)]
        law: Option<String>,
        /// Cases per trial (the evaluation flies as many fresh draws).
        #[arg(long, default_value_t = 500)]
        cases: u64,
        #[arg(long, default_value_t = 1)]
        seed: u64,
        #[arg(long)]
        out: PathBuf,
        #[command(flatten)]
        report: ReportArgs,
    },
    /// Print the column reference of every dataset (docs/datasets.md is this output).
    Datasets,
    /// Throughput: fly N cases spread around the scenario entry, print cases/s.
    Throughput {
        #[command(flatten)]
        sc: ScenarioArgs,
        #[arg(long, default_value_t = 10_000)]
        cases: usize,
        /// Flight-path angles spread uniformly over nominal +- this, deg.
        #[arg(long, default_value_t = 0.5)]
        fpa_spread_deg: f64,
        /// Entry speeds spread uniformly over nominal +- this, km/s.
        #[arg(long, default_value_t = 0.05)]
        speed_spread_km_s: f64,
        #[arg(long)]
        json: bool,
    },
}

#[derive(Args)]
pub struct FeasibilityCmd {
    #[command(flatten)]
    pub sc: ScenarioArgs,
    /// Arrival speeds, start:stop:step, km/s (vis-viva at the interface).
    #[arg(long, conflicts_with = "speeds")]
    pub v_infinity: Option<String>,
    /// Interface speeds in the scenario's entry frame, start:stop:step, km/s.
    #[arg(long)]
    pub speeds: Option<String>,
    /// L/D values, start:stop:step.
    #[arg(long)]
    pub lift_to_drag: String,
    /// Ballistic coefficients, start:stop:step, kg/m^2 [default: the scenario's].
    #[arg(long)]
    pub ballistic_coefficients: Option<String>,
    /// The entry-angle bracket the bisections search, lo:hi, deg.
    #[arg(long, default_value = "-89:-0.5", allow_hyphen_values = true)]
    pub fpa_bracket: String,
    #[arg(long)]
    pub out: PathBuf,
    #[arg(long, default_value_t = 0.001)]
    pub theoretical_tol_deg: f64,
    #[command(flatten)]
    pub report: ReportArgs,
}

#[derive(Args)]
pub struct AimCmd {
    #[command(flatten)]
    pub sc: ScenarioArgs,
    /// Monte Carlo cases per candidate aim.
    #[arg(long, default_value_t = 1000)]
    pub cases: u64,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Candidate aims spread evenly over the guided corridor.
    #[arg(long, default_value_t = 9)]
    pub candidates: usize,
    /// Bisection tolerance of the guided corridor's edges, deg.
    #[arg(long, default_value_t = 0.01)]
    pub tol_deg: f64,
    #[arg(long)]
    pub out: PathBuf,
    #[command(flatten)]
    pub report: ReportArgs,
}

#[derive(Args)]
pub struct CompareCmd {
    #[command(flatten)]
    pub sc: ScenarioArgs,
    /// Guidance modes, comma-separated (the first is the reference of the paired
    /// differences).
    #[arg(long, default_value = "predguid,fnpag")]
    pub modes: String,
    #[arg(long, default_value_t = 1000)]
    pub cases: u64,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// DIR/<mode>/ per law, DIR/compare.md, compare.json and plots.
    #[arg(long)]
    pub out: PathBuf,
    #[arg(long, default_value_t = 16384)]
    pub batch_cases: usize,
    /// Continue the laws' campaigns (each must be the same campaign).
    #[arg(long)]
    pub resume: bool,
    /// Replace aerocap's own files of earlier campaigns in each DIR/<mode>/ (nothing else).
    #[arg(long, conflicts_with = "resume")]
    pub overwrite: bool,
    #[command(flatten)]
    pub report: ReportArgs,
}
