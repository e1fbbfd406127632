//! Running a plan's jobs (all, or one shard's) on worker threads.

use std::collections::BTreeMap;
use std::sync::Arc;

use super::{Plan, Record};
use crate::sim::campaign::run_scenario;
use crate::sim::pool::map_in_order;
use crate::sim::{Setup, Shard, WeightSelector};

/// Runs the jobs of `plan` that `shard` owns on `threads` workers and returns their records in
/// job order. `setups` holds every block's track by id; `selector` chooses the weights in mode
/// `rl`. The records do not depend on the thread count or on how the jobs are sharded.
pub fn run(
    plan: &Plan,
    setups: &BTreeMap<String, Arc<Setup>>,
    selector: Option<&Arc<dyn WeightSelector>>,
    shard: Shard,
    threads: usize,
) -> Result<Vec<Record>, String> {
    plan.validate()?;
    for b in &plan.blocks {
        if !setups.contains_key(&b.track) {
            return Err(format!("plan block {}: track `{}` is not loaded", b.name, b.track));
        }
    }
    let jobs: Vec<(usize, super::Job)> =
        plan.jobs().into_iter().enumerate().filter(|(i, _)| shard.owns(*i)).collect();
    let results = map_in_order(&jobs, threads, |(i, job)| {
        let setup = &setups[&plan.blocks[job.block].track];
        let scenario = plan.scenario(setup, job);
        run_scenario(setup, &scenario, selector).map(|outcome| Record::new(*i, &outcome)).map_err(|e| {
            format!(
                "{} job {i} ({} scenario {}): {e}",
                plan.blocks[job.block].name,
                job.mode.name(),
                job.index
            )
        })
    })?;
    results.into_iter().collect()
}
