//! A sweep's table: one row per case, the case's index first, then its parameters and its
//! peaks. It is written as CSV, whole or as one shard of a sweep split across machines
//! (`--shard i/n`), and [`merge`] joins the shards into the table a single run writes.

use crate::{output, Error, Result};
use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};

/// One cell: a number (written in Rust's shortest round-trip form) or a text.
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    /// A number.
    Num(f64),
    /// A text (a cable model's name, a train's).
    Text(String),
}

impl fmt::Display for Cell {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Cell::Num(v) => write!(f, "{v}"),
            Cell::Text(s) => f.write_str(s),
        }
    }
}

/// The first column of every sweep table: the case's index in the sweep's list.
pub const CASE: &str = "index";

/// Which share of every sweep this process runs: case k belongs to shard k mod `count`,
/// so that each shard gets slow and fast cases alike.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// This shard, 0-based.
    pub index: usize,
    /// How many shards there are.
    pub count: usize,
}

impl Shard {
    /// `i/n` (0 ≤ i < n) or `auto`, which reads the scheduler's array index: Slurm's
    /// `SLURM_ARRAY_TASK_ID` (less `SLURM_ARRAY_TASK_MIN`) of `SLURM_ARRAY_TASK_COUNT`, or a
    /// Kubernetes Indexed Job's `JOB_COMPLETION_INDEX` of `JOB_COMPLETIONS` (which the
    /// manifest sets from its `completions`).
    pub fn parse(text: &str, env: impl Fn(&str) -> Option<String>) -> Result<Shard> {
        if text == "auto" {
            return Self::from_scheduler(env);
        }
        let bad = || {
            Error::input(format!(
                "--shard '{text}': give i/n with 0 <= i < n (0/4 is the first of four shards) or auto"
            ))
        };
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        let index: usize = i.trim().parse().map_err(|_| bad())?;
        let count: usize = n.trim().parse().map_err(|_| bad())?;
        if index >= count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }

    fn from_scheduler(env: impl Fn(&str) -> Option<String>) -> Result<Shard> {
        let num = |name: &str| -> Result<Option<usize>> {
            env(name)
                .map(|v| {
                    v.trim().parse::<usize>().map_err(|_| {
                        Error::input(format!("--shard auto: {name}='{v}' is not a whole number"))
                    })
                })
                .transpose()
        };
        let (index, count, names) = if let Some(id) = num("SLURM_ARRAY_TASK_ID")? {
            let min = num("SLURM_ARRAY_TASK_MIN")?.unwrap_or(0);
            let count = num("SLURM_ARRAY_TASK_COUNT")?.ok_or_else(|| {
                Error::input(
                    "--shard auto: SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT is not",
                )
            })?;
            let index = id.checked_sub(min).ok_or_else(|| {
                Error::input(format!(
                    "--shard auto: SLURM_ARRAY_TASK_ID {id} is below SLURM_ARRAY_TASK_MIN {min}"
                ))
            })?;
            (index, count, "SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN of SLURM_ARRAY_TASK_COUNT (an array given as 0-N or 1-N, step 1)")
        } else if let Some(index) = num("JOB_COMPLETION_INDEX")? {
            let count = num("JOB_COMPLETIONS")?.ok_or_else(|| {
                Error::input(
                    "--shard auto: JOB_COMPLETION_INDEX is set but JOB_COMPLETIONS is not; set it in the Job's env to its completions count",
                )
            })?;
            (index, count, "JOB_COMPLETION_INDEX of JOB_COMPLETIONS")
        } else {
            return Err(Error::input(
                "--shard auto: neither SLURM_ARRAY_TASK_ID (a Slurm job array) nor JOB_COMPLETION_INDEX (a Kubernetes Indexed Job) is set; give --shard i/n",
            ));
        };
        if index >= count {
            return Err(Error::input(format!(
                "--shard auto: shard {index} is not below the count {count} ({names})"
            )));
        }
        Ok(Shard { index, count })
    }

    /// Does case `k` belong to this shard?
    pub fn owns(&self, k: usize) -> bool {
        k % self.count == self.index
    }

