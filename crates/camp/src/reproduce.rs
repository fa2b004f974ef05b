//! `camp reproduce`: every table and figure of chapters 3-6, with the thesis' numbers beside
//! camp's.
//!
//! The report is built the way a reader would rebuild it: by running camp's own commands (in
//! this process, one per core at a time, each exactly as `camp` would run it) and reading their
//! `--json` output, the contract of docs/formats.md. Every number in the report names the command that produced it, so
//! each can be rerun and checked alone.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Mutex, PoisonError};
use std::time::Instant;

use anyhow::{Context, Result, anyhow};
use clap::{Args, Parser};
use indicatif::ProgressBar;
use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::{BadInput, emit};

/// Run every reproduced table and figure of chapters 3-6 and write the report.
#[derive(Debug, Args)]
pub struct ReproduceArgs {
    /// The folder for `REPRODUCTION.md`, `index.html`, `figures/` and `data/` (created if
    /// missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Smaller Monte Carlo runs, benchmarks and chapter 5 horizons: about half the full run's
    /// time.
    #[arg(long)]
    pub quick: bool,
    /// Commands run at once [default: the number of cores].
    #[arg(long, value_name = "N", value_parser = crate::flags::count(1..=256))]
    pub jobs: Option<usize>,
}

/// One command of the reproduction.
struct Step {
    /// Its name, and the file name of its JSON output.
    id: String,
    /// What it reproduces.
    what: String,
    /// The arguments to `camp`.
    args: Vec<String>,
    /// Steps whose files it reads.
    after: Vec<String>,
}

/// The commands, as `assets/reproduction.toml` lists them (its head says how).
const STEPS: &str = include_str!("../assets/reproduction.toml");

/// A command as the file lists it.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct StepSpec {
    id: String,
    what: String,
    command: String,
    #[serde(default)]
    after: Vec<String>,
}

/// The file of commands.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct StepFile {
    step: Vec<StepSpec>,
}

/// What a step produced.
struct Done {
    json: Option<Value>,
    seconds: f64,
    error: Option<String>,
}

/// The scenarios shipped with camp, found beside the binary's sources or in the working folder.
fn scenario(name: &str) -> Result<String> {
    let candidates = [
        Path::new("scenarios").join(name),
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../scenarios")
            .join(name),
    ];
    candidates
        .iter()
        .find(|p| p.is_file())
        .map(|p| p.display().to_string())
        .ok_or_else(|| {
            BadInput(format!(
                "scenarios/{name} not found: run camp reproduce from the camp repository"
            ))
            .into()
        })
}

/// The commands, in the order the report lists them, their placeholders filled in for the
/// output folder `out` and the run's size.
fn steps(out: &Path, quick: bool) -> Result<Vec<Step>> {
    let file: StepFile =
        toml::from_str(STEPS).context("assets/reproduction.toml (a bug in camp)")?;
    let sizes: [(&str, &str); 4] = if quick {
        [
            ("trials", "40"),
            ("bench_trials", "20"),
            ("iterations", "60"),
            ("horizon", "30"),
        ]
    } else {
        [
            ("trials", "200"),
            ("bench_trials", "100"),
            ("iterations", "100"),
            ("horizon", "50"),
        ]
    };
    let in_out = |name: &str| out.join(name).display().to_string();
    let expand = |token: &str| -> Result<Vec<String>> {
        let Some(inner) = token.strip_prefix('{').and_then(|t| t.strip_suffix('}')) else {
            return Ok(vec![token.to_string()]);
        };
        Ok(match inner.split_once(':') {
            Some(("plot" | "path-plot" | "plot-cspace", name)) => {
                let flag = format!("--{}", &inner[..inner.len() - name.len() - 1]);
                ["svg", "png"]
                    .iter()
                    .flat_map(|ext| [flag.clone(), in_out(&format!("figures/{name}.{ext}"))])
                    .collect()
            }
            Some(("data", name)) => vec![in_out(&format!("data/{name}"))],
            Some(("out", name)) => vec![in_out(name)],
            Some(("scenario", name)) => vec![scenario(name)?],
            _ => match sizes.iter().find(|(k, _)| *k == inner) {
                Some((_, v)) => vec![v.to_string()],
                None => return Err(anyhow!("assets/reproduction.toml: no placeholder {token}")),
            },
        })
    };
    let mut steps = Vec::new();
    for spec in file.step {
        let mut args = Vec::new();
        for token in spec.command.split_whitespace() {
            args.extend(expand(token)?);
        }
        steps.push(Step {
            id: spec.id,
            what: spec.what,
            args,
            after: spec.after,
        });
    }
    for step in &steps {
        for dep in &step.after {
            assert!(
                steps.iter().any(|s| s.id == *dep),
                "step {} waits for {dep}, which is not a step",
                step.id
            );
        }
    }
    Ok(steps)
}

/// On SIGINT or SIGTERM, exits as interrupted (130) at once: every step runs in this process,
/// so none goes on writing into the report.
fn exit_on_interrupt() -> Result<()> {
    ctrlc::set_handler(|| std::process::exit(130)).context("installing the interrupt handler")
}

