//! Checkpoints of long runs: a transient or a passage of a batch run saves, at a step
//! boundary, everything its later steps depend on — the bridge's committed state and the
//! integrator's memory (its kept factorisation as the matrix it factorised), the vehicles
//! and the coupling's memory, the train's records and safety monitor, and where the record
//! file stood — every few minutes and when the run is interrupted. `stayrail run FILE
//! --resume CKPT` runs the script again; the runs before the saved one run as before (they
//! are deterministic), and the saved one goes on from its checkpoint, bit for bit as the
//! run would have gone on.
//!
//! A checkpoint is MessagePack (exact floats, NaN and infinities included), written whole
//! or not at all, beside the record file as `NAME.checkpoint`. It names the run by its
//! place among the script's checkpointed runs and a fingerprint of the model, the start
//! state, the options and the train, and it is refused if the script's run there differs.

use crate::solve::newmark::{NewmarkMemory, TransientState};
use crate::{Error, Result};
use serde::{Deserialize, Serialize};
use std::hash::Hasher;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// How the runs of this process are checkpointed (set once, by the command line).
#[derive(Debug, Clone, Default)]
pub struct CheckpointSettings {
    /// Time between checkpoints (none: runs are not checkpointed).
    pub every: Option<Duration>,
    /// The checkpoint to go on from.
    pub resume: Option<PathBuf>,
    /// The command that resumes, for the message (`stayrail run FILE`).
    pub command: String,
}

static SETTINGS: Mutex<Option<CheckpointSettings>> = Mutex::new(None);
/// Checkpointed runs started so far in this process.
static STARTED: AtomicUsize = AtomicUsize::new(0);

/// Checkpoint the runs of this process as `settings` say. A checkpoint to resume from is
/// read at once, so that a bad one is refused before the script runs, and its default file
/// names are given again in order (the resumed script is the saved run continued).
pub fn configure(settings: CheckpointSettings) -> Result<()> {
    if let Some(path) = &settings.resume {
        let head = read_head(path)?;
        crate::output::replay_names(head.names);
        *RESUMED_RECORDS.lock().unwrap_or_else(|e| e.into_inner()) = Some(head.records.partial);
    }
    *SETTINGS.lock().unwrap_or_else(|e| e.into_inner()) = Some(settings);
    Ok(())
}

/// The records file that the run to resume had begun (its rows are taken over), if any.
static RESUMED_RECORDS: Mutex<Option<PathBuf>> = Mutex::new(None);

/// The unfinished records file that the checkpoint to resume from goes on with: not a
/// stale file to warn of.
pub fn resumed_records() -> Option<PathBuf> {
    RESUMED_RECORDS
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .clone()
}

/// The header of a checkpoint, its default names and where its records are (the rest is
/// left unread).
#[derive(Deserialize)]
struct Head {
    header: Header,
    names: Vec<String>,
    records: crate::results::RecordsMemory,
}

fn read_head(path: &Path) -> Result<Head> {
    let bad = |why: String| Error::input(format!("checkpoint {}: {why}", path.display()));
    let bytes = std::fs::read(path).map_err(|e| bad(e.to_string()))?;
    let head: Head =
        rmp_serde::from_slice(&bytes).map_err(|e| bad(format!("not a checkpoint ({e})")))?;
    if head.header.format != FORMAT || head.header.version != env!("CARGO_PKG_VERSION") {
        return Err(bad(format!(
            "written by stayrail {}, this is {}; run without --resume",
            head.header.version,
            env!("CARGO_PKG_VERSION")
        )));
    }
    Ok(head)
}

/// Is a run to be resumed from a checkpoint?
pub fn resuming() -> bool {
    settings().is_some_and(|s| s.resume.is_some())
}

/// The checkpoint given to resume from that no run has used yet (the script ended before
/// reaching the saved run), if any.
pub fn unused_resume() -> Option<PathBuf> {
    settings().and_then(|s| s.resume)
}

