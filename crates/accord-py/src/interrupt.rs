//! Long core calls that Ctrl-C can interrupt, and that can report progress.
//!
//! Python runs signal handlers only on its main thread, between bytecodes: while a core call
//! holds the calling thread, a Ctrl-C stays pending until the call returns (and then surfaces
//! in whatever Python code runs next, e.g. numpy's import of its C API, as a panic). So the
//! call runs on a worker thread with the GIL released, and the calling thread waits for it in
//! slices of [`POLL`], taking the GIL between slices to run the signal handlers
//! (`py.check_signals()`) and the progress callback. On a pending exception it stops the
//! core through the [`Monitor`], waits for it to return, drops its result and raises the
//! exception (`KeyboardInterrupt`) before any numpy array is made.
use accord_core::monitor::Monitor;
use pyo3::prelude::*;
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// How long the calling thread waits between signal checks: the delay Ctrl-C adds, on top of
/// the time the core takes to notice the stop request.
const POLL: Duration = Duration::from_millis(50);

/// At most one progress call per this interval (about 10 a second).
const PROGRESS_EVERY: Duration = Duration::from_millis(100);

/// Stack of the worker thread. Generous, because the call used to run on the main thread
/// (8 MiB on Linux) and recursive solvers must not get less; it is address space, not memory.
const STACK: usize = 64 << 20;

/// Runs `f` (a core call) so that Ctrl-C interrupts it; see the module docs.
///
/// `monitor` must be the one `f` polls (a core call without one still runs to its end, but
/// its result is then discarded and the `KeyboardInterrupt` raised).
///
/// # Errors
/// The pending Python exception (`KeyboardInterrupt`, or whatever a signal handler raised),
/// or an `InternalError` if the worker thread cannot be started.
pub fn run_interruptible<T, F>(py: Python<'_>, monitor: &Monitor, f: F) -> PyResult<T>
where
    T: Send,
    F: FnOnce() -> T + Send,
{
    run_watched(py, monitor, None, f)
}

/// [`run_interruptible`], also calling `progress(fraction)` (with the GIL, on the calling
/// thread) at most every 100 ms while `monitor` reports a new fraction of work done, and
/// with 1.0 at the end when all the work was done. An exception raised by `progress` stops
/// the call and is raised, as a signal's is.
///
/// # Errors
/// As [`run_interruptible`], or the exception raised by `progress`.
pub fn run_watched<T, F>(
    py: Python<'_>,
    monitor: &Monitor,
    progress: Option<&Bound<'_, PyAny>>,
    f: F,
) -> PyResult<T>
where
    T: Send,
    F: FnOnce() -> T + Send,
{
    std::thread::scope(|scope| {
        let (tx, rx) = mpsc::sync_channel(1);
        let worker = std::thread::Builder::new()
            .name("accord-call".into())
            .stack_size(STACK)
            .spawn_scoped(scope, move || {
                // The receiver outlives the worker unless the caller panicked; nothing to do then.
                let _ = tx.send(f());
            })
            .map_err(|e| {
                crate::errors::raise(
                    py,
                    "InternalError",
                    format!("could not start a worker thread: {e}"),
                )
            })?;
        let mut rx = Some(rx);
        let mut failure: Option<PyErr> = None;
        let mut last_report = Instant::now();
        let mut last_fraction = None;
        loop {
            let r = rx.take().expect("the receiver is put back after each wait");
            // `Receiver` is `Send` but not `Sync`: move it into the GIL-free closure and back.
            let (r, got) = py.detach(move || {
                let got = r.recv_timeout(POLL);
                (r, got)
            });
            rx = Some(r);
            match got {
                Ok(value) => {
                    if let Some(e) = failure {
                        return Err(e);
                    }
                    // A Ctrl-C in the last slice: raise it now, not in the caller's numpy calls.
                    py.check_signals()?;
                    // The numpy crate's first array runs Python code (numpy's version check)
                    // and panics on any exception there, a signal's included; this fallible
                    // call does that first run, so the arrays made next only read caches.
                    numpy::get_array_module(py)?;
                    // A last call at 1.0, so that a progress bar always closes.
                    if let Some(cb) = progress {
                        if last_fraction != Some(1.0) && monitor.fraction() == Some(1.0) {
                            cb.call1((1.0,))?;
                        }
                    }
                    return Ok(value);
                }
                Err(mpsc::RecvTimeoutError::Disconnected) => {
                    // The worker panicked without sending: re-raise its panic here, as if the
                    // call had run on this thread.
                    match worker.join() {
                        Err(panic) => std::panic::resume_unwind(panic),
                        Ok(()) => unreachable!("a worker that returns has sent its value"),
                    }
                }
                Err(mpsc::RecvTimeoutError::Timeout) => {}
            }
            if failure.is_some() {
                continue; // stopping: wait for the core to return
            }
            let mut check = || -> PyResult<()> {
                py.check_signals()?;
                if let Some(cb) = progress {
                    let fraction = monitor.fraction();
                    if fraction.is_some()
                        && fraction != last_fraction
                        && last_report.elapsed() >= PROGRESS_EVERY
                    {
                        last_fraction = fraction;
                        last_report = Instant::now();
                        cb.call1((fraction,))?;
                    }
                }
                Ok(())
            };
            if let Err(e) = check() {
                monitor.stop();
                failure = Some(e);
            }
        }
    })
}
