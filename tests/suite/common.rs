#![allow(dead_code)]
use aerocap::engine::{CaseOutput, RunConfig};
use aerocap::scenario::{parse_with_overrides, Scenario};

pub fn scenario(sets: &[&str]) -> Scenario {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    parse_with_overrides(None, &sets).unwrap_or_else(|e| panic!("test scenario rejected: {e}"))
}

pub fn run(s: &Scenario, record: bool) -> CaseOutput {
    aerocap::simulate::simulate(s, record)
        .expect("run config")
        .0
}

pub fn config(s: &Scenario) -> RunConfig {
    RunConfig::from_scenario(s).expect("run config")
}

pub fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

pub const MU: f64 = 4.28282804e4;
pub const R_MARS: f64 = 3396.2;
pub const OMEGA: f64 = 7.088218127e-5;
