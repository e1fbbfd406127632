//! The planner's conversion, checks, cost weights and behaviour; natively and in Node.

use glam::DVec2;
use overtake::geometry::Frenet;
use overtake::planner::{
    self, Check, FrenetState, PLANNING_STEP_S, PlannerConfig, Polynomial, Prediction, ReferenceLine, Station,
    WeightSet, first_failed_check, kinematics,
};
use overtake::track::Track;
use overtake::vehicle::Vehicle;
use wasm_bindgen_test::wasm_bindgen_test;

fn oval() -> (Track, Vehicle, ReferenceLine) {
    let track = Track::parse("tracks/oval.json", include_str!("../tracks/oval.json")).unwrap();
    let vehicle = Vehicle::ego_preset();
    let reference = ReferenceLine::for_track(&track, &vehicle).unwrap();
    (track, vehicle, reference)
}

/// Arc length of the middle of the oval's back straight on the reference line, m.
fn straight_s(reference: &ReferenceLine) -> f64 {
    // The oval's back straight runs from x = 400 to x = 0 at y = 240; find its middle.
    reference.line().project(DVec2::new(200.0, 240.0), None).s
}

#[wasm_bindgen_test(unsupported = test)]
fn cartesian_conversion_matches_finite_differences() {
    let (_, vehicle, reference) = oval();
    // A lane change in a curve: s from the turn's entry, n from 0 to 3 m.
    let s0 = reference.line().project(DVec2::new(460.0, 60.0), None).s;
    let lon = Polynomial::quartic(s0, 40.0, 1.0, 44.0, 0.0, 3.0);
    let lat = Polynomial::quintic(0.0, 0.0, 0.0, 3.0, 0.0, 0.0, 3.0);
    let pos = |t: f64| {
        let (s, n) = (lon.eval(t)[0], lat.eval(t)[0]);
        reference.line().to_cartesian(Frenet { s, n })
    };
    let h = 1e-3;
    for t in [0.4, 1.1, 1.7, 2.5] {
        let station = Station::new(&reference, &lon, t);
        let point = kinematics(&station, lat.eval(t), &vehicle).unwrap();
        assert!(point.pos.distance(pos(t)) < 1e-9);
        let vel = (pos(t + h) - pos(t - h)) / (2.0 * h);
        let acc = (pos(t + h) - 2.0 * pos(t) + pos(t - h)) / (h * h);
        let speed = vel.length();
        let tangent = vel / speed;
        assert!((point.v - speed).abs() < 1e-5, "v {} vs {speed}", point.v);
        assert!((point.ax - acc.dot(tangent)).abs() < 1e-3, "ax {} vs {}", point.ax, acc.dot(tangent));
        assert!(
            (point.ay - tangent.perp_dot(acc)).abs() < 1e-3,
            "ay {} vs {}",
            point.ay,
            tangent.perp_dot(acc)
        );
        let kappa = tangent.perp_dot(acc) / (speed * speed);
        assert!((point.kappa - kappa).abs() < 1e-6, "kappa {} vs {kappa}", point.kappa);
        // Heading relative to the reference line.
        let line_tangent = reference.line().at(lon.eval(t)[0]).tangent;
        let chi = line_tangent.perp_dot(tangent).atan2(line_tangent.dot(tangent));
        assert!((point.chi[0] - chi.sin()).abs() < 1e-6);
    }
}

/// The first failed check of a single point, for a straight-line state on the oval.
fn check_of(vehicle: &Vehicle, reference: &ReferenceLine, lon: [f64; 3], lat: [f64; 3]) -> Option<Check> {
    let s = straight_s(reference);
    let p = Polynomial { c: [s, lon[1], 0.5 * lon[2], 0.0, 0.0, 0.0] };
    let station = Station::new(reference, &p, 0.0);
    let point = kinematics(&station, lat, vehicle).unwrap();
    first_failed_check(&point, lat[0], &station, vehicle, 0.0)
}

