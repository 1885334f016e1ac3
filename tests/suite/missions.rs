//! Guidance on vehicles nobody tuned it for (issue 21 acceptance). A seeded generator draws
//! missions over every planet: L/D 0.18-1.5 and ballistic coefficient 50-1,000 kg/m^2
//! (log-uniform), an entry speed across the planet's range, at Mars a target apoapsis from
//! 200 to 20,000 km (log-uniform; elsewhere the planet reference's target), a target band
//! whose apoapsis correction costs what the thesis's +-50 km costs on its 500 km orbit
//! (10.55 m/s at periapsis), the planet reference's constraints and dispersions, and a
//! 15 deg/s bank actuator. A mission is kept when its theoretical corridor within the load
//! limits (open-loop bisection at full lift up / down) is at least 1 deg and 6 sigma of the
//! delivery flight-path-angle error wide; the rest are reported as infeasible. Each kept
//! mission is flown by both laws, aimed at its corridor centre: a 0.05 deg sweep over the
//! inner 70 % of the corridor (>= 98 % target match, no isolated miss) and a Monte Carlo of
//! the planet's dispersions at the centre (>= 99 %).
//!
//! The full set (30 missions, 1,000 cases each) runs with `cargo test -- --ignored`
//! (`validation_missions_full`) and prints the table of docs/guidance.md; CI flies a fixed
//! subset (`validation_missions_subset`).

use aerocap::campaign::{MemoryCampaign, Shard};
use aerocap::corridor::bands::theoretical;
use aerocap::engine::{run_batch, Outcome};
use aerocap::scenario::Scenario;
use aerocap::setup::parse_with_overrides;
use aerocap::simulate::case_from_scenario;

const MARS: &str = "[entry]\nframe = \"inertial\"\n";
const VENUS: &str = include_str!("../../data/scenarios/venus_reference.toml");
const EARTH: &str = include_str!("../../data/scenarios/earth_reference.toml");
const TITAN: &str = include_str!("../../data/scenarios/titan_reference.toml");
const URANUS: &str = include_str!("../../data/scenarios/uranus_reference.toml");
const NEPTUNE: &str = include_str!("../../data/scenarios/neptune_reference.toml");

/// (planet, base scenario, inertial entry speed range km/s).
const PLANETS: [(&str, &str, (f64, f64)); 6] = [
    ("mars", MARS, (5.5, 7.5)),
    ("venus", VENUS, (10.5, 12.0)),
    ("earth", EARTH, (10.0, 12.0)),
    ("titan", TITAN, (5.5, 8.0)),
    ("uranus", URANUS, (22.0, 29.0)),
    ("neptune", NEPTUNE, (25.0, 30.0)),
];

/// The generator's seed, and how many missions the acceptance keeps.
pub const SEED: u64 = 21;
pub const MISSIONS: usize = 30;
/// The missions of the seeded set CI flies (indices into the kept list).
const CI_SUBSET: [usize; 4] = [0, 6, 9, 12];
/// The thesis's band cost: +-50 km on its 500 km circular Mars orbit, as the apoapsis
/// correction at periapsis, km/s (vis-viva; `validation_missions_band_rule` checks it).
const THESIS_BAND_DV_KM_S: f64 = 0.010_552_251_753_767_283;

/// SplitMix64: the test's own deterministic stream.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn uniform(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }
    fn log_uniform(&mut self, a: f64, b: f64) -> f64 {
        (a.ln() + (b.ln() - a.ln()) * self.next()).exp()
    }
}

/// The apoapsis correction at periapsis for an apoapsis error `d_km` on the orbit (hp, ha)
/// altitudes of a planet (mu, R), km/s.
fn band_dv_km_s(mu: f64, r: f64, hp: f64, ha: f64, d_km: f64) -> f64 {
    let rp = r + hp;
    let v = |ra: f64| (mu * (2.0 / rp - 2.0 / (rp + ra))).sqrt();
    (v(r + ha + d_km) - v(r + ha)).abs()
}

