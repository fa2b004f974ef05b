//! `camp`: communication-aware motion planning for mobile robots, from the command line.
//!
//! The binary is thin: it parses arguments, calls the libraries (`camp-radio`, `camp-motion`,
//! `camp-coord`, `camp-mission`) and prints. Exit codes: see [`EXIT_CODES`] (also in `--help`
//! and docs/formats.md).

mod bench;
mod channel;
mod coord;
mod demo;
mod flags;
mod hybrid;
mod length;
mod margin;
mod plot;
mod progress;
mod radio;
mod reproduce;
mod stopping;
mod timed;
mod view;

use std::io::Write;
use std::process::ExitCode;

use anyhow::Result;
use clap::{CommandFactory, Parser, Subcommand};

/// What camp's exit status means, for every command.
const EXIT_CODES: &str = "Exit codes:
  0  success
  1  any other failure (a bug in camp, a numerical failure, an error writing to stdout)
  2  bad input or usage: a file, field, flag or value camp cannot use (the message names it)
  3  a proven negative answer: no connected plan exists (camp plan --method exact, or any
     method when the start or goal is not connected), or the plan given is not connected
     (camp verify, camp trajectory)
  4  a budget ran out before an answer (--time-limit, --max-nodes, --max-cells)";

/// Communication-aware motion planning for mobile robots (Lindhé, KTH 2012), in Rust.
#[derive(Debug, Parser)]
#[command(name = "camp", version, propagate_version = true, after_help = EXIT_CODES)]
struct Cli {
    /// No progress bars (they are drawn only when stderr is a terminal anyway).
    #[arg(long, global = true)]
    quiet: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// The radio layer: fading statistics, simulated traces and trace fitting (chapter 2).
    #[command(subcommand)]
    Radio(radio::RadioCommand),
    /// Channel-triggered stopping under a hard tracking bound (chapter 3).
    #[command(subcommand)]
    Stopping(stopping::StoppingCommand),
    /// Time-triggered stopping with a tracking loop (chapter 4).
    #[command(subcommand)]
    Timed(timed::TimedCommand),
    /// State-triggered stopping by hybrid optimal control and relaxed DP (chapter 5).
    #[command(subcommand)]
    Hybrid(hybrid::HybridCommand),
    /// Plan velocities that keep robots on given paths connected by line of sight (chapter 6).
    Plan(coord::PlanArgs),
    /// Check independently that every point of a plan is connected.
    Verify(coord::VerifyArgs),
    /// Time a plan under speed bounds: one trajectory per robot.
    Trajectory(coord::TrajectoryArgs),
    /// Write random scenario files: the corridors of Figs 6.8-6.11, or a field of obstacles.
    #[command(subcommand)]
    Scenario(coord::ScenarioCommand),
    /// Write an animated viewer of a scenario and a plan: one HTML file.
    View(view::ViewArgs),
    /// Whole experiments with timing statistics.
    #[command(subcommand)]
    Bench(bench::BenchCommand),
    /// Every reproduced table and figure of chapters 3-6, beside the thesis' numbers.
    Reproduce(reproduce::ReproduceArgs),
    /// The office patrol of Fig 1.5 through all three layers: the base robot runs each motion
    /// controller in turn on one connected plan; a summary, plots and viewer pages.
    Demo(demo::DemoArgs),
    /// Print a shell completion script, e.g. `camp completions bash > ~/.local/share/bash-completion/completions/camp`.
    Completions {
        /// The shell.
        shell: clap_complete::Shell,
    },
}

/// An error in what the user gave camp: a value, a file, a combination of flags (exit code 2).
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct BadInput(pub String);

/// A planner that ended without a plan: proved infeasible (exit code 3) or out of budget (4);
/// or a plan given that is not connected (3).
#[derive(Debug, thiserror::Error)]
pub enum Unsolved {
    /// No plan exists.
    #[error("{0}")]
    Infeasible(String),
    /// The plan given loses connectivity: proven by the verifier.
    #[error("{0}")]
    Disconnected(String),
    /// A budget ran out first.
    #[error("{0}")]
    GaveUp(String),
}

impl Unsolved {
    /// The same failure, with `more` said on the lines after it.
    pub fn and(self, more: &str) -> Unsolved {
        let more = more.trim_end();
        match self {
            Unsolved::Infeasible(s) => Unsolved::Infeasible(format!("{s}\n{more}")),
            Unsolved::Disconnected(s) => Unsolved::Disconnected(format!("{s}\n{more}")),
            Unsolved::GaveUp(s) => Unsolved::GaveUp(format!("{s}\n{more}")),
        }
    }
}

