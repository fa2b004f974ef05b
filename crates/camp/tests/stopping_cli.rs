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
    let cases: [(&[&str], &str); 6] = [
        (
            &["stopping", "thresholds", "--delta-max", "lambda/8"],
            "delta_max",
        ),
        (
            &["stopping", "thresholds", "--v-ref", "2"],
            "v_ref = 2 is invalid",
        ),
        (
            &["stopping", "curve", "--m", "0", "--trials", "0"],
            "m = 0 is invalid",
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
