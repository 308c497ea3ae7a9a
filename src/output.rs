//! The run's output folder: every file a script writes goes under it, and is written whole
//! (temporary file, then rename), so an interrupted run never leaves a truncated result.

use crate::{Error, Result};
use std::collections::VecDeque;
use std::path::{Component, Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// Resolve `file` (relative, as a script gives it) inside `out_dir`, refusing absolute
/// paths and `..` so that a script cannot write outside its output folder.
pub fn resolve(out_dir: &Path, file: &str) -> Result<PathBuf> {
    let p = Path::new(file);
    if file.is_empty() {
        return Err(Error::input("output file name is empty"));
    }
    for c in p.components() {
        match c {
            Component::Normal(_) | Component::CurDir => {}
            _ => {
                return Err(Error::input(format!(
                    "output file '{file}' must be a relative path inside the output folder ({})",
                    out_dir.display()
                )))
            }
        }
    }
    // the text after the last separator: empty, "." or ".." name a folder (Path's
    // components drop a trailing "." and "/")
    let last = file.rsplit(['/', std::path::MAIN_SEPARATOR]).next();
    if matches!(last, None | Some("" | "." | "..")) {
        return Err(Error::input(format!(
            "output file '{file}' names a folder, not a file"
        )));
    }
    Ok(out_dir.join(p))
}

/// A default file name `{stem}_N.csv` in `out_dir` that no earlier or running run holds:
/// the next N of `counter` whose file does not exist and is not being written (no
/// `.{stem}_N.csv.*.partial` beside it), so that default names never replace results.
///
/// A run resumed from a checkpoint takes, in order, the names the run it goes on chose
/// ([`replay_names`]): it is that run continued, and rewrites its files.
pub fn unused_name(out_dir: &Path, stem: &str, counter: &AtomicUsize) -> String {
    let replayed = REPLAY.lock().unwrap_or_else(|e| e.into_inner()).pop_front();
    let name = match replayed {
        Some(name) => {
            if let Some(n) = name
                .strip_prefix(&format!("{stem}_"))
                .and_then(|r| r.strip_suffix(".csv"))
                .and_then(|n| n.parse::<usize>().ok())
            {
                counter.fetch_max(n, Ordering::SeqCst);
            }
            name
        }
        None => {
            let partials = partials(out_dir);
            loop {
                let name = format!("{stem}_{}.csv", counter.fetch_add(1, Ordering::SeqCst) + 1);
                if !out_dir.join(&name).exists() && !partials.iter().any(|p| p.target == name) {
                    break name;
                }
            }
        }
    };
    CHOSEN
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .push(name.clone());
    name
}

/// Default names chosen so far in this process, in order (a checkpoint keeps them).
static CHOSEN: Mutex<Vec<String>> = Mutex::new(Vec::new());
/// Default names still to be given again, in order, to a resumed run.
static REPLAY: Mutex<VecDeque<String>> = Mutex::new(VecDeque::new());

/// The default names chosen so far in this process, in order.
pub(crate) fn chosen_names() -> Vec<String> {
    CHOSEN.lock().unwrap_or_else(|e| e.into_inner()).clone()
}

/// Give `names` again, in order, as the next default names (a resumed run's).
pub(crate) fn replay_names(names: Vec<String>) {
    *REPLAY.lock().unwrap_or_else(|e| e.into_inner()) = names.into();
}

/// A temporary file in an output folder ([`tmp_path`]).
struct Partial {
    /// Its own name.
    name: String,
    /// The file it becomes.
    target: String,
    /// The process writing it (none in the older `.name.partial` form).
    pid: Option<u32>,
}

/// The temporary files in `out_dir` (none if it cannot be read).
fn partials(out_dir: &Path) -> Vec<Partial> {
    let Ok(dir) = std::fs::read_dir(out_dir) else {
        return Vec::new();
    };
    dir.filter_map(|e| e.ok())
        .filter_map(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            let stem = name.strip_prefix('.')?.strip_suffix(".partial")?;
            let named = stem
                .rsplit_once('.')
                .and_then(|(t, p)| Some((t, p.parse::<u32>().ok()?)));
            let (target, pid) = named.map_or((stem, None), |(t, p)| (t, Some(p)));
            let target = target.to_string();
            Some(Partial { name, target, pid })
        })
        .collect()
}

