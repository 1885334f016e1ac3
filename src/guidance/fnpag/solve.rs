//! One-dimensional searches driven by predictions: each step either asks for a prediction
//! at some x or finishes with the answer. A miss beyond `MISS_CLIP_KM` (hyperbolic +inf, no
//! exit -inf) is "clipped": it orders the bracket by its sign but carries no slope, so
//! interpolation never leans on it (bisection instead). Away from a no-exit point an
//! unbracketed search steps by the miss that point is known to be below
//! (`SearchSpec::clip_bound`: an apoapsis at the interface) over a known slope, else (and
//! from a hyperbolic point) by a probe; the step doubles while the points stay clipped.

/// Misses are clipped to +-this, km.
pub const MISS_CLIP_KM: f64 = 1.0e5;

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Step {
    Predict(f64),
    Done(f64),
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Point {
    x: f64,
    f: f64,
    clipped: bool,
}

/// How one search runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchSpec {
    pub x_min: f64,
    pub x_max: f64,
    /// Converged when |f| is below this...
    pub tol_f: f64,
    /// ...or below this fraction of the first unclipped |f| (the cycle's new information:
    /// solving far below what the next cycle will change gains nothing).
    pub rel_tol_f: f64,
    /// Converged when the bracket is this narrow.
    pub tol_x: f64,
    pub max_iter: u32,
    /// Slope df/dx to use before two unclipped points are known.
    pub warm_slope: Option<f64>,
    /// Step away from a clipped point when no slope is known (doubles each time).
    pub probe: f64,
    /// A no-exit point's true miss is below this (< 0): over a slope, the step away from it.
    pub clip_bound: f64,
    /// The last step of the previous cycle's search when all its points were clipped on one
    /// side ([`RootSearch::clipped_step`]): this search's steps away from a clipped point
    /// go on doubling from it instead of starting again from the bound over the slope.
    pub carried_step: Option<f64>,
}

/// Root of an increasing f(x) on [x_min, x_max] from a first guess, with a warm slope from
/// the previous guidance cycle: Newton with the warm slope, secant, then Illinois regula
/// falsi once a sign change is bracketed (bisection where an end is clipped); the ends
/// saturate when f keeps one sign there.
#[derive(Debug, Clone, PartialEq)]
pub struct RootSearch {
    spec: SearchSpec,
    /// The tolerance in f of this search (`tol_f`, relaxed by the first point).
    tol_f: f64,
    iter: u32,
    warm_slope: Option<f64>,
    /// The step away from a clipped point (doubles each time).
    probe: Option<f64>,
    current: f64,
    lo: Option<Point>,
    hi: Option<Point>,
    /// The last two unclipped points, newest last.
    good: [Option<Point>; 2],
    /// Which end the last point replaced (-1 lo, +1 hi): the Illinois rule halves the other
    /// end's value when the same end is replaced twice running.
    side: i8,
    best: Option<Point>,
    /// Ended at a bound still on its wrong side (no root in the bracket).
    saturated: bool,
    /// Ended with the bracket narrower than `tol_x` (as converged as x can be).
    narrow: bool,
}

fn slope(a: Point, b: Point) -> Option<f64> {
    let d = (b.f - a.f) / (b.x - a.x);
    (d.is_finite() && d > 0.0).then_some(d)
}

impl RootSearch {
    pub fn new(x0: f64, spec: SearchSpec) -> (RootSearch, Step) {
        let x0 = x0.clamp(spec.x_min, spec.x_max);
        let s = RootSearch {
            spec,
            tol_f: spec.tol_f,
            iter: 0,
            warm_slope: spec.warm_slope.filter(|d| d.is_finite() && *d > 0.0),
            probe: spec.carried_step.filter(|s| s.is_finite() && *s > 0.0),
            current: x0,
            lo: None,
            hi: None,
            good: [None, None],
            side: 0,
            best: None,
            saturated: false,
            narrow: false,
        };
        (s, Step::Predict(x0))
    }

    /// The slope of the last two unclipped points (the next cycle's warm start).
    pub fn slope(&self) -> Option<f64> {
        slope(self.good[0]?, self.good[1]?)
    }

    /// The first prediction already met the tolerance.
    pub fn met_at_first(&self) -> bool {
        self.iter == 1 && self.best.is_some_and(|b| b.f.abs() <= self.tol_f)
    }