#[wasm_bindgen_test(unsupported = test)]
fn each_check_rejects_a_constructed_violation() {
    let (_, vehicle, reference) = oval();
    let ok = check_of(&vehicle, &reference, [0.0, 40.0, 0.0], [0.0, 0.0, 0.0]);
    assert_eq!(ok, None);
    // Curvature: a sharp lateral swerve at low speed, 5 m/s² sideways at 5 m/s is κ = 0.2 > 0.15.
    assert_eq!(check_of(&vehicle, &reference, [0.0, 5.0, 0.0], [0.0, 0.0, 5.0]), Some(Check::Curvature));
    // Speed above v_max = 90 m/s.
    assert_eq!(check_of(&vehicle, &reference, [0.0, 91.0, 0.0], [0.0, 0.0, 0.0]), Some(Check::Speed));
    // Track limits: 1 m from the left edge, inside the car's 1.165 m clearance.
    let room = reference.road(straight_s(&reference)).w_left;
    assert_eq!(check_of(&vehicle, &reference, [0.0, 40.0, 0.0], [room - 1.3, 0.0, 0.0]), None);
    assert_eq!(
        check_of(&vehicle, &reference, [0.0, 40.0, 0.0], [room - 1.0, 0.0, 0.0]),
        Some(Check::TrackLimits)
    );
    // Engine: 9 m/s² forward at 80 m/s, where the engine gives 5.95 minus drag (tyres allow more).
    assert_eq!(check_of(&vehicle, &reference, [0.0, 80.0, 9.0], [0.0, 0.0, 0.0]), Some(Check::Engine));
    // gg: 20 m/s² sideways at 50 m/s (κ = 0.008, within κ_max), beyond the ~16.5 m/s² limit there.
    assert_eq!(check_of(&vehicle, &reference, [0.0, 50.0, 0.0], [0.0, 0.0, 20.0]), Some(Check::Acceleration));
}

fn ego_and_opponent(
    reference: &ReferenceLine,
    gap: f64,
    n0: f64,
) -> (FrenetState, Prediction, PlannerConfig) {
    let s = straight_s(reference) - 150.0;
    let config = PlannerConfig::default();
    let ego = FrenetState { s, s_dot: 45.0, n: n0, ..FrenetState::default() };
    let opp = FrenetState { s: s + gap, s_dot: 35.0, ..FrenetState::default() };
    (ego, Prediction::constant_speed(&opp, &config.times(), 4.9, 1.93), config)
}

#[wasm_bindgen_test(unsupported = test)]
fn raising_a_weight_lowers_its_term_on_the_chosen_trajectory() {
    let (_, vehicle, reference) = oval();
    // Off the raceline and closing on a slower car: every term is at stake.
    let (ego, opp, config) = ego_and_opponent(&reference, 25.0, 2.0);
    let base = WeightSet { raceline: 1.0, velocity: 1.0, acceleration: 1.0, proximity: 1.0, collision: 1.0 };
    let chosen_terms = |w: &WeightSet| {
        let plan = planner::plan(&reference, &vehicle, &config, &ego, std::slice::from_ref(&opp), w);
        plan.candidates.terms[plan.chosen].as_array()
    };
    let before = chosen_terms(&base);
    for i in 0..5 {
        let mut w = base.as_array();
        w[i] *= 1000.0;
        let after = chosen_terms(&WeightSet::from_array(w).unwrap());
        assert!(after[i] <= before[i] + 1e-12, "term {i}: {} -> {}", before[i], after[i]);
        if before[i] > 1e-4 {
            assert!(after[i] < before[i], "term {i} did not fall: {} -> {}", before[i], after[i]);
        }
    }
}

/// Ego behind a slower non-reactive opponent on the oval's straight: the closest the two get
/// (centre distance in the Frenet frame, m) and whether a chosen plan ever predicted overlap.
fn close_approach(weights: &WeightSet) -> (f64, bool) {
    let (_, vehicle, reference) = oval();
    let (mut ego, _, config) = ego_and_opponent(&reference, 40.0, 0.0);
    let mut opp = FrenetState { s: ego.s + 40.0, s_dot: 35.0, ..FrenetState::default() };
    let (mut closest, mut overlap) = (f64::INFINITY, false);
    for _ in 0..30 {
        let prediction = Prediction::constant_speed(&opp, &config.times(), vehicle.length_m, vehicle.width_m);
        let plan =
            planner::plan(&reference, &vehicle, &config, &ego, std::slice::from_ref(&prediction), weights);
        overlap |= plan.candidates.terms[plan.chosen].collision > 0.0;
        for k in 0..=7 {
            let t = PLANNING_STEP_S * k as f64 / 7.0;
            let e = plan.state_at(t);
            let (ds, dn) = (opp.s + opp.s_dot * t - e.s, opp.n - e.n);
            closest = closest.min(libm::hypot(ds, dn));
        }
        ego = plan.state_at(PLANNING_STEP_S);
        opp.s += opp.s_dot * PLANNING_STEP_S;
    }
    (closest, overlap)
}

