//! The progress display of long work on standard error (indicatif; hidden when standard
//! error is not a terminal).

use dob_design::design::Progress;
use indicatif::{ProgressBar, ProgressStyle};
use std::cell::RefCell;
use std::fmt::Write;
use std::time::{Duration, Instant};

/// A spinner that shows the current step and, during the certified bounds, each search's
/// boxes and gap; it also times the steps.
pub struct Display {
    bar: ProgressBar,
    /// Each step and when it began.
    starts: RefCell<Vec<(&'static str, Instant)>>,
}

/// The wall-clock time of each step of a design (`dob design --stats`).
pub struct StepTimes(Vec<(&'static str, Duration)>);

impl StepTimes {
    /// A table of the steps in order and their total, in seconds.
    pub fn table(&self) -> String {
        let mut out = format!("{:<20} {:>9}\n", "step", "seconds");
        for (step, time) in &self.0 {
            let _ = writeln!(out, "{step:<20} {:>9.3}", time.as_secs_f64());
        }
        let total: Duration = self.0.iter().map(|(_, t)| *t).sum();
        let _ = writeln!(out, "{:<20} {:>9.3}", "total", total.as_secs_f64());
        out
    }
}

impl Display {
    pub fn new() -> Display {
        let bar = ProgressBar::new_spinner();
        bar.set_style(
            ProgressStyle::with_template("{spinner} [{elapsed}] {msg}")
                .unwrap_or_else(|_| ProgressStyle::default_spinner()),
        );
        bar.enable_steady_tick(Duration::from_millis(120));
        Display {
            bar,
            starts: RefCell::new(Vec::new()),
        }
    }

    /// Shows one progress report.
    pub fn show(&self, p: Progress) {
        match p {
            Progress::Step(step) => {
                self.starts.borrow_mut().push((step, Instant::now()));
                self.bar.set_message(step.to_string())
            }
            Progress::Bound(name, r) => self.bar.set_message(format!(
                "certified bounds: {} — {} boxes, certified {:.4e}, sampled {:.4e}",
                name.key(),
                r.boxes,
                r.certified,
                r.sampled
            )),
        }
    }

    /// Clears the display; the time of each step, the last one ending now.
    pub fn finish(&self) -> StepTimes {
        self.bar.finish_and_clear();
        let end = Instant::now();
        let starts = self.starts.borrow();
        let ends = starts.iter().skip(1).map(|(_, t)| *t).chain([end]);
        StepTimes(
            starts
                .iter()
                .zip(ends)
                .map(|((step, start), end)| (*step, end - *start))
                .collect(),
        )
    }
}