    /// The last step away from a clipped point, when every point of this search was clipped
    /// on the same side and it ended without saturating (the next cycle's carried step):
    /// the root lies further than the search got, so the next one must not crawl back up
    /// from the bound over a slope measured elsewhere.
    pub fn clipped_step(&self) -> Option<f64> {
        let one_sided = self.lo.is_some() != self.hi.is_some();
        let all_clipped = self.best.is_some_and(|b| b.clipped);
        (one_sided && all_clipped && !self.saturated && !self.narrow)
            .then_some(self.probe)
            .flatten()
    }

    /// The width of the final bracket (the next cycle's probe), when both ends were found.
    pub fn bracket_width(&self) -> Option<f64> {
        Some((self.hi?.x - self.lo?.x).abs())
    }

    /// The slope to step with: this search's secant, else the warm one.
    fn known_slope(&self) -> Option<f64> {
        self.slope().or(self.warm_slope)
    }

    /// The answer when the search stops early: the point closest to the target, unless every
    /// point so far was clipped, in which case the furthest one towards the root (f is
    /// increasing: beyond the largest x for a capture, below the smallest for hyperbolic).
    fn answer(&self) -> f64 {
        let best = self.best.expect("fed");
        if !best.clipped {
            return best.x;
        }
        match (self.lo, self.hi) {
            (Some(l), None) => l.x,
            (None, Some(h)) => h.x,
            (Some(l), Some(h)) => 0.5 * (l.x + h.x),
            (None, None) => best.x,
        }
    }

    fn clamp(&self, x: f64) -> f64 {
        x.clamp(self.spec.x_min, self.spec.x_max)
    }

    fn next_x(&mut self, p: Point) -> f64 {
        if let (Some(l), Some(h)) = (self.lo, self.hi) {
            let mid = 0.5 * (l.x + h.x);
            if l.clipped || h.clipped {
                return mid;
            }
            let c = l.x - l.f * (h.x - l.x) / (h.f - l.f);
            let inside = c.is_finite() && c > l.x.min(h.x) && c < l.x.max(h.x);
            return if inside { c } else { mid };
        }
        if let Some(d) = self.known_slope() {
            if !p.clipped {
                return self.clamp(p.x - p.f / d);
            }
        }
        // Away from a clipped point: the least distance its bound implies over the slope,
        // else the probe; doubling while the points stay clipped.
        let step = match (self.probe, self.known_slope()) {
            (Some(s), _) => 2.0 * s,
            (None, Some(d)) if p.clipped && p.f < 0.0 => {
                (self.spec.clip_bound.abs() / d).max(self.spec.tol_x)
            }
            (None, _) => self.spec.probe,
        };
        self.probe = Some(step);
        self.clamp(if p.f > 0.0 { p.x - step } else { p.x + step })
    }

    /// Both ends of a sign change are known (the answer lies within the bracket).
    pub fn bracketed(&self) -> bool {
        self.lo.is_some() && self.hi.is_some()
    }

    /// Bracketed against a clipped end (a cliff: no exit or a hyperbola on one side).
    pub fn on_a_cliff(&self) -> bool {
        matches!((self.lo, self.hi), (Some(l), Some(h)) if l.clipped || h.clipped)
    }

    /// The search stopped before reaching the tolerance with a root still possible in the
    /// bracket (out of iterations or steps): worth continuing next cycle. A saturated search
    /// (no root in the bracket) or a converged one is not.
    pub fn unfinished(&self) -> bool {
        !self.saturated && !self.narrow && self.best.is_none_or(|b| b.f.abs() > self.tol_f)
    }

