//! Long calls as a notebook expects them. The work runs on a thread of its own (the GIL
//! released) while the calling thread, every 100 ms, checks for signals — Ctrl-C asks the
//! work to stop ([`cableloop::Watch::cancelled`]), waits for it to end (at its next unit of
//! work) and raises `KeyboardInterrupt` — and moves a progress bar: tqdm's (`tqdm.auto`, a
//! widget in Jupyter), when tqdm is installed and `progress` is on, shown once the call has
//! taken a second. Rust's stderr does not reach a notebook's cell; this goes through Python.

use pyo3::prelude::*;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// How often the calling thread looks at the work.
const POLL: Duration = Duration::from_millis(100);

/// The work's side: units done, and whether to stop.
#[derive(Default)]
pub struct PyWatch {
    done: AtomicUsize,
    stop: AtomicBool,
}

impl cableloop::Watch for PyWatch {
    fn tick(&self) {
        self.done.fetch_add(1, Ordering::Relaxed);
    }

    fn cancelled(&self) -> bool {
        self.stop.load(Ordering::Relaxed)
    }
}

/// Says that the work has ended when it goes out of scope.
struct Done<'a>(&'a AtomicBool);

impl Drop for Done<'_> {
    fn drop(&mut self) {
        self.0.store(true, Ordering::Release);
    }
}

/// A tqdm bar of `total` units (unknown: `None`) named `what`, or none without tqdm.
fn bar<'py>(py: Python<'py>, total: Option<usize>, what: &str) -> Option<Bound<'py, PyAny>> {
    let tqdm = py.import("tqdm.auto").ok()?.getattr("tqdm").ok()?;
    let kwargs = pyo3::types::PyDict::new(py);
    kwargs.set_item("total", total).ok()?;
    kwargs.set_item("desc", what).ok()?;
    kwargs.set_item("delay", 1.0).ok()?;
    kwargs.set_item("leave", false).ok()?;
    tqdm.call((), Some(&kwargs)).ok()
}

/// Runs `work` on a thread of its own, watched from this one (see the module doc): its result,
/// or `KeyboardInterrupt` (any error a signal handler raised) once it has stopped.
pub fn watched<T: Send>(
    py: Python<'_>,
    progress: bool,
    total: Option<usize>,
    what: &str,
    work: impl FnOnce(&PyWatch) -> T + Send,
) -> PyResult<T> {
    let watch = PyWatch::default();
    let bar = progress.then(|| bar(py, total, what)).flatten();
    let mut shown = 0;
    // The bar's update runs Python code, where a pending Ctrl-C raises its KeyboardInterrupt:
    // that one is returned (to stop the work); any other failure to draw is no reason to fail
    // the work.
    let mut show = |bar: &Option<Bound<'_, PyAny>>| -> Option<PyErr> {
        let b = bar.as_ref()?;
        let done = watch.done.load(Ordering::Relaxed);
        if done <= shown {
            return None;
        }
        let step = done - shown;
        shown = done;
        b.call_method1("update", (step,))
            .err()
            .filter(|e| !e.is_instance_of::<pyo3::exceptions::PyException>(py))
    };
    let finished = AtomicBool::new(false);
    let result = std::thread::scope(|s| {
        let handle = s.spawn(|| {
            // Set however the work ends, a panic included (join reports that below).
            let _done = Done(&finished);
            work(&watch)
        });
        loop {
            let finished = py.detach(|| {
                let start = Instant::now();
                while !finished.load(Ordering::Acquire) && start.elapsed() < POLL {
                    std::thread::sleep(Duration::from_millis(5));
                }
                finished.load(Ordering::Acquire)
            });
            let raised = show(&bar);
            if finished && raised.is_none() {
                break;
            }
            if let Some(e) = raised.or_else(|| py.check_signals().err()) {
                watch.stop.store(true, Ordering::Relaxed);
                let _ = py.detach(|| handle.join());
                return Err(e);
            }
        }
        py.detach(|| handle.join()).map_err(|_| {
            crate::error::Error::new_err("the work stopped on an internal error (a panic)")
        })
    });
    if let Some(b) = &bar
        && let Err(e) = b.call_method0("close")
        && !e.is_instance_of::<pyo3::exceptions::PyException>(py)
    {
        return Err(e);
    }
    result
}
