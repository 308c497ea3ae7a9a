//! The interactive REPL (rustyline): one scope kept across lines, history, completion,
//! multi-line input, help, and Ctrl-C to stop a running analysis.

use std::process::ExitCode;

/// Run the REPL until the user leaves it.
pub fn run() -> ExitCode {
    eprintln!("stayrail REPL: not built yet");
    ExitCode::FAILURE
}