    /// Feed f at the current x.
    pub fn feed(&mut self, f: f64) -> Step {
        let x = self.current;
        let clipped = f.is_nan() || f.abs() >= MISS_CLIP_KM;
        let f = if f.is_nan() {
            -MISS_CLIP_KM
        } else {
            f.clamp(-MISS_CLIP_KM, MISS_CLIP_KM)
        };
        let p = Point { x, f, clipped };
        self.iter += 1;
        if !clipped && self.best.is_none_or(|b| b.clipped) {
            self.tol_f = self.tol_f.max(self.spec.rel_tol_f * f.abs());
        }
        if self.best.is_none_or(|b| f.abs() < b.f.abs()) {
            self.best = Some(p);
        }
        if f.abs() <= self.tol_f {
            return Step::Done(x);
        }
        // Saturated: at an end and still on its wrong side.
        if (f > 0.0 && x <= self.spec.x_min) || (f < 0.0 && x >= self.spec.x_max) {
            self.saturated = true;
            return Step::Done(x);
        }
        if f < 0.0 {
            if let (-1, Some(h)) = (self.side, self.hi.as_mut()) {
                h.f *= 0.5;
            }
            self.lo = Some(p);
            self.side = -1;
        } else {
            if let (1, Some(l)) = (self.side, self.lo.as_mut()) {
                l.f *= 0.5;
            }
            self.hi = Some(p);
            self.side = 1;
        }
        if !clipped {
            self.good = [self.good[1], Some(p)];
        }
        let best = self.answer();
        if let (Some(l), Some(h)) = (self.lo, self.hi) {
            if (h.x - l.x).abs() < self.spec.tol_x {
                // The end on the exit side of a cliff; else the closer end.
                self.narrow = true;
                let end = match (l.clipped, h.clipped) {
                    (true, false) => h.x,
                    (false, true) => l.x,
                    (true, true) => 0.5 * (l.x + h.x),
                    _ if l.f.abs() < h.f.abs() => l.x,
                    _ => h.x,
                };
                return Step::Done(end);
            }
        }
        if self.iter >= self.spec.max_iter {
            return Step::Done(best);
        }
        let n = self.next_x(p);
        if (n - x).abs() < 1e-12 {
            return Step::Done(best);
        }
        self.current = n;
        Step::Predict(n)
    }
}

