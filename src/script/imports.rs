//! Where `import` may load modules from: the script's folder, the stdlib, and folders the
//! user allows with `--allow-import DIR`. A path that leads elsewhere (`../x`, an absolute
//! path, a symbolic link out of the folder) is refused, so a script from someone else
//! cannot read modules from anywhere on the machine.

use rhai::module_resolvers::{FileModuleResolver, ModuleResolversCollection};
use rhai::{Engine, EvalAltResult, Module, ModuleResolver, Position, Shared};
use std::path::{Path, PathBuf};

/// A module resolver that searches `bases` in order and loads only files inside them.
pub(crate) struct ConfinedResolver {
    /// The folders searched, in order, each with its canonical form (`None` if missing).
    bases: Vec<(PathBuf, Option<PathBuf>)>,
    /// Rhai's file resolvers for the same folders (they compile and cache the modules).
    inner: ModuleResolversCollection,
}

impl ConfinedResolver {
    /// Search `bases` in this order.
    pub(crate) fn new(bases: Vec<PathBuf>) -> Self {
        let mut inner = ModuleResolversCollection::new();
        for b in &bases {
            inner.push(FileModuleResolver::new_with_path(b));
        }
        let bases = bases
            .into_iter()
            .map(|b| {
                // a script named without a folder has the folder "" (the current one)
                let here = if b.as_os_str().is_empty() {
                    Path::new(".")
                } else {
                    &b
                };
                let real = here.canonicalize().ok();
                (b, real)
            })
            .collect();
        ConfinedResolver { bases, inner }
    }

    /// The file `import "path"` would load (as Rhai's file resolver names it: the
    /// extension forced to `.rhai`), if any.
    fn file_of(&self, path: &str) -> Option<PathBuf> {
        self.bases
            .iter()
            .map(|(b, _)| b.join(Path::new(path)).with_extension("rhai"))
            .find(|f| f.is_file())
    }
}

impl ModuleResolver for ConfinedResolver {
    fn resolve(
        &self,
        engine: &Engine,
        source: Option<&str>,
        path: &str,
        pos: Position,
    ) -> Result<Shared<Module>, Box<EvalAltResult>> {
        if let Some(file) = self.file_of(path) {
            let real = file.canonicalize().unwrap_or_else(|_| file.clone());
            let inside = self
                .bases
                .iter()
                .any(|(_, r)| r.as_ref().is_some_and(|r| real.starts_with(r)));
            if !inside {
                let folders: Vec<String> = self
                    .bases
                    .iter()
                    .map(|(b, r)| r.as_ref().unwrap_or(b).display().to_string())
                    .collect();
                let msg = format!(
                    "import \"{path}\": the module {} is outside the folders modules load \
                     from ({}); allow its folder with --allow-import DIR",
                    real.display(),
                    folders.join(", ")
                );
                return Err(EvalAltResult::ErrorRuntime(msg.into(), pos).into());
            }
        }
        self.inner.resolve(engine, source, path, pos)
    }
}
