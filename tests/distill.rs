//! Distilling the lookahead shield into the policy (`rl::distill`): recording the shielded
//! policy changes none of its choices and marks the steps where the shield took another set;
//! fitting moves the copy's greedy choice to the shield's set there and keeps the teacher's
//! elsewhere, deterministically (a golden file natively); bad samples are refused by value.
//! Natively and in Node.

use std::sync::Arc;

use overtake::rl::PolicySelector;
use overtake::rl::checkpoint::Checkpoint;
use overtake::rl::distill::{self, DistillConfig, Sample};
use overtake::sim::campaign;
use overtake::sim::{Scenario, Setup, WeightSelector};
use wasm_bindgen_test::wasm_bindgen_test;

#[path = "support/follower.rs"]
mod follower;
use follower::{follower_scenario, shipped_setup};

const SHIPPED: &[u8] = include_bytes!("../www/policies/overtake-rl.safetensors");

fn braking_park() -> Arc<Setup> {
    shipped_setup("braking_park")
}

/// Scenario 10 of Braking Park's 40-scenario follower campaign (seed 1): the shipped policy
/// runs into the follower there, and behind the 4 s shield it does not (README, the shield).
fn contact_scenario(setup: &Setup) -> Scenario {
    follower_scenario(setup, 10)
}

fn shipped() -> Arc<PolicySelector> {
    Arc::new(PolicySelector::from_bytes(SHIPPED, "shipped").unwrap())
}

#[test]
#[wasm_bindgen_test]
fn recording_the_shielded_policy_changes_no_choice_and_marks_the_interventions() {
    let setup = braking_park();
    let sc = contact_scenario(&setup);
    let policy = shipped();
    let recorded = distill::record(&policy, &setup, std::slice::from_ref(&sc), 4.0, 1).unwrap();
    let (samples, metrics) = &recorded[0];
    let as_selector: Arc<dyn WeightSelector> = Arc::clone(&policy) as Arc<dyn WeightSelector>;
    let shielded = overtake::sim::shield::shielded(Arc::clone(&as_selector), Some(4.0)).unwrap();
    let reference = campaign::run_scenario(&setup, &sc, Some(&shielded)).unwrap();
    let bare = campaign::run_scenario(&setup, &sc, Some(&as_selector)).unwrap();
    // Recording is the shielded campaign's run to the bit, and the shield clears the contact.
    assert_eq!(metrics, &reference.metrics);
    assert!(!metrics.collision && metrics.overtakes() == 2, "{metrics:?}");
    let contact_s = bare.metrics.collision_time_s.expect("the bare policy runs into the follower");
    assert!((13.0..13.8).contains(&contact_s), "{contact_s}");
    // One sample per planning step; `chosen` is the policy's own greedy choice.
    assert_eq!(samples.len(), metrics.steps);
    assert!(samples.iter().all(|s| s.chosen == policy.policy().greedy(&s.obs)));
    // The first intervention comes within the horizon before the bare run's contact: the shield
    // foresaw it there (0.35 s per planning step).
    let steps: Vec<usize> = (0..samples.len()).filter(|&i| samples[i].intervened()).collect();
    assert!(!steps.is_empty() && steps.len() <= 5, "{steps:?}");
    let first_s = steps[0] as f64 * 0.35;
    assert!(first_s < contact_s && first_s > contact_s - 4.0 - 0.35, "{first_s} {contact_s}");
    // Where it intervened, the policy's own set ran into a car and the shield's ran clear; every
    // set was played wherever a car was near, and a contact was foreseen at more steps than the
    // shield had to act on (a set other than the policy's would have run into the car).
    for &i in &steps {
        let c = &samples[i].contact_s;
        assert!(c[samples[i].chosen].is_some() && c[samples[i].shielded].is_none(), "step {i}: {c:?}");
    }
    assert!(samples.iter().all(|s| s.contact_s.is_empty() || s.contact_s.len() == 3));
    let foreseen = samples.iter().filter(|s| s.foreseen()).count();
    assert!(foreseen > steps.len(), "{foreseen} foreseen, {} interventions", steps.len());
}

