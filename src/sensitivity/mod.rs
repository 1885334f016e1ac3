//! What drives failure and the delta-V tail (`aerocap sensitivity`): on one Monte Carlo, per
//! dispersed input (each drawn column of `cases.parquet`, the Gauss-Markov realisation's
//! mean and its value at peak dynamic pressure included), Spearman's rank correlation with
//! delta-V, apoapsis error, peak g and heat load, and the failure rate by input decile; then
//! the one-at-a-time campaigns on paired draws (every parameter draws from its own stream,
//! `crate::rng`, so switching one off leaves the others' draws as they were): each dispersed
//! factor alone, and all but it.

pub mod output;
pub mod rank;

use crate::campaign::{CampaignError, McStats, MemoryCampaign, Shard};
use crate::scenario::{DispersionsCfg, DistributionKind, Scenario};
use arrow::array::{Array, BooleanArray, Float64Array, StringArray};
use arrow::record_batch::RecordBatch;
use serde::Serialize;

/// A dispersion the one-at-a-time campaigns switch on and off.
#[derive(Debug, Clone, Copy)]
pub struct Factor {
    pub name: &'static str,
    pub active: fn(&DispersionsCfg) -> bool,
    pub switch_off: fn(&mut DispersionsCfg),
}

macro_rules! parameter {
    ($name:literal, $dist:ident) => {
        Factor {
            name: $name,
            active: |d| d.$dist != DistributionKind::None,
            switch_off: |d| d.$dist = DistributionKind::None,
        }
    };
}

/// Every factor of `[dispersions]`, in draw order.
pub const FACTORS: [Factor; 12] = [
    parameter!("entry_speed", entry_speed_distribution),
    parameter!("flight_path_angle", flight_path_angle_distribution),
    parameter!("heading", heading_distribution),
    parameter!("latitude", latitude_distribution),
    parameter!("density_bias", density_bias_distribution),
    parameter!("lift_to_drag_scale", lift_to_drag_scale_distribution),
    parameter!(
        "ballistic_coefficient_scale",
        ballistic_coefficient_scale_distribution
    ),
    parameter!("nose_radius", nose_radius_distribution),
    Factor {
        name: "density_gauss_markov",
        active: |d| d.density_gm_sigma > 0.0,
        switch_off: |d| d.density_gm_sigma = 0.0,
    },
    Factor {
        name: "density_profile",
        active: |d| d.density_profile_sigma > 0.0,
        switch_off: |d| d.density_profile_sigma = 0.0,
    },
    Factor {
        name: "wind_scale",
        active: |d| d.wind_scale_sigma > 0.0,
        switch_off: |d| d.wind_scale_sigma = 0.0,
    },
    Factor {
        name: "navigation",
        active: |d| d.navigation_dispersed() || d.velocity_random_walk_m_s_sqrt_s > 0.0,
        switch_off: |d| {
            d.nav_position_sigma_km = 0.0;
            d.nav_velocity_sigma_m_s = 0.0;
            d.accel_bias_sigma_m_s2 = 0.0;
            d.accel_scale_sigma = 0.0;
            d.velocity_random_walk_m_s_sqrt_s = 0.0;
        },
    },
];

/// The drawn columns of `cases.parquet` read as inputs (those with spread are analysed).
pub const INPUT_COLUMNS: [&str; 16] = [
    "entry_speed_km_s",
    "flight_path_angle_deg",
    "heading_deg",
    "latitude_deg",
    "density_bias",
    "wind_scale_factor",
    "density_profile_weight",
    "lift_to_drag_scale",
    "ballistic_coefficient_scale",
    "nose_radius_m",
    "nav_position_error_km",
    "nav_velocity_error_m_s",
    "accel_bias_m_s2",
    "accel_scale",
    "density_perturbation_mean",
    "density_perturbation_at_peak_q",
];

/// One input's ranks against the outcomes.
#[derive(Debug, Clone, Serialize)]
pub struct InputSensitivity {
    pub input: String,
    pub spearman_dv_total_m_s: Option<f64>,
    pub spearman_apoapsis_error_km: Option<f64>,
    pub spearman_peak_g_load: Option<f64>,
    pub spearman_heat_load_kj_cm2: Option<f64>,
    /// Rate of cases not matching the target in each decile of the input, lowest first.
    pub failure_rate_by_decile: Vec<Option<f64>>,
}

/// One factor's one-at-a-time campaigns.
#[derive(Debug, Clone, Serialize)]
pub struct OneAtATime {
    pub factor: String,
    pub alone: McStats,
    pub all_but: McStats,
}

#[derive(Debug, Clone, Serialize)]
pub struct SensitivityReport {
    pub cases: u64,
    pub seed: u64,
    pub all: McStats,
    pub inputs: Vec<InputSensitivity>,
    pub one_at_a_time: Vec<OneAtATime>,
}