    /// The file a shard writes for a table saved as `path`: `name.shard-i-of-n.csv`.
    pub fn file(&self, path: &Path) -> PathBuf {
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let ext = path
            .extension()
            .map(|e| format!(".{}", e.to_string_lossy()))
            .unwrap_or_default();
        path.with_file_name(format!(
            "{stem}.shard-{}-of-{}{ext}",
            self.index, self.count
        ))
    }
}

/// A sweep's results: named columns, one row per case in case order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Table {
    /// Column names, [`CASE`] first.
    pub columns: Vec<String>,
    /// Rows (as many cells as columns; `None` where a case gave no such value).
    pub rows: Vec<Vec<Option<Cell>>>,
    /// Cases in the whole sweep (more than the rows under `--shard`).
    pub cases: usize,
    /// The share of the sweep these rows are, if the run is one shard of many.
    pub shard: Option<Shard>,
}

impl Table {
    /// The table of `rows` — each a case index and its named values — in case order; the
    /// columns are [`CASE`] and then every name in the order it first appears, so that the
    /// same rows give the same table however they were split.
    pub fn from_rows(
        mut rows: Vec<(usize, Vec<(String, Cell)>)>,
        cases: usize,
        shard: Option<Shard>,
    ) -> Table {
        rows.sort_by_key(|r| r.0);
        let mut columns = vec![CASE.to_string()];
        for (_, values) in &rows {
            for (name, _) in values {
                if !columns.contains(name) {
                    columns.push(name.clone());
                }
            }
        }
        let rows = rows
            .into_iter()
            .map(|(k, values)| {
                let mut row = vec![None; columns.len()];
                row[0] = Some(Cell::Num(k as f64));
                for (name, cell) in values {
                    if let Some(i) = columns.iter().position(|c| *c == name) {
                        row[i] = Some(cell);
                    }
                }
                row
            })
            .collect();
        Table {
            columns,
            rows,
            cases,
            shard,
        }
    }

    /// The numbers of column `name` (NaN where a row has none or a text).
    pub fn column(&self, name: &str) -> Result<Vec<f64>> {
        let i = self.columns.iter().position(|c| c == name).ok_or_else(|| {
            Error::input(format!(
                "table: no column '{name}'; columns: {}",
                self.columns.join(", ")
            ))
        })?;
        Ok(self
            .rows
            .iter()
            .map(|r| match &r[i] {
                Some(Cell::Num(v)) => *v,
                _ => f64::NAN,
            })
            .collect())
    }

    /// The table as CSV text: a header line, then a line per row. A shard's table is led
    /// by a `#` line naming its share, which [`merge`] reads.
    pub fn to_csv(&self) -> Result<String> {
        let mut w = csv::Writer::from_writer(Vec::new());
        let fail = |e: csv::Error| Error::input(format!("table: {e}"));
        w.write_record(&self.columns).map_err(fail)?;
        for row in &self.rows {
            w.write_record(
                row.iter()
                    .map(|c| c.as_ref().map_or(String::new(), |c| c.to_string())),
            )
            .map_err(fail)?;
        }
        let body = String::from_utf8(w.into_inner().map_err(|e| fail(e.into_error().into()))?)
            .map_err(|e| Error::input(format!("table: {e}")))?;
        Ok(match self.shard {
            None => body,
            Some(s) => format!(
                "{SHARD_MARK} {} of {} ({} cases)\n{body}",
                s.index, s.count, self.cases
            ),
        })
    }

    /// Write the table to `path` whole; a shard's rows go to [`Shard::file`] of it.
    /// Returns the path written.
    pub fn save_csv(&self, path: &Path) -> Result<PathBuf> {
        let path = match self.shard {
            Some(s) => s.file(path),
            None => path.to_path_buf(),
        };
        output::write_atomic(&path, self.to_csv()?.as_bytes())?;
        Ok(path)
    }
}

/// The first words of a shard file's first line.
const SHARD_MARK: &str = "# stayrail shard";

