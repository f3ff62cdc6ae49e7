//! Long core calls that Ctrl-C can interrupt, and that can report progress.
//!
//! Python runs signal handlers only on its main thread, between bytecodes: while a core call
//! holds the calling thread, a Ctrl-C stays pending until the call returns (and then surfaces
//! in whatever Python code runs next, e.g. numpy's import of its C API, as a panic). So the
//! call runs on a worker thread with the GIL released, and the calling thread waits for it in
//! slices of [`POLL`], taking the GIL between slices to run the signal handlers
//! (`py.check_signals()`) and the progress callback. On a pending exception it stops the
//! core through the [`Monitor`], waits for it to return, drops its result and raises the
//! exception (`KeyboardInterrupt`) before any numpy array is made. Nothing here imports
//! numpy (the command line runs without it); see [`settle`] for calls that make arrays.
//!
//! Starting a thread per call would cost more than many calls take, so the workers are
//! kept: a few idle ones wait for their next call (see [`Worker`]).
use accord_core::monitor::Monitor;
use pyo3::prelude::*;
use std::panic::{catch_unwind, resume_unwind, AssertUnwindSafe};
use std::sync::{mpsc, Arc, Condvar, Mutex, PoisonError};
use std::thread::Result as ThreadResult;
use std::time::{Duration, Instant};

/// How long the calling thread waits between signal checks: the delay Ctrl-C adds, on top of
/// the time the core takes to notice the stop request.
const POLL: Duration = Duration::from_millis(50);

/// At most one progress call per this interval (about 10 a second).
const PROGRESS_EVERY: Duration = Duration::from_millis(100);

/// Stack of a worker thread. Generous, because the calls used to run on the main thread
/// (8 MiB on Linux) and recursive solvers must not get less; it is address space, not memory.
const STACK: usize = 64 << 20;

/// Idle workers kept for later calls (more are started when calls overlap).
const MAX_IDLE: usize = 4;

/// A call handed to a worker.
type Job = Box<dyn FnOnce() + Send + 'static>;

/// A worker thread, as the sending end of its queue of jobs.
struct Worker(mpsc::Sender<Job>);

/// The idle workers, and the process they were started in: a child made by `fork` has none
/// of its parent's threads, so it must not send them jobs.
static IDLE: Mutex<(u32, Vec<Worker>)> = Mutex::new((0, Vec::new()));

impl Worker {
    /// An idle worker, or a new one.
    fn take() -> std::io::Result<Worker> {
        let pid = std::process::id();
        // `try_lock`: after a fork the lock may be held by a thread the child does not have.
        if let Ok(mut idle) = IDLE.try_lock() {
            if idle.0 != pid {
                *idle = (pid, Vec::new());
            }
            if let Some(w) = idle.1.pop() {
                return Ok(w);
            }
        }
        let (tx, rx) = mpsc::channel::<Job>();
        std::thread::Builder::new()
            .name("accord-call".into())
            .stack_size(STACK)
            .spawn(move || {
                for job in rx {
                    job();
                }
            })?;
        Ok(Worker(tx))
    }

    /// Keeps the worker for a later call (or lets its thread end).
    fn put_back(self) {
        if let Ok(mut idle) = IDLE.try_lock() {
            if idle.0 == std::process::id() && idle.1.len() < MAX_IDLE {
                idle.1.push(self);
            }
        }
    }
}

/// Where a job leaves its result: `done` is set once, after the call returned (or panicked).
struct Slot<T> {
    state: Mutex<(bool, Option<ThreadResult<T>>)>,
    ready: Condvar,
}

impl<T> Slot<T> {
    fn lock(&self) -> std::sync::MutexGuard<'_, (bool, Option<ThreadResult<T>>)> {
        self.state.lock().unwrap_or_else(PoisonError::into_inner)
    }

    /// Waits at most `timeout` for the job; whether it is done.
    fn wait(&self, timeout: Duration) -> bool {
        let guard = self.lock();
        let (guard, _) = self
            .ready
            .wait_timeout_while(guard, timeout, |s| !s.0)
            .unwrap_or_else(PoisonError::into_inner);
        guard.0
    }
}

/// Blocks until the job is done when dropped: the job borrows from the caller's frame, so the
/// caller must not leave it (not even by unwinding) while the job may still run.
struct Join<'a, T>(&'a Slot<T>);

