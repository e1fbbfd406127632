//! The vehicle's engine and tyre limits in the form the planner evaluates at every point:
//! tables with precomputed slopes and reciprocal limits, so a point costs one division for the
//! gg check instead of a table division plus one per axis. Same limits as
//! [`Vehicle::engine_ax`] and [`Vehicle::tyre_limits`], equal up to rounding.

use super::lanes::{self, LANES, Lanes};
use crate::vehicle::{self, Vehicle};

/// A `[x, y]` table, linear between rows and clamped at both ends, as `(x, y, slope to the
/// next row)` rows behind a copy of the first row with slope 0: the row to interpolate from is
/// then the number of rows at or below x, found without branching (the planner looks up the
/// speed of every point, in no predictable order).
#[derive(Clone, Debug)]
struct Table(Vec<[f64; 3]>);

impl Table {
    fn new(rows: &[[f64; 2]]) -> Table {
        let slope =
            |i: usize| rows.get(i + 1).map_or(0.0, |next| (next[1] - rows[i][1]) / (next[0] - rows[i][0]));
        let first = [rows[0][0], rows[0][1], 0.0];
        Table(
            std::iter::once(first)
                .chain((0..rows.len()).map(|i| [rows[i][0], rows[i][1], slope(i)]))
                .collect(),
        )
    }

    #[inline(always)]
    fn at(&self, x: f64) -> f64 {
        let rows = &self.0;
        let k = rows[1..].iter().map(|r| usize::from(r[0] <= x)).sum::<usize>();
        // Below the first row and past the last the slope is 0: clamped.
        let [x0, y0, slope] = rows[k];
        y0 + slope * (x - x0)
    }

    /// [`Table::at`] for every lane. The rows' x increase strictly (the vehicle file is checked),
    /// so the last row at or below x is the one `at` counts its way to. The lanes of one station
    /// have nearly the same speed, so usually one row serves them all; otherwise it is picked per
    /// lane by comparing every lane against one row at a time, selects that vectorise.
    #[inline(always)]
    fn at_lanes(&self, x: &Lanes) -> Lanes {
        let (lo, hi) = x
            .iter()
            .fold((x[0], x[0]), |(lo, hi), &v| (if v < lo { v } else { lo }, if v > hi { v } else { hi }));
        // False if any lane is NaN (which fails every compare), which then takes the per-lane path.
        let no_nan = x.iter().fold(true, |all, &v| all & (lo <= v) & (v <= hi));
        let below = |v: f64| self.0[1..].iter().map(|r| usize::from(r[0] <= v)).sum::<usize>();
        let row = below(lo);
        let (x0, y0, slope) = if no_nan && row == below(hi) {
            let [rx, ry, rs] = self.0[row];
            ([rx; LANES], [ry; LANES], [rs; LANES])
        } else {
            let [rx, ry, rs] = self.0[0];
            let (mut x0, mut y0, mut slope) = ([rx; LANES], [ry; LANES], [rs; LANES]);
            for r in &self.0[1..] {
                for i in 0..LANES {
                    let take = r[0] <= x[i];
                    x0[i] = if take { r[0] } else { x0[i] };
                    y0[i] = if take { r[1] } else { y0[i] };
                    slope[i] = if take { r[2] } else { slope[i] };
                }
            }
            (x0, y0, slope)
        };
        std::array::from_fn(|i| y0[i] + slope[i] * (x[i] - x0[i]))
    }
}

/// Engine and tyre limits of one vehicle, prepared for the planner.
#[derive(Clone, Debug)]
pub struct Limits {
    /// Largest path curvature, 1/m.
    pub kappa_max: f64,
    /// Top speed, m/s.
    pub v_max: f64,
    /// Drive force per mass over speed, m/s².
    engine: Table,
    /// The smallest drive acceleration the engine table gives at any speed, m/s², slightly
    /// lowered: at or below it the engine check passes without looking up the table.
    engine_floor: f64,
    /// The gg scale over speed (downforce); `None`: 1 at every speed.
    speed_scale: Option<Table>,
    /// 1/a_x,max, 1/|a_x,min| and 1/a_y,max at scale 1, s²/m.
    inv_ax_forward: f64,
    inv_ax_braking: f64,
    inv_ay: f64,
    /// gg exponent p.
    p: f64,
}