#[wasm_bindgen_test(unsupported = test)]
fn nominal_racing_keeps_its_distance_and_close_driving_passes_closer() {
    let (nr_closest, nr_overlap) = close_approach(&WeightSet::NR);
    let (cd_closest, _) = close_approach(&WeightSet::CD);
    assert!(!nr_overlap, "NR chose a trajectory with predicted overlap");
    assert!(cd_closest < nr_closest, "CD closest {cd_closest} m, NR closest {nr_closest} m");
}

#[wasm_bindgen_test(unsupported = test)]
fn the_relative_set_doubles_the_grid() {
    let (_, vehicle, reference) = oval();
    let (ego, _, _) = ego_and_opponent(&reference, 40.0, 0.0);
    let config = PlannerConfig { relative: true, pace: false, ..PlannerConfig::default() };
    let plan = planner::plan(&reference, &vehicle, &config, &ego, &[], &WeightSet::NR);
    assert_eq!(plan.candidates.count, 1200);
    assert_eq!(plan.candidates.x.len(), 1200 * 30);
    assert!(plan.fallback.is_none() && plan.feasible() > 100);
}

#[wasm_bindgen_test(unsupported = test)]
fn the_pace_groups_pass_through_the_speed_profile_at_half_the_horizon() {
    let (_, vehicle, reference) = oval();
    let s = straight_s(&reference) - 150.0;
    let v = reference.road(s).v_ref;
    let ego = FrenetState { s, s_dot: v, ..FrenetState::default() };
    let config = PlannerConfig::default();
    let plan = planner::plan(&reference, &vehicle, &config, &ego, &[], &WeightSet::NR);
    assert_eq!(plan.candidates.count, 645);
    // The first pace group (100 % of the profile) follows the 600 grid candidates.
    let lon = plan.candidates.lon[600];
    for t in [1.5, 3.0] {
        let [s_t, v_t, _] = lon.eval(t);
        let v_ref = reference.road(s_t).v_ref;
        assert!((v_t - v_ref).abs() < 1.0, "at {t} s: {v_t} m/s against the profile's {v_ref}");
    }
    // The 94 % group ends 6 % slower.
    let slow = plan.candidates.lon[630].eval(3.0)[1];
    assert!((slow / lon.eval(3.0)[1] - 0.94).abs() < 0.01, "{slow}");
    let without = PlannerConfig { pace: false, ..config };
    assert_eq!(
        planner::plan(&reference, &vehicle, &without, &ego, &[], &WeightSet::NR).candidates.count,
        600
    );
}

#[wasm_bindgen_test(unsupported = test)]
fn a_continuation_adds_the_previous_plans_speed_profile() {
    let (_, vehicle, reference) = oval();
    let (ego, _, config) = ego_and_opponent(&reference, 40.0, 1.0);
    let first = planner::plan(&reference, &vehicle, &config, &ego, &[], &WeightSet::NR);
    let start = first.state_at(PLANNING_STEP_S);
    let continuation = first.continuation(PLANNING_STEP_S);
    let next = planner::plan_continuing(
        &reference,
        &vehicle,
        &config,
        &start,
        &[],
        &WeightSet::NR,
        Some(&continuation),
    );
    // 15 × 40, the three pace groups' 15 each, and the continuation's 15 + 1.
    assert_eq!(config.candidates(), 600 + 45);
    assert_eq!(next.candidates.count, 645 + 16);
    // The last candidate is the previous chosen trajectory itself, 0.35 s on: the same points.
    let last = next.candidates.count - 1;
    assert_eq!((next.candidates.lon[last], next.candidates.lat[last]), (continuation.lon, continuation.lat));
    for t in [0.0, 1.0, 2.65] {
        let (a, b) = (next.candidates.lon[last].eval(t), first.candidates.lon[first.chosen].eval(t + 0.35));
        let (c, d) = (next.candidates.lat[last].eval(t), first.candidates.lat[first.chosen].eval(t + 0.35));
        for i in 0..3 {
            assert!(
                (a[i] - b[i]).abs() < 1e-9 && (c[i] - d[i]).abs() < 1e-9,
                "t {t}: {a:?} {b:?} {c:?} {d:?}"
            );
        }
    }
    assert_eq!(next.candidates.lon[last].eval(0.0), [start.s, start.s_dot, start.s_ddot]);
    // On a straight at a steady pace the previous plan stays feasible where it was checked
    // before (up to 2.65 s); only its extrapolated last 0.35 s may fail.
    let times = config.times();
    let failure = next.candidates.failure[last];
    assert!(failure.is_none_or(|f| times[f.point] > 3.0 - PLANNING_STEP_S), "{failure:?}");
}