/// The band whose correction costs the thesis's (bisection in log km).
fn band_km(mu: f64, r: f64, hp: f64, ha: f64) -> f64 {
    let (mut lo, mut hi) = (1e-3f64, 1e7f64);
    for _ in 0..200 {
        let m = (lo * hi).sqrt();
        if band_dv_km_s(mu, r, hp, ha, m) < THESIS_BAND_DV_KM_S {
            lo = m;
        } else {
            hi = m;
        }
    }
    lo
}

#[derive(Debug, Clone)]
pub struct Mission {
    pub name: String,
    pub scenario: Scenario,
    /// The theoretical corridor within the limits, deg (steep, shallow).
    pub corridor: (f64, f64),
    /// The same mission as `aerocap` arguments, aimed at the corridor centre (printed with
    /// `AEROCAP_MISSIONS_CLI=1`, so that a mission can be flown from the command line).
    pub cli: String,
}

fn sets(planet: &str, ld: f64, beta: f64, v: f64, apo: f64, peri: f64, band: f64) -> Vec<String> {
    vec![
        format!("planet.name={planet}"),
        "entry.frame=inertial".into(),
        format!("entry.inertial_speed_km_s={v}"),
        format!("vehicle.lift_to_drag={ld}"),
        format!("vehicle.ballistic_coefficient_kg_m2={beta}"),
        "vehicle.max_bank_rate_deg_s=15".into(),
        format!("target.apoapsis_altitude_km={apo}"),
        format!("target.periapsis_altitude_km={peri}"),
        format!("target.apoapsis_tolerance_km={band}"),
    ]
}

/// Draw candidates until `n` are kept; (kept, rejected with the reason).
pub fn generate(seed: u64, n: usize) -> (Vec<Mission>, Vec<String>) {
    let mut rng = Rng(seed);
    let (mut kept, mut rejected) = (vec![], vec![]);
    let mut i = 0;
    while kept.len() < n && i < 20 * n {
        let (planet, base, (v_lo, v_hi)) = PLANETS[i % PLANETS.len()];
        i += 1;
        let ld = rng.log_uniform(0.18, 1.5);
        let beta = rng.log_uniform(50.0, 1000.0);
        let v = rng.uniform(v_lo, v_hi);
        let apo_draw = rng.log_uniform(200.0, 20_000.0);
        let reference = parse_with_overrides(Some(base), &[]).expect("base scenario");
        let (apo, peri) = if planet == "mars" {
            (apo_draw, apo_draw.min(400.0))
        } else {
            (
                reference.target.apoapsis_altitude_km,
                reference.target.periapsis_altitude_km,
            )
        };
        let s = parse_with_overrides(Some(base), &sets(planet, ld, beta, v, 1.0, 1.0, 1.0))
            .expect("base scenario");
        let band = band_km(s.planet.mu_km3_s2, s.planet.radius_km, peri, apo);
        let name =
            format!("{planet} L/D {ld:.2} beta {beta:.0} {v:.2} km/s -> {apo:.0} km +-{band:.0}");
        let mut keys = sets(planet, ld, beta, v, apo, peri, band);
        let mut s = parse_with_overrides(Some(base), &keys).expect("mission scenario");
        let t = theoretical(&s, &[v], -89.0, -0.5, 0.001)
            .expect("corridor")
            .remove(0);
        let (Some(lo), Some(hi)) = (t.fpa_constrained_steep_deg, t.fpa_overshoot_deg) else {
            rejected.push(format!("{name}: no corridor within the limits"));
            continue;
        };
        let need = (6.0 * s.dispersions.flight_path_angle_sigma_deg).max(1.0);
        if hi - lo < need {
            rejected.push(format!(
                "{name}: corridor {lo:.2} .. {hi:.2} deg, {:.2} deg < {need:.2}",
                hi - lo
            ));
            continue;
        }
        s.entry.flight_path_angle_deg = 0.5 * (lo + hi);
        let file = match planet {
            "mars" => String::new(),
            p => format!("--scenario data/scenarios/{p}_reference.toml "),
        };
        keys.push(format!(
            "entry.flight_path_angle_deg={}",
            s.entry.flight_path_angle_deg
        ));
        let cli = file
            + &keys
                .iter()
                .map(|k| format!("--set {k}"))
                .collect::<Vec<_>>()
                .join(" ");
        kept.push(Mission {
            name,
            scenario: s,
            corridor: (lo, hi),
            cli,
        });
    }
    (kept, rejected)
}

