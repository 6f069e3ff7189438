//! Progress of long commands on stderr: on a terminal a bar redrawn in place (at most five
//! times a second); elsewhere (a log file, CI) one line at each 5 % of the work, with the same
//! figures, so that a log shows where a long run stands.

use std::io::Write;
use std::time::{Duration, Instant};

/// Width of the bar in characters.
const BAR: usize = 24;

/// One long task's progress.
pub struct Progress {
    started: Instant,
    terminal: bool,
    /// The last 5 % step written off a terminal.
    last_step: usize,
    last_draw: Option<Instant>,
}

impl Progress {
    /// Progress from now; `terminal` chooses the bar over the 5 % lines.
    pub fn new(terminal: bool) -> Self {
        Self {
            started: Instant::now(),
            terminal,
            last_step: 0,
            last_draw: None,
        }
    }

    /// Progress on stderr, as a bar when stderr is a terminal.
    pub fn on_stderr() -> Self {
        Self::new(std::io::IsTerminal::is_terminal(&std::io::stderr()))
    }

    /// Reports `fraction` (0 to 1) of the work done, with `detail` (what is done, in its own
    /// units: made only when a line is written, as this runs every step); the time left is the
    /// elapsed time scaled by what remains. Writes to `out` when a bar is due or a 5 % step was
    /// crossed.
    pub fn update(&mut self, fraction: f64, detail: impl FnOnce() -> String, out: &mut impl Write) {
        let fraction = fraction.clamp(0.0, 1.0);
        let elapsed = self.started.elapsed().as_secs_f64();
        let left = if fraction > 0.0 {
            format!(
                "about {} left",
                clock(elapsed * (1.0 - fraction) / fraction)
            )
        } else {
            "time left unknown".into()
        };
        if self.terminal {
            let due = self
                .last_draw
                .is_none_or(|t| t.elapsed() >= Duration::from_millis(200));
            if due || fraction >= 1.0 {
                let detail = detail();
                let filled = (fraction * BAR as f64).round() as usize;
                let _ = write!(
                    out,
                    "\r[{}{}] {:3.0} % {detail}, {} elapsed, {left}   ",
                    "#".repeat(filled),
                    ".".repeat(BAR - filled),
                    100.0 * fraction,
                    clock(elapsed)
                );
                self.last_draw = Some(Instant::now());
            }
        } else {
            let step = (fraction * 20.0 + 1e-9).floor() as usize;
            if step > self.last_step {
                self.last_step = step;
                let detail = detail();
                let _ = writeln!(
                    out,
                    "{:3} % {detail}, {} elapsed, {left}",
                    5 * step,
                    clock(elapsed)
                );
            }
        }
    }

    /// Ends the bar's line on a terminal.
    pub fn finish(&self, out: &mut impl Write) {
        if self.terminal && self.last_draw.is_some() {
            let _ = writeln!(out);
        }
    }
}

/// Seconds as "42 s", "3 min 20 s" or "2 h 05 min".
fn clock(seconds: f64) -> String {
    let s = seconds.max(0.0).round() as u64;
    match s {
        0..60 => format!("{s} s"),
        60..3600 => format!("{} min {:02} s", s / 60, s % 60),
        _ => format!("{} h {:02} min", s / 3600, (s % 3600) / 60),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn off_a_terminal_it_writes_one_line_at_each_5_percent() {
        let mut progress = Progress::new(false);
        let mut out = Vec::new();
        for k in 0..=1000 {
            progress.update(k as f64 / 1000.0, || format!("step {k}"), &mut out);
        }
        let text = String::from_utf8(out).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 20, "{text}");
        assert!(lines[0].starts_with("  5 % step 50,") && lines[0].contains("left"));
        assert!(lines[19].starts_with("100 % step 1000,"));
    }

    #[test]
    fn times_read_as_a_clock() {
        assert_eq!(clock(42.4), "42 s");
        assert_eq!(clock(200.0), "3 min 20 s");
        assert_eq!(clock(7500.0), "2 h 05 min");
    }
}
