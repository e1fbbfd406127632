//! The planner's Frenet frame: the raceline as reference line, with the track edges, the
//! raceline speed profile and the road attitude tabulated along it.

use crate::geometry::SmoothLoop;
use crate::track::speed_profile::{self, SpeedProfile};
use crate::track::{Attitude, Track, reference};
use crate::vehicle::Vehicle;

/// Spacing of the tables along the reference line, m.
const TABLE_STEP_M: f64 = 1.0;
/// Share of the vehicle's acceleration limits the target speed profile uses. The raceline's
/// own profile sits exactly on the limits, where no polynomial candidate can follow it without
/// failing a check; with 10 % headroom the planner tracks it (approximate Yas Marina, NR: 3
/// fallback steps instead of 17 and a 5.7 s faster lap). The hard checks still use the full limits.
pub const TARGET_SPEED_LIMIT_SHARE: f64 = 0.9;

/// Everything the planner reads about the road at one arc length of the reference line.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RoadPoint {
    /// Room from the reference line to the left edge, m (positive).
    pub w_left: f64,
    /// Room from the reference line to the right edge, m (positive).
    pub w_right: f64,
    /// Raceline speed, m/s.
    pub v_ref: f64,
    /// Raceline longitudinal acceleration, m/s².
    pub a_ref: f64,
    /// Road attitude.
    pub attitude: Attitude,
}

/// The reference line (the raceline for one vehicle) and its tables.
#[derive(Clone, Debug)]
pub struct ReferenceLine {
    line: SmoothLoop,
    table: Vec<RoadPoint>,
    step: f64,
    profile: SpeedProfile,
    is_3d: bool,
}

impl ReferenceLine {
    /// The raceline of `track` for `vehicle` (cached or optimised) as the reference line.
    pub fn for_track(track: &Track, vehicle: &Vehicle) -> Result<ReferenceLine, String> {
        let (offsets, _) = reference::raceline_offsets(track, vehicle).map_err(|e| e.to_string())?;
        Ok(ReferenceLine::from_offsets(track, vehicle, &offsets))
    }

    /// The raceline through `offsets` (one per loaded point of `track`, m) as the reference line.
    pub fn from_offsets(track: &Track, vehicle: &Vehicle, offsets: &[f64]) -> ReferenceLine {
        ReferenceLine::along(reference::raceline_loop(track, offsets), track, vehicle)
    }

    /// `line` (a closed path on `track`) as the reference line.
    pub fn along(line: SmoothLoop, track: &Track, vehicle: &Vehicle) -> ReferenceLine {
        let samples = speed_profile::samples_along(&line, track, TABLE_STEP_M);
        let headroom = vehicle.with_acceleration_scale(TARGET_SPEED_LIMIT_SHARE, &vehicle.name);
        let profile = speed_profile::compute(&samples, &headroom);
        let step = samples[0].ds;
        let mut hint = None;
        let table = samples
            .iter()
            .enumerate()
            .map(|(i, sample)| {
                let p = line.at(sample.s);
                let foot = track.line().project(p.pos, hint);
                hint = Some(foot.s);
                RoadPoint {
                    // The edges are measured along the centreline normal, which stays within a few
                    // degrees of the raceline's: the error is below 1 % of the width.
                    w_left: track.w_left_at(foot.s) - foot.n,
                    w_right: track.w_right_at(foot.s) + foot.n,
                    v_ref: profile.v[i],
                    a_ref: profile.ax[i],
                    attitude: sample.attitude,
                }
            })
            .collect();
        ReferenceLine { line, table, step, profile, is_3d: track.is_3d() }
    }

    /// The smooth reference line.
    pub fn line(&self) -> &SmoothLoop {
        &self.line
    }

    /// Lap length along the reference line, m.
    pub fn length(&self) -> f64 {
        self.line.length()
    }

    /// The raceline speed profile.
    pub fn profile(&self) -> &SpeedProfile {
        &self.profile
    }

    /// Whether the road has slope or banking.
    pub fn is_3d(&self) -> bool {
        self.is_3d
    }

    /// Road data at arc length `s` (any real; wrapped), linear between table rows.
    pub fn road(&self, s: f64) -> RoadPoint {
        self.road_wrapped(self.line.wrap(s))
    }

    /// [`ReferenceLine::road`] at an `s` already wrapped into [0, lap length] (a
    /// [`crate::geometry::LinePoint`]'s, which is [`SmoothLoop::wrap`]'s to the bit), m: the
    /// same result without a second remainder.
    pub fn road_wrapped(&self, s: f64) -> RoadPoint {
        let u = s / self.step;
        let n = self.table.len();
        let i = (u as usize).min(n - 1);
        let f = u - i as f64;
        // The next row, wrapping at the end without an integer division.
        let next = if i + 1 == n { 0 } else { i + 1 };
        let (a, b) = (&self.table[i], &self.table[next]);
        let mix = |x: f64, y: f64| x + (y - x) * f;
        RoadPoint {
            w_left: mix(a.w_left, b.w_left),
            w_right: mix(a.w_right, b.w_right),
            v_ref: mix(a.v_ref, b.v_ref),
            a_ref: mix(a.a_ref, b.a_ref),
            attitude: Attitude {
                z: mix(a.attitude.z, b.attitude.z),
                pitch: mix(a.attitude.pitch, b.attitude.pitch),
                bank: mix(a.attitude.bank, b.attitude.bank),
                dpitch: mix(a.attitude.dpitch, b.attitude.dpitch),
                dbank: mix(a.attitude.dbank, b.attitude.dbank),
            },
        }
    }

    /// Slope of the left and right room along s, (dw_left/ds, dw_right/ds), from the table
    /// rows 5 m either side: smooth enough for end headings near the edges.
    pub fn room_slopes(&self, s: f64) -> (f64, f64) {
        const HALF_SPAN_M: f64 = 5.0;
        let (a, b) = (self.road(s - HALF_SPAN_M), self.road(s + HALF_SPAN_M));
        ((b.w_left - a.w_left) / (2.0 * HALF_SPAN_M), (b.w_right - a.w_right) / (2.0 * HALF_SPAN_M))
    }
}