/// A shard file read back: its share, its sweep's size, its header and its rows as text.
struct ShardFile {
    path: PathBuf,
    index: usize,
    count: usize,
    cases: usize,
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

fn read_shard(path: &Path) -> Result<Option<ShardFile>> {
    let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
        path: path.display().to_string(),
        source,
    })?;
    let Some((first, body)) = text.split_once('\n') else {
        return Ok(None);
    };
    let Some(share) = first.strip_prefix(SHARD_MARK) else {
        return Ok(None);
    };
    let bad = |why: &str| Error::input(format!("merge: {}: {why}", path.display()));
    // " i of n (c cases)"
    let words: Vec<&str> = share.split_whitespace().collect();
    let num = |w: Option<&&str>| w.and_then(|w| w.trim_start_matches('(').parse::<usize>().ok());
    let (Some(index), Some(count), Some(cases)) =
        (num(words.first()), num(words.get(2)), num(words.get(3)))
    else {
        return Err(bad(
            "its first line is not '# stayrail shard i of n (c cases)'",
        ));
    };
    let mut r = csv::ReaderBuilder::new()
        .has_headers(true)
        .from_reader(body.as_bytes());
    let header: Vec<String> = r
        .headers()
        .map_err(|e| bad(&e.to_string()))?
        .iter()
        .map(str::to_string)
        .collect();
    if header.first().map(String::as_str) != Some(CASE) {
        return Err(bad("its first column is not 'index'"));
    }
    let mut rows = Vec::new();
    for rec in r.records() {
        let rec = rec.map_err(|e| bad(&e.to_string()))?;
        rows.push(rec.iter().map(str::to_string).collect());
    }
    Ok(Some(ShardFile {
        path: path.to_path_buf(),
        index,
        count,
        cases,
        header,
        rows,
    }))
}

/// The name of the whole table a shard file belongs to (`speeds.shard-1-of-4.csv` →
/// `speeds.csv`).
fn whole_name(file: &str) -> Option<String> {
    let (stem, rest) = file.split_once(".shard-")?;
    let ext = rest
        .split_once('.')
        .map_or(String::new(), |(_, e)| format!(".{e}"));
    Some(format!("{stem}{ext}"))
}

/// Join the shard files found in `dirs` into the tables a single run writes, each into
/// `out` under its own name; returns the files written. Every shard of a table must be
/// there exactly once (or as identical copies), and every case once.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<Vec<PathBuf>> {
    let mut groups: BTreeMap<String, Vec<ShardFile>> = BTreeMap::new();
    for dir in dirs {
        let entries = std::fs::read_dir(dir).map_err(|source| Error::Io {
            path: dir.display().to_string(),
            source,
        })?;
        let mut files: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.is_file())
            .collect();
        files.sort();
        for f in files {
            let Some(name) = f.file_name().and_then(|n| n.to_str()).and_then(whole_name) else {
                continue;
            };
            if let Some(s) = read_shard(&f)? {
                groups.entry(name).or_default().push(s);
            }
        }
    }
    if groups.is_empty() {
        return Err(Error::input(format!(
            "merge: no shard files (NAME.shard-i-of-n.csv, written by stayrail run --shard) in {}",
            dirs.iter()
                .map(|d| d.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        )));
    }
    let mut written = Vec::new();
    for (name, shards) in groups {
        let table = join(&name, shards)?;
        let path = out.join(&name);
        output::write_atomic(&path, table.as_bytes())?;
        written.push(path);
    }
    Ok(written)
}

