//! Report text computed from one run: the scenario's description and figure captions built
//! from the trajectory's own numbers (no sentence states what the run did not compute).

use crate::engine::{Summary, Trajectory, TrajectoryRow};
use crate::scenario::{EntryFrame, Scenario};

/// One line naming the scenario: the embedded default or a user's, with its entry and vehicle.
pub fn describe_scenario(s: &Scenario) -> String {
    let which = if *s == Scenario::default_thesis() {
        "the embedded default scenario (the thesis baseline)"
    } else {
        "a user scenario"
    };
    let frame = match s.entry.frame {
        EntryFrame::Thesis => "thesis entry convention",
        EntryFrame::Inertial => "inertial",
        EntryFrame::Relative => "planet-relative",
    };
    let v = &s.vehicle;
    let actuator = if v.max_bank_rate_deg_s == 0.0 && v.max_bank_accel_deg_s2 == 0.0 {
        "ideal bank actuator".to_string()
    } else {
        format!(
            "bank actuator {} deg/s, {} deg/s^2 (0 = unlimited)",
            v.max_bank_rate_deg_s, v.max_bank_accel_deg_s2
        )
    };
    format!(
        "{which}: {:.3} km/s, {} deg ({frame}), L/D {}, beta {} kg/m^2, guidance {}, {actuator}",
        s.entry.speed_km_s(),
        s.entry.flight_path_angle_deg,
        v.lift_to_drag,
        v.ballistic_coefficient_kg_m2,
        s.guidance.mode
    )
}

/// The row where `f` is largest, with its value.
pub fn peak(rows: &[TrajectoryRow], f: impl Fn(&TrajectoryRow) -> f64) -> Option<(f64, f64)> {
    rows.iter()
        .map(|r| (r.time_s, f(r)))
        .filter(|(_, y)| y.is_finite())
        .max_by(|a, b| a.1.total_cmp(&b.1))
}

/// "1 reversal", "3 reversals".
pub fn reversals(n: u32) -> String {
    format!("{n} reversal{}", if n == 1 { "" } else { "s" })
}

fn fmt_value(x: f64, digits: usize, sci: bool) -> String {
    if sci {
        format!("{x:.digits$e}")
    } else {
        format!("{x:.digits$}")
    }
}

/// Captions for the model-assessment figures, from the flown trajectory and its summary.
pub struct Describe<'a> {
    tr: &'a Trajectory,
    s: &'a Summary,
}

impl<'a> Describe<'a> {
    pub fn new(tr: &'a Trajectory, s: &'a Summary) -> Self {
        Describe { tr, s }
    }

    fn min_row(&self) -> Option<&TrajectoryRow> {
        self.tr
            .rows
            .iter()
            .min_by(|a, b| a.altitude_km.total_cmp(&b.altitude_km))
    }

    fn phase_text(&self) -> String {
        match self.s.phase_change_time_s {
            Some(t) => format!("the phase change at {t:.0} s"),
            None => "no phase change".to_string(),
        }
    }

    /// Time spent within 1 km of the lowest altitude (the cruise, when there is one).
    fn cruise_span_s(&self) -> f64 {
        let lo = self.s.min_altitude_km;
        let near: Vec<f64> = self
            .tr
            .rows
            .iter()
            .filter(|r| r.altitude_km <= lo + 1.0)
            .map(|r| r.time_s)
            .collect();
        match (near.first(), near.last()) {
            (Some(a), Some(b)) => b - a,
            _ => 0.0,
        }
    }

    pub fn altitude(&self) -> String {
        let t = self.min_row().map_or(f64::NAN, |r| r.time_s);
        format!(
            "Altitude vs time (figure 4.7): lowest {:.1} km at {t:.0} s, {}, {}.",
            self.s.min_altitude_km,
            self.phase_text(),
            match self.s.exit_time_s {
                Some(e) => format!("atmospheric exit at {e:.0} s"),
                None => format!("no exit ({})", self.s.outcome.as_str()),
            }
        )
    }

    pub fn cruise(&self) -> String {
        format!(
            "Magnified below 60 km (figure 4.8): {:.0} s within 1 km of the lowest altitude ({:.1} km).",
            self.cruise_span_s(),
            self.s.min_altitude_km
        )
    }

