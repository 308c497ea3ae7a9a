//! A process-wide interrupt flag: Ctrl-C in the REPL sets it, long analyses poll it and stop
//! with [`crate::Error::Interrupted`], and the script engine's progress hook aborts a script.

use std::sync::atomic::{AtomicBool, Ordering};

static FLAG: AtomicBool = AtomicBool::new(false);

/// Does a stop keep what the analysis computed (the REPL)?
static KEEP: AtomicBool = AtomicBool::new(false);

/// In the REPL (`on`) a transient or passage stopped by Ctrl-C returns what it computed,
/// marked stopped (`h.stopped()`), and the input goes on; elsewhere — a batch run, which
/// checkpoints, or a sweep's case — the interrupt is an error that ends the script.
pub fn keep_partial_results(on: bool) {
    KEEP.store(on, Ordering::SeqCst);
}

/// Does the pending interrupt stop the current run with its results kept? If so the
/// request is taken (cleared), so that the rest of the input runs; a sweep's cases stop
/// with an error, so that the sweep stops as a whole.
pub(crate) fn take_for_partial_results() -> bool {
    KEEP.load(Ordering::SeqCst)
        && !crate::progress::in_sweep()
        && FLAG.swap(false, Ordering::SeqCst)
}

/// Ask every running analysis to stop at its next check.
pub fn request() {
    FLAG.store(true, Ordering::SeqCst);
}

/// Clear a pending request (the REPL does this before each line).
pub fn clear() {
    FLAG.store(false, Ordering::SeqCst);
}

/// Has a stop been requested?
pub fn requested() -> bool {
    FLAG.load(Ordering::Relaxed)
}

/// Return [`crate::Error::Interrupted`] if a stop has been requested.
pub fn check() -> crate::Result<()> {
    if requested() {
        Err(crate::Error::Interrupted)
    } else {
        Ok(())
    }
}