#[wasm_bindgen_test(unsupported = test)]
fn with_no_feasible_candidate_the_least_violating_one_is_flagged() {
    let (_, vehicle, reference) = oval();
    // Into the first turn 20 % faster than the raceline: no candidate stays inside the gg limit.
    let s = reference.line().project(DVec2::new(460.0, 60.0), None).s;
    let v = 1.2 * reference.road(s).v_ref;
    let start = FrenetState { s, s_dot: v, ..FrenetState::default() };
    let config = PlannerConfig::default();
    let plan = planner::plan(&reference, &vehicle, &config, &start, &[], &WeightSet::NR);
    assert_eq!(plan.feasible(), 0);
    assert_eq!(plan.fallback, Some(planner::Fallback::LeastViolating));
    let times = config.times();
    let of = |c| planner::violation::of_candidate(&reference, &vehicle, &times, &plan.candidates, c);
    let chosen = of(plan.chosen);
    assert!(chosen.track_m == 0.0 && chosen.dynamic > 0.0 && chosen.dynamic < 0.5, "{chosen:?}");
    for c in 0..plan.candidates.count {
        let other = of(c);
        assert!(other.track_m > 0.0 || other.dynamic >= chosen.dynamic, "candidate {c}: {other:?}");
    }
    // The search stops measuring a candidate once it ranks after the best so far; it must still
    // pick the exhaustive lexicographic minimum (track, dynamic, cost), lowest index on ties.
    let key = |c: usize| {
        let v = of(c);
        (v.track_m, v.dynamic, plan.candidates.terms[c].weighted(&WeightSet::NR))
    };
    let exhaustive = (1..plan.candidates.count).fold(0, |best, c| {
        if key(c).partial_cmp(&key(best)) == Some(std::cmp::Ordering::Less) { c } else { best }
    });
    assert_eq!(plan.chosen, exhaustive);
}

#[wasm_bindgen_test(unsupported = test)]
fn predictions_follow_constant_speed_or_the_opponents_own_plan() {
    let (_, vehicle, reference) = oval();
    let config = PlannerConfig::default();
    let times = config.times();
    let opp = FrenetState { s: 100.0, s_dot: 30.0, n: 1.5, ..FrenetState::default() };
    let constant = Prediction::constant_speed(&opp, &times, 4.9, 1.93);
    assert_eq!(constant.s[29], 100.0 + 30.0 * 3.0);
    assert!(constant.n.iter().all(|&n| n == 1.5));
    // The opponent plans for itself; predicting with its plan gives its own states.
    let plan = planner::plan(&reference, &vehicle, &config, &opp, &[], &WeightSet::NR);
    let states: Vec<FrenetState> = times.iter().map(|&t| plan.state_at(t)).collect();
    let own = Prediction::from_states(&states, 4.9, 1.93);
    assert_eq!(own.s.len(), 30);
    assert_eq!(own.n[0], 1.5);
    assert!((own.n[29] - plan.state_at(3.0).n).abs() < 1e-12);
    // NR returns towards the raceline (n = 0), so the planned prediction differs from the
    // constant-offset one.
    assert!(own.n[29].abs() < 1.5);
}

/// The headway scaling of the proximity Gaussian: a gap ahead shrinks by v_h/ṡ above v_h; a gap
/// behind, or at a speed below v_h, is left alone.
#[wasm_bindgen_test(unsupported = test)]
fn the_headway_speed_shortens_gaps_ahead_at_speed() {
    let scales = planner::CostScales { proximity_headway_mps: 15.0, ..planner::CostScales::default() };
    assert_eq!(scales.proximity_gap(17.0, 80.0), 17.0 * 15.0 / 80.0);
    assert_eq!(scales.proximity_gap(-17.0, 80.0), -17.0);
    assert_eq!(scales.proximity_gap(17.0, 10.0), 17.0);
    assert_eq!(planner::CostScales::default().proximity_gap(17.0, 80.0), 17.0);
}

