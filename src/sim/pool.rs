//! Independent jobs on worker threads with the results in job order, so the thread count can
//! never change what a campaign, a shard or a soak reports.

use std::sync::atomic::{AtomicUsize, Ordering};

/// Runs `run` on every job with `threads` workers (1 or fewer: on the calling thread) and returns
/// the results in the order of `jobs`. Workers take the next job from a shared counter, so a slow
/// job does not hold up the others. Errors only if a worker thread stopped early (it panicked).
pub fn map_in_order<J, R, F>(jobs: &[J], threads: usize, run: F) -> Result<Vec<R>, String>
where
    J: Sync,
    R: Send,
    F: Fn(&J) -> R + Sync,
{
    if threads <= 1 || jobs.len() <= 1 {
        return Ok(jobs.iter().map(run).collect());
    }
    let next = AtomicUsize::new(0);
    let mut indexed: Vec<(usize, R)> = std::thread::scope(|scope| {
        let workers: Vec<_> = (0..threads.min(jobs.len()))
            .map(|_| {
                scope.spawn(|| {
                    let mut done = Vec::new();
                    loop {
                        let i = next.fetch_add(1, Ordering::Relaxed);
                        let Some(job) = jobs.get(i) else { break };
                        done.push((i, run(job)));
                    }
                    done
                })
            })
            .collect();
        workers.into_iter().flat_map(|w| w.join().unwrap_or_default()).collect()
    });
    if indexed.len() != jobs.len() {
        return Err("a worker thread stopped early".to_owned());
    }
    indexed.sort_by_key(|(i, _)| *i);
    Ok(indexed.into_iter().map(|(_, r)| r).collect())
}

#[cfg(test)]
mod tests {
    use super::map_in_order;

    #[test]
    fn results_come_back_in_job_order_for_any_thread_count() {
        let jobs: Vec<u64> = (0..97).collect();
        // Uneven work, so workers finish out of order.
        let work = |&j: &u64| (0..(j % 7) * 1000).fold(j, |a, b| a.wrapping_mul(31).wrapping_add(b));
        let one = map_in_order(&jobs, 1, work).unwrap();
        for threads in [2, 3, 8, 200] {
            assert_eq!(map_in_order(&jobs, threads, work).unwrap(), one, "{threads} threads");
        }
        assert_eq!(one.len(), 97);
        assert_eq!(one[0], 0);
    }
}
