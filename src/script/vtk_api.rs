//! Script names of the ParaView output: `m.export_vtk`, `md.export_vtk` (and the `vtk`
//! option of `m.transient` and `m.passage`, read with the record options).

use super::modal_api::ModesRef;
use super::model_api::{ModelRef, Session};
use super::opts::Opts;
use super::{doc, Api, OrRhai, Rr};
use crate::output;
use crate::results::vtk::{export_mode_animation, export_model, export_modes};
use crate::solve::statics::model_size;
use crate::Result;
use rhai::Map;

/// Register the VTK export functions.
pub fn register(api: &mut Api) {
    let env = api.env.clone();
    api.reg(
        "export_vtk",
        doc(
            "m.export_vtk(file) -> path  (md.export_vtk(file [, #{ mode, frames, scale }]))",
            "Write the model for ParaView as a VTK XML unstructured grid (.vtu) in the output folder, whole, and return the path. Points are the nodes as built, with point data node (id), displacement (from the geometry as built: show it with Warp By Vector) and rotation in the current state; cells are a line per element, with cell data element (id), kind (0 beam, 1 cable segment, 2 spring), section (beams; −1 otherwise), cable (the cable id of a cable segment; −1 otherwise) and axial force (N: cable tension, beam axial force). On modes, md.export_vtk(\"modes.vtu\") writes the same grid with one vector per mode (\"mode 1 (f Hz)\", counted from 1, mass-normalised), and md.export_vtk(\"mode.pvd\", #{ mode: i, frames: 24, scale }) an animation of mode i over one period (frames .vtu files in a folder beside the .pvd; scale the amplitude, by default one that moves the largest translation 5 % of the model's size). Runs write a time series with the option vtk: #{ file: \"run.pvd\", every: s } of m.transient and m.passage.",
            "let m = model();\nlet steel = material(#{ e: 2.0e11, rho: 7850 });\nlet s = section(#{ a: 0.01, iy: 1e-4, iz: 1e-4, j: 2e-4 });\nlet n = [];\nfor i in 0..=4 { n.push(m.node(i * 2.0, 0, 0)); }\nfor i in 0..4 { m.beam(n[i], n[i + 1], steel, s); }\nm.fix(n[0], \"all\");\nm.gravity(9.81);\nm.statics();\nprint(m.export_vtk(\"beam.vtu\"));\nlet md = m.modes(#{ count: 3 });\nmd.export_vtk(\"modes.vtu\");\nmd.export_vtk(\"mode1.pvd\", #{ mode: 0, frames: 12 });",
        ),
    )
    .register_into_engine(api.engine, move |m: &mut ModelRef, file: &str| -> Rr<String> {
        let f = || -> Result<String> {
            let path = output::resolve(&env.out_dir, file)?;
            let mut s = m.write();
            let Session { model, state } = &mut *s;
            state.extend_to(model);
            export_model(model, state, &path)?;
            Ok(path.display().to_string())
        };
        f().rhai()
    });
    let env = api.env.clone();
    api.reg("export_vtk", super::Doc::Overload)
        .register_into_engine(
            api.engine,
            move |md: &mut ModesRef, file: &str| -> Rr<String> {
                let f = || -> Result<String> {
                    let path = output::resolve(&env.out_dir, file)?;
                    export_modes(md.model(), md.state(), md.modes(), &path)?;
                    Ok(path.display().to_string())
                };
                f().rhai()
            },
        );
    let env = api.env.clone();
    api.reg("export_vtk", super::Doc::Overload)
        .register_into_engine(
            api.engine,
            move |md: &mut ModesRef, file: &str, o: Map| -> Rr<String> {
                let f = || -> Result<String> {
                    let path = output::resolve(&env.out_dir, file)?;
                    let o = Opts::new(&o, "export_vtk", &["mode", "frames", "scale"])?;
                    let i = md.mode(o.req("mode")?, "export_vtk")?;
                    let frames = o.int_or("frames", 24)?;
                    let largest = md
                        .modes()
                        .shapes(i)?
                        .iter()
                        .flat_map(|s| s[..3].iter().map(|x| x.abs()))
                        .fold(0.0, f64::max);
                    let default = 0.05 * model_size(md.model()) / largest.max(1e-300);
                    let scale = o.num_or("scale", default)?;
                    export_mode_animation(
                        md.model(),
                        md.state(),
                        md.modes(),
                        i,
                        frames,
                        scale,
                        &path,
                    )?;
                    Ok(path.display().to_string())
                };
                f().rhai()
            },
        );
}