/// Runs one step's command in this process, as `camp` would run it, keeping what it prints;
/// a step that passes `--json` must print JSON.
fn run_step(step: &Step) -> Done {
    let clock = Instant::now();
    let (outcome, stdout) = crate::captured(|| {
        let args = std::iter::once("camp").chain(step.args.iter().map(String::as_str));
        let cli = crate::Cli::try_parse_from(args)?;
        crate::dispatch(&cli.command)
    });
    let seconds = clock.elapsed().as_secs_f64();
    let error = match outcome {
        Err(e) => Some(format!("{e:#}")),
        Ok(()) => None,
    };
    let json = serde_json::from_str(&stdout).ok();
    let error = error.or_else(|| {
        (json.is_none() && step.args.iter().any(|a| a == "--json"))
            .then(|| "printed no JSON".to_string())
    });
    Done {
        json: if error.is_none() { json } else { None },
        seconds,
        error,
    }
}

/// Runs the steps on `jobs` threads of their own, in waves: each wave every step whose inputs
/// are done; a step whose input failed is skipped, so no step reads a stale file.
fn run_steps(steps: &[Step], jobs: usize, bar: &ProgressBar) -> Vec<Done> {
    let index = |id: &str| steps.iter().position(|s| s.id == id);
    let mut done: Vec<Option<Done>> = (0..steps.len()).map(|_| None).collect();
    while done.iter().any(Option::is_none) {
        let ready: Vec<usize> = (0..steps.len())
            .filter(|&k| {
                done[k].is_none()
                    && steps[k]
                        .after
                        .iter()
                        .all(|a| index(a).is_some_and(|i| done[i].is_some()))
            })
            .collect();
        assert!(
            !ready.is_empty(),
            "the steps wait for each other in a circle"
        );
        let failed = |k: usize| {
            steps[k].after.iter().find(|a| {
                index(a).is_some_and(|i| done[i].as_ref().is_some_and(|d| d.error.is_some()))
            })
        };
        let run = |k: usize| {
            bar.set_message(steps[k].id.clone());
            let d = match failed(k) {
                Some(dep) => Done {
                    json: None,
                    seconds: 0.0,
                    error: Some(format!("skipped: `{dep}` failed")),
                },
                None => run_step(&steps[k]),
            };
            bar.inc(1);
            d
        };
        // Threads of their own, not a rayon pool's: a step that waits on rayon work must not
        // run another step meanwhile on its thread, or that step's time would count as its.
        let next = AtomicUsize::new(0);
        let wave: Mutex<Vec<(usize, Done)>> = Mutex::new(Vec::new());
        std::thread::scope(|scope| {
            for _ in 0..jobs.min(ready.len()) {
                scope.spawn(|| {
                    while let Some(&k) = ready.get(next.fetch_add(1, Ordering::Relaxed)) {
                        let d = run(k);
                        wave.lock()
                            .unwrap_or_else(PoisonError::into_inner)
                            .push((k, d));
                    }
                });
            }
        });
        for (k, d) in wave.into_inner().unwrap_or_else(PoisonError::into_inner) {
            done[k] = Some(d);
        }
    }
    done.into_iter().flatten().collect()
}

/// One reported number: the thesis' value, camp's, and why they differ.
#[derive(Debug, Serialize)]
struct Row {
    chapter: u8,
    what: String,
    thesis: String,
    camp: String,
    difference: String,
    why: String,
    step: &'static str,
}

/// The JSON outputs by step.
struct Results<'a> {
    steps: &'a [Step],
    done: &'a [Done],
}

impl Results<'_> {
    fn json(&self, id: &str) -> Option<&Value> {
        let k = self.steps.iter().position(|s| s.id == id)?;
        self.done[k].json.as_ref()
    }

    /// The number at `pointer` (a JSON pointer) in step `id`'s output.
    fn num(&self, id: &str, pointer: &str) -> Option<f64> {
        self.json(id)?.pointer(pointer)?.as_f64()
    }

    /// The curve row of `case` at the bound `over_lambda`.
    fn curve(&self, id: &str, case: &str, over_lambda: f64) -> Option<&Value> {
        self.json(id)?["rows"].as_array()?.iter().find(|r| {
            r["case"] == case
                && r["delta_max_over_lambda"]
                    .as_f64()
                    .is_some_and(|d| (d - over_lambda).abs() < 1e-9)
        })
    }
}

const BOUNDS: [f64; 7] = [0.25, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0];

fn fmt(v: Option<f64>, digits: usize) -> String {
    v.map_or_else(|| "failed".to_string(), |v| format!("{v:.digits$}"))
}

fn list(values: &[Option<f64>], digits: usize) -> String {
    values
        .iter()
        .map(|v| fmt(*v, digits))
        .collect::<Vec<_>>()
        .join(" / ")
}

/// `camp - thesis` for each pair, or "none" when all agree at the shown precision.
fn differences(camp: &[Option<f64>], thesis: &[f64], digits: usize, unit: &str) -> String {
    let d: Vec<Option<f64>> = camp
        .iter()
        .zip(thesis)
        .map(|(c, t)| c.map(|c| c - t))
        .collect();
    let scale = 10f64.powi(digits as i32);
    if d.iter()
        .all(|x| x.is_some_and(|x| (x * scale).round() == 0.0))
    {
        return "none".to_string();
    }
    let shown: Vec<String> = d
        .iter()
        .map(|x| {
            x.map_or("?".into(), |x| {
                format!("{:+.digits$}", (x * scale).round() / scale + 0.0)
            })
        })
        .collect();
    format!("{}{unit}", shown.join(" / "))
}

