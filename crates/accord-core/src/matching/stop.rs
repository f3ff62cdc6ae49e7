//! The stop request of the matching call running on this thread.
//!
//! [`solve_monitored`](super::solve_monitored) and
//! [`two_opt::run_monitored`](super::two_opt::run_monitored) install their [`Monitor`] here
//! for the duration of the call, and every method polls [`requested`] once per iteration (per
//! product `K x` in the eigensolver), ending its loop early. The methods' own signatures stay
//! those of the paper's algorithms; the iteration loops run on the calling thread (the
//! products inside may fan out), so a thread-local is the request's natural scope.

use crate::monitor::Monitor;
use std::cell::RefCell;

thread_local! {
    static CURRENT: RefCell<Option<Monitor>> = const { RefCell::new(None) };
}

/// Whether the monitor of the current call on this thread has been stopped.
#[inline]
pub(crate) fn requested() -> bool {
    CURRENT.with(|c| c.borrow().as_ref().is_some_and(Monitor::is_stopped))
}

/// Runs `f` with `monitor` installed as this thread's stop request (the previous one, if any,
/// is restored afterwards, also when `f` panics).
pub(crate) fn with<R>(monitor: &Monitor, f: impl FnOnce() -> R) -> R {
    struct Restore(Option<Monitor>);
    impl Drop for Restore {
        fn drop(&mut self) {
            let previous = self.0.take();
            CURRENT.with(|c| *c.borrow_mut() = previous);
        }
    }
    let previous = CURRENT.with(|c| c.borrow_mut().replace(monitor.clone()));
    let _restore = Restore(previous);
    f()
}