/// Minimum of a cost J(x) near x0 by one parabola through J(x0 - d), J(x0), J(x0 + d): the
/// vertex, limited to +-`max_step`; a concave or flat fit steps towards the lower side.
pub fn parabola_step(x0: f64, d: f64, j_minus: f64, j0: f64, j_plus: f64, max_step: f64) -> f64 {
    let curv = j_plus - 2.0 * j0 + j_minus;
    let slope = j_plus - j_minus;
    let step = if curv > 0.0 && curv.is_finite() && slope.is_finite() {
        -0.5 * d * slope / curv
    } else if j_plus < j_minus {
        max_step
    } else if j_minus < j_plus {
        -max_step
    } else {
        0.0
    };
    x0 + step.clamp(-max_step, max_step)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(max_iter: u32) -> SearchSpec {
        SearchSpec {
            x_min: 0.0,
            x_max: 20.0,
            tol_f: 0.5,
            rel_tol_f: 0.0,
            tol_x: 1e-6,
            max_iter,
            warm_slope: Some(1.0),
            probe: 1.0,
            clip_bound: -2.0,
            carried_step: None,
        }
    }

    /// Out of iterations after a sign change: unfinished and bracketed (f(x) = x - 10 from
    /// x0 = 0 with the warm slope 0.5: Newton to 20 overshoots, +10); before one: not. On a
    /// cliff only when an end is clipped.
    #[test]
    fn a_sign_change_brackets_the_search() {
        let mut sp = spec(2);
        sp.warm_slope = Some(0.5);
        let (mut rs, _) = RootSearch::new(0.0, sp);
        assert_eq!(rs.feed(-10.0), Step::Predict(20.0));
        assert!(!rs.bracketed());
        assert!(matches!(rs.feed(10.0), Step::Done(_)));
        assert!(rs.bracketed() && rs.unfinished() && !rs.on_a_cliff());
        // The same with no exit at 0 (clipped): a bracket against a cliff.
        let (mut rs, _) = RootSearch::new(0.0, sp);
        assert!(matches!(rs.feed(f64::NAN), Step::Predict(_)));
        assert!(matches!(rs.feed(10.0), Step::Done(_)));
        assert!(rs.bracketed() && rs.on_a_cliff());
    }

    /// A search out of iterations is unfinished; a converged or saturated one is not.
    #[test]
    fn unfinished_only_when_a_root_may_remain() {
        // f(x) = x - 10 on [0, 20] from x0 = 0 with one iteration allowed: out of iterations.
        let (mut rs, _) = RootSearch::new(0.0, spec(1));
        assert!(matches!(rs.feed(-10.0), Step::Done(_)));
        assert!(rs.unfinished());
        // Converged at once.
        let (mut rs, _) = RootSearch::new(10.2, spec(4));
        assert!(matches!(rs.feed(0.2), Step::Done(_)));
        assert!(!rs.unfinished());
        assert!(rs.met_at_first());
        // Saturated: at the upper end and still below the root.
        let (mut rs, _) = RootSearch::new(20.0, spec(4));
        assert!(matches!(rs.feed(-3.0), Step::Done(_)));
        assert!(!rs.unfinished());
    }

    /// A cliff: no exit (clipped) below x = 10, a 500 km overshoot above (the switch
    /// time's ill-conditioning, thousands of km per second, at its extreme): a bracket
    /// narrower than tol_x ends the search as converged in x, though |f| stays above tol_f.
    #[test]
    fn a_bracket_below_tol_x_is_converged() {
        let f = |x: f64| if x < 10.0 { -MISS_CLIP_KM } else { 500.0 };
        let mut sp = spec(40);
        sp.tol_x = 0.01;
        sp.warm_slope = None;
        let (mut rs, mut step) = RootSearch::new(12.0, sp);
        let mut n = 0;
        while let Step::Predict(x) = step {
            step = rs.feed(f(x));
            n += 1;
        }
        let Step::Done(x) = step else { unreachable!() };
        assert!((x - 10.0).abs() < 0.01, "{x} after {n}");
        assert!(!rs.unfinished());
        assert!(rs.bracket_width().unwrap() < 0.01);
    }

    /// The tolerance relaxes to rel_tol_f of the first unclipped |f|: f(x) = 2 (x - 10) from
    /// x0 = 0 (f0 = -20, tolerance 0.25 x 20 = 5) stops at the first point within 5.
    #[test]
    fn relative_tolerance_follows_the_first_miss() {
        let mut sp = spec(10);
        sp.rel_tol_f = 0.25;
        sp.warm_slope = Some(2.5); // an overestimate: the Newton step stops short, at 8
        let (mut rs, step) = RootSearch::new(0.0, sp);
        assert_eq!(step, Step::Predict(0.0));
        assert_eq!(rs.feed(-20.0), Step::Predict(8.0));
        assert_eq!(rs.feed(2.0 * (8.0 - 10.0)), Step::Done(8.0));
        assert!(!rs.unfinished());
    }

    /// From a clipped point with a known slope the search steps by the clip bound over the
    /// slope (the least distance the clipping implies), doubling while still clipped.
    #[test]
    fn steps_from_a_clipped_point_by_its_bound() {
        let (mut rs, _) = RootSearch::new(5.0, spec(10));
        // The clipped point's true miss is below -2 (the bound); slope 1: the next x is 7.
        assert_eq!(rs.feed(-MISS_CLIP_KM), Step::Predict(7.0));
        assert_eq!(rs.feed(-MISS_CLIP_KM), Step::Predict(11.0));
    }

    /// A search that ends with every point clipped on one side hands its last step on: the
    /// next search starts by doubling it (from x0 = 5 with slope 1: steps 2, 4 end at 11;
    /// carried, the next from 11 steps 8 to 19), and a search that found an unclipped point
    /// hands nothing on.
    #[test]
    fn an_all_clipped_search_carries_its_step() {
        let (mut rs, _) = RootSearch::new(5.0, spec(3));
        assert_eq!(rs.feed(-MISS_CLIP_KM), Step::Predict(7.0));
        assert_eq!(rs.feed(-MISS_CLIP_KM), Step::Predict(11.0));
        assert_eq!(rs.feed(-MISS_CLIP_KM), Step::Done(11.0));
        assert_eq!(rs.clipped_step(), Some(4.0));
        let mut sp = spec(3);
        sp.carried_step = rs.clipped_step();
        let (mut rs, _) = RootSearch::new(11.0, sp);
        assert_eq!(rs.feed(-MISS_CLIP_KM), Step::Predict(19.0));
        assert_eq!(rs.feed(-0.2), Step::Done(19.0));
        assert_eq!(rs.clipped_step(), None);
    }

    /// J = 3 (x - 7.3)^2 + 5: one parabola step from any centre lands on the vertex.
    #[test]
    fn parabola_step_finds_the_vertex_of_a_quadratic() {
        let j = |x: f64| 3.0 * (x - 7.3) * (x - 7.3) + 5.0;
        for x0 in [6.0, 7.0, 8.5] {
            let d = 0.25;
            let x = parabola_step(x0, d, j(x0 - d), j(x0), j(x0 + d), 10.0);
            assert!((x - 7.3).abs() < 1e-12, "{x0}: {x}");
        }
        // Limited to max_step; a concave fit steps downhill by max_step.
        let x = parabola_step(0.0, 0.25, j(-0.25), j(0.0), j(0.25), 1.0);
        assert_eq!(x, 1.0);
        let x = parabola_step(0.0, 1.0, 1.0, 2.0, 0.5, 0.7);
        assert_eq!(x, 0.7);
    }
}
