//! Targeting (thesis 3.3.8, figure 3.9) and its corrector (3.3.9, figure 3.10).
//!
//! The search runs in c = cos(bank): more c = more lift up = higher apoapsis. A prediction
//! is *high* (apoapsis above target), *low*, or a *capture* (never leaves: apoapsis -inf).
//! One [`Corrector`] lives for one targeting pass (its counters are re-initialised each pass).
//! Corrector cases, in the flow chart's order:
//! 1. first run: the last guess;
//! 2. bracketed, some low: interpolate high/low to the target;
//! 3. bracketed, no low, one high: interpolate high/capture (bisection: capture has no apoapsis);
//! 4. bracketed, no low, several highs: extrapolate the two highs, falling back to case 3 if
//!    that reaches the capture side;
//! 5. not bracketed, one good: smart guess +-1 deg;
//! 6. not bracketed, two or more goods: extrapolate the last two goods;
//! 7. only captures: march out of capture by raising c.

use super::PredGuidParams;

/// Misses beyond this are clipped before interpolation (a hyperbolic prediction is +inf).
const MISS_CLIP_KM: f64 = 1.0e5;

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Step {
    /// Predict the apoapsis for this cos(bank).
    Predict(f64),
    /// Done: the desired cos(bank).
    Done(f64),
}

#[derive(Debug, Clone, PartialEq)]
pub struct Corrector {
    run: u32,
    tol_km: f64,
    c_min: f64,
    c_max: f64,
    current: f64,
    /// Latest and previous high (c, miss).
    high: Option<(f64, f64)>,
    prev_high: Option<(f64, f64)>,
    n_high: u32,
    low: Option<(f64, f64)>,
    n_low: u32,
    /// Largest c that captured.
    capture: Option<f64>,
    /// Last two good predictions (c, miss), newest last.
    goods: [Option<(f64, f64)>; 2],
    n_good: u32,
}

fn secant(a: (f64, f64), b: (f64, f64)) -> Option<f64> {
    let d = b.1 - a.1;
    let c = a.0 - a.1 * (b.0 - a.0) / d;
    (d != 0.0 && c.is_finite()).then_some(c)
}

impl Corrector {
    /// Start a targeting pass at inertial speed `speed_km_s` from the last desired cos(bank).
    pub fn new(p: &PredGuidParams, speed_km_s: f64, last_cos: f64) -> (Corrector, Step) {
        let c_min = p.bank_max_rad.cos();
        let c_max = p.bank_min_rad.cos();
        let first = last_cos.clamp(c_min, c_max); // case 1: the last guess
        let c = Corrector {
            run: 0,
            tol_km: p.miss_tolerance_km_per_km_s * speed_km_s,
            c_min,
            c_max,
            current: first,
            high: None,
            prev_high: None,
            n_high: 0,
            low: None,
            n_low: 0,
            capture: None,
            goods: [None, None],
            n_good: 0,
        };
        (c, Step::Predict(first))
    }

    pub fn tolerance_km(&self) -> f64 {
        self.tol_km
    }

    fn bracketed(&self) -> bool {
        self.high.is_some() && (self.low.is_some() || self.capture.is_some())
    }

    /// The corrector proper: the next c to try from what is known.
    fn guess(&self, p: &PredGuidParams) -> f64 {
        let g = if self.bracketed() {
            let (h, cap) = (self.high.unwrap(), self.capture);
            if let (true, Some(l)) = (self.n_low > 0, self.low) {
                secant(h, l).unwrap_or(0.5 * (h.0 + l.0)) // case 2
            } else if self.n_high == 1 {
                0.5 * (h.0 + cap.unwrap()) // case 3
            } else {
                let cap = cap.unwrap();
                match self.prev_high.and_then(|ph| secant(ph, h)) {
                    Some(x) if x > cap => x, // case 4
                    _ => 0.5 * (h.0 + cap),  // "bank >= capture bank": back to case 3
                }
            }
        } else if self.n_good == 1 {
            // case 5: smart guess, +-1 deg of bank from the good one.
            let (c, miss) = self.goods[1].unwrap();
            let bank = c.clamp(-1.0, 1.0).acos();
            let step = if miss > 0.0 {
                p.smart_guess_step_rad
            } else {
                -p.smart_guess_step_rad
            };
            (bank + step).cos()
        } else if self.n_good >= 2 {
            let (a, b) = (self.goods[0].unwrap(), self.goods[1].unwrap());
            // case 6; a flat response gives no secant: step towards the target instead.
            let toward = if b.1 > 0.0 {
                -p.capture_march_cos_step
            } else {
                p.capture_march_cos_step
            };
            secant(a, b).unwrap_or(b.0 + toward)
        } else {
            self.capture.unwrap_or(self.current) + p.capture_march_cos_step // case 7
        };
        g.clamp(self.c_min, self.c_max)
    }

    /// Feed the predicted apoapsis altitude (km; -inf = capture, +inf = hyperbolic) of the
    /// current guess; returns the next step of figure 3.9.
    pub fn feed(&mut self, p: &PredGuidParams, apoapsis_km: f64) -> Step {
        self.run += 1;
        let c = self.current;
        let captured = apoapsis_km == f64::NEG_INFINITY || apoapsis_km.is_nan();
        let miss = (apoapsis_km - p.target_apoapsis_altitude_km).clamp(-MISS_CLIP_KM, MISS_CLIP_KM);
        if !captured && miss.abs() < self.tol_km {
            return Step::Done(c);
        }
        // Already at a limit and still on the wrong side: full lift down / up.
        if !captured && miss > 0.0 && c <= self.c_min + 1e-12 {
            return Step::Done(self.c_min);
        }
        if (captured || miss < 0.0) && c >= self.c_max - 1e-12 {
            return Step::Done(self.c_max);
        }
        if captured {
            self.capture = Some(self.capture.map_or(c, |x: f64| x.max(c)));
        } else {
            self.goods = [self.goods[1], Some((c, miss))];
            self.n_good += 1;
            if miss > 0.0 {
                self.prev_high = self.high;
                self.high = Some((c, miss));
                self.n_high += 1;
            } else {
                self.low = Some((c, miss));
                self.n_low += 1;
            }
        }
        let next = self.guess(p);
        if self.bracketed() {
            let other = self.low.map(|l| l.0).or(self.capture).unwrap();
            let gap = (self.high.unwrap().0.clamp(-1.0, 1.0).acos()
                - other.clamp(-1.0, 1.0).acos())
            .abs();
            if gap < p.bank_tolerance_rad {
                return Step::Done(next);
            }
        }
        if self.run >= p.max_corrector_iterations {
            return Step::Done(next); // last guess from the corrector, not predicted
        }
        self.current = next;
        Step::Predict(next)
    }
}
