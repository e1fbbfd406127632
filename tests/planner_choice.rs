//! Planning with `Detail::Choice` (branch and bound) picks exactly what `Detail::Full` picks:
//! the same candidate with the same bits, on many situations of the shipped Yas Marina layout;
//! and a World runs the same with the ego's fan shown or not. Natively and in Node.

use std::sync::Arc;

use overtake::planner::{
    self, Detail, FrenetState, PLANNING_STEP_S, PlanRequest, PlannerConfig, Prediction, ReferenceLine,
    WeightSet,
};
use overtake::rng::Rng;
use overtake::sim::{Mode, OpponentKind, OpponentStart, Scenario, Setup, World};
use overtake::track::shipped;
use overtake::vehicle::Vehicle;
use wasm_bindgen_test::wasm_bindgen_test;

fn yas() -> (Vehicle, ReferenceLine) {
    let track = shipped::shipped("yas_marina").unwrap().unwrap();
    let vehicle = Vehicle::ego_preset();
    let reference = ReferenceLine::for_track(&track, &vehicle).unwrap();
    (vehicle, reference)
}

/// A random situation: the ego somewhere on the lap near its target speed, off the raceline
/// and moving sideways, with up to two opponents around it.
fn situation(
    rng: &mut Rng,
    reference: &ReferenceLine,
    vehicle: &Vehicle,
    config: &PlannerConfig,
) -> (FrenetState, Vec<Prediction>) {
    let s = rng.uniform(0.0, reference.length());
    let v_ref = reference.road(s).v_ref;
    let ego = FrenetState {
        s,
        s_dot: v_ref * rng.uniform(0.7, 1.05),
        s_ddot: rng.uniform(-5.0, 3.0),
        n: rng.uniform(-2.5, 2.5),
        n_dot: rng.uniform(-1.0, 1.0),
        n_ddot: 0.0,
    };
    let opponents = (0..rng.below(3))
        .map(|_| {
            let opponent = FrenetState {
                s: s + rng.uniform(-15.0, 40.0),
                s_dot: ego.s_dot * rng.uniform(0.7, 1.0),
                n: rng.uniform(-3.0, 3.0),
                ..FrenetState::default()
            };
            Prediction::constant_speed(&opponent, &config.times(), vehicle.length_m, vehicle.width_m)
        })
        .collect();
    (ego, opponents)
}

#[wasm_bindgen_test(unsupported = test)]
fn choice_picks_the_same_candidate_as_full_to_the_bit() {
    let (vehicle, reference) = yas();
    let config = PlannerConfig::default();
    let sets = [WeightSet::NR, WeightSet::AG, WeightSet::CD];
    let mut rng = Rng::new(21);
    let (mut candidates, mut skipped, mut with_opponents) = (0usize, 0usize, 0usize);
    for case in 0..60 {
        let (start, opponents) = situation(&mut rng, &reference, &vehicle, &config);
        with_opponents += usize::from(!opponents.is_empty());
        let weights = sets[case % 3];
        // Half the cases continue a previous plan, as every step after the first does.
        let previous = (case % 2 == 1)
            .then(|| planner::plan(&reference, &vehicle, &config, &start, &opponents, &weights));
        let continuation = previous.as_ref().map(|p| p.continuation(PLANNING_STEP_S));
        let start = previous.as_ref().map_or(start, |p| p.state_at(PLANNING_STEP_S));
        let request = PlanRequest {
            reference: &reference,
            vehicle: &vehicle,
            config: &config,
            start: &start,
            opponents: &opponents,
            weights: &weights,
            continuation: continuation.as_ref(),
        };
        let full = planner::plan_detailed(&request, Detail::Full);
        let choice = planner::plan_detailed(&request, Detail::Choice);
        let (f, c) = (&full.candidates, &choice.candidates);
        assert_eq!(choice.chosen, full.chosen, "case {case}");
        assert_eq!(choice.fallback, full.fallback, "case {case}");
        assert_eq!(c.total[choice.chosen].to_bits(), f.total[full.chosen].to_bits(), "case {case}");
        assert_eq!(c.count, f.count);
        let span = |k: usize| k * f.points..(k + 1) * f.points;
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&c.x[span(choice.chosen)]), bits(&f.x[span(full.chosen)]), "case {case}");
        assert_eq!(bits(&c.y[span(choice.chosen)]), bits(&f.y[span(full.chosen)]), "case {case}");
        assert_eq!((c.x.len(), c.y.len()), (f.x.len(), f.y.len()));
        assert!(f.skipped.iter().all(|&s| !s), "case {case}: Full skips nothing");
        for i in 0..f.count {
            if c.is_skipped(i) {
                // Stopped above the bound: it ends above the chosen total or fails a check.
                assert!(f.total[i] > f.total[full.chosen], "case {case}, candidate {i}");
                assert!(c.total[i].is_infinite());
            } else {
                // Evaluated to its end, exactly as Full does.
                assert_eq!(c.failure[i], f.failure[i], "case {case}, candidate {i}");
                let bits = |t: [f64; 5]| t.map(f64::to_bits);
                assert_eq!(bits(c.terms[i].as_array()), bits(f.terms[i].as_array()), "case {case}, {i}");
                assert_eq!(c.total[i].to_bits(), f.total[i].to_bits(), "case {case}, candidate {i}");
            }
            assert_eq!(c.lat[i], f.lat[i]);
        }
        // Of the candidates Full finds feasible, the ones Choice stopped early.
        candidates += (0..f.count).filter(|&i| f.failure[i].is_none()).count();
        skipped += (0..f.count).filter(|&i| f.failure[i].is_none() && c.is_skipped(i)).count();
    }
    assert!(with_opponents > 20, "{with_opponents} cases with opponents");
    // The bound does stop work: 5195 of the 10184 feasible candidates here (51 %).
    let share = skipped as f64 / candidates as f64;
    assert!(share > 0.3, "skipped {skipped} of {candidates} feasible candidates");
}

