//! Every value-taking flag of every subcommand, driven with hostile values (NaN, +-inf, 0, -1,
//! 1e308 and integers beyond 64 bits): each run must succeed or refuse with exit 2, never
//! panic, and end within a bounded time.
//!
//! The flags are read off each command's own `-h`, so a flag added later is driven too. Each
//! command starts from a cheap base invocation (its required inputs, small sizes) so that a
//! value camp accepts runs the whole command quickly.

mod common;

use std::path::Path;
use std::process::{Command, Stdio};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use common::{camp, stderr};

const HOSTILE: [&str; 8] = [
    "nan",
    "inf",
    "-inf",
    "0",
    "-1",
    "1e308",
    "18446744073709551616",
    "99999999999999999999",
];

/// A run that takes longer than this is a hang (debug build, shared 2-core machine).
const LIMIT: Duration = Duration::from_secs(120);

/// The cheap base invocation of each leaf command: its required inputs and small sizes.
fn base(path: &str) -> Option<Vec<&'static str>> {
    let args: &[&'static str] = match path {
        "radio fit" => &["trace.csv"],
        "radio margin" => &["radio_walls.toml"],
        "radio field" | "stopping thresholds" | "stopping simulate" | "stopping pdf" => &[],
        "stopping curve" => &["--trials", "20", "--cases", "0,1A"],
        "timed policy" | "timed step" => &[],
        "timed table" => &["--distance", "200"],
        "hybrid solve" => &["--iterations", "30"],
        "hybrid simulate" | "hybrid law" => &["--controller", "c.json"],
        "hybrid compare" => &[
            "--controller",
            "c.json",
            "--duration",
            "5",
            "--settle",
            "1",
            "--horizon",
            "10",
            "--max-switches",
            "1",
        ],
        "hybrid spread" => &["--from", "28", "--to", "30", "--tolerances", "1e-9"],
        "plan" => &["fig6_4.toml"],
        "verify" | "trajectory" => &["fig6_4.toml", "plan.json"],
        "view" => &["fig6_4.toml", "plan.json", "-o", "view.html"],
        "scenario corridors" | "scenario field" => &[],
        "bench plan" => &["--trials", "1"],
        "bench exact" => &["--trials", "1", "--paths", "3", "--obstacles", "2"],
        "bench merge" => &["shard.json"],
        "reproduce" => &["--out", "report"],
        "demo" => &["--controller", "channel", "--out", "demo"],
        "completions" => &["bash"],
        _ => return None,
    };
    Some(args.to_vec())
}

/// The subcommands listed in `help` (its `Commands:` section), without `help` itself.
fn subcommands(help: &str) -> Vec<String> {
    help.lines()
        .skip_while(|l| !l.starts_with("Commands:"))
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .filter_map(|l| l.split_whitespace().next())
        .filter(|name| *name != "help")
        .map(String::from)
        .collect()
}

/// The long names of the flags in `help` that take a value (`--name <VALUE>`).
fn value_flags(help: &str) -> Vec<String> {
    help.lines()
        .map(str::trim_start)
        .filter(|l| l.starts_with('-'))
        .filter_map(|l| {
            // `-o, --output <OUTPUT>` or `--seed <SEED>`
            let (_, l) = l.split_once("--")?;
            let (name, rest) = l.split_once(' ')?;
            rest.starts_with('<').then(|| name.to_string())
        })
        .collect()
}

/// Every leaf command's path, by walking the help pages from the top.
fn leaves(dir: &Path) -> Vec<String> {
    let mut todo = vec![String::new()];
    let mut found = Vec::new();
    while let Some(path) = todo.pop() {
        let mut args: Vec<&str> = path.split_whitespace().collect();
        args.push("-h");
        let help = String::from_utf8_lossy(&camp(&args, dir).stdout).into_owned();
        let subs = subcommands(&help);
        if subs.is_empty() {
            found.push(path);
        } else {
            todo.extend(
                subs.iter()
                    .map(|s| format!("{path} {s}").trim().to_string()),
            );
        }
    }
    found
}