/// Unfinished files in `out_dir` left by runs that have ended (killed, or crashed): the
/// temporary files `.name.<pid>.partial` whose process no longer runs, and those of the
/// older `.name.partial` form. Returns (file name, process id if named). Where the system
/// cannot tell whether a process runs (no `/proc`), only the older form is returned.
pub fn stale_partials(out_dir: &Path) -> Vec<(String, Option<u32>)> {
    let proc_fs = Path::new("/proc/self").exists();
    let mut stale: Vec<(String, Option<u32>)> = partials(out_dir)
        .into_iter()
        .filter(|p| match p.pid {
            None => true,
            Some(pid) => {
                proc_fs
                    && pid != std::process::id()
                    && !Path::new("/proc").join(pid.to_string()).exists()
            }
        })
        .map(|p| (p.name, p.pid))
        .collect();
    stale.sort();
    stale
}

/// The lock file that marks an output folder as in use by a run.
const LOCK_FILE: &str = ".stayrail.lock";

/// An output folder held by this process for the length of a run: an operating-system
/// lock on `.stayrail.lock` in it, released when this is dropped or the process ends
/// (killed runs leave no stale lock).
#[derive(Debug)]
pub struct FolderLock {
    _file: std::fs::File,
}

/// Take `out_dir` (created if missing) for this run, or refuse with the process that
/// holds it: two runs streaming into one folder would mix each other's records.
pub fn lock_folder(out_dir: &Path) -> Result<FolderLock> {
    use std::io::{Read, Seek, Write};
    let io = |source| Error::Io {
        path: out_dir.join(LOCK_FILE).display().to_string(),
        source,
    };
    std::fs::create_dir_all(out_dir).map_err(io)?;
    let mut file = std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(false)
        .open(out_dir.join(LOCK_FILE))
        .map_err(io)?;
    match file.try_lock() {
        Ok(()) => {}
        Err(std::fs::TryLockError::WouldBlock) => {
            let mut holder = String::new();
            let _ = file.read_to_string(&mut holder);
            let by = match holder.trim().parse::<u32>() {
                Ok(pid) => format!("another stayrail run (process {pid})"),
                Err(_) => "another stayrail run".to_string(),
            };
            return Err(Error::input(format!(
                "output folder {} is in use by {by}; give this run a folder of its own with \
                 --out DIR, or wait for that run to end",
                out_dir.display()
            )));
        }
        Err(std::fs::TryLockError::Error(e)) => return Err(io(e)),
    }
    // the holder's process id, for the refusal message of a second run
    file.set_len(0).map_err(io)?;
    file.rewind().map_err(io)?;
    write!(file, "{}", std::process::id()).map_err(io)?;
    file.flush().map_err(io)?;
    Ok(FolderLock { _file: file })
}

/// Write `bytes` to `path` whole: into a temporary file beside it, then rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let io = |source| Error::Io {
        path: path.display().to_string(),
        source,
    };
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(io)?;
    }
    let tmp = tmp_path(path);
    std::fs::write(&tmp, bytes).map_err(io)?;
    std::fs::rename(&tmp, path).map_err(io)
}

/// The temporary name used while `path` is being written (`.name.<process id>.partial`):
/// the process id keeps two runs that write the same file into one folder out of each
/// other's way (the last to finish wins, and neither fails).
pub fn tmp_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.{}.partial", std::process::id()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refuses_paths_outside_the_output_folder() {
        let out = Path::new("out");
        assert!(resolve(out, "a/b.png").is_ok());
        let e = resolve(out, "../b.png").unwrap_err().to_string();
        assert_eq!(
            e,
            "output file '../b.png' must be a relative path inside the output folder (out)"
        );
        assert!(resolve(out, "/tmp/b.png").is_err());
        for folder in [".", "./", "a/.", "plots/"] {
            assert_eq!(
                resolve(out, folder).unwrap_err().to_string(),
                format!("output file '{folder}' names a folder, not a file")
            );
        }
    }

    #[test]
    fn writes_whole_files() {
        let dir = std::env::temp_dir().join(format!("stayrail-out-{}", std::process::id()));
        let f = dir.join("x.txt");
        write_atomic(&f, b"hello").unwrap();
        assert_eq!(std::fs::read(&f).unwrap(), b"hello");
        assert!(!tmp_path(&f).exists());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// Requirement: two runs writing into one output folder (a batch of scripts, a test
    /// suite beside a long run) never write into each other's temporary file: another
    /// run's partial file of the same name is left alone.
    #[test]
    fn leaves_another_runs_partial_file_alone() {
        let dir = std::env::temp_dir().join(format!("stayrail-out-other-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("passage_1.csv");
        let other = dir.join(".passage_1.csv.partial");
        std::fs::write(&other, b"another run's records").unwrap();
        write_atomic(&f, b"mine").unwrap();
        assert_eq!(std::fs::read(&f).unwrap(), b"mine");
        assert_eq!(std::fs::read(&other).unwrap(), b"another run's records");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