/// The shipped policy (a fresh one's near-uniform logits would tie everywhere), `rows` random
/// observations in [-1, 1], and at every `every`-th of them a "shield" that foresaw a contact
/// for the teacher's greedy set and took the next most probable one.
fn synthetic(rows: usize, every: usize) -> (Checkpoint, Vec<Sample>) {
    let checkpoint = Checkpoint::from_bytes_unchecked(SHIPPED).unwrap();
    let (policy, spec) = (&checkpoint.policy, checkpoint.policy.spec());
    let mut rng = overtake::rng::Rng::new(9);
    let samples = (0..rows)
        .map(|i| {
            let obs: Vec<f32> = (0..spec.len()).map(|_| rng.uniform(-1.0, 1.0) as f32).collect();
            let chosen = policy.greedy(&obs);
            if i % every != 0 {
                return Sample { obs, chosen, shielded: chosen, contact_s: vec![None; 3] };
            }
            let p = policy.probabilities(&obs);
            let shielded = (0..3).filter(|&a| a != chosen).max_by(|&a, &b| p[a].total_cmp(&p[b])).unwrap();
            let mut contact_s = vec![None; 3];
            contact_s[chosen] = Some(2.0);
            Sample { obs, chosen, shielded, contact_s }
        })
        .collect();
    (checkpoint, samples)
}

fn copy(checkpoint: &Checkpoint) -> Checkpoint {
    Checkpoint::from_bytes_unchecked(&checkpoint.to_bytes().unwrap()).unwrap()
}

#[test]
#[wasm_bindgen_test]
fn fitting_takes_the_shields_set_where_it_intervened_and_keeps_the_teachers_elsewhere() {
    let (teacher, samples) = synthetic(400, 50);
    let mut student = copy(&teacher);
    let config = DistillConfig { epochs: 30, learning_rate: 1e-3, ..DistillConfig::default() };
    let mut logs = Vec::new();
    distill::fit(&teacher.policy, &mut student.policy, &samples, &config, |l| logs.push(l.clone())).unwrap();
    let (first, last) = (&logs[0], logs.last().unwrap());
    assert_eq!(logs.len(), 30);
    assert_eq!(last.shield_agreement, Some(1.0), "{last:?}");
    assert_eq!(last.safe_share, Some(1.0), "{last:?}");
    // Random observations put many of the teacher's choices near a tie, so a few flip.
    assert!(last.teacher_agreement.unwrap() >= 0.9, "{last:?}");
    assert!(last.loss < 0.5 * first.loss, "{first:?} {last:?}");
    // At the start the student is the teacher: every other step agrees, no intervened one does.
    let mut fresh = copy(&teacher);
    let mut once = Vec::new();
    let no_steps = DistillConfig { learning_rate: 1e-9, epochs: 1, ..DistillConfig::default() };
    distill::fit(&teacher.policy, &mut fresh.policy, &samples, &no_steps, |l| once.push(l.clone())).unwrap();
    let start = &once[0];
    assert_eq!(
        (start.shield_agreement, start.safe_share, start.teacher_agreement),
        (Some(0.0), Some(0.0), Some(1.0))
    );
    // Each intervened step, one by one, now goes the shield's way.
    for s in samples.iter().filter(|s| s.intervened()) {
        assert_eq!(student.policy.greedy(&s.obs), s.shielded);
    }
}

/// The mean over `samples` without a foreseen contact of the mean squared difference between
/// the student's and the teacher's mean-centred logits (nats²).
fn centred_logit_gap(teacher: &Checkpoint, student: &Checkpoint, samples: &[Sample]) -> f64 {
    let centred = |z: Vec<f32>| {
        let mean = z.iter().sum::<f32>() / z.len() as f32;
        z.into_iter().map(move |x| f64::from(x - mean))
    };
    let (mut sum, mut n) = (0.0, 0usize);
    for s in samples.iter().filter(|s| !s.foreseen()) {
        let t = centred(teacher.policy.logits_and_value(&s.obs).0);
        let u = centred(student.policy.logits_and_value(&s.obs).0);
        let squares: Vec<f64> = t.zip(u).map(|(a, b)| (a - b).powi(2)).collect();
        sum += squares.iter().sum::<f64>() / squares.len() as f64;
        n += 1;
    }
    sum / n as f64
}

#[test]
#[wasm_bindgen_test]
fn the_logit_anchor_keeps_the_teachers_logits_where_the_shield_saw_nothing() {
    let (teacher, samples) = synthetic(400, 50);
    let fitted = |logit_anchor: f32| {
        let mut student = copy(&teacher);
        let config =
            DistillConfig { epochs: 30, learning_rate: 1e-3, logit_anchor, ..DistillConfig::default() };
        let mut last = None;
        distill::fit(&teacher.policy, &mut student.policy, &samples, &config, |l| last = Some(l.clone()))
            .unwrap();
        (centred_logit_gap(&teacher, &student, &samples), last.unwrap())
    };
    let (free_gap, free) = fitted(0.0);
    let (held_gap, held) = fitted(10.0);
    // Natively 5.0e-3 against 7.3e-2 nats²: the anchor holds the unforeseen steps' logits 14
    // times closer to the teacher's, and flips fewer of its choices there (0.969 against 0.952).
    assert!(held_gap < 0.1 * free_gap, "anchored {held_gap:.2e} nats², free {free_gap:.2e}");
    assert!(held.teacher_agreement > free.teacher_agreement, "{free:?} {held:?}");
    // Every foreseen step still goes to a clear set, and the shield's own set wins at 7 of the 8
    // interventions against all 8 without the anchor: the price of holding the rest.
    assert_eq!((free.safe_share, held.safe_share), (Some(1.0), Some(1.0)), "{free:?} {held:?}");
    assert_eq!(free.shield_agreement, Some(1.0), "{free:?}");
    assert!(held.shield_agreement >= Some(0.75), "{held:?}");
    let mut student = copy(&teacher);
    let bad = DistillConfig { logit_anchor: -1.0, ..DistillConfig::default() };
    let e = distill::fit(&teacher.policy, &mut student.policy, &samples, &bad, |_| {}).unwrap_err();
    assert!(e.to_string().contains("logit anchor -1"), "{e}");
}

