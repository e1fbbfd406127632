//! The vehicle's engine and tyre limits in the form the planner evaluates at every point:
//! tables with precomputed slopes and reciprocal limits, so a point costs one division for the
//! gg check instead of a table division plus one per axis. Same limits as
//! [`Vehicle::engine_ax`] and [`Vehicle::tyre_limits`], equal up to rounding.

use super::lanes::{self, F, LANES, Lanes};
use crate::vehicle::{self, Vehicle};

/// A `[x, y]` table, linear between rows and clamped at both ends, as `(x, y, slope to the
/// next row)` rows behind a copy of the first row with slope 0: the row to interpolate from is
/// then the number of rows at or below x, found without branching (the planner looks up the
/// speed of every point, in no predictable order).
#[derive(Clone, Debug)]
struct Table(Vec<[f64; 3]>, Vec<[F; 3]>);

impl Table {
    /// The table of `rows`, with an f32 copy for the lanes.
    fn new(rows: &[[f64; 2]]) -> Table {
        let slope =
            |i: usize| rows.get(i + 1).map_or(0.0, |next| (next[1] - rows[i][1]) / (next[0] - rows[i][0]));
        let first = [rows[0][0], rows[0][1], 0.0];
        let wide: Vec<[f64; 3]> = std::iter::once(first)
            .chain((0..rows.len()).map(|i| [rows[i][0], rows[i][1], slope(i)]))
            .collect();
        let narrow = wide.iter().map(|r| r.map(|x| x as F)).collect();
        Table(wide, narrow)
    }

    #[inline(always)]
    fn at(&self, x: f64) -> f64 {
        let rows = &self.0;
        let k = rows[1..].iter().map(|r| usize::from(r[0] <= x)).sum::<usize>();
        // Below the first row and past the last the slope is 0: clamped.
        let [x0, y0, slope] = rows[k];
        y0 + slope * (x - x0)
    }

    /// [`Table::at`] for every lane, in f32. The rows' x increase strictly (the vehicle file is
    /// checked), so the last row at or below x is the one `at` counts its way to: every lane is
    /// compared against one row at a time, selects that vectorise (cheaper, measured, than
    /// finding one row for all lanes with scalar compares first).
    #[inline(always)]
    fn at_lanes(&self, x: &Lanes) -> Lanes {
        let rows = &self.1;
        let [rx, ry, rs] = rows[0];
        let (mut x0, mut y0, mut slope) = ([rx; LANES], [ry; LANES], [rs; LANES]);
        for r in &rows[1..] {
            for i in 0..LANES {
                // A mask and bitwise selects: written as `if`, the AVX2 copy compared and
                // branched lane by lane (a fifth of the cycle).
                let take = lanes::mask(r[0] <= x[i]);
                x0[i] = lanes::select(take, r[0], x0[i]);
                y0[i] = lanes::select(take, r[1], y0[i]);
                slope[i] = lanes::select(take, r[2], slope[i]);
            }
        }
        lanes::each(|i| y0[i] + slope[i] * (x[i] - x0[i]))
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
    /// The limits above in the lanes' f32.
    lanes: LaneLimits,
}

/// The scalar limits of [`Limits`] in the lanes' f32.
#[derive(Clone, Debug)]
pub(super) struct LaneLimits {
    /// Largest path curvature, 1/m.
    pub kappa_max: F,
    /// Top speed, m/s.
    pub v_max: F,
    /// The engine floor (see `Limits`), m/s².
    engine_floor: F,
    /// 1/a_x,max at scale 1, s²/m.
    inv_ax_forward: F,
    /// 1/|a_x,min| at scale 1, s²/m.
    inv_ax_braking: F,
    /// 1/a_y,max at scale 1, s²/m.
    inv_ay: F,
}

impl Limits {
    /// The limits of `vehicle`.
    pub fn new(vehicle: &Vehicle) -> Limits {
        let lowest = vehicle.engine_ax_max_mps2.iter().map(|r| r[1]).fold(f64::INFINITY, f64::min);
        let gg = &vehicle.gg;
        let engine = Table::new(&vehicle.engine_ax_max_mps2);
        let lowest_lanes = engine.1.iter().map(|r| r[1]).fold(F::INFINITY, F::min);
        let lanes = LaneLimits {
            kappa_max: vehicle.kappa_max_per_m as F,
            v_max: vehicle.v_max_mps as F,
            // As the f64 floor, with room for f32's coarser rounding.
            engine_floor: lowest_lanes * (1.0 - 1e-5),
            inv_ax_forward: (1.0 / gg.ax_max_mps2) as F,
            inv_ax_braking: (-1.0 / gg.ax_min_mps2) as F,
            inv_ay: (1.0 / gg.ay_max_mps2) as F,
        };
        Limits {
            lanes,
            kappa_max: vehicle.kappa_max_per_m,
            v_max: vehicle.v_max_mps,
            engine,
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

    /// The limits in the lanes' f32.
    pub(super) fn lanes(&self) -> &LaneLimits {
        &self.lanes
    }

    /// [`Limits::exceeds_engine`] for every lane, in f32. The table is looked up only when some
    /// lane is above the floor, which few points are.
    #[inline(always)]
    pub fn exceeds_engine_lanes(&self, v: &Lanes, ax: &Lanes) -> [bool; LANES] {
        let floor = self.lanes.engine_floor;
        let mut out = [false; LANES];
        if lanes::any(|i| ax[i] > floor) {
            let table = self.engine.at_lanes(v);
            for i in 0..LANES {
                out[i] = (ax[i] > floor) & (ax[i] > table[i]);
            }
        }
        out
    }

    /// [`Limits::utilisation`] for every lane, in f32. The exponent is tested once for all lanes,
    /// not per point; exponents other than 2 and 1.5 take f64's `pow` per lane.
    #[inline(always)]
    pub fn utilisation_lanes(&self, v: &Lanes, load: &Lanes, ax: &Lanes, ay: &Lanes) -> Lanes {
        let scale = match &self.speed_scale {
            Some(t) => t.at_lanes(v),
            None => [1.0; LANES],
        };
        // One loop per exponent, each doing the whole point: split into stages, LLVM vectorised
        // the square roots in pieces of 8, 4, 2 and 1 lanes, and picked the braking or the
        // forward limit with a gather.
        let l = &self.lanes;
        if self.p == 2.0 {
            utilisation_with(l, &scale, load, ax, ay, |b| b * b)
        } else if self.p == 1.5 {
            utilisation_with(l, &scale, load, ax, ay, |b| b * b.sqrt())
        } else {
            utilisation_with(l, &scale, load, ax, ay, |b| vehicle::power(f64::from(b), self.p) as F)
        }
    }
}

/// Σ power(|a|/a_max) over both axes for every lane, with the gg scale `scale` and load factor
/// `load` (see [`Limits::utilisation`]).
#[inline(always)]
fn utilisation_with(
    l: &LaneLimits,
    scale: &Lanes,
    load: &Lanes,
    ax: &Lanes,
    ay: &Lanes,
    power: impl Fn(F) -> F,
) -> Lanes {
    let (forward, braking, inv_ay) = (l.inv_ax_forward, l.inv_ax_braking, l.inv_ay);
    let mut u = [0.0; LANES];
    for i in 0..LANES {
        let inv_k = 1.0 / (scale[i] * lanes::max(load[i], 0.0));
        let inv_ax = if ax[i] >= 0.0 { forward } else { braking };
        let bx = ax[i].abs() * inv_ax * inv_k;
        let by = ay[i].abs() * inv_ay * inv_k;
        u[i] = power(bx) + power(by);
    }
    u
}
