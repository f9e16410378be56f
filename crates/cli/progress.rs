//! Progress indicators on a terminal; silent with `--quiet` or when stderr is not a terminal.

use std::io::IsTerminal;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressStyle};

/// A spinner that names the current step; each step's duration is returned.
pub struct Steps {
    bar: Option<ProgressBar>,
}

impl Steps {
    /// A spinner on stderr unless `quiet` or stderr is not a terminal.
    pub fn new(quiet: bool) -> Self {
        let bar = (!quiet && std::io::stderr().is_terminal()).then(|| {
            let bar = ProgressBar::new_spinner();
            bar.set_style(ProgressStyle::with_template("{spinner} {msg} ({elapsed})").unwrap());
            bar.enable_steady_tick(Duration::from_millis(100));
            bar
        });
        Steps { bar }
    }

    /// Runs one step, showing its name; returns its result and the seconds it took.
    pub fn run<T>(&mut self, name: &str, step: impl FnOnce() -> T) -> (T, f64) {
        if let Some(bar) = &self.bar {
            bar.set_message(name.to_string());
        }
        let t = Instant::now();
        let value = step();
        (value, t.elapsed().as_secs_f64())
    }
}

impl Drop for Steps {
    fn drop(&mut self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}
