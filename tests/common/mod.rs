//! Helpers shared by the integration tests.

use stayrail::contact::profile::{RailProfile, WheelProfile};
use stayrail::contact::{ContactModel, ContactParams};
use stayrail::script::railway::Vehicle;
use stayrail::script::{create_engine, ScriptEnv};
use stayrail::train::VehicleParams;
use std::path::Path;
use std::sync::{Arc, Mutex};

/// The flanged 1:20 cone ("worn", the earlier default wheel) of radius `r0` on a canted
/// CHN60 rail: its contact jumps between separate valleys and to the flange.
#[allow(dead_code)]
pub fn worn_model(r0: f64) -> Arc<ContactModel> {
    pair(WheelProfile::worn(r0).unwrap(), r0)
}

/// The default wheel–rail pair of runs: the LM wheel of radius `r0` on a canted CHN60 rail.
#[allow(dead_code)]
pub fn lm_model(r0: f64) -> Arc<ContactModel> {
    pair(WheelProfile::lm(r0).unwrap(), r0)
}

fn pair(wheel: WheelProfile, r0: f64) -> Arc<ContactModel> {
    let rail = RailProfile::chn60().unwrap();
    let params = ContactParams {
        r0,
        ..ContactParams::default()
    };
    Arc::new(ContactModel::new(&wheel, &rail, params).unwrap())
}

/// A vehicle preset of `stdlib/vehicles.rhai`, e.g. `preset("c80")`.
#[allow(dead_code)]
pub fn preset(name: &str) -> VehicleParams {
    let (engine, _) = create_engine(ScriptEnv::new(std::env::temp_dir(), None));
    engine
        .eval::<Vehicle>(&format!(r#"import "vehicles" as lib; lib::{name}()"#))
        .unwrap_or_else(|e| panic!("the stdlib preset {name}: {e}"))
        .params
}

/// The cost of a rigid-track run of 31 vehicles: `train` over 50 m at `speed` (m/s) with
/// dt = 0.5 ms on a 1000 m FRA class 5 sample (seed 1), every vehicle on `contact`.
/// Returns (steps, µs per vehicle per step, Newton iterations per vehicle-step). For the
/// ignored benchmarks, never a timed assertion.
#[allow(dead_code)]
pub fn time_31(
    train: &stayrail::train::Train,
    speed: f64,
    contact: Arc<ContactModel>,
) -> (usize, f64, f64) {
    use stayrail::track::irregularity::{Irregularity, Spectrum};
    use stayrail::train::run::{run, RunOptions};
    let irr = Irregularity::generate(Spectrum::Fra(5), 1, 1000.0, [1.0, 150.0]).unwrap();
    let opts = RunOptions {
        speed,
        distance: 50.0,
        dt: 5e-4,
        irregularity: Some(Arc::new(irr)),
        contacts: vec![contact; 31],
        lead_in: 10.0,
        record_dt: 5e-3,
        strict: false,
    };
    let t0 = std::time::Instant::now();
    let r = run(train, &opts).unwrap();
    let vehicle_steps = r.steps as f64 * 31.0;
    (
        r.steps,
        t0.elapsed().as_secs_f64() * 1e6 / vehicle_steps,
        r.iterations as f64 / vehicle_steps,
    )
}

/// Run a script with its output folder `dir`; returns the lines it printed, or its error.
#[allow(dead_code)]
pub fn run_printing(dir: &Path, src: &str) -> Result<Vec<String>, String> {
    let (mut engine, _) = create_engine(ScriptEnv::new(dir.to_path_buf(), None));
    let printed = Arc::new(Mutex::new(Vec::<String>::new()));
    let sink = printed.clone();
    engine.on_print(move |s| sink.lock().unwrap().push(s.to_string()));
    engine.run(src).map_err(|e| e.to_string())?;
    let out = printed.lock().unwrap().clone();
    Ok(out)
}

/// The numbers after the first word of the printed line whose first word is `key`.
#[allow(dead_code)]
pub fn numbers(lines: &[String], key: &str) -> Vec<f64> {
    lines
        .iter()
        .find(|l| l.split_whitespace().next() == Some(key))
        .unwrap_or_else(|| panic!("no line '{key}' in {lines:?}"))
        .split_whitespace()
        .skip(1)
        .map(|x| x.parse().unwrap())
        .collect()
}
