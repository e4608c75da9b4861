//! A one-line progress bar on stderr: `\r[####    ] 57/240 O3 T2 S4`.
//!
//! Redrawn in place with a carriage return; stdout stays clean for the summary.

use std::io::Write;

/// Characters between the brackets.
const BAR_WIDTH: usize = 30;

pub struct Progress {
    total: usize,
    /// Length of the last line drawn, to blank out leftovers of a longer label.
    last_len: usize,
}

impl Progress {
    pub fn new(total: usize) -> Self {
        Self { total, last_len: 0 }
    }

    /// Shows item `current` (1-based) of the total with its label; the bar fills with the
    /// items already finished.
    pub fn show(&mut self, current: usize, label: &str) {
        let line = render(current.saturating_sub(1), current, self.total, label);
        self.draw(&line);
    }

    /// Draws the full bar and ends the line.
    pub fn finish(&mut self, label: &str) {
        let line = render(self.total, self.total, self.total, label);
        self.draw(&line);
        eprintln!();
    }

    /// Ends the line where the bar stands (the work stopped early, e.g. on an error).
    pub fn abandon(&mut self) {
        eprintln!();
    }

    fn draw(&mut self, line: &str) {
        let len = line.chars().count();
        let pad = self.last_len.saturating_sub(len);
        // A progress bar is best effort: a closed stderr must not stop the work.
        let mut err = std::io::stderr().lock();
        let _ = write!(err, "\r{line}{:pad$}", "");
        let _ = err.flush();
        self.last_len = len;
    }
}

/// `[#####     ] current/total label` with `done` of `total` filled.
fn render(done: usize, current: usize, total: usize, label: &str) -> String {
    let filled = (done * BAR_WIDTH).checked_div(total).unwrap_or(BAR_WIDTH);
    format!(
        "[{}{}] {current}/{total} {label}",
        "#".repeat(filled.min(BAR_WIDTH)),
        " ".repeat(BAR_WIDTH - filled.min(BAR_WIDTH))
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bar_fills_with_finished_items() {
        let start = render(0, 1, 240, "O1 T1 S1");
        assert_eq!(start, format!("[{}] 1/240 O1 T1 S1", " ".repeat(30)));
        let half = render(120, 121, 240, "x");
        assert!(half.starts_with(&format!("[{}{}]", "#".repeat(15), " ".repeat(15))));
        assert!(render(4, 4, 4, "").starts_with(&format!("[{}]", "#".repeat(30))));
        assert!(render(0, 0, 0, "").starts_with(&format!("[{}]", "#".repeat(30))));
    }
}
