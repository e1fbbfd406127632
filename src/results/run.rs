//! Running a plan's jobs (all, or one shard's) on worker threads.

use std::collections::BTreeMap;
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

use super::{Plan, Record};
use crate::sim::campaign::run_scenario;
use crate::sim::pool::map_in_order;
use crate::sim::{Setup, Shard, WeightSelector, shield};

/// Runs the jobs of `plan` that `shard` owns on `threads` workers and returns their records in
/// job order. `setups` holds every block's track by id; `selector` chooses the weights in mode
/// `rl`, and behind the shield over the plan's `shield_s` in its `rl-shield` rows. The records do not depend on the thread count or on how the jobs are sharded.
pub fn run(
    plan: &Plan,
    setups: &BTreeMap<String, Arc<Setup>>,
    selector: Option<&Arc<dyn WeightSelector>>,
    shard: Shard,
    threads: usize,
) -> Result<Vec<Record>, String> {
    run_with_progress(plan, setups, selector, shard, threads, &|_, _| {})
}

/// As [`run`], calling `progress(done, total)` after each job (from the worker that ran it), so a
/// long run can say how far it is.
pub fn run_with_progress(
    plan: &Plan,
    setups: &BTreeMap<String, Arc<Setup>>,
    selector: Option<&Arc<dyn WeightSelector>>,
    shard: Shard,
    threads: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<Record>, String> {
    plan.validate()?;
    for b in &plan.blocks {
        if !setups.contains_key(&b.track) {
            return Err(format!("plan block {}: track `{}` is not loaded", b.name, b.track));
        }
    }
    // The rl-shield jobs' selector (validation made sure such jobs come with the plan's horizon).
    let shielded = selector.map(|policy| shield::shielded(Arc::clone(policy), plan.shield_s)).transpose()?;
    let jobs: Vec<(usize, super::Job)> =
        plan.jobs().into_iter().enumerate().filter(|(i, _)| shard.owns(*i)).collect();
    let done = AtomicUsize::new(0);
    let results = map_in_order(&jobs, threads, |(i, job)| {
        let setup = &setups[&plan.blocks[job.block].track];
        let scenario = plan.scenario(setup, job);
        let result = run_scenario(setup, &scenario, if job.shielded { shielded.as_ref() } else { selector });
        progress(done.fetch_add(1, Ordering::Relaxed) + 1, jobs.len());
        result.map(|outcome| Record::new(*i, &outcome)).map_err(|e| {
            format!(
                "{} job {i} ({}{} scenario {}): {e}",
                plan.blocks[job.block].name,
                job.mode.name(),
                if job.shielded { " behind the shield" } else { "" },
                job.index
            )
        })
    })?;
    results.into_iter().collect()
}
