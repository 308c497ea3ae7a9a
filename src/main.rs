//! The `stayrail` command: a REPL, a script runner and the function reference.

mod repl;

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

/// Nonlinear dynamic analysis of cable-stayed railway bridges under moving trains.
#[derive(Parser)]
#[command(name = "stayrail", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Run a .rhai analysis script.
    Run {
        /// The script file.
        file: PathBuf,
        /// Folder for every file the script writes (plots, CSV, JSON).
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// A script argument, read in the script with `arg("key", default)`; repeat for
        /// more (e.g. --set speed=120 --set cables=oecs).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
    },
    /// Print the reference of every script function and stdlib module function.
    Doc,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Some(Command::Run { file, out, set }) => {
            match stayrail::script::run::run_file(&file, &out, &set) {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) => {
                    eprintln!("{e}");
                    ExitCode::FAILURE
                }
            }
        }
        Some(Command::Doc) => {
            let (_, docs) =
                stayrail::script::create_engine(stayrail::script::ScriptEnv::new("out", None));
            for d in docs.iter() {
                println!(
                    "## {}\n\n{}\n\n```rhai\n{}\n```\n",
                    d.signature, d.doc, d.example
                );
            }
            println!("# Standard library (import \"bridges\" as bridges; ...)\n");
            for d in stayrail::script::stdlib_doc::stdlib_docs() {
                println!("## {}\n\n```text\n{}\n```\n", d.signature, d.doc);
            }
            ExitCode::SUCCESS
        }
        None => repl::run(),
    }
}
