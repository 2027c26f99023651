//! The progress display of long work on standard error (indicatif; hidden when standard
//! error is not a terminal).

use dob_design::design::Progress;
use indicatif::{ProgressBar, ProgressStyle};
use std::time::Duration;

/// A spinner that shows the current step and, during the certified bounds, each search's
/// boxes and gap.
pub struct Display {
    bar: ProgressBar,
}

impl Display {
    pub fn new() -> Display {
        let bar = ProgressBar::new_spinner();
        bar.set_style(
            ProgressStyle::with_template("{spinner} [{elapsed}] {msg}")
                .unwrap_or_else(|_| ProgressStyle::default_spinner()),
        );
        bar.enable_steady_tick(Duration::from_millis(120));
        Display { bar }
    }

    /// Shows one progress report.
    pub fn show(&self, p: Progress) {
        match p {
            Progress::Step(step) => self.bar.set_message(step.to_string()),
            Progress::Bound(name, r) => self.bar.set_message(format!(
                "certified bounds: {} — {} boxes, certified {:.4e}, sampled {:.4e}",
                name.key(),
                r.boxes,
                r.certified,
                r.sampled
            )),
        }
    }

    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}
