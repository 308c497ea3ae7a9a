//! A transient analysis from end to end: the integrator stepped over the duration, the
//! recorder streaming its records, progress on stderr, and the warnings of the run.

use crate::model::Model;
use crate::results::{History, Progress, RecordSpec, Recorder};
use crate::solve::newmark::{Newmark, TransientOptions};
use crate::solve::State;
use crate::Result;
use std::time::Instant;

/// Run a transient analysis of `model` from `start` for `opts.duration`, recording as
/// `record` asks (streamed to `record.file`), and return the history handle.
pub fn transient(
    model: &Model,
    start: &State,
    opts: &TransientOptions,
    record: &RecordSpec,
) -> Result<History> {
    let wall = Instant::now();
    let (mut nm, mut ts) = Newmark::new(model, start, opts)?;
    let steps = opts.steps();
    let mut rec = Recorder::new(model, record)?;
    let mut progress = Progress::new(opts.progress, steps, opts.dt);
    progress.stage(&format!(
        "transient: {steps} steps of {} s, {} equations",
        opts.dt,
        nm.asm.neq()
    ));
    rec.record(&nm.asm, &ts)?;
    for _ in 0..steps {
        if let Err(e) = nm.step(&mut ts) {
            progress.clear();
            return Err(e);
        }
        rec.record(&nm.asm, &ts)?;
        progress.update(ts.step, ts.time);
    }
    nm.stats.wall_time = wall.elapsed().as_secs_f64();
    progress.clear();
    progress.stage(&format!(
        "transient: done, {} steps, {} iterations, {} factorisations, {:.2} s",
        nm.stats.steps, nm.stats.iterations, nm.stats.factorizations, nm.stats.wall_time
    ));
    let warnings = nm.warnings();
    for w in &warnings {
        eprintln!("warning: {w}");
    }
    Ok(rec.finish(nm.stats, ts)?.with_warnings(warnings))
}