#[test]
#[wasm_bindgen_test]
fn fitting_is_deterministic_for_a_seed() {
    let (teacher, samples) = synthetic(300, 30);
    let fit = |seed: u64| {
        let mut student = copy(&teacher);
        let config = DistillConfig { epochs: 3, seed, ..DistillConfig::default() };
        distill::fit(&teacher.policy, &mut student.policy, &samples, &config, |_| {}).unwrap();
        student.to_bytes().unwrap()
    };
    let a = fit(3);
    assert_eq!(a, fit(3));
    assert_ne!(a, fit(4));
    // A golden file natively. Candle's training arithmetic (its SIMD matrix products) differs
    // in wasm, as PPO's does (`tests/ppo_cartpole.rs`), so Node checks the repeat only; a
    // fitted checkpoint then drives the same bits in both (the inference path is plain Rust).
    #[cfg(not(target_arch = "wasm32"))]
    {
        let mut digest = overtake::sim::Digest::new();
        digest.write(&a);
        assert_eq!(digest.hex(), "544e617cf25025cb");
    }
}

#[test]
#[wasm_bindgen_test]
fn bad_samples_and_settings_are_refused_by_value() {
    let (teacher, mut samples) = synthetic(20, 5);
    let mut student = copy(&teacher);
    let config = DistillConfig::default();
    let len = samples[0].obs.len();
    samples[3].obs.pop();
    let e = distill::fit(&teacher.policy, &mut student.policy, &samples, &config, |_| {}).unwrap_err();
    assert!(e.to_string().contains(&format!("sample 3 has {} features", len - 1)), "{e}");
    samples[3].obs.push(0.0);
    samples[7].shielded = 3;
    let e = distill::fit(&teacher.policy, &mut student.policy, &samples, &config, |_| {}).unwrap_err();
    assert!(e.to_string().contains("sample 7") && e.to_string().contains("has 3"), "{e}");
    samples[7].shielded = 0;
    samples[9].contact_s = vec![None; 2];
    let e = distill::fit(&teacher.policy, &mut student.policy, &samples, &config, |_| {}).unwrap_err();
    assert!(e.to_string().contains("sample 9") && e.to_string().contains("2 contact times"), "{e}");
    samples[9].contact_s.clear();
    let zero = DistillConfig { epochs: 0, ..DistillConfig::default() };
    let e = distill::fit(&teacher.policy, &mut student.policy, &samples, &zero, |_| {}).unwrap_err();
    assert!(e.to_string().contains("epochs 0"), "{e}");
    // Nothing was fitted: the student is still the teacher.
    assert_eq!(student.to_bytes().unwrap(), teacher.to_bytes().unwrap());
    let setup = braking_park();
    let e = distill::record(&shipped(), &setup, &[contact_scenario(&setup)], 0.0, 1).unwrap_err();
    assert!(e.to_string().contains("shield horizon 0 s"), "{e}");
}

// Threads: native only.
#[cfg(not(target_arch = "wasm32"))]
#[test]
fn collecting_does_not_depend_on_the_thread_count() {
    let oval = shipped_setup("oval");
    use overtake::sim::OpponentKind;
    let sets = [(Arc::clone(&oval), OpponentKind::Raceline), (oval, OpponentKind::Reactive)];
    let one = distill::collect(&shipped(), &sets, 3, 11, 4.0, 1).unwrap();
    let two = distill::collect(&shipped(), &sets, 3, 11, 4.0, 2).unwrap();
    assert_eq!(one, two);
    assert_eq!(one.sets.len(), 2);
    assert_eq!(one.samples.len(), one.sets.iter().map(|s| s.steps).sum::<usize>());
    assert_eq!(
        one.samples.iter().filter(|s| s.intervened()).count(),
        one.sets.iter().map(|s| s.interventions).sum::<usize>()
    );
}