    pub fn bank(&self) -> String {
        let cmd: Vec<f64> = self
            .tr
            .rows
            .iter()
            .map(|r| r.commanded_bank_deg.abs())
            .collect();
        let lo = cmd.iter().cloned().fold(f64::INFINITY, f64::min);
        let hi = cmd.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        let after = self
            .s
            .phase_change_time_s
            .and_then(|t| self.tr.rows.iter().find(|r| r.time_s > t + 1.0))
            .map(|r| {
                format!(
                    "; {:.1} deg just after {}",
                    r.commanded_bank_deg.abs(),
                    self.phase_text()
                )
            })
            .unwrap_or_default();
        format!(
            "Commanded bank (figure 4.9): magnitude between {lo:.1} and {hi:.1} deg, {}{after}.",
            reversals(self.s.bank_reversals)
        )
    }

    pub fn lateral(&self, sc: &Scenario) -> String {
        let (t, v) =
            peak(&self.tr.rows, |r| r.lateral_speed_km_s.abs()).unwrap_or((f64::NAN, f64::NAN));
        let margin = sc
            .guidance
            .law_table(sc.guidance.mode.as_str())
            .and_then(|t| t.get("lateral_margin"))
            .and_then(|m| m.as_float());
        let corridor = margin.map_or(String::new(), |m| {
            format!(" against the corridor of {m} x inertial speed")
        });
        format!(
            "Lateral velocity (figure 4.10): largest magnitude {v:.3} km/s at {t:.0} s, {}{corridor}; final inclination {} deg.",
            reversals(self.s.bank_reversals),
            self.s.inclination_deg.map_or("-".to_string(), |i| format!("{i:.2}"))
        )
    }

    pub fn speed(&self) -> String {
        let rows = &self.tr.rows;
        let (first, last) = match (rows.first(), rows.last()) {
            (Some(a), Some(b)) => (a.speed_inertial_km_s, b.speed_inertial_km_s),
            _ => (f64::NAN, f64::NAN),
        };
        let (t, vmax) = peak(rows, |r| r.speed_inertial_km_s).unwrap_or((f64::NAN, f64::NAN));
        format!(
            "Inertial speed (figure 4.11): {first:.3} km/s at entry, peak {vmax:.3} km/s at {t:.0} s, {last:.3} km/s at the end of the record."
        )
    }

    pub fn energy(&self) -> String {
        let rows = &self.tr.rows;
        let e0 = rows.first().map_or(f64::NAN, |r| r.specific_energy_mj_kg);
        let e1 = rows.last().map_or(f64::NAN, |r| r.specific_energy_mj_kg);
        let sign = |e: f64| if e > 0.0 { "hyperbolic" } else { "bound" };
        format!(
            "Two-body energy (figure 4.12): {e0:.3} MJ/kg ({}) at entry, {e1:.3} MJ/kg ({}) at the end.",
            sign(e0),
            sign(e1)
        )
    }

    pub fn peak(
        &self,
        label: &str,
        f: impl Fn(&TrajectoryRow) -> f64,
        unit: &str,
        digits: usize,
        sci: bool,
    ) -> String {
        match peak(&self.tr.rows, f) {
            Some((t, y)) => format!(
                "{label}: peak {} {unit} at {t:.0} s.",
                fmt_value(y, digits, sci)
            ),
            None => format!("{label}: no finite values."),
        }
    }

    /// A peak next to the thesis's bound, saying which side of it this run is.
    pub fn compare_peak(
        &self,
        label: &str,
        f: impl Fn(&TrajectoryRow) -> f64,
        unit: &str,
        digits: usize,
        thesis_bound: f64,
        thesis_text: &str,
    ) -> String {
        match peak(&self.tr.rows, f) {
            Some((t, y)) => format!(
                "{label}: peak {y:.digits$} {unit} at {t:.0} s, {} the thesis's {thesis_bound} (it reports {thesis_text}).",
                if y < thesis_bound { "below" } else { "above" }
            ),
            None => format!("{label}: no finite values."),
        }
    }
}