/// 25 m behind a car at 35 m/s on the oval's straight, every candidate's proximity term grows
/// with a 15 m/s headway speed (the same candidates: only the cost changes).
#[wasm_bindgen_test(unsupported = test)]
fn a_headway_speed_raises_the_proximity_term_behind_a_fast_car() {
    let (_, vehicle, reference) = oval();
    let (ego, opp, plain) = ego_and_opponent(&reference, 25.0, 0.0);
    let mut headway = plain;
    headway.costs.proximity_headway_mps = 15.0;
    let plan = |config: &PlannerConfig| {
        planner::plan(&reference, &vehicle, config, &ego, std::slice::from_ref(&opp), &WeightSet::AG)
    };
    let (a, b) = (plan(&plain), plan(&headway));
    assert_eq!(a.candidates.count, b.candidates.count);
    let proximity = |p: &planner::Plan, c: usize| p.candidates.terms[c].proximity;
    let feasible: Vec<usize> =
        (0..a.candidates.count).filter(|&c| a.candidates.failure[c].is_none()).collect();
    for &c in &feasible {
        assert!(
            proximity(&b, c) >= proximity(&a, c),
            "candidate {c}: {} -> {}",
            proximity(&a, c),
            proximity(&b, c)
        );
    }
    let mut ratios: Vec<f64> = feasible
        .iter()
        .filter(|&&c| proximity(&a, c) > 0.0)
        .map(|&c| proximity(&b, c) / proximity(&a, c))
        .collect();
    ratios.sort_by(f64::total_cmp);
    let median = ratios[ratios.len() / 2];
    assert!(median > 10.0, "median ratio {median} (18 when written)");
}

#[test]
fn the_rear_factor_stretches_gaps_to_cars_behind_only() {
    let scales = planner::CostScales { proximity_rear_factor: 3.0, ..planner::CostScales::default() };
    assert_eq!(scales.proximity_gap(-7.0, 20.0), -21.0);
    assert_eq!(scales.proximity_gap(7.0, 20.0), 7.0);
    assert_eq!(scales.proximity_gap(0.0, 20.0), 0.0);
    let ignored = planner::CostScales { proximity_rear_factor: f64::INFINITY, ..scales };
    assert_eq!(ignored.proximity_gap(-7.0, 20.0), f64::NEG_INFINITY);
    assert_eq!(planner::CostScales::default().proximity_gap(-7.0, 20.0), -7.0);
}

/// A car 8 m behind on the oval's straight at the same speed: with the rear factor, no
/// candidate's proximity term rises and many halve; with followers ignored, the chosen plan
/// (which stays ahead) has none; the chosen plan keeps at least as much speed, and the other
/// terms keep their bits.
#[wasm_bindgen_test(unsupported = test)]
fn the_rear_factor_lowers_the_proximity_of_a_car_behind() {
    let (_, vehicle, reference) = oval();
    let config = PlannerConfig::default();
    let s = straight_s(&reference) - 150.0;
    let ego = FrenetState { s, s_dot: 35.0, ..FrenetState::default() };
    let follower = FrenetState { s: s - 8.0, s_dot: 35.0, n: 0.5, ..FrenetState::default() };
    let prediction = Prediction::constant_speed(&follower, &config.times(), 4.9, 1.93);
    let plan = |rear: f64| {
        let mut config = config;
        config.costs.proximity_rear_factor = rear;
        planner::plan(&reference, &vehicle, &config, &ego, std::slice::from_ref(&prediction), &WeightSet::NR)
    };
    let (plain, rear, ignored) = (plan(1.0), plan(3.0), plan(f64::INFINITY));
    let mut lowered = 0;
    for c in 0..plain.candidates.count {
        let (a, b, z) = (plain.candidates.terms[c], rear.candidates.terms[c], ignored.candidates.terms[c]);
        assert!(b.proximity <= a.proximity, "candidate {c}: {} -> {}", a.proximity, b.proximity);
        assert!(z.proximity <= b.proximity, "candidate {c}: {} -> {}", b.proximity, z.proximity);
        for (x, y) in [(a.raceline, b.raceline), (a.velocity, b.velocity), (a.collision, b.collision)] {
            assert_eq!(x.to_bits(), y.to_bits(), "candidate {c}");
        }
        if a.proximity > 1e-6 && b.proximity < 0.5 * a.proximity {
            lowered += 1;
        }
    }
    assert!(lowered > plain.candidates.count / 4, "{lowered} of {} halved", plain.candidates.count);
    assert_eq!(ignored.candidates.terms[ignored.chosen].proximity, 0.0);
    let end_speed = |p: &planner::Plan| p.state_at(config.horizon_s).s_dot;
    assert!(end_speed(&rear) >= end_speed(&plain), "{} -> {}", end_speed(&plain), end_speed(&rear));
}