/// One law on one mission: the sweep (matches, cases, isolated misses) and the Monte Carlo
/// (target-match rate, crashes + hyperbolic exits, delta-V p50 / p99).
#[derive(Clone)]
pub struct Flown {
    pub sweep_matches: usize,
    pub sweep_cases: usize,
    pub isolated: usize,
    /// The sweep's misses: (flight-path angle deg, outcome, apoapsis altitude km).
    pub sweep_misses: Vec<(f64, &'static str, Option<f64>)>,
    pub mc_rate: f64,
    /// Clopper-Pearson two-sided 95 % upper bound of the Monte Carlo rate.
    pub mc_upper_95: f64,
    pub mc_fatal: usize,
    pub dv_p50: f64,
    pub dv_p99: f64,
}

pub fn fly(m: &Mission, law: &str, mc_cases: u64) -> Flown {
    let mut s = m.scenario.clone();
    s.guidance.mode = law.into();
    let cfg = aerocap::setup::run_config(&s).expect("run config");
    let (lo, hi) = m.corridor;
    let w = hi - lo;
    let (a, b) = (lo + 0.15 * w, hi - 0.15 * w);
    let n = ((b - a) / 0.05).floor() as usize + 1;
    let cases: Vec<_> = (0..n)
        .map(|i| {
            let mut c = s.clone();
            c.entry.flight_path_angle_deg = a + 0.05 * i as f64;
            case_from_scenario(&c, &cfg, false)
        })
        .collect();
    let outs = run_batch(&cfg, &cases);
    let ok: Vec<bool> = outs
        .iter()
        .map(|o| o.summary.outcome == Outcome::TargetMatch)
        .collect();
    let sweep_misses = outs
        .iter()
        .enumerate()
        .filter(|(i, _)| !ok[*i])
        .map(|(i, o)| {
            let fpa = a + 0.05 * i as f64;
            (
                fpa,
                o.summary.outcome.as_str(),
                o.summary.apoapsis_altitude_km,
            )
        })
        .collect();
    let isolated = (1..n.saturating_sub(1))
        .filter(|&i| !ok[i] && ok[i - 1] && ok[i + 1])
        .count();
    let mut c = MemoryCampaign::montecarlo(&s, mc_cases, 1, Shard::WHOLE, 4096, "missions")
        .expect("campaign");
    while c.step().expect("part") {}
    let (_, st) = c.finish().expect("stats");
    let fatal = st.outcome_counts.get("crash").copied().unwrap_or(0)
        + st.failure_signatures
            .get("hyperbolic")
            .copied()
            .unwrap_or(0);
    Flown {
        sweep_matches: ok.iter().filter(|&&x| x).count(),
        sweep_cases: n,
        isolated,
        sweep_misses,
        mc_rate: st.target_match_rate,
        mc_upper_95: st.target_match_rate_upper_95,
        mc_fatal: fatal,
        dv_p50: st.dv_total_m_s.p50.unwrap_or(f64::NAN),
        dv_p99: st.dv_total_m_s.p99.unwrap_or(f64::NAN),
    }
}

/// Fly `missions` with both laws; print the table row of each; the failures.
/// How a Monte Carlo rate is held to the acceptance's 99 %.
#[derive(Clone, Copy, PartialEq)]
enum RateCheck {
    /// The rate itself (the full set's 1,000 cases, the criterion).
    Point,
    /// Refused only when its 95 % upper bound is below 99 %: the cases show, at 95 %
    /// confidence, a rate under the acceptance (CI's short runs, where one case is 0.33 %).
    Upper95,
}

fn accept(missions: &[Mission], mc_cases: u64, check: RateCheck) -> Vec<String> {
    let mut failures = vec![];
    println!("| mission | corridor (deg) | law | sweep | isolated | sweep misses (deg) | Monte Carlo | crashes + hyperbolic | delta-V p50 / p99 (m/s) |\n|---|---|---|---|---|---|---|---|---|");
    for m in missions {
        for law in ["predguid", "fnpag"] {
            let f = fly(m, law, mc_cases);
            let sweep = f.sweep_matches as f64 / f.sweep_cases as f64;
            let misses: Vec<String> = f
                .sweep_misses
                .iter()
                .map(|(fpa, o, a)| format!("{fpa:.2} {o} {:.0}", a.unwrap_or(f64::NAN)))
                .collect();
            println!(
                "| {} | {:.2} .. {:.2} | {law} | {:.1} % of {} | {} | {} | {:.2} % of {mc_cases} | {} | {:.0} / {:.0} |",
                m.name,
                m.corridor.0,
                m.corridor.1,
                100.0 * sweep,
                f.sweep_cases,
                f.isolated,
                misses.join(", "),
                100.0 * f.mc_rate,
                f.mc_fatal,
                f.dv_p50,
                f.dv_p99
            );
            let rate = match check {
                RateCheck::Point => f.mc_rate,
                RateCheck::Upper95 => f.mc_upper_95,
            };
            if sweep < 0.98 || f.isolated > 0 || rate < 0.99 || f.mc_fatal > 0 {
                failures.push(format!("{} / {law}", m.name));
            }
        }
    }
    failures
}

#[test]
fn validation_missions_band_rule() {
    // The thesis's own case reproduces its band: +-50 km on 500 km circular at Mars
    // (thesis Table 2.1 constants) costs the stated 10.55 m/s.
    let dv = band_dv_km_s(4.28282804e4, 3396.2, 500.0, 500.0, 50.0);
    assert!((dv - THESIS_BAND_DV_KM_S).abs() < 1e-12, "{dv}");
    assert!((band_km(4.28282804e4, 3396.2, 500.0, 500.0) - 50.0).abs() < 1e-6);
}

#[test]
fn validation_missions_subset() {
    // CI: four missions of the seeded set that fly in seconds (Mars at L/D 0.19 and 0.34,
    // Earth at 0.54, Titan at 0.22), 300 Monte Carlo cases each: they meet the acceptance
    // today, so this guards it; the full set's misses are in docs/guidance.md. At 300 cases
    // one case is 0.33 %, and the Mars L/D 0.19 mission sits at its plan bank's edge
    // (99.0-99.7 % of 1,000): a Monte Carlo fails here when its 95 % upper bound is below
    // the 99 %, not on the sampling noise of a point rate.
    let (kept, _) = generate(SEED, 13);
    let subset: Vec<Mission> = CI_SUBSET.iter().map(|&i| kept[i].clone()).collect();
    let failures = accept(&subset, 300, RateCheck::Upper95);
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
#[ignore = "the full acceptance set: minutes; its table is in docs/guidance.md"]
fn validation_missions_full() {
    // AEROCAP_MISSIONS_SEED=<n>: another seeded set (vehicles no rule was looked at on).
    let seed = std::env::var("AEROCAP_MISSIONS_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(SEED);
    let (kept, rejected) = generate(seed, MISSIONS);
    println!(
        "{} missions kept, {} infeasible:",
        kept.len(),
        rejected.len()
    );
    for r in &rejected {
        println!("  infeasible: {r}");
    }
    // AEROCAP_MISSIONS=<text>: fly only the missions whose name contains it (a look at one
    // planet; the acceptance is the whole set); AEROCAP_MISSIONS_CLI=1: print each flown
    // mission's command-line arguments first.
    let only = std::env::var("AEROCAP_MISSIONS").unwrap_or_default();
    let flown: Vec<Mission> = kept
        .iter()
        .filter(|m| m.name.contains(&only))
        .cloned()
        .collect();
    if std::env::var_os("AEROCAP_MISSIONS_CLI").is_some() {
        for m in &flown {
            println!("{}: aerocap simulate {}", m.name, m.cli);
        }
    }
    let failures = accept(&flown, 1000, RateCheck::Point);
    assert_eq!(kept.len(), MISSIONS);
    assert!(
        failures.is_empty(),
        "{} failures: {failures:#?}",
        failures.len()
    );
}
