//! The reference of the Rhai standard library (`stdlib/*.rhai`) for `stayrail doc`: each
//! module function with the comment block written above it, which lists its options.

use super::stdlib_dir;

/// One documented stdlib function: `module::name` and its comment text.
#[derive(Debug, Clone, PartialEq)]
pub struct StdlibDoc {
    /// `module::name(args)`, as a script calls it after `import "module" as module;`.
    pub signature: String,
    /// The comment lines above the function, without their `//`.
    pub doc: String,
}

/// The documented functions of every stdlib module, module by module in name order and
/// in file order within a module (functions without a comment above them are left out:
/// they are helpers).
pub fn stdlib_docs() -> Vec<StdlibDoc> {
    let Ok(dir) = std::fs::read_dir(stdlib_dir()) else {
        return Vec::new();
    };
    let mut files: Vec<_> = dir
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "rhai"))
        .collect();
    files.sort();
    let mut out = Vec::new();
    for path in files {
        let (Some(module), Ok(src)) = (
            path.file_stem()
                .and_then(|s| s.to_str())
                .map(str::to_string),
            std::fs::read_to_string(&path),
        ) else {
            continue;
        };
        out.extend(module_docs(&module, &src));
    }
    out
}

/// The documented functions of one module's source.
fn module_docs(module: &str, src: &str) -> Vec<StdlibDoc> {
    let mut out = Vec::new();
    let mut comment: Vec<&str> = Vec::new();
    for line in src.lines() {
        if let Some(c) = line.strip_prefix("//") {
            comment.push(c.strip_prefix(' ').unwrap_or(c));
            continue;
        }
        if let Some(rest) = line.strip_prefix("fn ") {
            if let Some(end) = rest.find(')') {
                if !comment.is_empty() {
                    out.push(StdlibDoc {
                        signature: format!("{module}::{}", &rest[..=end]),
                        doc: comment.join("\n"),
                    });
                }
            }
        }
        comment.clear();
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Requirement: a function's doc is the comment block right above it; a blank line
    /// or code between them detaches the comment, and undocumented helpers are left out.
    #[test]
    fn the_comment_above_a_function_is_its_doc() {
        let src = "// header\n\n// f(o): does f\n//   key  what it is\nfn f(o) {\n}\nfn helper(x) { x }\n// stray\nlet a = 1;\nfn g() {}\n";
        let d = module_docs("m", src);
        assert_eq!(
            d,
            vec![StdlibDoc {
                signature: "m::f(o)".into(),
                doc: "f(o): does f\n  key  what it is".into()
            }]
        );
    }
}