/// Runs `camp args` in `dir`, killing it after [`LIMIT`]: its exit code (`None` if it was
/// killed or died by a signal), its stderr and how long it took.
fn run_bounded(args: &[String], dir: &Path) -> (Option<i32>, String, Duration) {
    let started = Instant::now();
    let mut child = Command::new(env!("CARGO_BIN_EXE_camp"))
        .args(args)
        .current_dir(dir)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("camp runs");
    let mut stderr_pipe = child.stderr.take().expect("piped");
    let reader = std::thread::spawn(move || {
        let mut text = String::new();
        let _ = std::io::Read::read_to_string(&mut stderr_pipe, &mut text);
        text
    });
    let code = loop {
        if let Some(status) = child.try_wait().expect("waiting on camp") {
            break status.code();
        }
        if started.elapsed() > LIMIT {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    (code, reader.join().unwrap_or_default(), started.elapsed())
}

#[test]
fn every_numeric_flag_refuses_or_survives_hostile_values() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    for name in ["fig6_4.toml", "radio_walls.toml"] {
        std::fs::copy(root.join(name), dir.path().join(name)).expect("a scenario");
    }
    for setup in [
        &["plan", "fig6_4.toml", "-o", "plan.json"][..],
        &["radio", "field", "--length", "20", "-o", "trace.csv"],
        &["hybrid", "solve", "--iterations", "30", "-o", "c.json"],
    ] {
        let out = camp(setup, dir.path());
        assert!(out.status.success(), "{setup:?}: {}", stderr(&out));
    }
    let shard = camp(
        &["bench", "plan", "--trials", "1", "--shard", "1/1"],
        dir.path(),
    );
    assert!(shard.status.success(), "a shard: {}", stderr(&shard));
    std::fs::write(dir.path().join("shard.json"), &shard.stdout).expect("a shard file");
    let mut runs = Vec::new();
    for path in leaves(dir.path()) {
        let base = base(&path).unwrap_or_else(|| {
            panic!("`camp {path}` is new: give it a cheap base invocation in base()")
        });
        let mut help_args: Vec<&str> = path.split_whitespace().collect();
        help_args.push("-h");
        let help = String::from_utf8_lossy(&camp(&help_args, dir.path()).stdout).into_owned();
        for flag in value_flags(&help) {
            for value in HOSTILE {
                let mut args: Vec<String> = path.split_whitespace().map(String::from).collect();
                args.extend(base.iter().map(|a| a.to_string()));
                args.push(format!("--{flag}={value}"));
                args.push("--quiet".into());
                runs.push(args);
            }
        }
    }
    assert!(
        runs.len() > 500,
        "only {} runs: is the help parsed?",
        runs.len()
    );
    // Two at a time, the machine's cores.
    let queue = Mutex::new(runs.into_iter());
    let failures = Mutex::new(Vec::new());
    let slowest = Mutex::new((Duration::ZERO, Vec::new()));
    std::thread::scope(|scope| {
        for _ in 0..2 {
            scope.spawn(|| {
                loop {
                    // The queue's lock is released at the end of this statement.
                    let Some(args) = queue.lock().expect("no worker panics").next() else {
                        break;
                    };
                    let (code, text, took) = run_bounded(&args, dir.path());
                    let ok = matches!(code, Some(0 | 2)) && !text.contains("panicked");
                    if !ok {
                        let last = text.lines().last().unwrap_or("").to_string();
                        failures
                            .lock()
                            .expect("no worker panics")
                            .push(format!("camp {} -> {code:?}: {last}", args.join(" ")));
                    }
                    let mut s = slowest.lock().expect("no worker panics");
                    if took > s.0 {
                        *s = (took, args);
                    }
                }
            });
        }
    });
    let failures = failures.into_inner().expect("no worker panicked");
    let (took, args) = slowest.into_inner().expect("no worker panicked");
    eprintln!("slowest: {took:?} for camp {}", args.join(" "));
    assert!(
        failures.is_empty(),
        "{} runs failed:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