pub use camp_radio::limits::MAX_DB;

impl BadInput {
    /// Checks that the flag `--name` holds a finite level within +-[`MAX_DB`] dB.
    pub fn check_level(name: &str, value: f64) -> Result<(), BadInput> {
        if value.is_nan() || value.abs() > MAX_DB {
            Err(BadInput(format!(
                "--{name} must be a level within +-{MAX_DB} dB, got {value}"
            )))
        } else {
            Ok(())
        }
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    progress::set_quiet(cli.quiet);
    match dispatch(&cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {error:#}");
            ExitCode::from(exit_code(&error))
        }
    }
}

/// Runs one command: `main`'s, or one of `camp reproduce`'s steps.
fn dispatch(command: &Command) -> Result<()> {
    match command {
        Command::Radio(command) => radio::run(command),
        Command::Stopping(command) => stopping::run(command),
        Command::Timed(command) => timed::run(command),
        Command::Hybrid(command) => hybrid::run(command),
        Command::Plan(args) => coord::plan(args),
        Command::Verify(args) => coord::verify(args),
        Command::Trajectory(args) => coord::trajectory(args),
        Command::Scenario(command) => coord::scenario(command),
        Command::View(args) => view::run(args),
        Command::Bench(command) => bench::run(command),
        Command::Reproduce(args) => reproduce::run(args),
        Command::Demo(args) => demo::run(args),
        Command::Completions { shell } => {
            let mut script = Vec::new();
            clap_complete::generate(*shell, &mut Cli::command(), "camp", &mut script);
            emit(&String::from_utf8_lossy(&script))
        }
    }
}

/// 2 when the error is the user's input (a bad file, value or flag), 3 for a problem proved
/// infeasible, 4 for a planner out of budget, 1 otherwise.
fn exit_code(error: &anyhow::Error) -> u8 {
    match error.downcast_ref::<Unsolved>() {
        Some(Unsolved::Infeasible(_) | Unsolved::Disconnected(_)) => return 3,
        Some(Unsolved::GaveUp(_)) => return 4,
        None => {}
    }
    let bad_input = error.chain().any(|cause| {
        cause.is::<BadInput>()
            || cause.is::<length::LengthError>()
            || cause.is::<camp_radio::RadioError>()
            || cause.is::<camp_radio::trace::TraceError>()
            || cause.is::<camp_motion::MotionError>()
    });
    if bad_input { 2 } else { 1 }
}

thread_local! {
    /// What this thread's command has printed, while [`captured`] runs it.
    static CAPTURED: std::cell::RefCell<Option<String>> = const { std::cell::RefCell::new(None) };
}

/// Runs `f` with what it prints on stdout kept and returned instead, its notes and progress
/// bars left out: a command run in process (`camp reproduce`'s steps), on this thread.
pub fn captured<T>(f: impl FnOnce() -> T) -> (T, String) {
    let outer = CAPTURED.with(|c| c.replace(Some(String::new())));
    let value = f();
    let text = CAPTURED.with(|c| c.replace(outer)).unwrap_or_default();
    (value, text)
}

/// Whether this thread's output is being [`captured`].
pub fn capturing() -> bool {
    CAPTURED.with(|c| c.borrow().is_some())
}

/// Writes `text` to stdout; a closed pipe (`camp ... | head`) ends the output quietly.
pub fn emit(text: &str) -> Result<()> {
    if let Some(()) = CAPTURED.with(|c| c.borrow_mut().as_mut().map(|out| out.push_str(text))) {
        return Ok(());
    }
    match std::io::stdout().lock().write_all(text.as_bytes()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(e.into()),
        _ => Ok(()),
    }
}

/// Writes `text`, a summary or a warning beside the output, to stderr (not while
/// [`captured`]).
pub fn note(text: &str) {
    if !capturing() {
        eprint!("{text}");
    }
}

/// `rows` as CSV, with a header from their field names.
pub fn csv_of(rows: &[impl serde::Serialize]) -> Result<Vec<u8>> {
    let mut csv = csv::Writer::from_writer(Vec::new());
    for row in rows {
        csv.serialize(row)?;
    }
    csv.into_inner()
        .map_err(|e| anyhow::anyhow!("buffering the CSV: {e}"))
}

/// Writes `bytes` to the file `path` (an unwritable path is bad input), or to stdout.
pub fn write_output(path: Option<&std::path::Path>, bytes: &[u8]) -> Result<()> {
    match path {
        Some(path) => std::fs::write(path, bytes)
            .map_err(|e| BadInput(format!("{}: cannot write: {e}", path.display())).into()),
        None => emit(&String::from_utf8_lossy(bytes)),
    }
}

/// The file `path` names, for comparing files: canonical if it exists, else its folder's
/// canonical path joined with its name.
fn identity(path: &std::path::Path) -> std::path::PathBuf {
    if let Ok(p) = path.canonicalize() {
        return p;
    }
    let folder = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(std::path::Path::new("."));
    match (folder.canonicalize(), path.file_name()) {
        (Ok(folder), Some(name)) => folder.join(name),
        _ => path.to_path_buf(),
    }
}

/// Refuses to write over a file the command reads, or to write one file twice, before
/// anything runs. `inputs` are `(what it is, path)`, `outputs` `(flag, path)`; files are
/// compared on disk, so `s.toml`, `./s.toml` and a link to it are one file.
pub fn check_outputs(
    inputs: &[(&str, &std::path::Path)],
    outputs: &[(&str, &std::path::Path)],
) -> Result<(), BadInput> {
    let inputs: Vec<_> = inputs
        .iter()
        .map(|(what, p)| (*what, identity(p)))
        .collect();
    let mut written: Vec<(&str, std::path::PathBuf)> = Vec::new();
    for (flag, path) in outputs {
        let id = identity(path);
        let shown = path.display();
        if let Some((what, _)) = inputs.iter().find(|(_, p)| *p == id) {
            return Err(BadInput(format!(
                "{flag} {shown} is {what}, which this command reads: refusing to overwrite it"
            )));
        }
        if let Some((other, _)) = written.iter().find(|(_, p)| *p == id) {
            return Err(BadInput(format!(
                "{flag} {shown} is also written by {other}: give each output its own file"
            )));
        }
        written.push((flag, id));
    }
    Ok(())
}

/// Prints `value` as pretty JSON on stdout.
pub fn print_json(value: &impl serde::Serialize) -> Result<()> {
    emit(&(serde_json::to_string_pretty(value)? + "\n"))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every subcommand and every flag of the tree, with its path.
    fn walk(command: &clap::Command, path: &str, out: &mut Vec<(String, clap::Command)>) {
        out.push((path.to_string(), command.clone()));
        for sub in command.get_subcommands() {
            walk(sub, &format!("{path} {}", sub.get_name()), out);
        }
    }

    #[test]
    fn every_command_and_flag_has_help() {
        let cli = Cli::command();
        cli.clone().debug_assert();
        let mut all = Vec::new();
        walk(&cli, "camp", &mut all);
        assert!(all.len() > 25, "{} commands", all.len());
        for (path, command) in &all {
            assert!(command.get_about().is_some(), "`{path}` has no help");
            for arg in command.get_arguments() {
                let id = arg.get_id().as_str();
                if matches!(id, "help" | "version") {
                    continue;
                }
                assert!(arg.get_help().is_some(), "`{path}`: --{id} has no help");
            }
        }
    }

    #[test]
    fn outputs_may_not_be_inputs_or_each_other() {
        let dir = tempfile::tempdir().expect("a temporary folder");
        let input = dir.path().join("s.toml");
        std::fs::write(&input, "").expect("writable");
        let same = dir.path().join(".").join("s.toml");
        let fresh = dir.path().join("p.json");
        let e = check_outputs(&[("the scenario", &input)], &[("--output", &same)]);
        assert!(e.expect_err("an input").0.contains("is the scenario"));
        let e = check_outputs(&[], &[("--output", &fresh), ("--plot", &fresh)]);
        assert!(e.expect_err("twice").0.contains("also written by --output"));
        assert!(check_outputs(&[("the scenario", &input)], &[("--output", &fresh)]).is_ok());
    }

    #[test]
    fn completions_cover_every_subcommand() {
        let mut script = Vec::new();
        clap_complete::generate(
            clap_complete::Shell::Bash,
            &mut Cli::command(),
            "camp",
            &mut script,
        );
        let script = String::from_utf8(script).expect("a bash script is text");
        for sub in Cli::command().get_subcommands() {
            assert!(script.contains(sub.get_name()), "{}", sub.get_name());
        }
    }
}
