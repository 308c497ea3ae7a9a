//! How much a script may do: operations, call depth and the sizes of strings, arrays and
//! maps. The defaults are generous for any analysis script (the analyses themselves run
//! in Rust and cost no script operations); they stop a runaway `loop {}` or an
//! `a.pad(1e10, 0)` with an error that names the flag to raise, instead of running until
//! killed or aborting on a failed allocation.

use rhai::{Engine, EvalAltResult};

/// The script engine's limits; 0 means no limit (for all but the call depth).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    /// Script operations (a few per statement; this machine runs about 14 million a second,
    /// and building the DRCB model takes under a million).
    pub operations: u64,
    /// Nested function calls.
    pub call_depth: usize,
    /// Characters in one string.
    pub string_len: usize,
    /// Items in one array.
    pub array_len: usize,
    /// Entries in one object map.
    pub map_len: usize,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            operations: 1_000_000_000,
            call_depth: 64,
            string_len: 64 << 20,
            array_len: 16 << 20,
            map_len: 1 << 20,
        }
    }
}

/// The largest call depth a script may be given: deeper script recursion would overflow
/// the native stack, which aborts the process instead of giving an error.
pub const MAX_CALL_DEPTH: usize = 256;

impl Limits {
    /// Set these limits on `engine`.
    pub(crate) fn apply(&self, engine: &mut Engine) {
        engine.set_max_operations(self.operations);
        engine.set_max_call_levels(self.call_depth.min(MAX_CALL_DEPTH));
        engine.set_max_string_size(self.string_len);
        engine.set_max_array_size(self.array_len);
        engine.set_max_map_size(self.map_len);
    }

    /// The command-line flag that raises the limit `err` hit, and the limit, for the
    /// error message; `None` when `err` is not a limit.
    pub fn hint(&self, err: &EvalAltResult) -> Option<String> {
        match err {
            EvalAltResult::ErrorTooManyOperations(_) => Some(format!(
                "the limit is {} script operations; raise it with --max-operations N \
                 (0 for none)",
                self.operations
            )),
            EvalAltResult::ErrorStackOverflow(_) => Some(format!(
                "the limit is {} nested calls; raise it with --max-call-depth N (at most \
                 {MAX_CALL_DEPTH})",
                self.call_depth
            )),
            EvalAltResult::ErrorDataTooLarge(what, _) => {
                let (limit, flag) = if what.contains("array") {
                    (self.array_len, "--max-array")
                } else if what.contains("map") {
                    (self.map_len, "--max-map")
                } else {
                    (self.string_len, "--max-string")
                };
                Some(format!(
                    "the limit is {limit}; raise it with {flag} N (0 for none)"
                ))
            }
            EvalAltResult::ErrorInFunctionCall(_, _, inner, _)
            | EvalAltResult::ErrorInModule(_, inner, _) => self.hint(inner),
            _ => None,
        }
    }
}