fn ratio_text(camp: Option<f64>, thesis: f64) -> String {
    camp.map_or("?".into(), |c| format!("{:.0} times faster", thesis / c))
}

/// Every thesis number beside camp's.
/// The rows of the report, chapter by chapter.
fn rows(r: &Results) -> Vec<Row> {
    let mut rows = Rows {
        chapter: 0,
        rows: Vec::new(),
    };
    chapter3_horizons(r, &mut rows);
    chapter3_gains(r, &mut rows);
    chapter3_dense(r, &mut rows);
    chapter4_table(r, &mut rows);
    chapter4_stability(r, &mut rows);
    chapter4_policies(r, &mut rows);
    chapter5(r, &mut rows);
    chapter6_rrt(r, &mut rows);
    chapter6_exact(r, &mut rows);
    rows.rows
}

/// The rows so far, and the chapter the next ones belong to.
struct Rows {
    chapter: u8,
    rows: Vec<Row>,
}

impl Rows {
    /// Adds a row of the current chapter, from step `step`.
    fn push(
        &mut self,
        what: &str,
        thesis: String,
        camp: String,
        difference: String,
        why: &str,
        step: &'static str,
    ) {
        self.rows.push(Row {
            chapter: self.chapter,
            what: what.to_string(),
            thesis,
            camp,
            difference,
            why: why.to_string(),
            step,
        });
    }
}

/// Table 3.2's horizons and Fig 3.3-3.5's thresholds.
fn chapter3_horizons(r: &Results, rows: &mut Rows) {
    rows.chapter = 3;
    for (case, thesis, label) in [
        ("1A", [1.0, 2.0, 5.0, 7.0, 10.0, 15.0, 20.0], "independent"),
        (
            "1B",
            [7.0, 15.0, 30.0, 45.0, 60.0, 90.0, 120.0],
            "correlated",
        ),
    ] {
        let camp: Vec<Option<f64>> = BOUNDS
            .iter()
            .map(|&b| {
                r.curve("capacity", case, b)
                    .and_then(|row| row["n_max"].as_f64())
            })
            .collect();
        rows.push(
            &format!("Table 3.2: N_max, {label} samples, Delta_max = lambda/4 ... 4 lambda"),
            list(&thesis.map(Some), 0),
            list(&camp, 0),
            differences(&camp, &thesis, 0, ""),
            "N_max is a floor of the bound over the sample spacing; camp takes a quotient within \
             1e-9 of an integer as that integer, as the thesis' table does.",
            "capacity",
        );
    }
    let t1b = r.num("thresholds_1b", "/thresholds_db/0");
    rows.push(
        "Fig 3.4: first threshold of case 1B, rho = 0.87 between neighbours",
        "-1.7 dB".into(),
        format!("{} dB", fmt(t1b, 2)),
        t1b.map_or("?".into(), |t| format!("{:+.2} dB", t + 1.7)),
        "camp reads rho in (2.8) as the power correlation, as the bivariate Nakagami density \
         takes it; the thesis' value is matched (-1.66 dB) only if 0.87 is an amplitude \
         correlation (see docs/stopping.md).",
        "thresholds_1b",
    );
}

/// Figs 3.10 and 3.11: what stopping gains at 4 lambda.
fn chapter3_gains(r: &Results, rows: &mut Rows) {
    rows.chapter = 3;
    let gain = |id: &str, case: &str| {
        let at = r.curve(id, case, 4.0)?["analytic"].as_f64()?;
        let nominal = r.curve(id, "0", 4.0)?["analytic"].as_f64()?;
        Some(at / nominal)
    };
    let g = gain("capacity", "1A");
    // How far the simulation of case 1A is from its analysis, at worst over the bounds.
    let sim_gap = BOUNDS
        .iter()
        .map(|&b| {
            let row = r.curve("capacity", "1A", b)?;
            Some((row["simulated"].as_f64()? / row["analytic"].as_f64()? - 1.0).abs() * 100.0)
        })
        .try_fold(0.0_f64, |m, d| Some(m.max(d?)));
    rows.push(
        "Fig 3.10: capacity gain at Delta_max = 4 lambda, only the distribution known (1A)",
        "about x2 (\"roughly doubles\")".into(),
        format!("x{}", fmt(g, 3)),
        g.map_or("?".into(), |g| format!("{:+.1} %", (g / 2.0 - 1.0) * 100.0)),
        &format!(
            "The thesis reads the factor off its figure; camp's analysis is exact for \
             independent samples, and its simulation is within {} % of it at every bound.",
            fmt(sim_gap, 2)
        ),
        "capacity",
    );
    let nominal2 = r
        .curve("throughput", "0", 4.0)
        .and_then(|row| row["analytic"].as_f64());
    let nominal1 = r
        .curve("throughput_stated_ber", "0", 4.0)
        .and_then(|row| row["analytic"].as_f64());
    rows.push(
        "Fig 3.11: nominal throughput at Omega = 3 dB, R0 = 1 (packets/s)",
        "0.11".into(),
        format!(
            "{} with Pb = Q(sqrt(2 gamma)); {} with Pb = Q(sqrt(gamma)) as the text states",
            fmt(nominal2, 4),
            fmt(nominal1, 4)
        ),
        nominal2.map_or("?".into(), |n| format!("{:+.4} (kappa = 2)", n - 0.11)),
        "The thesis' throughput numbers follow a BER 3 dB better than the formula it states \
         (docs/stopping.md); with kappa = 2 they agree to the thesis' two digits.",
        "throughput",
    );
    let g = gain("throughput", "1A");
    rows.push(
        "Fig 3.11: throughput gain at 4 lambda, case 1A (kappa = 2)",
        "x5 or more".into(),
        format!("x{}", fmt(g, 2)),
        g.map_or("?".into(), |g| {
            if g >= 5.0 {
                "none: at least x5".into()
            } else {
                format!("{g:.2} < 5")
            }
        }),
        "The claim is a lower bound, and camp's exact analysis of case 1A meets it.",
        "throughput",
    );
}

