//! Bounded parallelism: run a closure on a rayon pool of a given size.
//!
//! Pools are built once per thread count and reused, so a caller that solves thousands of
//! small problems with `threads = Some(k)` does not start k threads per call.

use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};
use thiserror::Error;

/// The worker pool for `threads` could not be used.
#[derive(Debug, Error, Clone, PartialEq, Eq)]
pub enum ThreadsError {
    /// `threads = Some(0)`.
    #[error("threads must be at least 1")]
    Zero,
    /// The operating system refused to start the threads.
    #[error("could not start {threads} worker threads: {reason}")]
    Spawn {
        /// Requested thread count.
        threads: usize,
        /// The pool builder's message.
        reason: String,
    },
}

/// The largest thread count the front ends accept: `4 ×` the available cores, at least 64
/// (so that a script that works on one machine keeps working on a smaller one) and at most
/// 1024 (each thread is a stack and an OS thread; thousands take seconds to start and can
/// exhaust the process's thread limit).
///
/// # Example
/// ```
/// let cap = accord_core::parallel::max_threads();
/// assert!((64..=1024).contains(&cap));
/// ```
pub fn max_threads() -> usize {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    cores.saturating_mul(4).clamp(64, 1024)
}

fn pools() -> &'static Mutex<HashMap<usize, Arc<rayon::ThreadPool>>> {
    static POOLS: OnceLock<Mutex<HashMap<usize, Arc<rayon::ThreadPool>>>> = OnceLock::new();
    POOLS.get_or_init(|| Mutex::new(HashMap::new()))
}

/// Runs `f` with at most `threads` rayon workers (`None`: rayon's global pool, all cores).
///
/// # Errors
/// [`ThreadsError::Zero`] for `Some(0)`, [`ThreadsError::Spawn`] if the pool cannot start.
///
/// # Example
/// ```
/// use accord_core::parallel::with_threads;
/// let n = with_threads(Some(2), || rayon::current_num_threads()).unwrap();
/// assert_eq!(n, 2);
/// ```
pub fn with_threads<R, F>(threads: Option<usize>, f: F) -> Result<R, ThreadsError>
where
    R: Send,
    F: FnOnce() -> R + Send,
{
    let Some(t) = threads else {
        return Ok(f());
    };
    if t == 0 {
        return Err(ThreadsError::Zero);
    }
    let pool = {
        let mut map = pools().lock().unwrap_or_else(|e| e.into_inner());
        match map.get(&t) {
            Some(p) => Arc::clone(p),
            None => {
                let p = rayon::ThreadPoolBuilder::new()
                    .num_threads(t)
                    .thread_name(move |i| format!("accord-{t}-{i}"))
                    .build()
                    .map_err(|e| ThreadsError::Spawn {
                        threads: t,
                        reason: e.to_string(),
                    })?;
                let p = Arc::new(p);
                map.insert(t, Arc::clone(&p));
                p
            }
        }
    };
    Ok(pool.install(f))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pools_are_reused_and_sized() {
        for _ in 0..50 {
            assert_eq!(
                with_threads(Some(3), rayon::current_num_threads).unwrap(),
                3
            );
        }
        let cached = pools().lock().unwrap().len();
        assert_eq!(with_threads(Some(3), || 1).unwrap(), 1);
        assert_eq!(
            pools().lock().unwrap().len(),
            cached,
            "the pool of 3 was reused"
        );
        assert!(matches!(
            with_threads(Some(0), || ()),
            Err(ThreadsError::Zero)
        ));
    }
}
