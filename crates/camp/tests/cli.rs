//! The `camp` binary as a user meets it: exit codes, error messages, JSON shapes.

mod common;

use common::{assert_bad_input, camp, stderr};

#[test]
fn field_then_fit_round_trip_with_the_documented_json() {
    let dir = tempfile::tempdir().unwrap();
    let out = camp(
        &[
            "radio",
            "field",
            "--kind",
            "iid",
            "--m",
            "1.5",
            "--length",
            "100",
            "--spacing",
            "lambda/12",
            "--path-loss",
            "--stops",
            "2",
            "--stop-samples",
            "300",
            "--measurement-noise-db",
            "0.5",
            "-o",
            "t.csv",
        ],
        dir.path(),
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let out = camp(&["radio", "fit", "t.csv", "--json"], dir.path());
    assert!(out.status.success(), "{}", stderr(&out));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for field in ["samples", "m", "ks_distance", "stops", "m_total"] {
        assert!(json.get(field).is_some(), "missing `{field}` in {json}");
    }
    // One sample every lambda/12 over 100 m, lambda = c / 2.4 GHz.
    let spacing = 299_792_458.0 / 2.4e9 / 12.0;
    assert_eq!(json["samples"], (100.0_f64 / spacing).floor() as u64 + 1);
    assert_eq!(json["stops"].as_array().unwrap().len(), 2);
    assert!(json["stops"][0]["m"].as_f64().unwrap() > 20.0);
    let m = json["m"].as_f64().unwrap();
    assert!((1.3..1.7).contains(&m), "m = {m}");

    let table = camp(&["radio", "fit", "t.csv"], dir.path());
    let text = String::from_utf8(table.stdout).unwrap();
    assert!(
        text.contains("driving") && text.contains("m_total"),
        "{text}"
    );
}

#[test]
fn bad_traces_exit_2_naming_file_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| std::fs::write(dir.path().join(name), text).unwrap();
    write("nan.csv", "position_m,rss_dbm\n0.0,-70\n0.1,loud\n");
    write("cols.csv", "pos,rss\n0.0,-70\n");
    write("few.csv", "position_m,rss_dbm\n0.0,-70\n0.1,-72\n0.2,\n");
    let cases = [
        ("missing.csv", "missing.csv: cannot read the trace"),
        (
            "nan.csv",
            "nan.csv:3: column `rss_dbm`: expected a finite number, got \"loud\"",
        ),
        (
            "cols.csv",
            "cols.csv: the header has no `position_m` column",
        ),
        (
            "few.csv",
            "few.csv: 2 driving samples with an RSS, a fit needs at least 10",
        ),
    ];
    for (file, message) in cases {
        let out = camp(&["radio", "fit", file], dir.path());
        assert_eq!(out.status.code(), Some(2), "{file}: {}", stderr(&out));
        assert!(stderr(&out).contains(message), "{file}: {}", stderr(&out));
        assert!(!stderr(&out).contains("panicked"));
    }
}

#[test]
fn bad_flags_exit_2_with_a_hint() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&[&str], &str); 5] = [
        (
            &["radio", "field", "--spacing", "two"],
            "`two` is not a length",
        ),
        (
            &["radio", "field", "--spacing", "-1"],
            "--spacing must be positive",
        ),
        (
            &["radio", "field", "--kind", "sos", "--m", "2"],
            "use --kind nakagami",
        ),
        (&["radio", "field", "--m", "0"], "m = 0 is invalid"),
        (
            &["radio", "fit", "t.csv", "--window", "0"],
            "--window must be positive",
        ),
    ];
    assert_bad_input(dir.path(), &cases);
    let usage = camp(&["radio", "fly"], dir.path());
    assert_eq!(usage.status.code(), Some(2));
}

#[test]
fn demo_runs_the_office_patrol_and_says_where_it_wrote() {
    let dir = tempfile::tempdir().unwrap();
    // The nominal and chapter 3 into `out`, with more flags.
    let demo = |out: &str, more: &[&str]| -> serde_json::Value {
        let args = [
            &["demo", "--out", out, "--json", "--controller", "channel"],
            more,
        ]
        .concat();
        let run = camp(&args, dir.path());
        assert!(run.status.success(), "{}", stderr(&run));
        serde_json::from_slice(&run.stdout).unwrap()
    };
    let json = demo("patrol", &[]);
    assert_eq!(json["connected_fraction"], 1.0);
    assert!(json["throughput_gain_percent"].as_f64().unwrap() > 0.0);
    let bound = json["tracking_bound_m"].as_f64().unwrap();
    assert!(json["max_tracking_error_m"].as_f64().unwrap() <= bound + 1e-9);
    let runs = json["runs"].as_array().unwrap();
    let names: Vec<&str> = runs
        .iter()
        .map(|r| r["controller"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["constant", "channel-triggered"]);
    for output in json["outputs"].as_array().unwrap() {
        let path = dir.path().join(output.as_str().unwrap());
        assert!(path.exists(), "{}", path.display());
    }
    let csv = std::fs::read_to_string(dir.path().join("patrol/runs.csv")).unwrap();
    assert!(csv.starts_with(
        "controller,time_s,base_position_m,base_reference_m,base_lead_m,base_snr_db,"
    ));
    // The same seeds, the same numbers; another radio map, others.
    let throughput = |json: &serde_json::Value| json["runs"][1]["throughput_packets_per_s"].clone();
    assert_eq!(throughput(&demo("again", &[])), throughput(&json));
    assert_ne!(
        throughput(&demo("other", &["--seed", "2"])),
        throughput(&json)
    );
}

#[test]
fn demo_refuses_a_bad_mission_file_naming_it_and_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let office = include_str!("../../../scenarios/office.toml");
    std::fs::write(
        dir.path().join("slow.toml"),
        office.replacen("speed_m_per_s = 0.3", "speed_m_per_s = 0.0", 1),
    )
    .unwrap();
    std::fs::write(dir.path().join("broken.toml"), "base_station = [").unwrap();
    std::fs::write(
        dir.path().join("tight.toml"),
        office.replacen("tracking_bound_m = 1.0", "tracking_bound_m = 0.01", 1),
    )
    .unwrap();
    let cases: [(&[&str], &str); 4] = [
        (
            &["demo", "--scenario", "tight.toml"],
            "tight.toml: the channel-triggered controller cannot work with this mission's \
             speed_m_per_s, max_speed_m_per_s and tracking_bound_m",
        ),
        (
            &["demo", "--scenario", "slow.toml"],
            "slow.toml: robots[0].speed_m_per_s must be a positive speed, got 0",
        ),
        (
            &["demo", "--scenario", "broken.toml"],
            "broken.toml: TOML parse error",
        ),
        (
            &["demo", "--scenario", "missing.toml"],
            "missing.toml: cannot read",
        ),
    ];
    assert_bad_input(dir.path(), &cases);
}