/// Fig 3.11: dense partial information against sparse full information.
fn chapter3_dense(r: &Results, rows: &mut Rows) {
    rows.chapter = 3;
    let (b, a) = (
        r.curve("throughput", "1B", 4.0)
            .and_then(|row| row["analytic"].as_f64()),
        r.curve("throughput", "2A", 4.0)
            .and_then(|row| row["analytic"].as_f64()),
    );
    rows.push(
        "Fig 3.11: dense partial information (1B) beats sparse full information (2A), at 4 lambda",
        "1B above 2A".into(),
        format!("1B {} vs 2A {} (analysis)", fmt(b, 3), fmt(a, 3)),
        match (b, a) {
            (Some(b), Some(a)) if b > a => "none: 1B above 2A".into(),
            (Some(_), Some(_)) => "1B not above 2A".into(),
            _ => "?".into(),
        },
        "In simulation over the physical field the two are level at 4 lambda (docs/stopping.md): \
         the thesis' 1B analysis overestimates by a few per cent.",
        "throughput",
    );
}

/// Table 4.1: the open- and closed-loop rows.
fn chapter4_table(r: &Results, rows: &mut Rows) {
    rows.chapter = 4;
    let omegas = ["0", "3", "6", "10"];
    let open: Vec<Option<f64>> = omegas
        .iter()
        .map(|o| r.num("table_4_1", &format!("/open_loop_improvement_percent/{o}")))
        .collect();
    rows.push(
        "Table 4.1: open-loop improvement at Omega = 0 / 3 / 6 / 10 dB (%)",
        "150 / 100 / 40 / 13".into(),
        list(&open, 0),
        differences(&open, &[150.0, 100.0, 40.0, 13.0], 0, " points"),
        "camp evaluates (4.2) exactly for the threshold policy with Pb = Q(sqrt(4 gamma)), \
         the BER that matches the thesis' row (docs/timed.md); the point left at 6 dB (39.5 \
         against 40) is not traced, as the thesis does not say how it computed the row.",
        "table_4_1",
    );
    let row_of = |a: f64| {
        r.json("table_4_1")?["rows"]
            .as_array()?
            .iter()
            .find(|row| row["a"].as_f64().is_some_and(|x| (x - a).abs() < 1e-9))
    };
    let rms = |a: f64| row_of(a).and_then(|row| row["rms_position_error_m"].as_f64());
    let closed: Vec<Option<f64>> = omegas
        .iter()
        .map(|o| row_of(0.9).and_then(|row| row["improvement_percent"][o].as_f64()))
        .collect();
    rows.push(
        "Table 4.1, a = 0.9: RMS position error (m)",
        "1.5".into(),
        fmt(rms(0.9), 2),
        rms(0.9).map_or("?".into(), |v| format!("{:+.2} m", v - 1.5)),
        "5 km runs over independent Rayleigh samples; the thesis does not give its run length \
         or seed, and its value is rounded to two digits.",
        "table_4_1",
    );
    rows.push(
        "Table 4.1, a = 0.9: improvement at 0 / 3 / 6 / 10 dB (%)",
        "133 / 83 / 39 / 13".into(),
        list(&closed, 0),
        differences(&closed, &[133.0, 83.0, 39.0, 13.0], 0, " points"),
        "camp's closed-loop gains are lower at 0 dB by 7-15 points, more as the loop gets \
         faster (docs/timed.md): there the throughput rests on rare good samples, and the \
         thesis does not give its estimator's start-up or its run length.",
        "table_4_1",
    );
    rows.push(
        "Table 4.1, a = 0.5: RMS position error (m)",
        "0.83".into(),
        fmt(rms(0.5), 2),
        rms(0.5).map_or("?".into(), |v| format!("{:+.2} m", v - 0.83)),
        "As for a = 0.9: a different random channel; the fast loop's error is dominated by the \
         stops themselves.",
        "table_4_1",
    );
}

