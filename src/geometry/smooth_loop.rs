//! A closed reference line as a C² curve parameterised by arc length, with Frenet ↔ Cartesian
//! conversion.
//!
//! Built in two passes: a periodic cubic spline through the input points on chord length, whose
//! true arc length is integrated with Gauss–Legendre quadrature; then points on that curve at even
//! arc-length steps are interpolated again, so the final parameter is arc length to within
//! ~1e-7 relative and every query is an O(1) interval lookup.

use glam::DVec2;

use super::periodic_spline::PeriodicSpline;

/// Target spacing of the arc-length resampling, m.
const RESAMPLE_STEP_M: f64 = 1.0;
/// Half-width of the search window around a hint `s` when projecting, m.
const HINT_WINDOW_M: f64 = 60.0;
/// Step of the coarse nearest-point scan before Newton refinement, m.
const SCAN_STEP_M: f64 = 2.0;

/// Geometry of the line at one arc length.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LinePoint {
    /// Arc length, m, in `[0, length)`.
    pub s: f64,
    /// Position, m.
    pub pos: DVec2,
    /// Unit tangent in the driving direction.
    pub tangent: DVec2,
    /// Signed curvature, 1/m (positive turning left).
    pub kappa: f64,
    /// Derivative of curvature along s, 1/m².
    pub dkappa: f64,
}

impl LinePoint {
    /// Heading of the tangent, rad, in `(-π, π]`.
    pub fn heading(&self) -> f64 {
        libm::atan2(self.tangent.y, self.tangent.x)
    }

    /// Unit normal pointing left of the driving direction.
    pub fn normal(&self) -> DVec2 {
        self.tangent.perp()
    }
}

/// Frenet coordinates of a point relative to a reference line.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frenet {
    /// Arc length of the foot point, m, in `[0, length)`.
    pub s: f64,
    /// Signed lateral offset, m (positive to the left).
    pub n: f64,
}

/// A smooth closed curve parameterised by arc length.
#[derive(Clone, Debug)]
pub struct SmoothLoop {
    x: PeriodicSpline,
    y: PeriodicSpline,
    length: f64,
    input_s: Vec<f64>,
}

impl SmoothLoop {
    /// The smooth loop through `points` (closed, at least 3, no repeats).
    pub fn through(points: &[DVec2]) -> SmoothLoop {
        let n = points.len();
        let mut chord = Vec::with_capacity(n);
        let mut u = 0.0;
        for i in 0..n {
            chord.push(u);
            u += points[i].distance(points[(i + 1) % n]);
        }
        let chord_period = u;
        let xs: Vec<f64> = points.iter().map(|p| p.x).collect();
        let ys: Vec<f64> = points.iter().map(|p| p.y).collect();
        let first_x = PeriodicSpline::new(chord.clone(), &xs, chord_period);
        let first_y = PeriodicSpline::new(chord.clone(), &ys, chord_period);
        let speed = |t: f64| libm::hypot(first_x.eval(t).d1, first_y.eval(t).d1);

        // Arc length of each chord interval.
        let mut input_s = Vec::with_capacity(n + 1);
        input_s.push(0.0);
        for i in 0..n {
            let (a, b) = (chord[i], if i + 1 < n { chord[i + 1] } else { chord_period });
            input_s.push(input_s[i] + gauss_legendre(&speed, a, b));
        }
        let length = input_s[n];

        let count = ((length / RESAMPLE_STEP_M).round() as usize).max(12);
        let step = length / count as f64;
        let mut rx = Vec::with_capacity(count);
        let mut ry = Vec::with_capacity(count);
        let mut interval = 0;
        for k in 0..count {
            let target = k as f64 * step;
            while input_s[interval + 1] < target {
                interval += 1;
            }
            let t = invert_arc_length(&speed, &input_s, &chord, chord_period, interval, target);
            rx.push(first_x.value(t));
            ry.push(first_y.value(t));
        }
        let knots: Vec<f64> = (0..count).map(|k| k as f64 * step).collect();
        input_s.pop();
        SmoothLoop {
            x: PeriodicSpline::new(knots.clone(), &rx, length),
            y: PeriodicSpline::new(knots, &ry, length),
            length,
            input_s,
        }
    }

