//! The progress display of `raindem run` and the Ctrl-C flag.
//!
//! On a terminal: an indicatif bar over the simulated time, with the rain so far, the
//! last equilibrium ratio and an estimate of the time left. Elsewhere (a log, a CI
//! job): one plain line per report on stderr.
//!
//! The estimate of the time left extrapolates the wall time per simulated second of the
//! intervals done so far (settling excluded: it is a one-off cost):
//! `left = elapsed_since_settled × (duration − t) / t`.
//!
//! Ctrl-C sets a flag; the run's progress callback returns `Break` when it is set, and
//! the run (`scenario::run_stoppable`) reads it between two steps of the water and every
//! 2 000 steps of a relaxation, so the run ends within its interval and the record of
//! the intervals done is written.
//! A second Ctrl-C exits at once (code 130) without writing.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use scenario::Progress;
use std::io::IsTerminal;
use std::ops::ControlFlow;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Installs the Ctrl-C handler and returns its flag. Fails (for a note, not an error) if
/// a handler is already installed or the system refuses one.
pub fn ctrl_c_flag() -> Result<Arc<AtomicBool>, ctrlc::Error> {
    let flag = Arc::new(AtomicBool::new(false));
    let f = flag.clone();
    ctrlc::set_handler(move || {
        if f.swap(true, Ordering::SeqCst) {
            eprintln!("\nraindem: second Ctrl-C: exiting without writing the results");
            std::process::exit(130);
        }
        eprintln!(
            "\nraindem: Ctrl-C: stopping and writing the intervals done (Ctrl-C again to exit at \
             once)"
        );
    })?;
    Ok(flag)
}

/// Formats seconds as `1 h 02 min`, `3 min 20 s` or `12 s`.
pub fn human_duration(s: f64) -> String {
    if !s.is_finite() || s < 0.0 {
        return "?".into();
    }
    let s = s.round() as u64;
    match s {
        0..=59 => format!("{s} s"),
        60..=3599 => format!("{} min {:02} s", s / 60, s % 60),
        _ => format!("{} h {:02} min", s / 3600, (s % 3600) / 60),
    }
}

/// The display of one run.
pub struct RunProgress {
    bar: Option<ProgressBar>,
    stop: Option<Arc<AtomicBool>>,
    target_ratio: f64,
    max_settle_steps: u64,
    settled_at: Option<Instant>,
    last_settling: Option<Instant>,
    last_plain: Option<Instant>,
}

impl RunProgress {
    /// A display for a run of `duration_s` simulated seconds; `stop` is the Ctrl-C flag.
    pub fn new(
        duration_s: f64,
        target_ratio: f64,
        max_settle_steps: u64,
        stop: Option<Arc<AtomicBool>>,
    ) -> Self {
        let bar = std::io::stderr().is_terminal().then(|| {
            let bar = ProgressBar::with_draw_target(
                Some(duration_s.ceil().max(1.0) as u64),
                ProgressDrawTarget::stderr(),
            );
            bar.set_style(
                ProgressStyle::with_template("{spinner} [{elapsed_precise}] {bar:30} {msg}")
                    .expect("the template is valid")
                    .progress_chars("=> "),
            );
            bar.enable_steady_tick(Duration::from_millis(250));
            bar
        });
        RunProgress {
            bar,
            stop,
            target_ratio,
            max_settle_steps,
            settled_at: None,
            last_settling: None,
            last_plain: None,
        }
    }

    /// The line describing `p`.
    fn message(&mut self, p: &Progress) -> String {
        if p.phase.is_settling() {
            return format!(
                "settling {} particles: {} / {} steps, ratio {:.2e} (target {:.0e})",
                p.particles, p.steps, self.max_settle_steps, p.ratio, self.target_ratio
            );
        }
        // The last settling report marks the end of settling (it comes right after the
        // last relaxation slice); the intervals' wall time counts from there.
        let settled = self.last_settling.unwrap_or_else(Instant::now);
        let started = *self.settled_at.get_or_insert(settled);
        let left = if p.time_s > 0.0 {
            let el = started.elapsed().as_secs_f64();
            human_duration(el * (p.duration_s - p.time_s) / p.time_s)
        } else {
            "?".into()
        };
        format!(
            "t = {:.0} / {:.0} s, rain {:.1} mm, ratio {:.2e}, ~{left} left",
            p.time_s,
            p.duration_s,
            p.rain_depth_m * 1e3,
            p.ratio
        )
    }

    /// Called by the run at every report.
    pub fn report(&mut self, p: &Progress) -> ControlFlow<()> {
        if p.phase.is_settling() {
            self.last_settling = Some(Instant::now());
        }
        let msg = self.message(p);
        match &self.bar {
            Some(bar) => {
                bar.set_position(p.time_s.round() as u64);
                bar.set_message(msg);
            }
            None => {
                // At most one plain line every 2 s during settling; every interval.
                let due = !p.phase.is_settling()
                    || self
                        .last_plain
                        .is_none_or(|t| t.elapsed() >= Duration::from_secs(2));
                if due {
                    eprintln!("  {msg}");
                    self.last_plain = Some(Instant::now());
                }
            }
        }
        match &self.stop {
            Some(f) if f.load(Ordering::SeqCst) => ControlFlow::Break(()),
            _ => ControlFlow::Continue(()),
        }
    }

    /// Clears the bar.
    pub fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_read_naturally() {
        assert_eq!(human_duration(12.4), "12 s");
        assert_eq!(human_duration(200.0), "3 min 20 s");
        assert_eq!(human_duration(3720.0), "1 h 02 min");
        assert_eq!(human_duration(f64::NAN), "?");
    }
}
