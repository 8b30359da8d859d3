//! What a campaign shows while it runs and how it stops: progress on stderr (a bar on a
//! terminal, plain lines in a batch log) and Ctrl-C (SIGINT), which stops the runs cleanly.

use std::io::IsTerminal;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressState, ProgressStyle};

/// Progress on stderr: a bar on a terminal, else a plain line every `every` seconds
/// (`sarasim: 1200/10000 runs (12 %), 8.1 s, ETA 59 s`), or nothing.
pub struct Progress {
    bar: Option<ProgressBar>,
    lines: Option<Mutex<Instant>>,
    every: Duration,
    started: Instant,
    total: u64,
    before: u64,
    done: AtomicU64,
}

impl Progress {
    /// Progress of `total` runs of which `before` are already done (a resumed campaign); plain
    /// lines every `every_s` seconds when stderr is not a terminal; nothing when `quiet`.
    pub fn new(total: u64, before: u64, every_s: f64, quiet: bool) -> Self {
        let terminal = std::io::stderr().is_terminal();
        let bar = (!quiet && terminal).then(|| {
            let bar = ProgressBar::new(total);
            if let Ok(style) = ProgressStyle::with_template(
                "{spinner} montecarlo [{bar:30}] {pos}/{len} runs, {rate}, ETA {eta}",
            ) {
                let rate = |s: &ProgressState, w: &mut dyn std::fmt::Write| {
                    let _ = write!(w, "{:.0} runs/s", s.per_sec());
                };
                bar.set_style(style.with_key("rate", rate).progress_chars("=> "));
            }
            bar.set_position(before);
            bar.reset_eta();
            bar
        });
        let now = Instant::now();
        Progress {
            bar,
            lines: (!quiet && !terminal).then(|| Mutex::new(now)),
            every: Duration::from_secs_f64(every_s),
            started: now,
            total,
            before,
            done: AtomicU64::new(0),
        }
    }

    /// One more run finished.
    pub fn tick(&self) {
        let done = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        if let Some(bar) = &self.bar {
            bar.inc(1);
        }
        if let Some(last) = &self.lines
            && let Ok(mut last) = last.try_lock()
            && last.elapsed() >= self.every
        {
            *last = Instant::now();
            eprintln!("{}", self.line(done));
        }
    }

    /// The plain progress line after `done` runs of this invocation.
    pub fn line(&self, done: u64) -> String {
        let elapsed = self.started.elapsed().as_secs_f64();
        let all = self.before + done;
        let left = self.total.saturating_sub(all);
        let eta = if done > 0 {
            format!(", ETA {:.0} s", elapsed / done as f64 * left as f64)
        } else {
            String::new()
        };
        format!(
            "sarasim: {all}/{} runs ({:.0} %), {elapsed:.1} s{eta}",
            self.total,
            100.0 * all as f64 / self.total.max(1) as f64
        )
    }

    /// Clears the bar; in a log, the last line (every run of this invocation counted).
    pub fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
        let done = self.done.load(Ordering::Relaxed);
        if self.lines.is_some() && done > 0 {
            eprintln!("{}", self.line(done));
        }
    }
}

/// Ctrl-C (SIGINT) sets `flag` while registered; a second Ctrl-C ends the process at once.
pub struct Interrupt {
    ids: Vec<signal_hook::SigId>,
}

impl Interrupt {
    /// Registers the handlers (they are removed when this is dropped).
    pub fn register(flag: &std::sync::Arc<AtomicBool>) -> Self {
        use signal_hook::consts::SIGINT;
        let mut ids = Vec::new();
        // The order matters: the shutdown checks the flag before the second handler sets it.
        if let Ok(id) = signal_hook::flag::register_conditional_shutdown(SIGINT, 130, flag.clone())
        {
            ids.push(id);
        }
        if let Ok(id) = signal_hook::flag::register(SIGINT, flag.clone()) {
            ids.push(id);
        }
        Interrupt { ids }
    }
}

impl Drop for Interrupt {
    fn drop(&mut self) {
        for id in self.ids.drain(..) {
            signal_hook::low_level::unregister(id);
        }
    }
}

/// The command line that resumes this campaign (the arguments as given).
pub fn resume_command() -> String {
    let args: Vec<String> = std::env::args()
        .map(|a| {
            if a.is_empty() || a.contains(|c: char| c.is_whitespace() || "'\"$`\\*?".contains(c)) {
                format!("'{}'", a.replace('\'', "'\\''"))
            } else {
                a
            }
        })
        .collect();
    args.join(" ")
}
