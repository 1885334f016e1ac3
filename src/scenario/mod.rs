//! Scenario file: TOML, units in every key name, defaults = the thesis baseline embedded in
//! the binary (`data/scenarios/default.toml`). A user file is merged over the defaults, then
//! `--set section.key=value` overrides are applied, then the whole is checked (unknown keys,
//! types, ranges). Every error names the field, its value and the allowed range.

pub mod arrival;
mod dispersions;
mod error;
mod load;
mod mode;
pub mod rules;
mod user_keys;
pub mod validate;

pub use dispersions::{check_nominal, physical_ranges, PhysicalRange, MAX_TRUNCATED_FRACTION};
pub use error::{did_you_mean, ScenarioError};
pub use load::{
    apply_override, from_table, load, load_flying, parse_flying, parse_with_overrides,
    scenario_from_table, DEFAULT_SCENARIO_TOML,
};
pub use mode::{GuidanceMode, MODE_BANK_SCHEDULE, MODE_CONSTANT_BANK};
pub use user_keys::{
    actuator_step_unused, law_table_of, LawsFlown, ACTUATOR_STEP_KEY, SHALLOWEST_ENTRY_FPA_DEG,
};
pub use validate::validate;

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    pub entry: Entry,
    pub planet: PlanetCfg,
    pub atmosphere: AtmosphereCfg,
    pub vehicle: Vehicle,
    pub heating: HeatingCfg,
    pub guidance: GuidanceCfg,
    pub target: Target,
    pub constraints: Constraints,
    pub sim: Sim,
    pub budget: BudgetCfg,
    pub dispersions: DispersionsCfg,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DistributionKind {
    None,
    Normal,
    Uniform,
    TruncatedNormal,
}

/// Where the entry-speed dispersion applies (`dispersions.entry_speed_at`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SpeedDispersedAt {
    /// The interface speed of the entry frame (km/s).
    Interface,
    /// The arrival's hyperbolic excess speed `entry.v_infinity_km_s`: each case's interface
    /// speed is vis-viva's for its drawn v-infinity (docs/physics.md).
    VInfinity,
}

/// How a Monte Carlo spreads its cases over the scalar inputs (`dispersions.sampling`,
/// `crate::campaign::sampling`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Sampling {
    /// Independent draws, one stream per input.
    Random,
    /// Owen-scrambled Sobol points by case index.
    Sobol,
    /// A Latin hypercube over the campaign's case count.
    Lhs,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DispersionsCfg {
    pub sampling: Sampling,
    pub truncation_sigmas: f64,
    pub entry_speed_distribution: DistributionKind,
    pub entry_speed_sigma_km_s: f64,
    pub entry_speed_half_width_km_s: f64,
    pub entry_speed_at: SpeedDispersedAt,
    pub flight_path_angle_distribution: DistributionKind,
    pub flight_path_angle_sigma_deg: f64,
    pub flight_path_angle_half_width_deg: f64,
    pub heading_distribution: DistributionKind,
    pub heading_sigma_deg: f64,
    pub heading_half_width_deg: f64,
    pub latitude_distribution: DistributionKind,
    pub latitude_sigma_deg: f64,
    pub latitude_half_width_deg: f64,
    pub density_bias_distribution: DistributionKind,
    pub density_bias_sigma: f64,
    pub density_bias_half_width: f64,
    pub density_gm_sigma: f64,
    pub density_gm_correlation_length_km: f64,
    /// Per-case density profile weight w ~ N(0, sigma), redrawn outside [-1, 1]: the profile
    /// between the atmosphere table's low (-1), mean (0) and high (+1) envelope.
    pub density_profile_sigma: f64,
    /// Per-case wind factor 1 + x, x ~ N(0, sigma), redrawn below 0, on `atmosphere.wind_scale`.
    pub wind_scale_sigma: f64,
    pub lift_to_drag_scale_distribution: DistributionKind,
    pub lift_to_drag_scale_sigma: f64,
    pub lift_to_drag_scale_half_width: f64,
    pub ballistic_coefficient_scale_distribution: DistributionKind,
    pub ballistic_coefficient_scale_sigma: f64,
    pub ballistic_coefficient_scale_half_width: f64,
    pub nose_radius_distribution: DistributionKind,
    pub nose_radius_sigma_m: f64,
    pub nose_radius_half_width_m: f64,
    /// Navigation errors (normal, 1 sigma per inertial axis; 0 = perfect navigation).
    pub nav_position_sigma_km: f64,
    pub nav_velocity_sigma_m_s: f64,
    pub accel_bias_sigma_m_s2: f64,
    pub accel_scale_sigma: f64,
    pub velocity_random_walk_m_s_sqrt_s: f64,
}