/// Section 4.3: the stability bound and the circle criterion.
fn chapter4_stability(r: &Results, rows: &mut Rows) {
    rows.chapter = 4;
    let bar_db = r.num("table_4_1", "/omega_bar_db");
    rows.push(
        "Omega_bar, the SNR bound of the stability analysis (dB)",
        "12".into(),
        fmt(bar_db, 2),
        bar_db.map_or("?".into(), |v| format!("{:+.2} dB", v - 12.0)),
        "camp computes Omega_bar from the slope bound k_max of the loop's nonlinearity for \
         Table 4.1's parameters (docs/timed.md); the thesis gives 12 dB without its \
         computation, so the 0.5 dB gap is not traced. The stability conclusion is the same.",
        "table_4_1",
    );
    let stable = r.json("table_4_1").and_then(|t| {
        let rows = t["rows"].as_array()?;
        Some(
            rows.iter()
                .filter(|row| row["a"].as_f64().is_some_and(|a| a >= 0.5))
                .all(|row| row["circle_criterion_holds"] == true),
        )
    });
    rows.push(
        "Circle criterion: stability guaranteed for a >= 0.5",
        "holds for a >= 0.5".into(),
        match stable {
            Some(true) => "holds at every a of the table (0.5 to 0.99)".into(),
            Some(false) => "fails for some a >= 0.5".into(),
            None => "failed".into(),
        },
        if stable == Some(true) {
            "none".into()
        } else {
            "see camp".into()
        },
        "camp's frequency sweep finds the criterion holding down to a = 0.3 (docs/timed.md), \
         which contains the thesis' statement.",
        "table_4_1",
    );
}

/// Figs 4.2 and 4.3: the stop-length policies.
fn chapter4_policies(r: &Results, rows: &mut Rows) {
    rows.chapter = 4;
    let policy_at = |omega: f64, key: &str| {
        r.json("policies")?["rows"]
            .as_array()?
            .iter()
            .find(|row| row["omega_db"].as_f64() == Some(omega))?[key]
            .as_f64()
    };
    let gain_pc =
        |key: &str| Some((policy_at(0.0, key)? / policy_at(0.0, "driving")? - 1.0) * 100.0);
    rows.push(
        "Fig 4.3: optimal against threshold stop-length policy, Omega = 0 dB (gain over driving, %)",
        "\"differ very little\"".into(),
        format!(
            "optimal +{} %, threshold +{} %",
            fmt(gain_pc("optimal"), 0),
            fmt(gain_pc("threshold"), 0)
        ),
        {
            // How far apart the two policies' throughputs are from 8 dB up.
            let apart = r.json("policies").and_then(|p| {
                p["rows"]
                    .as_array()?
                    .iter()
                    .filter(|row| row["omega_db"].as_f64().is_some_and(|o| o >= 8.0))
                    .map(|row| {
                        Some((row["optimal"].as_f64()? / row["threshold"].as_f64()? - 1.0) * 100.0)
                    })
                    .try_fold(0.0_f64, |m, d| Some(m.max(d?)))
            });
            match (gain_pc("optimal"), gain_pc("threshold"), apart) {
                (Some(o), Some(t), Some(a)) => format!(
                    "{:+.0} points at 0 dB; at most {a:.1} % apart from 8 dB up",
                    o - t
                ),
                _ => "?".into(),
            }
        },
        "camp solves the quantized QCQP globally (a cone program, checked against its KKT \
         solution); the global optimum stands very long at rare good samples, which the \
         thesis' local solutions presumably missed.",
        "policies",
    );
}

/// Chapter 5: relaxed dynamic programming and its limit cycle.
fn chapter5(r: &Results, rows: &mut Rows) {
    rows.chapter = 5;
    let stopped = r.num("relaxed_dp", "/stopped_growing_at");
    let kept = r.num("relaxed_dp", "/candidates");
    rows.push(
        "Fig 5.2: iteration after which N_k stops growing (alpha = 2, eta = 0.9)",
        "about 50".into(),
        format!("{} ({} matrices kept)", fmt(stopped, 0), fmt(kept, 0)),
        stopped.map_or("?".into(), |s| format!("{:+.0} iterations", s - 50.0)),
        "Both read the plateau off the count: camp's N_k first reaches 90 % of its maximum \
         near k = 48 and then wanders, as the thesis describes; the wandering is not the \
         pruning tolerance's (1e-6 to 1e-12 keep the same sets, docs/hybrid.md).",
        "relaxed_dp",
    );
    let fraction = r.num("limit_cycle", "/stop_fraction");
    let thesis_period = r.num("limit_cycle_thesis", "/period_s");
    rows.push(
        "Fig 5.5: period of the limit cycle under the thesis' literal law (s)",
        "5.6".into(),
        fmt(thesis_period, 1),
        thesis_period.map_or("?".into(), |p| format!("{:+.1} s", p - 5.6)),
        "The law as printed: P*'s first mode, and (5.4) with P* for P[n+1] and the full R. \
         P* is about alpha_lo times the cost-to-go, so this weighs u twice as hard as (5.1) \
         does: a lazier, longer and costlier cycle, most plausibly the thesis' own. Its \
         period varies with the iteration of the table (docs/hybrid.md).",
        "limit_cycle_thesis",
    );
    let law = |name: &str| {
        r.json("laws")?
            .as_array()?
            .iter()
            .find(|row| row["law"].as_str().is_some_and(|l| l.starts_with(name)))
    };
    let summary = |row: Option<&Value>| {
        row.map_or("?".into(), |row| {
            format!(
                "{} s, J = {}",
                fmt(row["period_s"].as_f64(), 1),
                fmt(row["discounted_cost"].as_f64(), 2)
            )
        })
    };
    rows.push(
        "Fig 5.5: period and cost (5.1) from rest of camp's default law, beside a near-optimal \
         reference",
        "5.6 s (no cost reported)".into(),
        format!(
            "lookahead {}; reference {}",
            summary(law("lookahead")),
            summary(law("reference"))
        ),
        law("lookahead")
            .and_then(|row| row["cost_gap_percent"].as_f64())
            .map_or("?".into(), |g| format!("{g:+.1} % above the reference")),
        "The reference enumerates every switching sequence of the horizon with up to 3 \
         switches under the exactly modelled buffer, and applies the first step of the best \
         (receding horizon): near-optimal, since longer horizons and more switches lower its \
         cost by under 0.1 %. camp's default reads the table by one step of value iteration \
         and is within a few per cent of it; the thesis' law is further off (docs/hybrid.md).",
        "laws",
    );
    rows.push(
        "Fig 5.5: fraction of the time standing",
        "50 %".into(),
        fraction.map_or("failed".into(), |f| format!("{:.1} %", f * 100.0)),
        fraction.map_or("?".into(), |f| format!("{:+.1} points", f * 100.0 - 50.0)),
        "Balance of the buffer forces it: R_in - U_hat = -1 and R_in - U_bar = 1 mean equal \
         times in each mode over a cycle.",
        "limit_cycle",
    );
}

