//! Threads. Every parallel loop of the step writes disjoint slots and sums in a fixed order,
//! so the results are bitwise the same for any number of threads; the threads only change
//! the wall time.
//!
//! A stepping loop must run *inside* a pool ([`run_in_pool`]): a parallel loop started from
//! outside a rayon pool hands its work to the pool and sleeps until it is done. And the other
//! workers must not fall asleep between the step's parallel loops: waking a sleeping thread
//! (a halted virtual CPU, on a cloud machine) takes 50-100 us, more than a parallel loop of
//! a few thousand particles saves. So while the loop runs, every other worker spins,
//! looking for work ([`rayon::yield_now`]); the spinning costs a core the run has anyway.
//!
//! For the same reason every loop of the step is cut into tasks of a few microseconds, each
//! chunk its own task (`with_max_len(1)`): the thread that finishes first then waits for at
//! most one task. Rayon puts a worker that has found no work for some 30 rounds (~20 us here)
//! to sleep, even while it waits for the other half of its own loop; with chunks of 30-40 us
//! that happened in most loops, and waking it cost more than the loop's second thread saved
//! (docs/kernels.md). The force pass's pair sums are the exception: one part a thread, of as many pairs each (every
//! further cut adds pairs evaluated twice: see [`crate::forces`]).

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// The count [`set_threads`] gave, 0 for none.
static THREADS: AtomicUsize = AtomicUsize::new(0);

/// Sets the number of threads [`threads`] gives from now on, in place of `RAYON_NUM_THREADS`
/// (the command line's `--threads`); 0 goes back to the environment. The results do not
/// depend on it, only the wall time.
pub fn set_threads(n: usize) {
    THREADS.store(n, Ordering::Relaxed);
}

/// Number of threads a pool gets: the count of [`set_threads`], else `RAYON_NUM_THREADS`
/// (or all cores), with the `parallel` feature; one without it.
pub fn threads() -> usize {
    if cfg!(feature = "parallel") {
        let set = THREADS.load(Ordering::Relaxed);
        if set > 0 {
            return set;
        }
        std::env::var("RAYON_NUM_THREADS")
            .ok()
            .and_then(|v| v.parse().ok())
            .filter(|&n: &usize| n > 0)
            .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
    } else {
        1
    }
}

/// Runs `work` on a pool of `threads` threads, the calling code on one of them, the others
/// spinning for work until `work` returns.
pub fn run_in_pool<R: Send>(threads: usize, work: impl FnOnce() -> R + Send) -> R {
    let Ok(pool) = rayon::ThreadPoolBuilder::new().num_threads(threads).build() else {
        // No thread could be started: the loops run on the caller's thread, the same bits.
        return work();
    };
    if threads == 1 {
        return pool.install(work);
    }
    let done = AtomicBool::new(false);
    pool.install(|| {
        rayon::scope(|s| {
            for _ in 1..threads {
                s.spawn(|_| {
                    while !done.load(Ordering::Acquire) {
                        if rayon::yield_now() != Some(rayon::Yield::Executed) {
                            std::hint::spin_loop();
                        }
                    }
                });
            }
            // Set even if `work` panics, so that the spinners stop and the panic propagates.
            let _stop = Stop(&done);
            work()
        })
    })
}

struct Stop<'a>(&'a AtomicBool);

impl Drop for Stop<'_> {
    fn drop(&mut self) {
        self.0.store(true, Ordering::Release);
    }
}
