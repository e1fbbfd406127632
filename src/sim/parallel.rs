//! Runs independent jobs on worker threads and gives the results back in job order, so the
//! thread count can never change what a caller sees (the pattern of [`super::campaign::run_with`]).

use std::sync::atomic::{AtomicUsize, Ordering};

/// `f` applied to every job, on `threads` workers (1 or fewer: on the calling thread), in job
/// order. `None` if a worker thread stopped early (a panic `f` did not catch); callers that
/// must survive panics catch them inside `f`.
pub fn map_in_order<J: Sync, R: Send>(
    jobs: &[J],
    threads: usize,
    f: impl Fn(&J) -> R + Sync,
) -> Option<Vec<R>> {
    if threads <= 1 {
        return Some(jobs.iter().map(f).collect());
    }
    // Workers take the next job from a shared counter and return (index, result); the results
    // are put back in job order.
    let next = AtomicUsize::new(0);
    let mut indexed: Vec<(usize, R)> = std::thread::scope(|scope| {
        let workers: Vec<_> = (0..threads.min(jobs.len().max(1)))
            .map(|_| {
                scope.spawn(|| {
                    let mut done = Vec::new();
                    loop {
                        let i = next.fetch_add(1, Ordering::Relaxed);
                        let Some(job) = jobs.get(i) else { break };
                        done.push((i, f(job)));
                    }
                    done
                })
            })
            .collect();
        workers.into_iter().flat_map(|w| w.join().unwrap_or_default()).collect()
    });
    indexed.sort_by_key(|(i, _)| *i);
    (indexed.len() == jobs.len()).then(|| indexed.into_iter().map(|(_, r)| r).collect())
}