impl Limits {
    /// The limits of `vehicle`.
    pub fn new(vehicle: &Vehicle) -> Limits {
        let lowest = vehicle.engine_ax_max_mps2.iter().map(|r| r[1]).fold(f64::INFINITY, f64::min);
        let gg = &vehicle.gg;
        Limits {
            kappa_max: vehicle.kappa_max_per_m,
            v_max: vehicle.v_max_mps,
            engine: Table::new(&vehicle.engine_ax_max_mps2),
            // Interpolating between two rows stays within them up to rounding; the factor covers
            // that rounding, so the shortcut never passes a point the table would fail.
            engine_floor: lowest * (1.0 - 1e-9),
            speed_scale: (!gg.speed_scale.is_empty()).then(|| Table::new(&gg.speed_scale)),
            inv_ax_forward: 1.0 / gg.ax_max_mps2,
            inv_ax_braking: -1.0 / gg.ax_min_mps2,
            inv_ay: 1.0 / gg.ay_max_mps2,
            p: gg.p,
        }
    }

    /// Whether apparent longitudinal acceleration `ax` (m/s²) at speed `v` (m/s) exceeds what
    /// the engine can drive.
    #[inline]
    pub fn exceeds_engine(&self, v: f64, ax: f64) -> bool {
        ax > self.engine_floor && ax > self.engine.at(v)
    }

    /// Tyre utilisation (1 = on the gg limit) of apparent accelerations `ax`, `ay` (m/s²) at
    /// speed `v` (m/s) and load factor `load` (g̃/g).
    #[inline]
    pub fn utilisation(&self, v: f64, load: f64, ax: f64, ay: f64) -> f64 {
        let scale = self.speed_scale.as_ref().map_or(1.0, |t| t.at(v));
        let inv_k = 1.0 / (scale * load.max(0.0));
        let inv_ax = if ax >= 0.0 { self.inv_ax_forward } else { self.inv_ax_braking };
        vehicle::power(ax.abs() * inv_ax * inv_k, self.p)
            + vehicle::power(ay.abs() * self.inv_ay * inv_k, self.p)
    }

    /// [`Limits::exceeds_engine`] for every lane. The table is looked up only when some lane is
    /// above the floor, which few points are.
    #[inline(always)]
    pub fn exceeds_engine_lanes(&self, v: &Lanes, ax: &Lanes) -> [bool; LANES] {
        let mut out = [false; LANES];
        if ax.iter().any(|&a| a > self.engine_floor) {
            let table = self.engine.at_lanes(v);
            for i in 0..LANES {
                out[i] = ax[i] > self.engine_floor && ax[i] > table[i];
            }
        }
        out
    }

    /// [`Limits::utilisation`] for every lane, with the same operations in the same order. The
    /// exponent is tested once for all lanes, not per point; `f64::sqrt` is IEEE-exact like
    /// `libm::sqrt`, but compiles to the SIMD square root.
    #[inline(always)]
    pub fn utilisation_lanes(&self, v: &Lanes, load: &Lanes, ax: &Lanes, ay: &Lanes) -> Lanes {
        let scale = match &self.speed_scale {
            Some(t) => t.at_lanes(v),
            None => [1.0; LANES],
        };
        let mut bx = [0.0; LANES];
        let mut by = [0.0; LANES];
        for i in 0..LANES {
            let inv_k = 1.0 / (scale[i] * lanes::max(load[i], 0.0));
            let inv_ax = if ax[i] >= 0.0 { self.inv_ax_forward } else { self.inv_ax_braking };
            bx[i] = ax[i].abs() * inv_ax * inv_k;
            by[i] = ay[i].abs() * self.inv_ay * inv_k;
        }
        let mut u = [0.0; LANES];
        if self.p == 2.0 {
            for i in 0..LANES {
                u[i] = bx[i] * bx[i] + by[i] * by[i];
            }
        } else if self.p == 1.5 {
            for i in 0..LANES {
                u[i] = bx[i] * bx[i].sqrt() + by[i] * by[i].sqrt();
            }
        } else {
            for i in 0..LANES {
                u[i] = vehicle::power(bx[i], self.p) + vehicle::power(by[i], self.p);
            }
        }
        u
    }
}