impl DispersionsCfg {
    /// Whether any navigation error is dispersed.
    pub fn navigation_dispersed(&self) -> bool {
        self.nav_position_sigma_km > 0.0
            || self.nav_velocity_sigma_m_s > 0.0
            || self.accel_bias_sigma_m_s2 > 0.0
            || self.accel_scale_sigma > 0.0
            || self.velocity_random_walk_m_s_sqrt_s > 0.0
    }
}

/// One parameter's distribution (additive draw around zero).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dist {
    pub kind: DistributionKind,
    pub sigma: f64,
    pub half_width: f64,
}

impl DispersionsCfg {
    /// (name, unit suffix of its keys, distribution) for every dispersed parameter, in draw order.
    pub fn parameters(&self) -> [(&'static str, &'static str, Dist); 8] {
        let d = |kind, sigma, half_width| Dist {
            kind,
            sigma,
            half_width,
        };
        [
            (
                "entry_speed",
                "_km_s",
                d(
                    self.entry_speed_distribution,
                    self.entry_speed_sigma_km_s,
                    self.entry_speed_half_width_km_s,
                ),
            ),
            (
                "flight_path_angle",
                "_deg",
                d(
                    self.flight_path_angle_distribution,
                    self.flight_path_angle_sigma_deg,
                    self.flight_path_angle_half_width_deg,
                ),
            ),
            (
                "heading",
                "_deg",
                d(
                    self.heading_distribution,
                    self.heading_sigma_deg,
                    self.heading_half_width_deg,
                ),
            ),
            (
                "latitude",
                "_deg",
                d(
                    self.latitude_distribution,
                    self.latitude_sigma_deg,
                    self.latitude_half_width_deg,
                ),
            ),
            (
                "density_bias",
                "",
                d(
                    self.density_bias_distribution,
                    self.density_bias_sigma,
                    self.density_bias_half_width,
                ),
            ),
            (
                "lift_to_drag_scale",
                "",
                d(
                    self.lift_to_drag_scale_distribution,
                    self.lift_to_drag_scale_sigma,
                    self.lift_to_drag_scale_half_width,
                ),
            ),
            (
                "ballistic_coefficient_scale",
                "",
                d(
                    self.ballistic_coefficient_scale_distribution,
                    self.ballistic_coefficient_scale_sigma,
                    self.ballistic_coefficient_scale_half_width,
                ),
            ),
            (
                "nose_radius",
                "_m",
                d(
                    self.nose_radius_distribution,
                    self.nose_radius_sigma_m,
                    self.nose_radius_half_width_m,
                ),
            ),
        ]
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum EntryFrame {
    Inertial,
    Relative,
    Thesis,
}

impl EntryFrame {
    /// The name `entry.frame` takes.
    pub fn name(self) -> &'static str {
        match self {
            EntryFrame::Inertial => "inertial",
            EntryFrame::Relative => "relative",
            EntryFrame::Thesis => "thesis",
        }
    }
    /// An axis label of the entry speed as this frame reads it.
    pub fn speed_axis_label(self) -> String {
        format!("entry speed ({} frame) [km/s]", self.name())
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Entry {
    pub frame: EntryFrame,
    pub altitude_km: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inertial_speed_km_s: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub relative_speed_km_s: Option<f64>,
    /// Hyperbolic excess speed of the arrival, km/s: when set, the interface speed of the
    /// frame flown follows from it (`arrival`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub v_infinity_km_s: Option<f64>,
    pub flight_path_angle_deg: f64,
    pub heading_deg: f64,
    pub latitude_deg: f64,
    pub longitude_deg: f64,
}

impl Entry {
    /// The entry speed of the convention the scenario flies (`relative_speed_km_s` in the
    /// relative frame, `inertial_speed_km_s` otherwise); NaN when that key is unset.
    pub fn speed_km_s(&self) -> f64 {
        match self.frame {
            EntryFrame::Relative => self.relative_speed_km_s.unwrap_or(f64::NAN),
            _ => self.inertial_speed_km_s.unwrap_or(f64::NAN),
        }
    }

    /// Set the entry speed of the convention the scenario flies (an arrival speed it came
    /// from no longer holds).
    pub fn set_speed_km_s(&mut self, speed_km_s: f64) {
        self.v_infinity_km_s = None;
        match self.frame {
            EntryFrame::Relative => self.relative_speed_km_s = Some(speed_km_s),
            _ => self.inertial_speed_km_s = Some(speed_km_s),
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanetCfg {
    /// `data/planets/<name>.toml` is merged over the default before the user's keys.
    pub name: String,
    pub radius_km: f64,
    pub mu_km3_s2: f64,
    pub rotation_rate_rad_s: f64,
    pub j2: f64,
    pub j3: f64,
    pub j4: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum AtmosphereKind {
    Cospar,
    Table,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AtmosphereCfg {
    pub enabled: bool,
    pub model: AtmosphereKind,
    pub table_file: String,
    pub interface_altitude_km: f64,
    pub density_scale: f64,
    /// CSV altitude_km,east_m_s,north_m_s of wind relative to the co-rotating atmosphere
    /// ("" = still air).
    pub wind_table_file: String,
    /// Multiplies the wind table (each Monte Carlo case draws its own around this).
    pub wind_scale: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Vehicle {
    pub mass_kg: f64,
    pub reference_area_m2: f64,
    pub ballistic_coefficient_kg_m2: f64,
    pub lift_to_drag: f64,
    pub nose_radius_m: f64,
    /// Bank actuator limits (0 = no limit; both 0 = ideal, the thesis's behaviour).
    pub max_bank_rate_deg_s: f64,
    pub max_bank_accel_deg_s2: f64,
}

impl Vehicle {
    /// The actuator limits in the kernels' units.
    pub fn bank_limits(&self) -> aerocap_kernels::actuator::BankLimits {
        aerocap_kernels::actuator::BankLimits {
            max_rate_rad_s: self.max_bank_rate_deg_s.to_radians(),
            max_accel_rad_s2: self.max_bank_accel_deg_s2.to_radians(),
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum HeatingKind {
    Fuhry,
    SuttonGraves,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HeatingCfg {
    pub model: HeatingKind,
    /// Sutton-Graves constant of the planet's gas, kg^0.5/m (model = "sutton-graves").
    pub sutton_graves_k_si: f64,
}

/// `[guidance]`: the mode, the open-loop programs, and one table per closed-loop law
/// (`[guidance.<law>]`, defaults in `data/guidance/<law>.toml`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GuidanceCfg {
    pub mode: GuidanceMode,
    pub constant_bank_deg: f64,
    pub bank_schedule_time_s: Vec<f64>,
    pub bank_schedule_deg: Vec<f64>,
    /// The law tables (checked against the registry by `validate`: anything else in
    /// `[guidance]` is an unknown key).
    #[serde(flatten)]
    pub laws: BTreeMap<String, toml::Value>,
}

impl GuidanceCfg {
    /// Closed loop: the mode names a registered law.
    pub fn is_closed_loop(&self) -> bool {
        self.mode.law().is_some()
    }
    /// The table `[guidance.<law>]`.
    pub fn law_table(&self, law: &str) -> Option<&toml::Table> {
        self.laws.get(law).and_then(|v| v.as_table())
    }
    /// Mutable access to one key of a law's table (tests and studies vary constants).
    pub fn set_law_value(&mut self, law: &str, key: &str, value: toml::Value) {
        if let Some(toml::Value::Table(t)) = self.laws.get_mut(law) {
            t.insert(key.to_string(), value);
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Target {
    pub apoapsis_altitude_km: f64,
    pub periapsis_altitude_km: f64,
    pub apoapsis_tolerance_km: f64,
    /// Which plane the final orbit should lie in (thesis eq. 4.7's n_dp).
    pub plane: TargetPlaneKind,
    /// The target plane when `plane = "inclination"`: inclination and ascending node
    /// (right ascension in the inertial frame at entry), deg.
    pub inclination_deg: f64,
    pub node_deg: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TargetPlaneKind {
    /// The plane of `target.inclination_deg` and `target.node_deg`.
    Inclination,
    /// The entry orbit's plane (inertial r0 x v0 of each case).
    Entry,
}

/// How the orbit after exit is carried to its first apoapsis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CoastKind {
    /// Numerical coast under the planet's zonal gravity (`aerocap_kernels::coast`).
    Zonal,
    /// The two-body orbit of the exit state (the thesis's AECASIM reading).
    TwoBody,
}

/// How the truth is integrated (`sim.integrator`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum IntegratorKind {
    /// Fixed-step classical RK4 at `sim.step_s` (thesis section 3.4.3).
    Rk4,
    /// Dormand-Prince 5(4), each lane on its own error-controlled step sequence.
    Adaptive,
}

impl From<CoastKind> for aerocap_kernels::coast::Coast {
    fn from(k: CoastKind) -> Self {
        match k {
            CoastKind::Zonal => aerocap_kernels::coast::Coast::Zonal,
            CoastKind::TwoBody => aerocap_kernels::coast::Coast::TwoBody,
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Constraints {
    pub max_g_load: f64,
    pub max_heat_flux_w_cm2: f64,
    pub max_heat_load_kj_cm2: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sim {
    pub step_s: f64,
    pub max_time_s: f64,
    pub stop_at_exit: bool,
    pub coast: CoastKind,
    pub integrator: IntegratorKind,
    /// Adaptive truth: velocity error allowed per step, km/s (position: 1000 s times it, km).
    pub adaptive_tolerance_km_s: f64,
    /// Adaptive truth: longest step, s.
    pub adaptive_max_step_s: f64,
    pub lanes_per_group: u32,
    pub threads: u32,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BudgetCfg {
    pub earth_mu_km3_s2: f64,
    pub earth_radius_km: f64,
    pub earth_parking_altitude_km: f64,
    pub earth_v_infinity_km_s: f64,
    pub mars_v_infinity_km_s: f64,
    pub isp_s: f64,
    pub exit_apoapsis_altitude_km: f64,
    pub exit_apoapsis_speed_km_s: f64,
    pub lateral_dv_km_s: f64,
    pub plane_change_inclinations_deg: Vec<f64>,
    pub time_to_final_orbit_s: f64,
}

impl Scenario {
    /// The embedded thesis baseline.
    pub fn default_thesis() -> Scenario {
        parse_with_overrides(None, &[]).expect("embedded default scenario is valid")
    }

    /// The scenario as TOML (for `aerocap scenario` and Parquet metadata).
    pub fn to_toml(&self) -> String {
        toml::to_string(self)
            .unwrap_or_else(|e| format!("# scenario could not be serialised: {e}\n"))
    }
}