    /// Loop length, m.
    pub fn length(&self) -> f64 {
        self.length
    }

    /// Arc length at which each input point lies, m.
    pub fn input_s(&self) -> &[f64] {
        &self.input_s
    }

    /// `s` wrapped into `[0, length)`, m.
    pub fn wrap(&self, s: f64) -> f64 {
        let w = super::fmod(s, self.length);
        if w < 0.0 { w + self.length } else { w }
    }

    /// Signed shortest distance from `from` to `to` along the loop, m, in `[-L/2, L/2)`.
    pub fn delta_s(&self, from: f64, to: f64) -> f64 {
        let d = self.wrap(to - from);
        if d >= 0.5 * self.length { d - self.length } else { d }
    }

    /// Position, m, at arc length `s`.
    pub fn position(&self, s: f64) -> DVec2 {
        DVec2::new(self.x.value(s), self.y.value(s))
    }

    /// Full geometry at arc length `s`.
    pub fn at(&self, s: f64) -> LinePoint {
        let Derivatives { wrapped, pos, d1, d2, d3 } = self.derivatives(s);
        let speed2 = d1.length_squared();
        // f64::sqrt is exactly rounded as libm's, but one instruction on wasm32, where libm's
        // is a software routine.
        let speed = speed2.sqrt();
        let cross = d1.perp_dot(d2);
        let kappa = cross / (speed2 * speed);
        let dkappa = (d1.perp_dot(d3) / (speed2 * speed)
            - 3.0 * cross * d1.dot(d2) / (speed2 * speed2 * speed))
            / speed;
        let tangent = d1 / speed;
        LinePoint { s: wrapped, pos, tangent, kappa, dkappa }
    }

    /// [`SmoothLoop::at`] with one division and one square root instead of six divisions, for
    /// the planner, which evaluates thousands of points per cycle (divisions were most of this
    /// function's time there). The values agree with `at` to a few ulp, not to the bit.
    pub fn at_fast(&self, s: f64) -> LinePoint {
        fast_point(self.derivatives(s))
    }

    /// [`SmoothLoop::at_fast`] at every arc length of `s` (m) into `out` (as many), to the bit:
    /// the same operations in two passes (all lookups, then all points), so the divisions of
    /// neighbouring points overlap instead of each waiting on the one before.
    pub fn at_fast_many(&self, s: &[f64], out: &mut [LinePoint]) {
        const BLOCK: usize = 32;
        for (block, out) in s.chunks(BLOCK).zip(out.chunks_mut(BLOCK)) {
            let mut located = [(0, 0.0, 0.0); BLOCK];
            for (l, &s) in located.iter_mut().zip(block) {
                *l = self.x.locate_wrapped(s);
            }
            for (o, &l) in out.iter_mut().zip(&located) {
                *o = fast_point(self.derivatives_in(l));
            }
        }
    }

    /// The wrapped `s`, the position and the first three derivatives by the spline parameter at
    /// arc length `s`. x and y share their knots (from 0, period = length), so one remainder and
    /// one lookup serve both and the wrapped s: the same operations as three separate ones.
    #[inline(always)]
    fn derivatives(&self, s: f64) -> Derivatives {
        self.derivatives_in(self.x.locate_wrapped(s))
    }

    /// [`SmoothLoop::derivatives`] from what `locate_wrapped` gives: the spline interval, the
    /// offset into it and the wrapped arc length.
    #[inline(always)]
    fn derivatives_in(&self, (i, a, wrapped): (usize, f64, f64)) -> Derivatives {
        let (px, py) = (self.x.eval_in(i, a), self.y.eval_in(i, a));
        Derivatives {
            wrapped,
            pos: DVec2::new(px.value, py.value),
            d1: DVec2::new(px.d1, py.d1),
            d2: DVec2::new(px.d2, py.d2),
            d3: DVec2::new(px.d3, py.d3),
        }
    }

    /// Cartesian position of Frenet `(s, n)`, m.
    pub fn to_cartesian(&self, f: Frenet) -> DVec2 {
        let p = self.at(f.s);
        p.pos + p.normal() * f.n
    }