/// Figs 6.7-6.11: the RRT's times and success rates.
fn chapter6_rrt(r: &Results, rows: &mut Rows) {
    rows.chapter = 6;
    let secs = |id: &str| r.num(id, "/stats/seconds");
    rows.push(
        "Fig 6.7: seven robots, 19 obstacles (RRT, seconds)",
        "144 (2 min 24 s)".into(),
        format!("{} s", fmt(secs("fig6_7"), 3)),
        ratio_text(secs("fig6_7"), 144.0),
        "Matlab on a 2.2 GHz Core 2 Duo in 2012 against compiled Rust with an exact outage \
         detector; camp's scenario is modelled on the figure, not the thesis' own data.",
        "fig6_7",
    );
    for (id, label, rate, mean, why) in [
        (
            "small",
            "Fig 6.8: random scenarios, small triangles",
            100.0,
            6.3,
            "Same experiment (5 paths, 2 triangles of base 20 % per corridor), camp's own random \
             scenarios; the time ratio is language and hardware.",
        ),
        (
            "large",
            "Fig 6.9: random scenarios, large triangles (within 50 000 nodes)",
            89.0,
            78.0,
            "Same experiment with base 50 %; the success rate depends on the random scenarios \
             and on how close to the path ends triangles may lie, which the thesis does not give.",
        ),
        (
            "same_small",
            "Fig 6.10: one scenario, many RRT runs, small triangles",
            97.0,
            f64::NAN,
            "The thesis aborted 3 of 100 trials; its scenario is not given, so camp runs its own.",
        ),
        (
            "same_large",
            "Fig 6.11: one scenario, many RRT runs, large triangles",
            98.0,
            f64::NAN,
            "The thesis aborted 2 of 100 trials; its scenario is not given, so camp runs its own.",
        ),
    ] {
        let solved = r.num(id, "/summaries/0/success_rate").map(|s| s * 100.0);
        let camp_mean = r.num(id, "/summaries/0/mean_seconds");
        let trials = r.num(id, "/summaries/0/trials");
        rows.push(
            &format!("{label}: solved (%)"),
            format!("{rate:.0}"),
            format!("{} of {} trials", fmt(solved, 0), fmt(trials, 0)),
            solved.map_or("?".into(), |s| format!("{:+.0} points", s - rate)),
            why,
            id,
        );
        if mean.is_finite() {
            rows.push(
                &format!("{label}: mean solution time (s)"),
                format!("{mean}"),
                fmt(camp_mean, 4),
                ratio_text(camp_mean, mean),
                "Matlab on 2012 hardware against compiled Rust; camp's detector answers a \
                 query in microseconds.",
                id,
            );
        }
    }
}

/// Figs 6.14 and 6.15: the exact planner.
fn chapter6_exact(r: &Results, rows: &mut Rows) {
    rows.chapter = 6;
    let secs = |id: &str| r.num(id, "/stats/seconds");
    rows.push(
        "Fig 6.14: four robots, three obstacles (exact, seconds)",
        "2.9".into(),
        format!("{} s", fmt(secs("fig6_14"), 4)),
        ratio_text(secs("fig6_14"), 2.9),
        "Matlab on a 2.7 GHz i7 against Rust; camp's scenario is modelled on the figure.",
        "fig6_14",
    );
    rows.push(
        "Fig 6.15: six paths, ten obstacles (exact, seconds)",
        "566 (9 min 26 s)".into(),
        format!("{} s", fmt(secs("fig6_15"), 2)),
        ratio_text(secs("fig6_15"), 566.0),
        "Language and hardware, and camp prunes candidate cells by necessary conditions before \
         each linear program (docs/coord.md).",
        "fig6_15",
    );
    let nearest = r.num("fig6_15", "/stats/nearest_cells");
    rows.push(
        "Fig 6.15: T0 cells in the graph",
        "381".into(),
        fmt(nearest, 0),
        nearest.map_or("?".into(), |n| format!("{:+.0}", n - 381.0)),
        "A different random scenario of the same size: the count depends on where the ten \
         triangles lie, and A* stops once it reaches the goal.",
        "fig6_15",
    );
    let on_path = r.num("fig6_15", "/stats/cells_on_path");
    rows.push(
        "Fig 6.15: cells on the solution path",
        "21".into(),
        fmt(on_path, 0),
        on_path.map_or("?".into(), |n| format!("{:+.0}", n - 21.0)),
        "A different scenario; camp's A* minimises the number of cells passed.",
        "fig6_15",
    );
}