/// The pinch room beside a car: infinite with no look-ahead; with one, the room to the edge's
/// clearance at the car's own station, shrinking (never growing) as the look-ahead lengthens.
#[wasm_bindgen_test(unsupported = test)]
fn the_pinch_room_is_the_narrowest_room_beside_a_car_over_its_look_ahead() {
    let (_, vehicle, reference) = oval();
    let clearance = vehicle.clearance_m();
    let s = straight_s(&reference);
    assert_eq!(planner::pinch_room(&reference, s, 0.5, 40.0, 0.0, clearance), (f64::INFINITY, f64::INFINITY));
    let road = reference.road(s);
    let (left, right) = planner::pinch_room(&reference, s, 0.5, 0.0, 2.0, clearance);
    assert!((left - (road.w_left - clearance - 0.5)).abs() < 1e-12, "left {left}");
    assert!((right - (0.5 - (clearance - road.w_right))).abs() < 1e-12, "right {right}");
    let mut last = (f64::INFINITY, f64::INFINITY);
    for look in [0.5, 1.0, 2.0, 4.0] {
        let room = planner::pinch_room(&reference, s, 0.5, 40.0, look, clearance);
        assert!(room.0 <= last.0 && room.1 <= last.1, "look {look} s: {room:?} after {last:?}");
        assert!(room.0 >= 0.0 && room.1 >= 0.0);
        last = room;
    }
}

/// With the pinch on (against it off), a car beside the opponent where the road ahead of it
/// narrows on that side is charged as if nearer to it: no candidate's proximity term falls,
/// some on that side rise more than threefold, and the raceline, velocity and acceleration
/// terms keep their bits.
#[wasm_bindgen_test(unsupported = test)]
fn the_pinch_raises_the_proximity_term_beside_a_car_where_the_road_narrows() {
    let (_, vehicle, reference) = oval();
    let clearance = vehicle.clearance_m();
    // A station with wide room on one side that closes within the 90 m the car ahead covers
    // in 2 s: the end of a straight, where the raceline runs out to the edge before the turn.
    let room_here = |s: f64| planner::pinch_room(&reference, s, 0.0, 0.0, 1.0, clearance);
    let room_ahead = |s: f64| planner::pinch_room(&reference, s, 0.0, 45.0, 2.0, clearance);
    let (s_opp, side) = (0..(reference.length() as usize / 5))
        .map(|k| 5.0 * k as f64)
        .find_map(|s| {
            let (here, ahead) = (room_here(s), room_ahead(s));
            if here.0 > 5.0 && ahead.0 < 1.0 {
                Some((s, 1.0))
            } else if here.1 > 5.0 && ahead.1 < 1.0 {
                Some((s, -1.0))
            } else {
                None
            }
        })
        .expect("the oval has a straight whose raceline runs out to an edge");
    let mut config = PlannerConfig::default();
    config.costs.proximity_pinch_s = 0.0;
    let ego = FrenetState { s: s_opp - 8.0, s_dot: 46.0, n: 4.0 * side, ..FrenetState::default() };
    let opp = FrenetState { s: s_opp, s_dot: 45.0, ..FrenetState::default() };
    let prediction = Prediction::constant_speed(&opp, &config.times(), 4.9, 1.93);
    let mut pinched = config;
    pinched.costs.proximity_pinch_s = 2.0;
    let plan = |config: &PlannerConfig| {
        planner::plan(&reference, &vehicle, config, &ego, std::slice::from_ref(&prediction), &WeightSet::NR)
    };
    let (a, b) = (plan(&config), plan(&pinched));
    assert_eq!(a.candidates.count, b.candidates.count);
    let mut most: f64 = 1.0;
    for c in 0..a.candidates.count {
        let (ta, tb) = (a.candidates.terms[c], b.candidates.terms[c]);
        assert!(tb.proximity >= ta.proximity, "candidate {c}: {} -> {}", ta.proximity, tb.proximity);
        for (x, y) in
            [(ta.raceline, tb.raceline), (ta.velocity, tb.velocity), (ta.acceleration, tb.acceleration)]
        {
            assert_eq!(x.to_bits(), y.to_bits(), "candidate {c}");
        }
        if ta.proximity > 1e-9 {
            most = most.max(tb.proximity / ta.proximity);
        }
    }
    // 4 m beside at k_n = 0.1 the Gaussian's lateral factor is exp(−0.1·4²) = 0.20; capped
    // to under 1 m it is above exp(−0.1) = 0.90, so a candidate that stays beside rises more
    // than 3× (4.90 when written).
    assert!(most > 3.0, "largest rise of the proximity term: {most}");
}