fn settings() -> Option<CheckpointSettings> {
    SETTINGS.lock().unwrap_or_else(|e| e.into_inner()).clone()
}

/// Format tag and version of the program that wrote a checkpoint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Header {
    format: String,
    version: String,
    kind: String,
    /// Place of the run among the script's checkpointed runs (1: the first).
    ordinal: usize,
    fingerprint: u64,
    steps: usize,
}

const FORMAT: &str = "stayrail checkpoint";

/// A checkpoint as written: the integrator's part, the records' and the run's own `X`.
#[derive(Serialize)]
struct Snapshot<'a, X: Serialize> {
    header: &'a Header,
    names: Vec<String>,
    ts: &'a TransientState,
    newmark: NewmarkMemory,
    records: crate::results::RecordsMemory,
    extra: X,
}

/// A checkpoint as read back.
#[derive(Deserialize)]
pub(crate) struct Saved<X> {
    /// The committed state.
    pub ts: TransientState,
    /// The integrator's memory.
    pub newmark: NewmarkMemory,
    /// Where the records stood.
    pub records: crate::results::RecordsMemory,
    /// The run's own part (a passage's train and coupling).
    pub extra: X,
}

/// The fingerprint of a run (of its parts, each written into bytes): a hash of what makes it the run it is (its model and start
/// state serialised, and the debug forms of its options, train and record request, which
/// print floats exactly).
pub(crate) fn fingerprint(parts: &[FingerprintPart]) -> u64 {
    let mut h = std::hash::DefaultHasher::new();
    let mut buf = Vec::new();
    for p in parts {
        buf.clear();
        p(&mut buf);
        h.write(&buf);
        h.write_u8(0xff);
    }
    h.finish()
}

/// One part of a run's fingerprint: it writes its bytes.
pub(crate) type FingerprintPart<'a> = &'a dyn Fn(&mut Vec<u8>);

/// Add `x` serialised to a fingerprint's bytes.
pub(crate) fn bytes_of<T: Serialize>(x: &T, out: &mut Vec<u8>) {
    // a value that cannot be serialised adds nothing (never the case for model data)
    let _ = rmp_serde::encode::write(out, x);
}

/// The checkpoints of one run.
pub(crate) struct Checkpointer {
    header: Header,
    path: PathBuf,
    every: Option<Duration>,
    last: Instant,
    command: String,
    /// The checkpoint this run went on from, and its records: removed once this run has
    /// written a checkpoint of its own or has ended.
    superseded: Option<(PathBuf, PathBuf)>,
}

impl Checkpointer {
    /// The checkpoints of a run of `kind` (transient, passage) of `steps` steps recording
    /// to `record_file`, with its [`fingerprint`]; inactive unless the command line asked
    /// for checkpoints and the run is not a sweep's case.
    pub fn new(
        kind: &str,
        record_file: &Path,
        fingerprint: impl FnOnce() -> u64,
        steps: usize,
    ) -> Self {
        let s = settings().filter(|_| !crate::progress::in_sweep());
        let (ordinal, fingerprint) = if s.is_some() {
            (STARTED.fetch_add(1, Ordering::SeqCst) + 1, fingerprint())
        } else {
            (0, 0)
        };
        let s = s.unwrap_or_default();
        Checkpointer {
            header: Header {
                format: FORMAT.into(),
                version: env!("CARGO_PKG_VERSION").into(),
                kind: kind.into(),
                ordinal,
                fingerprint,
                steps,
            },
            path: record_file.with_extension("checkpoint"),
            every: s.every,
            last: Instant::now(),
            command: s.command,
            superseded: None,
        }
    }

    /// Is this run checkpointed?
    pub fn active(&self) -> bool {
        self.every.is_some()
    }

