//! A progress bar on stderr that appears only once the work has taken a second, and never when
//! stderr is not a terminal (indicatif hides it then).

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// The bar for `len` units of work (see [`cableloop::Progress`]).
pub struct Progress {
    bar: ProgressBar,
    len: u64,
    started: Instant,
    shown: AtomicBool,
}

impl Progress {
    pub fn new(len: usize, what: &str) -> Self {
        let len = len as u64;
        let bar = ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::hidden());
        if let Ok(style) =
            ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} ({elapsed}, eta {eta})")
        {
            bar.set_style(style.progress_chars("=> "));
        }
        bar.set_message(what.to_string());
        Self {
            bar,
            len,
            started: Instant::now(),
            shown: AtomicBool::new(false),
        }
    }

    /// One unit done (the count stops at the length, for work whose length is an estimate).
    pub fn inc(&self) {
        if self.bar.position() < self.len {
            self.bar.inc(1);
        }
        if self.started.elapsed() > Duration::from_secs(1)
            && !self.shown.swap(true, Ordering::Relaxed)
        {
            self.bar.set_draw_target(ProgressDrawTarget::stderr());
        }
    }

    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}