/// A raceline scale multiplies the raceline term of every candidate and leaves the others.
#[wasm_bindgen_test(unsupported = test)]
fn the_raceline_scale_multiplies_the_raceline_term() {
    let (_, vehicle, reference) = oval();
    let (ego, opp, config) = ego_and_opponent(&reference, 25.0, 2.0);
    let plan = |scale: f64| {
        let mut config = config;
        config.costs.raceline_scale = scale;
        planner::plan(&reference, &vehicle, &config, &ego, std::slice::from_ref(&opp), &WeightSet::AG)
    };
    let (one, ninth) = (plan(1.0), plan(1.0 / 9.0));
    let mut compared = 0;
    for c in 0..one.candidates.count {
        let (a, b) = (one.candidates.terms[c], ninth.candidates.terms[c]);
        assert_eq!(a.velocity.to_bits(), b.velocity.to_bits(), "candidate {c}");
        if one.candidates.failure[c].is_none() {
            // The terms are f32 sums: equal to 1e-6 relative (a few ulp of f32 over 30 points).
            assert!((b.raceline - a.raceline / 9.0).abs() <= 1e-6 * a.raceline.max(1.0), "candidate {c}");
            compared += usize::from(a.raceline > 1.0);
        }
    }
    assert!(compared > 50, "{compared} candidates compared");
}

/// 20 m behind a car at 35 m/s on the oval's straight, at 45 m/s: room for it braking 6 m/s²
/// harder than predicted adds predicted overlap to candidates that close up behind it, takes
/// none away, and leaves the other four terms and every check as they were.
#[wasm_bindgen_test(unsupported = test)]
fn a_braking_slack_counts_closing_up_behind_a_car_as_overlap() {
    let (_, vehicle, reference) = oval();
    let (ego, opp, config) = ego_and_opponent(&reference, 20.0, 0.0);
    let slack = opp.clone().with_braking_slack(&config.times(), 6.0);
    let plan = |p: &Prediction| {
        planner::plan(&reference, &vehicle, &config, &ego, std::slice::from_ref(p), &WeightSet::AG)
    };
    let (plain, braking) = (plan(&opp), plan(&slack));
    assert_eq!(plain.candidates.count, braking.candidates.count);
    let mut added = 0;
    for c in 0..plain.candidates.count {
        assert_eq!(plain.candidates.failure[c], braking.candidates.failure[c], "candidate {c}");
        if plain.candidates.failure[c].is_some() {
            continue;
        }
        let (a, b) = (plain.candidates.terms[c].as_array(), braking.candidates.terms[c].as_array());
        assert_eq!(a[..4], b[..4], "candidate {c}: only the collision term may change");
        assert!(b[4] >= a[4], "candidate {c}: collision {} -> {}", a[4], b[4]);
        added += usize::from(a[4] == 0.0 && b[4] > 0.0);
    }
    assert!(added > 50, "{added} candidates gained overlap");
}