    /// The saved state to go on from, if the checkpoint to resume from is this run's; an
    /// error if it is of this run's place but of another run.
    pub fn resume<X: serde::de::DeserializeOwned>(&mut self) -> Result<Option<Saved<X>>> {
        if self.header.ordinal == 0 {
            return Ok(None);
        }
        let mut guard = SETTINGS.lock().unwrap_or_else(|e| e.into_inner());
        let Some(path) = guard.as_ref().and_then(|s| s.resume.clone()) else {
            return Ok(None);
        };
        let bad = |why: String| Error::input(format!("checkpoint {}: {why}", path.display()));
        // the header first, to name a mismatch before the rest is read
        let head = read_head(&path)?;
        let h = &head.header;
        if h.ordinal != self.header.ordinal {
            return Ok(None);
        }
        if h.kind != self.header.kind
            || h.fingerprint != self.header.fingerprint
            || h.steps != self.header.steps
        {
            return Err(bad(format!(
                "it is of the script's {} {} ({} steps), but the script's run there is a {} of {} steps{}: the script, its arguments or its data changed since; run without --resume",
                ordinal_name(h.ordinal),
                h.kind,
                h.steps,
                self.header.kind,
                self.header.steps,
                if h.kind == self.header.kind && h.steps == self.header.steps {
                    " with another model, train or options"
                } else {
                    ""
                }
            )));
        }
        let bytes = std::fs::read(&path).map_err(|e| bad(e.to_string()))?;
        let saved: Saved<X> =
            rmp_serde::from_slice(&bytes).map_err(|e| bad(format!("unreadable ({e})")))?;
        if let Some(s) = guard.as_mut() {
            s.resume = None;
        }
        self.superseded = Some((path, saved.records.partial.clone()));
        Ok(Some(saved))
    }

    /// Is a checkpoint due: the interval has passed, or the run was interrupted?
    pub fn due(&self) -> bool {
        self.every
            .is_some_and(|e| crate::interrupt::requested() || self.last.elapsed() >= e)
    }

    /// Write a checkpoint of the state `ts` with the integrator's memory, the records'
    /// and the run's own `extra`; on an interrupt, say where it is and how to go on.
    pub fn write<X: Serialize>(
        &mut self,
        ts: &TransientState,
        newmark: NewmarkMemory,
        records: crate::results::RecordsMemory,
        extra: X,
    ) -> Result<()> {
        let snap = Snapshot {
            header: &self.header,
            names: crate::output::chosen_names(),
            ts,
            newmark,
            records,
            extra,
        };
        let bytes = rmp_serde::to_vec_named(&snap)
            .map_err(|e| Error::input(format!("checkpoint {}: {e}", self.path.display())))?;
        crate::output::write_atomic(&self.path, &bytes)?;
        self.last = Instant::now();
        if let Some((ckpt, partial)) = self.superseded.take() {
            if ckpt != self.path {
                let _ = std::fs::remove_file(ckpt);
            }
            let _ = std::fs::remove_file(partial);
        }
        if crate::interrupt::requested() {
            eprintln!(
                "stayrail: {} checkpoint at t = {} s (step {} of {}) written to {}; go on with: {} --resume {}",
                self.header.kind,
                ts.time,
                ts.step,
                self.header.steps,
                self.path.display(),
                self.command,
                self.path.display()
            );
        }
        Ok(())
    }

    /// The run has ended: its checkpoint, and the one it went on from with its records,
    /// are of no more use.
    pub fn finish(self) {
        if !self.active() {
            return;
        }
        let _ = std::fs::remove_file(&self.path);
        if let Some((ckpt, partial)) = self.superseded {
            let _ = std::fs::remove_file(ckpt);
            let _ = std::fs::remove_file(partial);
        }
    }
}

fn ordinal_name(n: usize) -> String {
    let suffix = match (n % 10, n % 100) {
        (1, x) if x != 11 => "st",
        (2, x) if x != 12 => "nd",
        (3, x) if x != 13 => "rd",
        _ => "th",
    };
    format!("{n}{suffix}")
}
