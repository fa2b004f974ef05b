//! The `camp` binary as a user meets it: exit codes, error messages, JSON shapes.

mod common;

use common::{assert_bad_input, camp, stderr};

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