/// One in-memory Monte Carlo of `s` (the analysis's campaigns).
pub fn campaign(
    s: &Scenario,
    cases: u64,
    seed: u64,
) -> Result<(Vec<RecordBatch>, McStats), CampaignError> {
    let mut mc = MemoryCampaign::montecarlo(s, cases, seed, Shard::WHOLE, 4096, "sensitivity")?;
    while mc.step()? {}
    mc.finish()
}

/// The values of a float64 column over the batches (None: null or absent).
fn column(batches: &[RecordBatch], name: &str) -> Vec<Option<f64>> {
    let mut out = vec![];
    for b in batches {
        match b
            .column_by_name(name)
            .and_then(|c| c.as_any().downcast_ref::<Float64Array>())
        {
            Some(a) => out.extend((0..a.len()).map(|i| a.is_valid(i).then(|| a.value(i)))),
            None => out.extend(std::iter::repeat_n(None, b.num_rows())),
        }
    }
    out
}

fn matched(batches: &[RecordBatch]) -> Vec<bool> {
    let mut out = vec![];
    for b in batches {
        if let Some(a) = b
            .column_by_name("outcome")
            .and_then(|c| c.as_any().downcast_ref::<StringArray>())
        {
            out.extend((0..a.len()).map(|i| a.value(i) == "target_match"));
        }
    }
    out
}

fn captured(batches: &[RecordBatch]) -> Vec<bool> {
    let mut out = vec![];
    for b in batches {
        if let Some(a) = b
            .column_by_name("captured")
            .and_then(|c| c.as_any().downcast_ref::<BooleanArray>())
        {
            out.extend((0..a.len()).map(|i| a.value(i)));
        }
    }
    out
}

/// The rank statistics of every input with spread.
fn inputs(s: &Scenario, batches: &[RecordBatch]) -> Vec<InputSensitivity> {
    let ok = matched(batches);
    let fail: Vec<bool> = ok.iter().map(|m| !m).collect();
    let cap = captured(batches);
    let only_captured = |v: Vec<Option<f64>>| -> Vec<Option<f64>> {
        v.into_iter()
            .zip(&cap)
            .map(|(x, &c)| x.filter(|_| c))
            .collect()
    };
    let target = s.target.apoapsis_altitude_km;
    let dv = only_captured(column(batches, "dv_total_m_s"));
    let apo: Vec<Option<f64>> = only_captured(column(batches, "apoapsis_altitude_km"))
        .into_iter()
        .map(|a| a.map(|a| a - target))
        .collect();
    let g = column(batches, "peak_g_load");
    let q = column(batches, "heat_load_kj_cm2");
    let mut out = vec![];
    for name in INPUT_COLUMNS {
        let x: Vec<f64> = column(batches, name)
            .into_iter()
            .map(|v| v.unwrap_or(f64::NAN))
            .collect();
        let finite: Vec<f64> = x.iter().copied().filter(|v| v.is_finite()).collect();
        let spread = finite.iter().any(|v| *v != finite[0]);
        if finite.len() != x.len() || !spread {
            continue;
        }
        out.push(InputSensitivity {
            input: name.to_string(),
            spearman_dv_total_m_s: rank::spearman(&x, &dv),
            spearman_apoapsis_error_km: rank::spearman(&x, &apo),
            spearman_peak_g_load: rank::spearman(&x, &g),
            spearman_heat_load_kj_cm2: rank::spearman(&x, &q),
            failure_rate_by_decile: rank::rate_by_decile(&x, &fail),
        });
    }
    out
}

/// The whole analysis of `s`'s dispersions on `cases` cases of `seed`.
pub fn sensitivity(
    s: &Scenario,
    cases: u64,
    seed: u64,
) -> Result<SensitivityReport, CampaignError> {
    let (batches, all) = campaign(s, cases, seed)?;
    let active: Vec<&Factor> = FACTORS
        .iter()
        .filter(|f| (f.active)(&s.dispersions))
        .collect();
    let mut oat = vec![];
    for f in &active {
        let mut alone = s.clone();
        for g in active.iter().filter(|g| g.name != f.name) {
            (g.switch_off)(&mut alone.dispersions);
        }
        let mut all_but = s.clone();
        (f.switch_off)(&mut all_but.dispersions);
        oat.push(OneAtATime {
            factor: f.name.to_string(),
            alone: campaign(&alone, cases, seed)?.1,
            all_but: campaign(&all_but, cases, seed)?.1,
        });
    }
    Ok(SensitivityReport {
        cases,
        seed,
        inputs: inputs(s, &batches),
        all,
        one_at_a_time: oat,
    })
}
