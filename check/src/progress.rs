//! Progress on long work: a bar on a terminal, and a plain line every few seconds when stderr is
//! not a terminal (CI logs), so a long job never looks hung.

use indicatif::{
    HumanDuration, ProgressBar, ProgressDrawTarget, ProgressState, ProgressStyle, TermLike,
};
use std::io::{IsTerminal, Write as _};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// Seconds between two progress lines in a log (stderr not a terminal): often enough that a CI
/// job shows it is alive, rare enough not to flood the log.
pub(crate) const LOG_INTERVAL: Duration = Duration::from_secs(5);

/// A progress bar on stderr: drawn in place on a terminal, a line every [`LOG_INTERVAL`] in a
/// log, hidden with `--quiet`.
pub fn progress_bar(len: u64, quiet: bool, what: &str) -> ProgressBar {
    if quiet {
        return ProgressBar::hidden();
    }
    let pb = if std::io::stderr().is_terminal() {
        ProgressBar::new(len)
    } else {
        let pb = ProgressBar::with_draw_target(
            Some(len),
            ProgressDrawTarget::term_like_with_hz(Box::new(LogLines::new(LOG_INTERVAL)), 1),
        );
        // Redraw while one long step runs, so the log still gets its line every interval.
        pb.enable_steady_tick(Duration::from_secs(1));
        pb
    };
    pb.set_style(
        ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} {elapsed_precise} eta {eta}")
            .expect("static template")
            .with_key("eta", |s: &ProgressState, w: &mut dyn std::fmt::Write| {
                let _ = w.write_str(&linear_eta(s.elapsed(), s.pos(), s.len()));
            })
            .progress_chars("=> "),
    );
    pb.set_message(what.to_string());
    pb
}

/// The time left if the remaining steps take as long on average as the finished ones. Indicatif's
/// own estimate weights recent rates and, with a steady tick and steps minutes apart, decays to
/// a rate of zero and prints an eta of 584942417355 years.
fn linear_eta(elapsed: Duration, pos: u64, len: Option<u64>) -> String {
    match len {
        Some(len) if pos > 0 && pos <= len => {
            let left = elapsed.as_secs_f64() * (len - pos) as f64 / pos as f64;
            format!("{}", HumanDuration(Duration::from_secs_f64(left.round())))
        }
        _ => "?".to_string(),
    }
}

/// A "terminal" for indicatif that writes each drawn state as one line on stderr, at most one
/// line per interval (the first draw is printed at once).
#[derive(Debug)]
struct LogLines {
    interval: Duration,
    state: Mutex<(String, Option<Instant>)>,
}

impl LogLines {
    fn new(interval: Duration) -> LogLines {
        LogLines {
            interval,
            state: Mutex::new((String::new(), None)),
        }
    }

    /// Take the buffered drawing and say whether it is due now.
    fn take_due(&self, now: Instant) -> Option<String> {
        let mut st = self.state.lock().unwrap_or_else(|e| e.into_inner());
        let line = std::mem::take(&mut st.0);
        let line = line.trim().to_string();
        let due = st.1.is_none_or(|t| now.duration_since(t) >= self.interval);
        if line.is_empty() || !due {
            return None;
        }
        st.1 = Some(now);
        Some(line)
    }
}

impl TermLike for LogLines {
    fn width(&self) -> u16 {
        100
    }
    fn move_cursor_up(&self, _: usize) -> std::io::Result<()> {
        Ok(())
    }
    fn move_cursor_down(&self, _: usize) -> std::io::Result<()> {
        Ok(())
    }
    fn move_cursor_right(&self, _: usize) -> std::io::Result<()> {
        Ok(())
    }
    fn move_cursor_left(&self, _: usize) -> std::io::Result<()> {
        Ok(())
    }
    fn write_line(&self, s: &str) -> std::io::Result<()> {
        self.write_str(s)
    }
    fn write_str(&self, s: &str) -> std::io::Result<()> {
        let mut st = self.state.lock().unwrap_or_else(|e| e.into_inner());
        if !s.trim().is_empty() {
            st.0.push_str(s);
        }
        Ok(())
    }
    fn clear_line(&self) -> std::io::Result<()> {
        Ok(())
    }
    fn flush(&self) -> std::io::Result<()> {
        if let Some(line) = self.take_due(Instant::now()) {
            let mut e = std::io::stderr().lock();
            writeln!(e, "{line}")?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eta_is_linear_in_the_steps_done_and_unknown_before_the_first() {
        let e = Duration::from_secs(60);
        assert_eq!(linear_eta(e, 0, Some(4)), "?");
        assert_eq!(linear_eta(e, 1, Some(4)), "3 minutes");
        assert_eq!(linear_eta(e, 4, Some(4)), "0 seconds");
        assert_eq!(linear_eta(e, 1, None), "?");
    }

    #[test]
    fn log_lines_print_the_first_state_then_at_most_one_per_interval() {
        let t = LogLines::new(Duration::from_secs(5));
        let t0 = Instant::now();
        t.write_str("a [=>  ] 1/4").unwrap();
        assert_eq!(t.take_due(t0).as_deref(), Some("a [=>  ] 1/4"));
        t.write_str("a [==> ] 2/4").unwrap();
        assert_eq!(t.take_due(t0 + Duration::from_secs(2)), None);
        t.write_str("a [===>] 3/4").unwrap();
        assert_eq!(
            t.take_due(t0 + Duration::from_secs(6)).as_deref(),
            Some("a [===>] 3/4")
        );
    }
}
