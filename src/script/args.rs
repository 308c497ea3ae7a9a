//! Script arguments: `stayrail run FILE --set speed=120 --set cables=oecs`, read in the
//! script with `arg("speed", 80)`, so that one script serves a sweep over its parameters
//! (a job array's task picks its case on the command line) instead of generated copies.

use super::{doc, rhai_err, Api, Rr};
use crate::Error;
use rhai::Dynamic;
use std::collections::{BTreeMap, BTreeSet};
use std::sync::Mutex;

/// The `--set` values of a run, and which of them the script has read.
#[derive(Debug, Default)]
pub struct ScriptArgs {
    values: BTreeMap<String, String>,
    read: Mutex<BTreeSet<String>>,
}

impl ScriptArgs {
    /// Parse `key=value` pairs; a pair without `=`, an empty key or a key given twice is
    /// an error naming it.
    pub fn parse(pairs: &[String]) -> crate::Result<Self> {
        let mut values = BTreeMap::new();
        for p in pairs {
            let Some((k, v)) = p.split_once('=') else {
                return Err(Error::input(format!(
                    "--set {p}: give key=value, e.g. --set speed=120"
                )));
            };
            let k = k.trim();
            if k.is_empty() {
                return Err(Error::input(format!("--set {p}: the key is empty")));
            }
            if values.insert(k.to_string(), v.trim().to_string()).is_some() {
                return Err(Error::input(format!("--set {k}: given twice")));
            }
        }
        Ok(ScriptArgs {
            values,
            read: Mutex::new(BTreeSet::new()),
        })
    }

    /// The keys given but never read by the script (a mistyped `--set`).
    pub fn unread(&self) -> Vec<String> {
        let read = self.read.lock().unwrap_or_else(|e| e.into_inner());
        self.values
            .keys()
            .filter(|k| !read.contains(*k))
            .cloned()
            .collect()
    }

    /// The value of `key` as the type of `default` (integer, float, bool or string), or
    /// `default` when it was not given.
    fn get(&self, key: &str, default: Dynamic) -> crate::Result<Dynamic> {
        self.read
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .insert(key.to_string());
        let Some(v) = self.values.get(key) else {
            return Ok(default);
        };
        let bad = |what: &str| {
            Error::input(format!(
                "arg: --set {key}={v} is not {what} (the script's default for '{key}' is {default})"
            ))
        };
        Ok(if default.is_int() {
            Dynamic::from(v.parse::<i64>().map_err(|_| bad("an integer"))?)
        } else if default.is_float() {
            Dynamic::from(v.parse::<f64>().map_err(|_| bad("a number"))?)
        } else if default.is_bool() {
            Dynamic::from(v.parse::<bool>().map_err(|_| bad("true or false"))?)
        } else {
            Dynamic::from(v.clone())
        })
    }
}

/// Register `arg(name, default)` and `arg(name)`.
pub fn register(api: &mut Api) {
    let args = api.env.args.clone();
    api.reg(
        "arg",
        doc(
            "arg(name, default) -> value; arg(name) -> string",
            "A script argument given on the command line as `stayrail run FILE --set name=value`, read as the type of `default` (integer, float, bool or string); `default` when it was not given. `arg(name)` without a default requires it. A `--set` the script never reads is reported when the run ends.",
            "let speed = arg(\"speed\", 80.0); // 80.0 unless --set speed=...\nif speed != 80.0 { print(`speed ${speed}`); }",
        ),
    )
    .register_into_engine(api.engine, move |name: &str, default: Dynamic| -> Rr<Dynamic> {
        args.get(name, default).map_err(rhai_err)
    });
    let args = api.env.args.clone();
    api.reg("arg", super::Doc::Overload).register_into_engine(
        api.engine,
        move |name: &str| -> Rr<Dynamic> {
            if !args.values.contains_key(name) {
                return Err(rhai_err(Error::input(format!(
                    "arg: the script needs --set {name}=VALUE"
                ))));
            }
            args.get(name, Dynamic::from(String::new()))
                .map_err(rhai_err)
        },
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Requirement: values take the default's type, bad pairs and values are refused by
    /// name, and unread keys are reported.
    #[test]
    fn arguments_take_the_defaults_type() {
        let a = ScriptArgs::parse(&[
            "speed=120".into(),
            "cables = oecs".into(),
            "n=4".into(),
            "sped=1".into(),
        ])
        .unwrap();
        assert_eq!(
            a.get("speed", Dynamic::from(80.0)).unwrap().as_float(),
            Ok(120.0)
        );
        assert_eq!(a.get("n", Dynamic::from(1_i64)).unwrap().as_int(), Ok(4));
        assert_eq!(
            a.get("cables", Dynamic::from("mecs".to_string()))
                .unwrap()
                .into_string()
                .unwrap(),
            "oecs"
        );
        assert_eq!(a.get("seed", Dynamic::from(7_i64)).unwrap().as_int(), Ok(7));
        assert_eq!(
            a.get("n", Dynamic::from(false)).unwrap_err().to_string(),
            "arg: --set n=4 is not true or false (the script's default for 'n' is false)"
        );
        assert_eq!(a.unread(), vec!["sped".to_string()]);
        assert_eq!(
            ScriptArgs::parse(&["speed".into()])
                .unwrap_err()
                .to_string(),
            "--set speed: give key=value, e.g. --set speed=120"
        );
        assert_eq!(
            ScriptArgs::parse(&["a=1".into(), "a=2".into()])
                .unwrap_err()
                .to_string(),
            "--set a: given twice"
        );
    }
}
