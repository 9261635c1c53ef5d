//! The command's one progress bar, on stderr, drawn only where stderr is a terminal.
//!
//! Every long phase of work (a reference's rows, its light tracing, an animation's frames, a
//! benchmark's presets) shows on the same bar: a phase started while another is shown takes the
//! bar over and gives it back, as it was, when it ends; the last phase to end clears it. Log
//! lines go above the bar ([`suspend`]), not through it.
use std::sync::{Mutex, MutexGuard};

use indicatif::{ProgressBar, ProgressStyle};

/// The bar and what its phase shows, while a phase is shown.
static BAR: Mutex<Option<(ProgressBar, Shown)>> = Mutex::new(None);

fn bar() -> MutexGuard<'static, Option<(ProgressBar, Shown)>> {
    BAR.lock().unwrap_or_else(|e| e.into_inner())
}

/// What a phase shows: its length, position, message and unit.
#[derive(Clone)]
struct Shown {
    len: u64,
    pos: u64,
    what: String,
    unit: String,
}

impl Shown {
    fn apply(&self, b: &ProgressBar) {
        // In progress again if a phase's caller finished it.
        b.reset();
        b.set_style(
            ProgressStyle::with_template(&format!(
                "{{msg}} [{{bar:40}}] {{pos}}/{{len}} {}, {{eta}} left",
                self.unit
            ))
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        b.set_message(self.what.clone());
        b.set_length(self.len);
        b.set_position(self.pos);
    }
}

/// A phase of work on the one bar: `len` `unit`s of `what`. Dereferences to the bar, which
/// worker threads may advance ([`ProgressBar::inc`]).
pub struct Phase {
    bar: ProgressBar,
    /// The phase it took the bar from, restored when this one ends.
    outer: Option<Shown>,
}

impl Phase {
    /// Starts a phase of `len` `unit`s of `what` on the bar.
    pub fn start(len: usize, what: &str, unit: &str) -> Phase {
        let mut slot = bar();
        let shown = Shown {
            len: len as u64,
            pos: 0,
            what: what.to_string(),
            unit: unit.to_string(),
        };
        let (bar, outer) = match slot.take() {
            Some((b, outer)) => {
                let pos = b.position();
                (b, Some(Shown { pos, ..outer }))
            }
            None => (ProgressBar::new(len as u64), None),
        };
        shown.apply(&bar);
        *slot = Some((bar.clone(), shown));
        Phase { bar, outer }
    }

    /// Renames the phase (a benchmark's preset).
    pub fn set_what(&self, what: &str) {
        self.bar.set_message(what.to_string());
        if let Some((_, shown)) = bar().as_mut() {
            shown.what = what.to_string();
        }
    }
}

impl std::ops::Deref for Phase {
    type Target = ProgressBar;
    fn deref(&self) -> &ProgressBar {
        &self.bar
    }
}

impl Drop for Phase {
    fn drop(&mut self) {
        let mut slot = bar();
        match self.outer.take() {
            Some(outer) => {
                outer.apply(&self.bar);
                *slot = Some((self.bar.clone(), outer));
            }
            None => {
                self.bar.finish_and_clear();
                *slot = None;
            }
        }
    }
}

/// Runs `f` (a log line's write) with the bar taken off the screen and drawn again after, so
/// the line is printed above the bar.
pub fn suspend<R>(f: impl FnOnce() -> R) -> R {
    let shown = bar().as_ref().map(|(b, _)| b.clone());
    match shown {
        Some(b) => b.suspend(f),
        None => f(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_inner_phase_gives_the_bar_back_as_it_was() {
        let outer = Phase::start(5, "bench", "presets");
        outer.inc(2);
        {
            let inner = Phase::start(100, "reference", "rows");
            assert_eq!((inner.length(), inner.position()), (Some(100), 0));
            inner.inc(40);
            assert_eq!(inner.message(), "reference");
        }
        assert_eq!((outer.length(), outer.position()), (Some(5), 2));
        assert_eq!(outer.message(), "bench");
        assert!(bar().is_some());
        drop(outer);
        assert!(bar().is_none(), "the last phase clears the bar");
        assert_eq!(suspend(|| 7), 7);
    }
}