/// An opponent on the oval's straight 6 m ahead and 3.4 m to the left, crossing to the right at
/// 3 m/s while the ego runs at 40 m/s beside it: its heading turns it 0.19 m farther across than
/// its half width; with no margin, so the check is as tight as the footprints allow.
fn crossing_opponent(reference: &ReferenceLine) -> (FrenetState, Vec<FrenetState>, PlannerConfig) {
    let s = straight_s(reference) - 100.0;
    let mut config = PlannerConfig::default();
    config.costs.collision_margin_m = 0.0;
    let ego = FrenetState { s, s_dot: 40.0, ..FrenetState::default() };
    let path = |t: f64| FrenetState {
        s: s + 6.0 + 38.0 * t,
        s_dot: 38.0,
        n: 3.4 - 3.0 * t,
        n_dot: -3.0,
        ..FrenetState::default()
    };
    let states = config.times().iter().map(|&t| path(t)).collect();
    (ego, states, config)
}

#[wasm_bindgen_test(unsupported = test)]
fn the_collision_term_counts_every_point_where_the_footprints_overlap() {
    use overtake::sim::collision::Footprint;
    let (_, vehicle, reference) = oval();
    let (ego, states, config) = crossing_opponent(&reference);
    let (l, w) = (vehicle.length_m, vehicle.width_m);
    let opponent = Prediction::from_states(&states, l, w);
    let plan =
        planner::plan(&reference, &vehicle, &config, &ego, std::slice::from_ref(&opponent), &WeightSet::AG);
    let c = &plan.candidates;
    let (mut touching, mut beyond_half_widths) = (0, 0);
    for i in (0..c.count).filter(|&i| c.is_open(i)) {
        let mut touch = false;
        let mut only_turned = true;
        for (k, &t) in config.times().iter().enumerate() {
            let e = FrenetState::along(&c.lon[i], &c.lat[i], t);
            let (fe, fo) = (Footprint::of(&reference, &e, l, w), Footprint::of(&reference, &states[k], l, w));
            if fe.overlaps(&fo) {
                touch = true;
                // Whether the two as rectangles along the line would have been apart here.
                only_turned &= (states[k].n - e.n).abs() >= w || (states[k].s - e.s).abs() >= l;
            }
        }
        if touch {
            touching += 1;
            beyond_half_widths += usize::from(only_turned);
            assert!(
                c.terms[i].collision > 0.0,
                "candidate {i} touches the opponent but its collision term is 0"
            );
        }
    }
    assert!(touching > 20, "{touching} candidates touch the opponent");
    assert!(beyond_half_widths > 0, "no candidate touches only through the cars' headings");
    // Taken as heading along the line, the opponent seems farther away than it is.
    let mut along_the_line = opponent.clone();
    along_the_line.sin_heading.clear();
    let unturned = planner::plan(
        &reference,
        &vehicle,
        &config,
        &ego,
        std::slice::from_ref(&along_the_line),
        &WeightSet::AG,
    );
    let missed =
        (0..c.count).filter(|&i| c.terms[i].collision > 0.0 && unturned.candidates.terms[i].collision == 0.0);
    assert!(missed.count() > 0, "the opponent's heading adds no overlap");
}

#[wasm_bindgen_test(unsupported = test)]
fn a_prediction_turns_a_crossing_car_by_its_heading() {
    let (_, vehicle, reference) = oval();
    let (_, states, config) = crossing_opponent(&reference);
    let (l, w) = (vehicle.length_m, vehicle.width_m);
    let turned = Prediction::from_states(&states, l, w);
    let sin = 3.0 / libm::hypot(38.0, 3.0);
    let cos = 38.0 / libm::hypot(38.0, 3.0);
    for k in 0..config.points {
        assert!((turned.sin_heading[k] - sin).abs() < 1e-12);
        assert!((turned.half_across_at(k) - (0.5 * w * cos + 0.5 * l * sin)).abs() < 1e-12);
        assert!((turned.half_along_at(k) - (0.5 * l * cos + 0.5 * w * sin)).abs() < 1e-12);
    }
    // 0.19 m farther across than the half width, 0.07 m farther along than the half length.
    assert!((turned.half_across_at(0) - 0.5 * w - 0.19).abs() < 0.005, "{}", turned.half_across_at(0));
    assert!((turned.half_along_at(0) - 0.5 * l - 0.068).abs() < 0.005, "{}", turned.half_along_at(0));
    // A constant-speed prediction heads along the line.
    let straight = Prediction::constant_speed(&states[0], &config.times(), l, w);
    assert_eq!((straight.half_across_at(3), straight.half_along_at(3)), (0.5 * w, 0.5 * l));
}
