//! A handle on a long call: a stop request from outside, and how far the call has got.
//!
//! A front end (the Python binding, a GUI, a batch runner) cannot interrupt a Rust thread; it
//! can only ask. A [`Monitor`] is that request, shared by the caller and the computation: the
//! caller calls [`Monitor::stop`] (on Ctrl-C, a cancel button, a deadline of its own) and
//! reads [`Monitor::fraction`]; the computation polls [`Monitor::is_stopped`] in its long
//! loops and reports its work with [`Monitor::set_total`] and [`Monitor::advance`].
//!
//! Clones share one state, so the caller keeps a clone and hands the other to the call.
//!
//! # Example
//! ```
//! use accord_core::monitor::Monitor;
//! let m = Monitor::new();
//! let worker = m.clone();
//! worker.set_total(10);
//! worker.advance(4);
//! assert_eq!(m.fraction(), Some(0.4));
//! m.stop();
//! assert!(worker.is_stopped());
//! ```

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Arc;

#[derive(Debug, Default)]
struct State {
    stopped: AtomicBool,
    done: AtomicU64,
    total: AtomicU64,
}

/// A shared stop request and progress counter (see the module docs).
#[derive(Clone, Debug, Default)]
pub struct Monitor {
    state: Arc<State>,
}

impl Monitor {
    /// A monitor that is not stopped and has no work recorded.
    pub fn new() -> Monitor {
        Monitor::default()
    }

    /// Asks the computation to stop as soon as it can. Idempotent.
    pub fn stop(&self) {
        self.state.stopped.store(true, Ordering::Relaxed);
    }

    /// Whether [`Monitor::stop`] was called (one relaxed atomic load: cheap in inner loops).
    #[inline]
    pub fn is_stopped(&self) -> bool {
        self.state.stopped.load(Ordering::Relaxed)
    }

    /// Declares the amount of work (in any unit) and resets the work done to 0.
    pub fn set_total(&self, total: u64) {
        self.state.done.store(0, Ordering::Relaxed);
        self.state.total.store(total, Ordering::Relaxed);
    }

    /// Records `units` more of work done (from any thread).
    #[inline]
    pub fn advance(&self, units: u64) {
        self.state.done.fetch_add(units, Ordering::Relaxed);
    }

    /// The fraction of the declared work done, in `[0, 1]`; `None` before
    /// [`Monitor::set_total`] (or with a total of 0).
    pub fn fraction(&self) -> Option<f64> {
        let total = self.state.total.load(Ordering::Relaxed);
        if total == 0 {
            return None;
        }
        let done = self.state.done.load(Ordering::Relaxed).min(total);
        Some(done as f64 / total as f64)
    }
}
