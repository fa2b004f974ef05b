//! `camp stopping` as a user meets it.

mod common;

use common::{assert_bad_input, camp, json};

#[test]
fn thresholds_have_the_documented_shape() {
    let dir = tempfile::tempdir().unwrap();
    for (case, n_max) in [("1A", 20), ("1B", 120)] {
        let v = json(&camp(
            &[
                "stopping",
                "thresholds",
                "--case",
                case,
                "--delta-max",
                "4lambda",
                "--json",
            ],
            dir.path(),
        ));
        assert_eq!(v["n_max"], n_max);
        let t = v["thresholds_db"].as_array().unwrap();
        assert_eq!(t.len(), n_max, "gamma_bar(1) .. gamma_bar(N_max)");
        assert!(t[n_max - 1].is_null(), "gamma_bar(N_max) is infinite");
        let finite: Vec<f64> = t[..n_max - 1].iter().map(|x| x.as_f64().unwrap()).collect();
        assert!(finite.windows(2).all(|w| w[1] > w[0]), "{case}: {finite:?}");
    }
}

#[test]
fn curve_rows_have_the_documented_fields() {
    let dir = tempfile::tempdir().unwrap();
    let v = json(&camp(
        &[
            "stopping",
            "curve",
            "--cases",
            "0,1A,2B",
            "--bounds",
            "lambda,2lambda",
            "--trials",
            "10",
            "--samples",
            "600",
            "--warmup",
            "100",
            "--json",
            "-o",
            "curve.csv",
            "--plot",
            "curve.svg",
        ],
        dir.path(),
    ));
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 6);
    for row in rows {
        for field in [
            "case",
            "delta_max_over_lambda",
            "n_max",
            "analytic",
            "simulated",
            "simulated_stderr",
        ] {
            assert!(row.get(field).is_some(), "missing `{field}` in {row}");
        }
    }
    assert_eq!(rows[2]["case"], "1A");
    assert!(
        std::fs::read_to_string(dir.path().join("curve.csv"))
            .unwrap()
            .starts_with("case,omega_db,delta_max_over_lambda")
    );
    let svg = std::fs::read_to_string(dir.path().join("curve.svg")).unwrap();
    assert!(svg.contains("tracking bound"));
}

#[test]
fn simulate_writes_a_trajectory_and_its_plot() {
    let dir = tempfile::tempdir().unwrap();
    let out = camp(
        &[
            "stopping", "simulate", "--case", "2A", "-o", "t.csv", "--plot", "t.svg",
        ],
        dir.path(),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = std::fs::read_to_string(dir.path().join("t.csv")).unwrap();
    assert!(csv.starts_with("time_s,position_m,delta_m,snr_db,stand"));
    assert!(csv.lines().count() > 20);
    let svg = std::fs::read_to_string(dir.path().join("t.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("tracking error"));
}

#[test]
fn bad_windows_and_channels_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    // The libraries' complaints name the flags (`--delta-max`, not `delta_max`).
    let cases: [(&[&str], &str); 9] = [
        (
            &["stopping", "thresholds", "--delta-max", "lambda/8"],
            "--delta-max 0.0156",
        ),
        (
            &["stopping", "thresholds", "--v-ref", "2"],
            "--v-ref 2 is invalid: a speed > 0 and below --v-max = 1 m/s",
        ),
        (
            &["stopping", "curve", "--m", "0", "--trials", "0"],
            "'--m <M>'",
        ),
        (
            &[
                "stopping",
                "curve",
                "--bounds",
                "lambda,40lambda",
                "--trials",
                "0",
            ],
            "--bounds 4.99",
        ),
        (
            &["stopping", "thresholds", "--case", "1B", "--m", "30"],
            "--m 30 is invalid: at most 20 for correlated samples",
        ),
        (
            &["stopping", "curve", "--trials", "1", "--cases", "0"],
            "--trials 1 is invalid",
        ),
        (
            &["stopping", "thresholds", "--omega-db", "nan"],
            "--omega-db",
        ),
        (
            &["stopping", "thresholds", "--case", "2A"],
            "has no thresholds",
        ),
        (&["stopping", "simulate", "--case", "3C"], "not a case"),
    ];
    assert_bad_input(dir.path(), &cases);
}

#[test]
fn flags_that_another_flag_would_override_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&[&str], &str); 5] = [
        (
            &[
                "stopping",
                "curve",
                "--delta-max",
                "2lambda",
                "--bounds",
                "lambda",
            ],
            "cannot be used with",
        ),
        (
            &["stopping", "curve", "--omega-db", "3", "--omegas-db", "0,3"],
            "cannot be used with",
        ),
        (
            &["stopping", "thresholds", "--packet-rate", "64"],
            "--packet-rate sets the throughput utility's packets",
        ),
        (
            &[
                "stopping",
                "thresholds",
                "--ber-scale",
                "nan",
                "--utility",
                "throughput",
            ],
            "'--ber-scale <BER_SCALE>'",
        ),
        (
            &["stopping", "pdf", "--packet-bytes", "21"],
            "no effect with --utility capacity",
        ),
    ];
    assert_bad_input(dir.path(), &cases);
    // --delta-max alone is the curve's one bound (it used to lose to --bounds' default).
    let v = json(&camp(
        &[
            "stopping",
            "curve",
            "--delta-max",
            "2lambda",
            "--cases",
            "0,1A",
            "--trials",
            "0",
            "--json",
        ],
        dir.path(),
    ));
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 2);
    assert!(
        rows.iter().all(|r| r["delta_max_over_lambda"] == 2.0),
        "{v}"
    );
}

