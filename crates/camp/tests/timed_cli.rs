//! `camp timed` as a user meets it.

mod common;

use std::process::Output;

use common::{assert_bad_input, json};

fn camp(args: &[&str]) -> Output {
    common::camp(args, &std::env::temp_dir())
}

#[test]
fn policy_json_has_the_documented_fields() {
    let out = camp(&[
        "timed",
        "policy",
        "--utility",
        "throughput",
        "--omega-db",
        "3",
        "--json",
    ]);
    let v = json(&out);
    for field in ["driving", "threshold", "optimal"] {
        assert!(v[field].as_f64().is_some(), "missing `{field}` in {v}");
    }
    let (driving, threshold, optimal) = (
        v["driving"].as_f64().unwrap(),
        v["threshold"].as_f64().unwrap(),
        v["optimal"].as_f64().unwrap(),
    );
    assert!(
        optimal >= threshold * (1.0 - 1e-4) && threshold > driving,
        "{v}"
    );
}

#[test]
fn bad_budgets_exit_2() {
    let cases: [(&[&str], &str); 6] = [
        (&["timed", "policy", "--sigma2", "0"], "'--sigma2 <SIGMA2>'"),
        (&["timed", "policy", "--tau-d", "-1"], "'--tau-d <TAU_D>'"),
        // alpha = sigma^2 / tau_d^2 + 1 overflowed to inf and wrote a NaN threshold.
        (
            &["timed", "policy", "--tau-d", "1e-308"],
            "--sigma2 75 is invalid: a variance that makes alpha",
        ),
        (&["timed", "step", "--a", "1.5"], "'--a <A>'"),
        (
            &["timed", "step", "--v-d", "0.05"],
            "--v-d 0.05 is invalid: a driving speed above --v-ref = 0.1 m/s",
        ),
        (&["timed", "table", "--poles", "0.9,1"], "'--poles <POLES>'"),
    ];
    assert_bad_input(&std::env::temp_dir(), &cases);
}

#[test]
fn nan_offsets_and_unreachable_starts_are_refused() {
    // An offset of NaN wrote NaN columns (and the table printed "0 %"); a start of 1e308 m
    // an empty CSV.
    let cases: [(&[&str], &str); 4] = [
        (
            &["timed", "step", "--initial-offset-db", "nan"],
            "'--initial-offset-db <INITIAL_OFFSET_DB>'",
        ),
        (
            &["timed", "table", "--initial-offset-db", "nan"],
            "'--initial-offset-db <INITIAL_OFFSET_DB>'",
        ),
        (&["timed", "step", "--start", "1e308"], "'--start <START>'"),
        (
            &["timed", "step", "--distance", "1e-12"],
            "--distance 0.000000000001 is invalid",
        ),
    ];
    assert_bad_input(&std::env::temp_dir(), &cases);
}

#[test]
fn runs_too_long_to_finish_are_refused_at_once() {
    // v_d = 1e6 m/s sampled 8e7 times a drive and ran for minutes; so did a window of 1e6.
    let start = std::time::Instant::now();
    let cases: [(&[&str], &str); 3] = [
        (
            &["timed", "table", "--v-d", "100", "--tau-d", "1e4"],
            "field samples",
        ),
        (
            &[
                "timed",
                "table",
                "--frequency-hz",
                "1e11",
                "--distance",
                "1e5",
            ],
            "more than 5e6",
        ),
        (
            &["timed", "table", "--estimator-window", "1000000"],
            "'--estimator-window <ESTIMATOR_WINDOW>'",
        ),
    ];
    assert_bad_input(&std::env::temp_dir(), &cases);
    assert!(start.elapsed().as_secs() < 10);
}

#[test]
fn omega_db_and_the_packet_flags_are_never_ignored() {
    let cases: [(&[&str], &str); 3] = [
        (
            &["timed", "table", "--omega-db", "3", "--omegas-db", "0,3"],
            "cannot be used with",
        ),
        (
            &["timed", "table", "--packet-rate", "nan"],
            "'--packet-rate <PACKET_RATE>'",
        ),
        (
            &["timed", "step", "--ber-scale", "4"],
            "--ber-scale sets the throughput utility's packets",
        ),
    ];
    assert_bad_input(&std::env::temp_dir(), &cases);
    // --omega-db alone is the table's one column (it used to lose to the default sweep).
    let v = json(&camp(&[
        "timed",
        "table",
        "--omega-db",
        "3",
        "--distance",
        "500",
        "--poles",
        "0.9",
        "--json",
    ]));
    let columns: Vec<&String> = v["open_loop_improvement_percent"]
        .as_object()
        .unwrap()
        .keys()
        .collect();
    assert_eq!(columns, ["3"], "{v}");
}

#[test]
fn table_json_has_the_documented_shape() {
    let out = camp(&[
        "timed",
        "table",
        "--utility",
        "throughput",
        "--packet-rate",
        "64",
        "--ber-scale",
        "4",
        "--distance",
        "1000",
        "--json",
    ]);
    let v = json(&out);
    for omega in ["0", "3", "6", "10"] {
        assert!(
            v["open_loop_improvement_percent"][omega].as_f64().is_some(),
            "{v}"
        );
    }
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 5);
    for row in rows {
        assert!(row["a"].as_f64().is_some() && row["rms_position_error_m"].as_f64().is_some());
        assert!(row["improvement_percent"]["3"].as_f64().is_some(), "{row}");
    }
}

#[test]
fn step_writes_every_cycle() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("step.csv");
    let svg = dir.path().join("step.svg");
    let out = camp(&[
        "timed",
        "step",
        "-o",
        csv.to_str().unwrap(),
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.starts_with("time_s,delta_m,offset_db,snr_db,threshold_db,stand_s"));
    assert!(
        text.lines().nth(1).unwrap().contains(",-30.0,"),
        "starts 30 m behind"
    );
    assert!(svg.exists());
    let bad = camp(&["timed", "step", "--a", "1.5"]);
    assert_eq!(bad.status.code(), Some(2));
}

#[test]
fn a_table_without_any_throughput_says_so() {
    // Packets of 65 535 bytes at -300 dB never get through: no gain to speak of, not "NaN %".
    let out = camp(&[
        "timed",
        "table",
        "--utility",
        "throughput",
        "--packet-bytes",
        "65535",
        "--omega-db",
        "-300",
        "--distance",
        "500",
    ]);
    assert!(out.status.success(), "{}", common::stderr(&out));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("n/a") && !text.contains("NaN"), "{text}");
}