    /// Frenet coordinates of `p`. With `hint` (an arc length near the answer, e.g. the previous
    /// step's) only ±60 m around it are searched, which keeps the right branch at a figure-eight
    /// crossing and on hairpins; without it the whole loop is scanned.
    pub fn project(&self, p: DVec2, hint: Option<f64>) -> Frenet {
        let (start, span) = match hint {
            Some(h) => (h - HINT_WINDOW_M, 2.0 * HINT_WINDOW_M),
            None => (0.0, self.length),
        };
        let steps = (span / SCAN_STEP_M).ceil() as usize;
        let mut best = (f64::INFINITY, start);
        for k in 0..=steps {
            let s = start + span * k as f64 / steps as f64;
            let d = self.position(s).distance_squared(p);
            if d < best.0 {
                best = (d, s);
            }
        }
        // Newton on g(s) = (r(s) − p)·r'(s), whose root is the foot point.
        let mut s = best.1;
        for _ in 0..30 {
            let (px, py) = (self.x.eval(s), self.y.eval(s));
            let r = DVec2::new(px.value, py.value) - p;
            let d1 = DVec2::new(px.d1, py.d1);
            let d2 = DVec2::new(px.d2, py.d2);
            let g = r.dot(d1);
            let dg = d1.length_squared() + r.dot(d2);
            let step = if dg > 1e-9 { (g / dg).clamp(-SCAN_STEP_M, SCAN_STEP_M) } else { 0.0 };
            s -= step;
            if step.abs() < 1e-10 {
                break;
            }
        }
        let foot = self.at(s);
        Frenet { s: foot.s, n: (p - foot.pos).dot(foot.normal()) }
    }
}