impl<T> Drop for Join<'_, T> {
    fn drop(&mut self) {
        while !self.0.wait(Duration::from_secs(3600)) {}
    }
}

/// Runs `f` on a worker; the returned [`Join`] must be waited on before the caller's frame
/// (which `f` borrows) ends, which its `Drop` guarantees.
fn start<'a, T, F>(slot: &'a Arc<Slot<T>>, f: F) -> std::io::Result<(Worker, Join<'a, T>)>
where
    T: Send + 'static,
    F: FnOnce() -> T + Send,
{
    let job_slot = Arc::clone(slot);
    let job = move || {
        let result = catch_unwind(AssertUnwindSafe(f));
        // `f` has been consumed: nothing borrowed is touched after this point.
        let mut state = job_slot.lock();
        *state = (true, Some(result));
        job_slot.ready.notify_all();
    };
    let job: Box<dyn FnOnce() + Send + '_> = Box::new(job);
    // SAFETY: only the lifetime is erased (`T: 'static`, so it is `f`'s borrows). They live
    // in frames enclosing the caller's, which holds the `Join` returned below until the job
    // is done, and `Join` does not let that frame end, not even by unwinding, before the job
    // has set `done` after its last use of `f`. A job that cannot be sent is dropped here,
    // before any `Join` exists.
    let job: Job = unsafe { std::mem::transmute::<Box<dyn FnOnce() + Send + '_>, Job>(job) };
    let mut job = Some(job);
    for _ in 0..2 {
        let worker = Worker::take()?;
        match worker
            .0
            .send(job.take().expect("the job is put back after a failed send"))
        {
            Ok(()) => return Ok((worker, Join(slot))),
            // the worker's thread has gone (it cannot, short of a fork): try a new one
            Err(mpsc::SendError(back)) => job = Some(back),
        }
    }
    Err(std::io::Error::other("no worker thread accepted the call"))
}

/// Runs `f` (a core call) so that Ctrl-C interrupts it; see the module docs.
///
/// `monitor` must be the one `f` polls (a core call without one still runs to its end, but
/// its result is then discarded and the `KeyboardInterrupt` raised).
///
/// # Errors
/// The pending Python exception (`KeyboardInterrupt`, or whatever a signal handler raised),
/// or an `InternalError` if no worker thread can be started.
pub fn run_interruptible<T, F>(py: Python<'_>, monitor: &Monitor, f: F) -> PyResult<T>
where
    T: Send + 'static,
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
    T: Send + 'static,
    F: FnOnce() -> T + Send,
{
    let slot = Arc::new(Slot {
        state: Mutex::new((false, None)),
        ready: Condvar::new(),
    });
    let (worker, join) = start(&slot, f).map_err(|e| {
        crate::errors::raise(
            py,
            "InternalError",
            format!("could not start a worker thread: {e}"),
        )
    })?;
    let mut failure: Option<PyErr> = None;
    let mut last_report = Instant::now();
    let mut last_fraction = None;
    while !py.detach(|| slot.wait(POLL)) {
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
    drop(join); // done: returns at once
    let result = slot
        .lock()
        .1
        .take()
        .expect("a done job has left its result");
    worker.put_back();
    let value = match result {
        Ok(value) => value,
        // re-raise the core's panic here, as if it had run on this thread
        Err(panic) => resume_unwind(panic),
    };
    if let Some(e) = failure {
        return Err(e);
    }
    // A Ctrl-C in the last slice: raise it now, not in the caller's conversions (a caller
    // that makes the first numpy arrays of the process calls `settle` too).
    py.check_signals()?;
    // A last call at 1.0, so that a progress bar always closes.
    if let Some(cb) = progress {
        if last_fraction != Some(1.0) && monitor.fraction() == Some(1.0) {
            cb.call1((1.0,))?;
        }
    }
    Ok(value)
}

/// For a core call whose result becomes numpy arrays and whose arguments were none (so
/// numpy's C API may not be loaded yet): raises a Ctrl-C that came during the call (dropping
/// its result, as Python would at its next bytecode), then loads numpy's API fallibly. The
/// numpy crate loads it on the first array by running Python code (numpy's version check)
/// and panics on any exception there, a pending signal's included.
///
/// # Errors
/// The pending Python exception, or numpy's import error.
pub fn settle(py: Python<'_>) -> PyResult<()> {
    py.check_signals()?;
    numpy::get_array_module(py)?;
    Ok(())
}
