//! Time limits and cooperative cancellation shared by all solvers.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// A deadline plus a stop flag, shared by every worker of one solve.
///
/// Solvers call [`Control::should_stop`] often (every few hundred branch-and-bound nodes or
/// every iteration); it is cheap once the flag is set, and reads the clock otherwise.
#[derive(Debug)]
pub struct Control {
    deadline: Option<Instant>,
    stopped: AtomicBool,
}

impl Control {
    /// A control that expires `limit` from now (`None`: never).
    pub fn new(limit: Option<Duration>) -> Control {
        Control {
            deadline: limit.map(|d| Instant::now() + d),
            stopped: AtomicBool::new(false),
        }
    }

    /// A control that never expires.
    pub fn unlimited() -> Control {
        Control::new(None)
    }

    /// Whether the solver should stop now (the deadline passed or [`Control::stop`] was called).
    #[inline]
    pub fn should_stop(&self) -> bool {
        if self.stopped.load(Ordering::Relaxed) {
            return true;
        }
        match self.deadline {
            Some(d) if Instant::now() >= d => {
                self.stopped.store(true, Ordering::Relaxed);
                true
            }
            _ => false,
        }
    }

    /// Whether the solve was stopped (without reading the clock).
    #[inline]
    pub fn was_stopped(&self) -> bool {
        self.stopped.load(Ordering::Relaxed)
    }

    /// Asks every worker to stop.
    pub fn stop(&self) {
        self.stopped.store(true, Ordering::Relaxed);
    }
}