/// The figures, by chapter, with captions.
const FIGURES: [(u8, &str, &str); 24] = [
    (
        3,
        "fig3_3_thresholds_1a",
        "Fig 3.3: stop thresholds, case 1A",
    ),
    (
        3,
        "fig3_5_thresholds_1b",
        "Fig 3.5: stop thresholds, case 1B",
    ),
    (3, "fig3_7_3_8_pdfs", "Figs 3.7, 3.8: SNR distributions"),
    (3, "fig3_9_trajectory", "Fig 3.9: a trajectory"),
    (
        3,
        "fig3_10_capacity",
        "Fig 3.10: capacity against the bound",
    ),
    (
        3,
        "fig3_11_throughput",
        "Fig 3.11: throughput against the bound",
    ),
    (
        3,
        "fig3_20_throughput_vs_omega",
        "Fig 3.20: throughput against Omega",
    ),
    (4, "fig4_2_policies", "Fig 4.2: stop-length policies"),
    (
        4,
        "fig4_3_throughput",
        "Fig 4.3: throughput of the policies",
    ),
    (4, "fig4_13_step", "Fig 4.13: a step response"),
    (5, "fig5_2_sizes", "Fig 5.2: matrices kept by relaxed DP"),
    (5, "fig5_3_law", "Fig 5.3: the control law"),
    (5, "fig5_4_plane", "Fig 5.4: the robot on a sinusoidal path"),
    (5, "fig5_5_cycle", "Fig 5.5: the limit cycle"),
    (5, "fig5_6_noise", "Fig 5.6: noisy stand throughput"),
    (
        6,
        "fig6_5_cspace",
        "Fig 6.5: configuration space of Fig 6.4 and the plan (the thesis also draws the RRT)",
    ),
    (
        6,
        "fig6_6_snapshots",
        "Fig 6.6: snapshots of the RRT's plan for Fig 6.4",
    ),
    (
        6,
        "fig6_7_snapshot",
        "Fig 6.7: seven robots, 19 obstacles, mid-way",
    ),
    (
        6,
        "fig6_8_small",
        "Fig 6.8: solution times, small triangles",
    ),
    (
        6,
        "fig6_9_large",
        "Fig 6.9: solution times, large triangles",
    ),
    (
        6,
        "fig6_10_same_small",
        "Fig 6.10: one scenario, small triangles",
    ),
    (
        6,
        "fig6_11_same_large",
        "Fig 6.11: one scenario, large triangles",
    ),
    (
        6,
        "fig6_14_switches",
        "Fig 6.14: the exact plan at each switch of topology",
    ),
    (
        6,
        "fig6_15_switches",
        "Fig 6.15: six paths, ten obstacles: the exact plan's switches",
    ),
];

const CHAPTERS: [(u8, &str); 4] = [
    (3, "Chapter 3: channel-triggered stopping"),
    (4, "Chapter 4: time-triggered stopping"),
    (5, "Chapter 5: state-triggered stopping"),
    (6, "Chapter 6: line-of-sight connectivity"),
];

/// The step's command, with the output folder written `OUT`.
fn command_line(step: &Step, out: &Path) -> String {
    let args: Vec<String> = step
        .args
        .iter()
        .map(|a| match Path::new(a).strip_prefix(out) {
            Ok(rest) => format!("OUT/{}", rest.display()),
            Err(_) => a.clone(),
        })
        .collect();
    format!("camp {}", args.join(" "))
}

/// The report's templates: Markdown, and HTML whose text is escaped by the `text` filter.
const MARKDOWN: &str = include_str!("../assets/reproduction.md.jinja");
const HTML: &str = include_str!("../assets/reproduction.html.jinja");

/// A chapter of the report: its rows and figures.
#[derive(Debug, Serialize)]
struct Chapter<'a> {
    number: u8,
    title: &'a str,
    rows: Vec<&'a Row>,
    figures: Vec<Figure>,
}

/// A figure of the report.
#[derive(Debug, Serialize)]
struct Figure {
    name: &'static str,
    caption: &'static str,
}

/// A command of the report, as its last table lists it.
#[derive(Debug, Serialize)]
struct CommandRow<'a> {
    id: &'a str,
    what: &'a str,
    status: String,
    seconds: String,
    command: String,
}

/// What the templates see: the header, the chapters, and the commands with their times.
#[derive(Debug, Serialize)]
struct Report<'a> {
    header: &'a str,
    chapters: Vec<Chapter<'a>>,
    commands: Vec<CommandRow<'a>>,
}

impl<'a> Report<'a> {
    fn new(steps: &'a [Step], done: &[Done], rows: &'a [Row], out: &Path, header: &'a str) -> Self {
        let chapters = CHAPTERS
            .iter()
            .map(|&(number, title)| Chapter {
                number,
                title,
                rows: rows.iter().filter(|r| r.chapter == number).collect(),
                figures: FIGURES
                    .iter()
                    .filter(|(c, _, _)| *c == number)
                    .map(|&(_, name, caption)| Figure { name, caption })
                    .collect(),
            })
            .collect();
        let commands = steps
            .iter()
            .zip(done)
            .map(|(step, d)| CommandRow {
                id: &step.id,
                what: &step.what,
                status: d
                    .error
                    .as_ref()
                    .map_or(String::new(), |e| format!(" (failed: {e})")),
                seconds: format!("{:.2}", d.seconds),
                command: command_line(step, out),
            })
            .collect();
        Report {
            header,
            chapters,
            commands,
        }
    }