/// ∫ f over [a, b] by 5-point Gauss–Legendre (exact for polynomials up to degree 9).
fn gauss_legendre(f: &impl Fn(f64) -> f64, a: f64, b: f64) -> f64 {
    const NODES: [(f64, f64); 5] = [
        (0.0, 0.568_888_888_888_888_9),
        (-0.538_469_310_105_683, 0.478_628_670_499_366_5),
        (0.538_469_310_105_683, 0.478_628_670_499_366_5),
        (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
        (0.906_179_845_938_664, 0.236_926_885_056_189_1),
    ];
    let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
    half * NODES.iter().map(|(x, w)| w * f(mid + half * x)).sum::<f64>()
}

/// The chord parameter inside `interval` whose arc length from the start is `target`.
fn invert_arc_length(
    speed: &impl Fn(f64) -> f64,
    input_s: &[f64],
    chord: &[f64],
    chord_period: f64,
    interval: usize,
    target: f64,
) -> f64 {
    let a = chord[interval];
    let b = chord.get(interval + 1).copied().unwrap_or(chord_period);
    let (s_a, s_b) = (input_s[interval], input_s[interval + 1]);
    let mut t = a + (b - a) * (target - s_a) / (s_b - s_a);
    for _ in 0..8 {
        let err = s_a + gauss_legendre(speed, a, t) - target;
        t = (t - err / speed(t)).clamp(a, b);
        if err.abs() < 1e-10 {
            break;
        }
    }
    t
}

/// What [`SmoothLoop::at`] and [`SmoothLoop::at_fast`] are computed from.
struct Derivatives {
    /// Arc length wrapped into the lap, m.
    wrapped: f64,
    /// Position, m.
    pos: DVec2,
    /// First, second and third derivatives of the position.
    d1: DVec2,
    d2: DVec2,
    d3: DVec2,
}

/// The [`LinePoint`] of `d` with one division and one square root ([`SmoothLoop::at_fast`]).
#[inline(always)]
fn fast_point(Derivatives { wrapped, pos, d1, d2, d3 }: Derivatives) -> LinePoint {
    let inv_speed = 1.0 / d1.length_squared().sqrt();
    let inv_speed2 = inv_speed * inv_speed;
    let inv_speed3 = inv_speed2 * inv_speed;
    let cross = d1.perp_dot(d2);
    let kappa = cross * inv_speed3;
    let dkappa =
        (d1.perp_dot(d3) * inv_speed3 - 3.0 * cross * d1.dot(d2) * inv_speed3 * inv_speed2) * inv_speed;
    LinePoint { s: wrapped, pos, tangent: d1 * inv_speed, kappa, dkappa }
}

#[cfg(test)]
mod tests {
    use super::*;
    use wasm_bindgen_test::wasm_bindgen_test;

    fn circle(radius: f64, count: usize) -> SmoothLoop {
        let pts: Vec<DVec2> = (0..count)
            .map(|k| {
                let a = core::f64::consts::TAU * k as f64 / count as f64;
                DVec2::new(radius * a.cos(), radius * a.sin())
            })
            .collect();
        SmoothLoop::through(&pts)
    }

    /// `at` wraps s with the splines' own lookup; `ReferenceLine::road_wrapped` relies on that
    /// being `wrap` to the bit, past either end of the lap too.
    #[wasm_bindgen_test(unsupported = test)]
    fn the_wrapped_s_of_a_point_is_wrap_to_the_bit() {
        let line = circle(100.0, 40);
        let l = line.length();
        for s in [-2.0 * l - 0.3, -l, -1e-17, -0.0, 0.0, 1e-9, 0.5 * l, l - 1e-9, l, 3.7 * l] {
            assert_eq!(line.at(s).s.to_bits(), line.wrap(s).to_bits(), "s = {s}");
        }
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn circle_curvature_within_a_tenth_of_a_percent() {
        let c = circle(50.0, 120);
        assert!((c.length() / (core::f64::consts::TAU * 50.0) - 1.0).abs() < 1e-4);
        for k in 0..200 {
            let p = c.at(k as f64 * c.length() / 200.0);
            assert!((p.kappa * 50.0 - 1.0).abs() < 1e-3, "kappa {} at {}", p.kappa, p.s);
            assert!((p.pos.length() - 50.0).abs() < 1e-3);
        }
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn projection_round_trips_across_the_seam() {
        let c = circle(80.0, 90);
        for &(s, n) in &[(0.0, 3.0), (c.length() - 0.3, -4.0), (0.2, 0.0), (123.4, 7.5)] {
            let p = c.to_cartesian(Frenet { s, n });
            let back = c.project(p, Some(s + 5.0));
            assert!(c.delta_s(s, back.s).abs() < 1e-6 && (back.n - n).abs() < 1e-6, "{s},{n} -> {back:?}");
        }
    }

    /// `at_fast` is `at` up to rounding: the same interval and s to the bit, the rest within a
    /// few ulp, on an ellipse (varying curvature and its rate).
    #[wasm_bindgen_test(unsupported = test)]
    fn at_fast_is_at_up_to_rounding() {
        let pts: Vec<DVec2> = (0..300)
            .map(|k| {
                let a = core::f64::consts::TAU * k as f64 / 300.0;
                DVec2::new(300.0 * a.cos(), 120.0 * a.sin())
            })
            .collect();
        let line = SmoothLoop::through(&pts);
        let (mut differ, mut worst) = (0, 0.0_f64);
        for k in 0..2000 {
            let s = -50.0 + line.length() * 1.05 * k as f64 / 2000.0;
            let (a, b) = (line.at(s), line.at_fast(s));
            assert_eq!(a.s.to_bits(), b.s.to_bits());
            assert_eq!(a.pos, b.pos);
            let close = |x: f64, y: f64, scale: f64| (x - y).abs() <= 1e-14 * scale;
            assert!(close(a.tangent.x, b.tangent.x, 1.0) && close(a.tangent.y, b.tangent.y, 1.0), "{s}");
            assert!(close(a.kappa, b.kappa, 1.0 / 120.0), "kappa at {s}: {} vs {}", a.kappa, b.kappa);
            assert!(close(a.dkappa, b.dkappa, 1e-4), "dkappa at {s}: {} vs {}", a.dkappa, b.dkappa);
            differ += usize::from(a.kappa != b.kappa || a.dkappa != b.dkappa);
            worst = worst.max((a.kappa - b.kappa).abs());
        }
        assert!(differ > 0, "the rounding differs somewhere (worst {worst:e})");
    }
}