#[test]
fn thresholds_say_what_n_is_and_which_speeds_they_rest_on() {
    let dir = tempfile::tempdir().unwrap();
    let text = |args: &[&str]| {
        let out = camp(&[&["stopping", "thresholds"], args].concat(), dir.path());
        assert!(out.status.success(), "{}", common::stderr(&out));
        String::from_utf8(out.stdout).unwrap()
    };
    let nominal = text(&[]);
    for words in [
        "N is how many samples ahead",
        "v_ref = 0.2 m/s, v_max = 1 m/s",
        "--v-ref and --v-max",
    ] {
        assert!(nominal.contains(words), "{nominal}");
    }
    // The same ratio v_ref / v_max, the same thresholds; another ratio, another N_max.
    let table = |t: &str| t.lines().skip(4).map(str::to_string).collect::<Vec<_>>();
    assert_eq!(
        table(&text(&["--v-ref", "0.4", "--v-max", "2"])),
        table(&nominal)
    );
    let v = json(&camp(
        &["stopping", "thresholds", "--v-ref", "0.5", "--json"],
        dir.path(),
    ));
    assert_eq!(
        (v["v_ref"].as_f64(), v["v_max"].as_f64()),
        (Some(0.5), Some(1.0))
    );
    let q = v["quantum_m"].as_f64().unwrap();
    assert!((q - v["spacing_m"].as_f64().unwrap() * 0.5).abs() < 1e-15);
    assert_eq!(
        v["n_max"],
        (2.0 * v["delta_max_m"].as_f64().unwrap() / q).floor() as u64
    );
}

#[test]
fn long_computations_are_refused_before_they_start() {
    // A dense horizon of 10 000 took minutes to analyse; so did 1e5 trials or a week-long
    // trajectory sampled every micrometre.
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&[&str], &str); 3] = [
        (
            &["stopping", "pdf", "--cases", "1B", "--delta-max", "41.6"],
            "at most 240 for the dense cases",
        ),
        (
            &["stopping", "curve", "--trials", "100000"],
            "samples' work, more than 6e8",
        ),
        (
            &[
                "stopping",
                "simulate",
                "--duration",
                "1e4",
                "--delta",
                "1e-6",
                "--delta-max",
                "1e-6",
            ],
            "more than 2e6",
        ),
    ];
    let start = std::time::Instant::now();
    assert_bad_input(dir.path(), &cases);
    assert!(start.elapsed().as_secs() < 10);
}

#[test]
fn an_m_outside_nakagamis_range_is_refused_not_panicked_on() {
    // m = 1e-308 made the Bessel order -1 and puruspe panicked; m = 1e17 ran for minutes.
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&[&str], &str); 3] = [
        (&["stopping", "pdf", "--m", "1e-308"], "[0.5, 100]"),
        (&["stopping", "thresholds", "--m", "0.3"], "[0.5, 100]"),
        (&["stopping", "thresholds", "--m", "1e17"], "[0.5, 100]"),
    ];
    assert_bad_input(dir.path(), &cases);
}

#[test]
fn pdf_tabulates_densities_that_integrate_to_one() {
    let dir = tempfile::tempdir().unwrap();
    let out = camp(
        &[
            "stopping",
            "pdf",
            "--cases",
            "0,1A,2A",
            "--max-over-omega",
            "40",
            "--points",
            "4001",
            "-o",
            "pdf.csv",
            "--plot",
            "pdf.svg",
        ],
        dir.path(),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(dir.path().join("pdf.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("snr,pdf_case_0,pdf_case_1A,pdf_case_2A"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    for column in 1..4 {
        // Trapezoid rule on a 0.01 grid: the staircase jumps cost ~1e-3.
        let mass: f64 = rows
            .windows(2)
            .map(|w| 0.5 * (w[0][column] + w[1][column]) * (w[1][0] - w[0][0]))
            .sum();
        assert!((mass - 1.0).abs() < 5e-3, "column {column}: {mass}");
    }
    assert!(dir.path().join("pdf.svg").exists());
}