    /// The report through `template`.
    fn render(&self, template: &str) -> Result<String> {
        let mut env = minijinja::Environment::new();
        let syntax = minijinja::syntax::SyntaxConfig::builder()
            .keep_trailing_newline(true)
            .build()
            .context("the report's template syntax")?;
        env.set_syntax(syntax);
        env.set_auto_escape_callback(|_| minijinja::AutoEscape::None);
        env.add_filter("text", |s: String| escape(&s));
        env.render_str(template, minijinja::value::Serde(self))
            .context("rendering the reproduction report (a bug in its template)")
    }
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// `camp reproduce`.
pub fn run(args: &ReproduceArgs) -> Result<()> {
    for dir in ["figures", "data"] {
        let path = args.out.join(dir);
        std::fs::create_dir_all(&path)
            .map_err(|e| BadInput(format!("{}: cannot create: {e}", path.display())))?;
    }
    let steps = steps(&args.out, args.quick)?;
    let jobs = args
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(2, |n| n.get()));
    exit_on_interrupt()?;
    let bar = crate::progress::bar(
        Some(steps.len() as u64),
        "{bar:30} {pos}/{len} commands [{elapsed}] {wide_msg}",
    );
    let clock = Instant::now();
    let done = run_steps(&steps, jobs, &bar);
    bar.finish_and_clear();
    for (step, d) in steps.iter().zip(&done) {
        if let Some(json) = &d.json {
            let path = args.out.join(format!("data/{}.json", step.id));
            std::fs::write(&path, serde_json::to_string_pretty(json)? + "\n")
                .with_context(|| format!("writing {}", path.display()))?;
        }
    }
    let rows = rows(&Results {
        steps: &steps,
        done: &done,
    });
    let header = format!(
        "Generated by `camp reproduce{}` (camp {}) in {:.0} s with {jobs} commands at a time.",
        if args.quick { " --quick" } else { "" },
        env!("CARGO_PKG_VERSION"),
        clock.elapsed().as_secs_f64()
    );
    let report = Report::new(&steps, &done, &rows, &args.out, &header);
    std::fs::write(args.out.join("REPRODUCTION.md"), report.render(MARKDOWN)?)
        .with_context(|| format!("writing {}", args.out.display()))?;
    std::fs::write(args.out.join("index.html"), report.render(HTML)?)
        .with_context(|| format!("writing {}", args.out.display()))?;
    let failed: Vec<String> = steps
        .iter()
        .zip(&done)
        .filter_map(|(s, d)| d.error.as_ref().map(|e| format!("{}: {e}", s.id)))
        .collect();
    emit(&format!(
        "wrote {}/REPRODUCTION.md and index.html: {} numbers, {} figures, {} commands in {:.0} s\n",
        args.out.display(),
        rows.len(),
        FIGURES.len(),
        steps.len(),
        clock.elapsed().as_secs_f64()
    ))?;
    if failed.is_empty() {
        Ok(())
    } else {
        Err(anyhow!(
            "{} commands failed: {}",
            failed.len(),
            failed.join("; ")
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_row_names_a_step_of_the_reproduction_and_a_chapter() {
        let steps = steps(Path::new("/tmp/out"), true).expect("the shipped scenarios");
        let done: Vec<Done> = steps
            .iter()
            .map(|_| Done {
                json: None,
                seconds: 0.0,
                error: Some("not run".into()),
            })
            .collect();
        let rows = rows(&Results {
            steps: &steps,
            done: &done,
        });
        assert!(!rows.is_empty());
        for row in &rows {
            assert!(steps.iter().any(|s| s.id == row.step), "{}", row.step);
            assert!(CHAPTERS.iter().any(|(c, _)| *c == row.chapter));
        }
    }

    #[test]
    fn the_report_lists_each_row_once_and_escapes_html() {
        let row = |chapter, what: &str| Row {
            chapter,
            what: what.into(),
            thesis: "1 > 0".into(),
            camp: "2".into(),
            difference: "+1".into(),
            why: "a & b".into(),
            step: "law",
        };
        let rows = vec![row(3, "first <x>"), row(6, "second")];
        let steps = vec![Step {
            id: "law".into(),
            what: "the law".into(),
            args: vec!["hybrid".into(), "/tmp/out/figures/law.svg".into()],
            after: vec![],
        }];
        let done = vec![Done {
            json: None,
            seconds: 1.5,
            error: Some("boom".into()),
        }];
        let report = Report::new(&steps, &done, &rows, Path::new("/tmp/out"), "head");
        let md = report.render(MARKDOWN).expect("renders");
        assert_eq!(
            md.matches("| first <x> | 1 > 0 | 2 | +1 | a & b | `law` |")
                .count(),
            1
        );
        assert!(md.contains(
            "| `law` | the law (failed: boom) | 1.50 | `camp hybrid OUT/figures/law.svg` |"
        ));
        assert_eq!(md.matches("\n## Chapter").count(), CHAPTERS.len());
        let html = report.render(HTML).expect("renders");
        assert!(html.contains("<td>first &lt;x&gt;</td><td>1 &gt; 0</td>"));
        assert!(html.contains("<td>a &amp; b</td>") && html.ends_with("</body></html>\n"));
    }
}
