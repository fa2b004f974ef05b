//! `camp hybrid`: the documented JSON, the files it writes, and clear refusals.

mod common;

use common::{assert_bad_input, camp, json};

#[test]
fn solve_writes_a_controller_that_simulate_and_law_read() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let solved = json(&camp(
        &[
            "hybrid",
            "solve",
            "--iterations",
            "30",
            "-o",
            "c.json",
            "--csv",
            "n.csv",
            "--plot",
            "n.svg",
            "--json",
        ],
        dir.path(),
    ));
    let sizes = solved["sizes"].as_array().expect("sizes");
    assert_eq!(sizes.len(), 30);
    assert_eq!(sizes[0], 1);
    assert!(solved["health"]["healthy"].as_bool().expect("health"));
    for file in ["c.json", "n.csv", "n.svg"] {
        assert!(dir.path().join(file).exists(), "{file}");
    }
    let run = json(&camp(
        &[
            "hybrid",
            "simulate",
            "--controller",
            "c.json",
            "--impulse",
            "40:5",
            "-o",
            "run.csv",
            "--plot",
            "run.svg",
            "--path-plot",
            "plane.svg",
            "--json",
        ],
        dir.path(),
    ));
    for field in [
        "period_s",
        "stop_fraction",
        "max_abs_delta_m",
        "max_buffer",
        "discounted_cost",
        "mean_stage_cost_per_s",
    ] {
        assert!(run[field].is_number(), "{field}: {run}");
    }
    assert!(
        run["max_buffer"].as_f64().expect("a buffer") >= 5.0,
        "the impulse arrived"
    );
    let csv = std::fs::read_to_string(dir.path().join("run.csv")).expect("the samples");
    assert!(csv.starts_with("time_s,delta_m,speed_m_s,delta_integral,buffer,mode,u,x_m,y_m"));
    let law = json(&camp(
        &[
            "hybrid",
            "law",
            "--controller",
            "c.json",
            "--resolution",
            "21",
            "--plot",
            "law.svg",
            "--json",
        ],
        dir.path(),
    ));
    assert_eq!(law["points"], 441);
    assert_bad_input(
        dir.path(),
        &[
            (
                &[
                    "hybrid",
                    "simulate",
                    "--controller",
                    "c.json",
                    "--duration",
                    "1e9",
                ],
                "--duration <DURATION>'",
            ),
            (
                &[
                    "hybrid",
                    "simulate",
                    "--controller",
                    "c.json",
                    "--sine",
                    "1,0",
                    "--path-plot",
                    "p.svg",
                ],
                "--sine needs",
            ),
            (
                &[
                    "hybrid",
                    "simulate",
                    "--controller",
                    "c.json",
                    "-o",
                    "c.json",
                ],
                "refusing to overwrite",
            ),
            (
                &[
                    "hybrid",
                    "law",
                    "--controller",
                    "c.json",
                    "--plot",
                    "./c.json",
                ],
                "refusing to overwrite",
            ),
            (
                &[
                    "hybrid",
                    "simulate",
                    "--controller",
                    "c.json",
                    "--stand-noise-std=-1",
                ],
                "--stand-noise-std <STAND_NOISE_STD>'",
            ),
        ],
    );
    // Every rule beside the receding-horizon reference, under one model and one cost.
    let compared = json(&camp(
        &[
            "hybrid",
            "compare",
            "--controller",
            "c.json",
            "--duration",
            "20",
            "--settle",
            "5",
            "--horizon",
            "20",
            "--max-switches",
            "2",
            "--json",
        ],
        dir.path(),
    ));
    let rows = compared.as_array().expect("one row a law");
    let laws: Vec<&str> = rows.iter().filter_map(|r| r["law"].as_str()).collect();
    assert_eq!(laws[..3], ["lookahead", "sequence", "thesis"]);
    assert!(laws[3].starts_with("reference (horizon 20"), "{laws:?}");
    assert_eq!(rows[3]["cost_gap_percent"], 0.0);
    let thesis = json(&camp(
        &[
            "hybrid",
            "simulate",
            "--controller",
            "c.json",
            "--rule",
            "thesis",
            "--duration",
            "20",
            "--json",
        ],
        dir.path(),
    ));
    assert_eq!(thesis["rule"], "thesis");
    assert_eq!(thesis["discounted_cost"], rows[2]["discounted_cost"]);
    let stand = law["stand_fraction"].as_f64().expect("a fraction");
    assert!(
        stand > 0.0 && stand < 1.0,
        "the law both stands and drives: {law}"
    );
}

#[test]
fn bad_settings_and_files_exit_2_with_a_reason() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    std::fs::write(dir.path().join("broken.json"), "{\"problem\": 1}").expect("a file");
    std::fs::write(dir.path().join("text.json"), "not json").expect("a file");
    assert_bad_input(
        dir.path(),
        &[
            (&["hybrid", "solve", "--alpha", "1"], "--alpha <ALPHA>'"),
            (
                &["hybrid", "solve", "--eta", "1.5"],
                "--eta <ETA>': expected a number in (0, 1)",
            ),
            (&["hybrid", "solve", "--tau", "0"], "--tau <TAU>'"),
            (&["hybrid", "solve", "--k-v", "1e308"], "--k-v <K_V>'"),
            (&["hybrid", "solve", "--v-ref", "0"], "--v-ref <V_REF>'"),
            (&["hybrid", "solve", "--v-ref=-1"], "--v-ref <V_REF>'"),
            (
                &["hybrid", "solve", "--drive-throughput=-1"],
                "--drive-throughput",
            ),
            (&["hybrid", "solve", "--inflow=-1"], "--inflow <INFLOW>'"),
            (
                &["hybrid", "solve", "--inflow", "5"],
                "U_bar < R_in < U_hat",
            ),
            (&["hybrid", "solve", "--q", "1,nan,0,0,0"], "--q <Q>'"),
            (&["hybrid", "solve", "--q", "1,2"], "--q needs 5 weights"),
            (&["hybrid", "solve", "--iterations", "0"], "--iterations"),
            (
                &["hybrid", "simulate", "--controller", "broken.json"],
                "broken.json: not a camp controller",
            ),
            (
                &["hybrid", "simulate", "--controller", "text.json"],
                "text.json: not a camp controller",
            ),
            (
                &["hybrid", "simulate", "--controller", "missing.json"],
                "missing.json: cannot read",
            ),
            (&["hybrid", "simulate", "--impulse", "40"], "TIME:DATA"),
            (&["hybrid", "law", "--delta", "3,-3"], "LOW < HIGH"),
            (&["hybrid", "law", "--delta", "0.5"], "expected LOW,HIGH"),
            (&["hybrid", "law", "--buffer", "3"], "expected LOW,HIGH"),
            (
                &["hybrid", "law", "--resolution", "18446744073709551616"],
                "--resolution",
            ),
        ],
    );
}
