//! Progress of long computations on stderr: a transient's or passage's time steps, the
//! shape-finding's iterations and the modal solver's windows. On a terminal a line is
//! redrawn; off one (a batch job's log) a line comes every [`BATCH_INTERVAL`] seconds.
//! The cases of a sweep, which run side by side, show none.

use std::io::IsTerminal;
use std::time::Instant;

/// Seconds between progress lines when stderr is not a terminal (the environment variable
/// `STAYRAIL_PROGRESS_SECONDS` sets another).
pub const BATCH_INTERVAL: f64 = 10.0;

thread_local! {
    /// Set while a sweep's case runs on this thread: its runs show no progress of their own.
    static QUIET: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Is a sweep's case running on this thread? (Its runs are not checkpointed: a sweep's
/// cases are short, and many run at once.)
pub(crate) fn in_sweep() -> bool {
    QUIET.with(std::cell::Cell::get)
}

/// Run `f` with the progress display of its runs off (the cases of a sweep, which run side
/// by side and report one line each when they end).
pub fn quietly<R>(f: impl FnOnce() -> R) -> R {
    let was = QUIET.with(|q| q.replace(true));
    let r = f();
    QUIET.with(|q| q.set(was));
    r
}

/// Progress of a long run on stderr (simulated time, steps/s, expected finish, and a
/// passage's coupling iterations): a line redrawn with `\r` on a terminal; off one, a line
/// every [`BATCH_INTERVAL`] s, so that a batch job's log shows how far it is.
pub struct Progress {
    enabled: bool,
    /// Seconds between lines off a terminal.
    every: f64,
    tty: bool,
    total: usize,
    dt: f64,
    start: Instant,
    last: Instant,
    drawn: bool,
}

impl Progress {
    /// A progress display for `total` steps of `dt`; silent unless `enabled`.
    pub fn new(enabled: bool, total: usize, dt: f64) -> Self {
        let now = Instant::now();
        // a batch job may ask for its own interval
        let every = std::env::var("STAYRAIL_PROGRESS_SECONDS")
            .ok()
            .and_then(|v| v.parse::<f64>().ok())
            .filter(|v| *v >= 0.0)
            .unwrap_or(BATCH_INTERVAL);
        Progress {
            enabled: enabled && !QUIET.with(std::cell::Cell::get),
            every,
            tty: std::io::stderr().is_terminal(),
            total,
            dt,
            start: now,
            last: now,
            drawn: false,
        }
    }

    /// Print a stage line (both on and off a terminal).
    pub fn stage(&mut self, msg: &str) {
        if self.enabled {
            eprintln!("{msg}");
        }
    }

    /// A progress display of a computation without time steps (the shape-finding's
    /// iterations, the modal solver's windows), for [`Progress::note`].
    pub fn stages() -> Self {
        Progress::new(true, 0, 0.0)
    }

    /// Is a line due: at most five a second on a terminal, off one every
    /// [`BATCH_INTERVAL`] seconds (or `STAYRAIL_PROGRESS_SECONDS`), and always when
    /// `last` (the final step, drawn on a terminal)?
    fn due(&mut self, last: bool) -> bool {
        if !self.enabled {
            return false;
        }
        let now = Instant::now();
        let every = if self.tty { 0.2 } else { self.every };
        if now.duration_since(self.last).as_secs_f64() < every && !(self.tty && last) {
            return false;
        }
        self.last = now;
        true
    }

    /// Show `msg()`, at the pace of [`Progress::update`]; the text is made only when a
    /// line is due.
    pub fn note(&mut self, msg: impl FnOnce() -> String) {
        if !self.due(false) {
            return;
        }
        let el = self.start.elapsed().as_secs_f64();
        if self.tty {
            eprint!("\r{} ({el:.0} s)   ", msg());
        } else {
            eprintln!("{} ({el:.0} s)", msg());
        }
        self.drawn = self.tty;
    }

    /// Show how far the run is: on a terminal a line redrawn at most five times a
    /// second, off one (a batch job's log) a new line every [`BATCH_INTERVAL`] seconds
    /// (or `STAYRAIL_PROGRESS_SECONDS`).
    /// `coupling` is the coupling iterations done so far, for a passage.
    pub fn update(&mut self, step: usize, time: f64, coupling: Option<usize>) {
        if !self.due(step >= self.total) {
            return;
        }
        let now = self.last;
        let el = now.duration_since(self.start).as_secs_f64().max(1e-9);
        let rate = step as f64 / el;
        let eta = (self.total.saturating_sub(step)) as f64 / rate.max(1e-9);
        let eta = eta.round() as u64;
        let (lead, tail) = if self.tty { ("\r", "   ") } else { ("", "\n") };
        eprint!(
            "{lead}t = {time:.3} / {:.3} s  {rate:.0} steps/s  finish in {}:{:02}:{:02}",
            self.total as f64 * self.dt,
            eta / 3600,
            eta / 60 % 60,
            eta % 60,
        );
        if let Some(c) = coupling {
            eprint!(
                "  {:.2} coupling iterations/step",
                c as f64 / step.max(1) as f64
            );
        }
        eprint!("{tail}");
        self.drawn = self.tty;
    }

    /// Erase the progress line.
    pub fn clear(&mut self) {
        if self.drawn {
            eprint!("\r{:78}\r", "");
            self.drawn = false;
        }
    }
}

impl Drop for Progress {
    /// A computation that ends, by any path, leaves no half line on the terminal.
    fn drop(&mut self) {
        self.clear();
    }
}
