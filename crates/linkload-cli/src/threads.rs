//! The threads a command runs on.

use anyhow::Context as _;

/// Positions per block when nothing is kept per sample (`--summary-only`,
/// `sweep`): large enough that merging blocks costs nothing, small enough to
/// share a cycle of a few hundred thousand steps among the threads.
pub const SUMMARY_BLOCK: usize = 8192;

/// A pool of `jobs` threads (default: one per core).
pub fn thread_pool(jobs: Option<usize>) -> anyhow::Result<rayon::ThreadPool> {
    let jobs = jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .with_context(|| format!("cannot start {jobs} threads"))
}