/// One table's CSV text from all of its shards.
fn join(name: &str, shards: Vec<ShardFile>) -> Result<String> {
    let first = &shards[0];
    let (count, cases) = (first.count, first.cases);
    let mut by_index: Vec<Option<&ShardFile>> = vec![None; count];
    for s in &shards {
        if (s.count, s.cases) != (count, cases) {
            return Err(Error::input(format!(
                "merge: {name}: {} is shard {} of {} of {} cases, but {} is of {} of {} cases: shards of different sweeps",
                s.path.display(), s.index, s.count, s.cases, first.path.display(), count, cases
            )));
        }
        match by_index[s.index] {
            Some(o) if o.rows != s.rows || o.header != s.header => {
                return Err(Error::input(format!(
                    "merge: {name}: shard {} of {count} is both {} and {}, and they differ",
                    s.index,
                    o.path.display(),
                    s.path.display()
                )))
            }
            _ => by_index[s.index] = Some(s),
        }
    }
    let missing: Vec<String> = (0..count)
        .filter(|&i| by_index[i].is_none())
        .map(|i| i.to_string())
        .collect();
    if !missing.is_empty() {
        return Err(Error::input(format!(
            "merge: {name}: shard {} of {count} missing (run them, or give their folders)",
            missing.join(", ")
        )));
    }
    // rows keyed by case, and the columns in the order a single run puts them
    let mut rows: Vec<(usize, Vec<(String, String)>)> = Vec::new();
    for s in by_index.into_iter().flatten() {
        for row in &s.rows {
            let k: usize = row[0].parse().map_err(|_| {
                Error::input(format!(
                    "merge: {}: case '{}' is not a whole number",
                    s.path.display(),
                    row[0]
                ))
            })?;
            let values = s.header[1..]
                .iter()
                .cloned()
                .zip(row[1..].iter().cloned())
                .filter(|(_, v)| !v.is_empty())
                .collect();
            rows.push((k, values));
        }
    }
    rows.sort_by_key(|r| r.0);
    let ks: Vec<usize> = rows.iter().map(|r| r.0).collect();
    if ks != (0..cases).collect::<Vec<_>>() {
        return Err(Error::input(format!(
            "merge: {name}: the shards hold cases {ks:?}, not each of 0..{cases} once"
        )));
    }
    let cells = rows
        .into_iter()
        .map(|(k, v)| (k, v.into_iter().map(|(n, s)| (n, Cell::Text(s))).collect()))
        .collect();
    Table::from_rows(cells, cases, None).to_csv()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn env<'a>(vars: &'a [(&'a str, &'a str)]) -> impl Fn(&str) -> Option<String> + 'a {
        move |k| {
            vars.iter()
                .find(|(n, _)| *n == k)
                .map(|(_, v)| v.to_string())
        }
    }

    /// Requirement: `--shard i/n` and `--shard auto` name the share, from Slurm's array
    /// variables or a Kubernetes Indexed Job's, and refuse what is not a share.
    #[test]
    fn shards_are_read_from_the_flag_and_the_schedulers() {
        let none = env(&[]);
        assert_eq!(
            Shard::parse("1/4", &none).unwrap(),
            Shard { index: 1, count: 4 }
        );
        assert!(Shard::parse("4/4", &none).is_err());
        assert!(Shard::parse("x", &none).is_err());
        let slurm = env(&[
            ("SLURM_ARRAY_TASK_ID", "3"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
        ]);
        assert_eq!(
            Shard::parse("auto", slurm).unwrap(),
            Shard { index: 2, count: 4 }
        );
        let k8s = env(&[("JOB_COMPLETION_INDEX", "0"), ("JOB_COMPLETIONS", "3")]);
        assert_eq!(
            Shard::parse("auto", k8s).unwrap(),
            Shard { index: 0, count: 3 }
        );
        let e = Shard::parse("auto", &none).unwrap_err().to_string();
        assert!(e.contains("neither SLURM_ARRAY_TASK_ID"), "{e}");
        let e = Shard::parse("auto", env(&[("JOB_COMPLETION_INDEX", "0")]))
            .unwrap_err()
            .to_string();
        assert!(e.contains("JOB_COMPLETIONS is not"), "{e}");
        assert_eq!(
            Shard { index: 1, count: 4 }.file(Path::new("o/speeds.csv")),
            Path::new("o/speeds.shard-1-of-4.csv")
        );
        assert_eq!(
            whole_name("speeds.shard-1-of-4.csv").as_deref(),
            Some("speeds.csv")
        );
    }

    /// Requirement: the columns come in first-appearance order over the rows in case
    /// order, texts with commas are quoted, and a missing value is an empty cell.
    #[test]
    fn a_table_is_written_in_case_order_with_quoted_texts() {
        let t = Table::from_rows(
            vec![
                (1, vec![("v".into(), Cell::Num(2.5))]),
                (
                    0,
                    vec![
                        ("v".into(), Cell::Num(1.0)),
                        ("train".into(), Cell::Text("SS4, 30 C80".into())),
                    ],
                ),
            ],
            2,
            None,
        );
        assert_eq!(
            t.to_csv().unwrap(),
            "index,v,train\n0,1,\"SS4, 30 C80\"\n1,2.5,\n"
        );
    }
}