#[wasm_bindgen_test(unsupported = test)]
fn with_no_feasible_candidate_choice_skips_nothing() {
    let (vehicle, reference) = yas();
    let config = PlannerConfig::default();
    // Far above the top speed: every candidate fails at once, so no bound ever forms.
    let start = FrenetState { s: 500.0, s_dot: 1.5 * vehicle.v_max_mps, ..FrenetState::default() };
    let request = PlanRequest {
        reference: &reference,
        vehicle: &vehicle,
        config: &config,
        start: &start,
        opponents: &[],
        weights: &WeightSet::NR,
        continuation: None,
    };
    let full = planner::plan_detailed(&request, Detail::Full);
    let choice = planner::plan_detailed(&request, Detail::Choice);
    assert!(full.fallback.is_some());
    assert_eq!(choice.fallback, full.fallback);
    assert_eq!(choice.chosen, full.chosen);
    assert!(choice.candidates.skipped.iter().all(|&s| !s));
    assert_eq!(choice.feasible(), 0);
}

#[wasm_bindgen_test(unsupported = test)]
fn a_world_runs_the_same_with_the_fan_shown_or_not() {
    let track = shipped::shipped("yas_marina").unwrap().unwrap();
    let setup = Arc::new(Setup::new("yas_marina", track, PlannerConfig::default()).unwrap());
    for (mode, kind) in [(Mode::Ag, OpponentKind::Reactive), (Mode::Cd, OpponentKind::Raceline)] {
        let mut scenario = Scenario::paper("yas_marina", kind, mode);
        scenario.ego.s_m = 1000.0;
        scenario.opponents = vec![OpponentStart { kind, gap_m: 25.0, n_m: -1.0, v_mps: None }];
        let mut hidden = World::new(Arc::clone(&setup), &scenario).unwrap();
        let mut shown = World::new(Arc::clone(&setup), &scenario).unwrap();
        shown.show_candidates(true);
        let (mut skipped_steps, mut steps) = (0, 0);
        while hidden.end.is_none() && steps < 60 {
            let (h, s) = (hidden.ego().plan.as_ref().unwrap(), shown.ego().plan.as_ref().unwrap());
            assert_eq!(h.chosen, s.chosen, "{mode:?} step {steps}");
            assert!(s.candidates.skipped.iter().all(|&x| !x), "the shown fan is whole");
            skipped_steps += usize::from(h.candidates.skipped.iter().any(|&x| x));
            hidden.step();
            shown.step();
            steps += 1;
            assert_eq!(hidden.digest(), shown.digest(), "{mode:?} step {steps}");
        }
        assert_eq!(hidden.end, shown.end);
        assert!(skipped_steps > steps / 2, "{mode:?}: pruned in {skipped_steps} of {steps} steps");
    }
}

/// A plan written into an earlier plan's buffers (`plan_reusing`, as the simulator's cars plan)
/// is the plan made afresh, to the bit, whether the earlier one was larger or smaller, fully
/// worked out or pruned.
#[wasm_bindgen_test(unsupported = test)]
fn a_plan_in_reused_buffers_is_the_fresh_plan_to_the_bit() {
    let (vehicle, reference) = yas();
    let wide = PlannerConfig { relative: true, ..PlannerConfig::default() };
    let narrow = PlannerConfig::default();
    let mut rng = Rng::new(5);
    let mut spent = planner::Candidates::default();
    for case in 0..12 {
        // Alternate grids and details, so the buffers shrink and grow and hold NaN and numbers.
        let config = if case % 2 == 0 { &wide } else { &narrow };
        let detail = if case % 3 == 0 { Detail::Choice } else { Detail::Full };
        let (start, opponents) = situation(&mut rng, &reference, &vehicle, config);
        let request = PlanRequest {
            reference: &reference,
            vehicle: &vehicle,
            config,
            start: &start,
            opponents: &opponents,
            weights: &WeightSet::AG,
            continuation: None,
        };
        let fresh = planner::plan_detailed(&request, detail);
        let reused = planner::plan_reusing(&request, detail, std::mem::take(&mut spent));
        let (f, r) = (&fresh.candidates, &reused.candidates);
        assert_eq!((reused.chosen, reused.fallback), (fresh.chosen, fresh.fallback), "case {case}");
        assert_eq!((r.count, r.points), (f.count, f.points), "case {case}");
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&r.x), bits(&f.x), "case {case}");
        assert_eq!(bits(&r.y), bits(&f.y), "case {case}");
        assert_eq!(bits(&r.total), bits(&f.total), "case {case}");
        assert_eq!((&r.failure, &r.skipped, &r.lat, &r.lon), (&f.failure, &f.skipped, &f.lat, &f.lon));
        let terms = |c: &planner::Candidates| {
            c.terms.iter().map(|t| t.as_array().map(f64::to_bits)).collect::<Vec<_>>()
        };
        assert_eq!(terms(r), terms(f), "case {case}");
        spent = reused.candidates;
    }
    assert!(spent.x.capacity() >= 1200 * 30, "the buffers kept the largest plan's room");
}
