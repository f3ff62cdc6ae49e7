//! Time limits and cooperative cancellation shared by all solvers.

use crate::monitor::Monitor;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// A deadline plus a stop flag, shared by every worker of one solve, and optionally a
/// caller's [`Monitor`] whose stop request ends the solve as the deadline does.
///
/// Solvers call [`Control::should_stop`] often (every few hundred branch-and-bound nodes or
/// every iteration); it is cheap once the flag is set, and reads the clock otherwise.
#[derive(Debug)]
pub struct Control {
    deadline: Option<Instant>,
    stopped: AtomicBool,
    monitor: Option<Monitor>,
}

impl Control {
    /// A control that expires `limit` from now (`None`: never).
    pub fn new(limit: Option<Duration>) -> Control {
        Control {
            deadline: limit.map(|d| Instant::now() + d),
            stopped: AtomicBool::new(false),
            monitor: None,
        }
    }

    /// A control that expires `limit` from now (`None`: never) or when `monitor` is stopped.
    pub fn with_monitor(limit: Option<Duration>, monitor: Monitor) -> Control {
        Control {
            monitor: Some(monitor),
            ..Control::new(limit)
        }
    }

    /// A control that never expires.
    pub fn unlimited() -> Control {
        Control::new(None)
    }

    /// Whether the solver should stop now (the deadline passed, [`Control::stop`] was called
    /// or the monitor was stopped).
    #[inline]
    pub fn should_stop(&self) -> bool {
        if self.stopped.load(Ordering::Relaxed) {
            return true;
        }
        if self.monitor.as_ref().is_some_and(Monitor::is_stopped) {
            self.stopped.store(true, Ordering::Relaxed);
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
