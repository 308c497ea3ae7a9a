//! A process-wide interrupt flag: Ctrl-C in the REPL sets it, long analyses poll it and stop
//! with [`crate::Error::Interrupted`], and the script engine's progress hook aborts a script.

use std::sync::atomic::{AtomicBool, Ordering};

static FLAG: AtomicBool = AtomicBool::new(false);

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
