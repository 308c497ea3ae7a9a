//! The `stayrail` command: a REPL, a script runner and the function reference.

mod repl;

use clap::{Parser, Subcommand};
use stayrail::results::table::{merge, Shard};
use stayrail::script::limits::{Limits, MAX_CALL_DEPTH};
use stayrail::script::run::RunOptions;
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
        /// A folder besides the script's and the stdlib that `import` may load modules
        /// from; repeat for more.
        #[arg(long = "allow-import", value_name = "DIR")]
        allow_import: Vec<PathBuf>,
        /// Most script operations the script may run (0 for no limit); the analyses
        /// themselves run in Rust and do not count.
        #[arg(long, value_name = "N", default_value_t = Limits::default().operations)]
        max_operations: u64,
        /// Most nested function calls.
        #[arg(long, value_name = "N", default_value_t = Limits::default().call_depth as u64,
              value_parser = clap::value_parser!(u64).range(1..=MAX_CALL_DEPTH as u64))]
        max_call_depth: u64,
        /// Most characters in one string (0 for no limit).
        #[arg(long, value_name = "N", default_value_t = Limits::default().string_len)]
        max_string: usize,
        /// Most items in one array (0 for no limit).
        #[arg(long, value_name = "N", default_value_t = Limits::default().array_len)]
        max_array: usize,
        /// Most entries in one object map (0 for no limit).
        #[arg(long, value_name = "N", default_value_t = Limits::default().map_len)]
        max_map: usize,
        /// Run the i-th of n shares of every sweep in the script (0 <= i < n), writing
        /// tables that `stayrail merge` joins; `auto` reads a Slurm job array's or a
        /// Kubernetes Indexed Job's index.
        #[arg(long, value_name = "i/n|auto")]
        shard: Option<String>,
        /// Minutes between checkpoints of a long transient or passage (0: none); a run
        /// interrupted by a signal also writes one. Each goes beside the run's record file
        /// as NAME.checkpoint.
        #[arg(long, value_name = "MINUTES", default_value_t = 10.0)]
        checkpoint_every: f64,
        /// Go on from a checkpoint: the script runs again, and the run the checkpoint saved
        /// goes on from it, as it would have without the interruption.
        #[arg(long, value_name = "CKPT")]
        resume: Option<PathBuf>,
    },
    /// Join the sweep tables that `run --shard` wrote in the folders DIR... into the tables
    /// a single run writes.
    Merge {
        /// Folders holding shard files (NAME.shard-i-of-n.csv).
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// Folder for the merged tables.
        #[arg(long, default_value = "out")]
        out: PathBuf,
    },
    /// Print the reference of every script function and stdlib module function.
    Doc,
}

/// SIGINT, SIGTERM or SIGHUP during a script run: the running analysis stops at its next
/// check (its output folder's lock and finished files intact) and the run ends with 130; a
/// second signal ends it at once.
fn on_signal() {
    if stayrail::interrupt::requested() {
        eprintln!("stayrail: a second signal, ending now");
        std::process::exit(130);
    }
    stayrail::interrupt::request();
    eprintln!(
        "stayrail: signal received, stopping at the next check (a second one ends the run at once)"
    );
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Some(Command::Run {
            file,
            out,
            set,
            allow_import,
            max_operations,
            max_call_depth,
            max_string,
            max_array,
            max_map,
            shard,
            checkpoint_every,
            resume,
        }) => {
            if !(checkpoint_every >= 0.0 && checkpoint_every.is_finite()) {
                eprintln!(
                    "--checkpoint-every must be a number of minutes >= 0, got {checkpoint_every}"
                );
                return ExitCode::FAILURE;
            }
            // the command that goes on, for the interrupted run's message
            let mut command = vec!["stayrail".to_string()];
            let mut args = std::env::args().skip(1);
            while let Some(a) = args.next() {
                if a == "--resume" {
                    args.next();
                } else if !a.starts_with("--resume=") {
                    command.push(a);
                }
            }
            let settings = stayrail::analysis::checkpoint::CheckpointSettings {
                every: (checkpoint_every > 0.0)
                    .then(|| std::time::Duration::from_secs_f64(checkpoint_every * 60.0)),
                resume: resume.clone(),
                command: command.join(" "),
            };
            if let Err(e) = stayrail::analysis::checkpoint::configure(settings) {
                eprintln!("{e}");
                return ExitCode::FAILURE;
            }
            let shard = match shard
                .map(|s| Shard::parse(&s, |k| std::env::var(k).ok()))
                .transpose()
            {
                Ok(s) => s,
                Err(e) => {
                    eprintln!("{e}");
                    return ExitCode::FAILURE;
                }
            };
            let opts = RunOptions {
                out_dir: out,
                set,
                limits: Limits {
                    operations: max_operations,
                    call_depth: max_call_depth as usize,
                    string_len: max_string,
                    array_len: max_array,
                    map_len: max_map,
                },
                allow_import,
                shard,
            };
            if let Err(e) = ctrlc::set_handler(on_signal) {
                eprintln!("warning: a signal will end the run without a word: {e}");
            }
            match stayrail::script::run::run_file(&file, &opts) {
                Ok(()) => match stayrail::analysis::checkpoint::unused_resume() {
                    Some(p) => {
                        eprintln!(
                            "checkpoint {}: the script ended without reaching the run it saved; nothing went on from it",
                            p.display()
                        );
                        ExitCode::FAILURE
                    }
                    None => ExitCode::SUCCESS,
                },
                Err(e) => {
                    eprintln!("{e}");
                    if stayrail::interrupt::requested() {
                        // as a shell reports a run ended by SIGINT
                        ExitCode::from(130)
                    } else {
                        ExitCode::FAILURE
                    }
                }
            }
        }
        Some(Command::Merge { dirs, out }) => match merge(&dirs, &out) {
            Ok(files) => {
                for f in files {
                    println!("{}", f.display());
                }
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("{e}");
                ExitCode::FAILURE
            }
        },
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
