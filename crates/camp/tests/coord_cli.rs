//! `camp plan`, `verify`, `trajectory`, `scenario` and `bench plan`: the plan file contract,
//! exit codes, and clear refusals of bad scenario files.

mod common;

use std::path::{Path, PathBuf};

use common::{assert_bad_input, camp, json, stderr};
use serde_json::Value;

fn scenario(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../scenarios/{name}"))
}

fn path_str(p: &Path) -> &str {
    p.to_str().expect("a UTF-8 path")
}

/// `camp plan SCENARIO --method exact -o p.json` with `extra` flags, in `dir`.
fn plan_exact(scenario: &str, extra: &[&str], dir: &Path) -> std::process::Output {
    let args = ["plan", scenario, "--method", "exact", "-o", "p.json"];
    camp(&[&args[..], extra].concat(), dir)
}

/// The JSON file `name` a command wrote in `dir`.
fn written_json(dir: &Path, name: &str) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join(name)).expect("the file is written");
    serde_json::from_str(&text).expect("JSON")
}

#[test]
fn a_plan_is_written_verified_and_timed() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let fig = scenario("fig6_4.toml");
    let plan = json(&camp(
        &[
            "plan",
            path_str(&fig),
            "--seed",
            "3",
            "-o",
            "p.json",
            "--json",
            "--quiet",
        ],
        dir.path(),
    ));
    assert_eq!(plan["status"], "solved");
    assert_eq!(plan["method"], "rrt");
    let waypoints = plan["waypoints"].as_array().expect("waypoints");
    assert_eq!(waypoints[0], serde_json::json!([0.0, 0.0, 0.0]));
    for field in ["seconds", "nodes", "outage_queries"] {
        assert!(plan["stats"][field].is_number(), "{field}");
    }
    let verdict = json(&camp(
        &["verify", path_str(&fig), "p.json", "--json"],
        dir.path(),
    ));
    assert_eq!(verdict["connected"], true);
    let timing = json(&camp(
        &[
            "trajectory",
            path_str(&fig),
            "p.json",
            "--speeds",
            "1,0.5,1",
            "-o",
            "traj",
            "--json",
        ],
        dir.path(),
    ));
    assert!(timing["duration_s"].as_f64().expect("a duration") > 0.0);
    let csv = std::fs::read_to_string(dir.path().join("traj/robot_1.csv")).expect("robot 1");
    assert!(csv.starts_with("time_s,arc_length_m,x_m,y_m,speed_m_per_s"));
}

#[test]
fn a_straight_plan_through_an_outage_fails_verification() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let fig = scenario("fig6_4.toml");
    let plan = json(&camp(
        &["plan", path_str(&fig), "--json", "--quiet"],
        dir.path(),
    ));
    let goal = plan["waypoints"]
        .as_array()
        .and_then(|w| w.last())
        .expect("a goal");
    std::fs::write(
        dir.path().join("straight.json"),
        format!(
            r#"{{"status":"solved","method":"rrt","waypoints":[[0,0,0],{goal}],"stats":{{"seconds":0}}}}"#
        ),
    )
    .expect("writable");
    // A proven negative answer, the same for both commands: exit 3.
    let out = camp(&["verify", path_str(&fig), "straight.json"], dir.path());
    assert_eq!(out.status.code(), Some(3), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("outage on segment 0"),
        "{}",
        stderr(&out)
    );
    let out = camp(&["trajectory", path_str(&fig), "straight.json"], dir.path());
    assert_eq!(out.status.code(), Some(3), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("outage on segment 0") && stderr(&out).contains("s into the plan"),
        "{}",
        stderr(&out)
    );
    std::fs::write(
        dir.path().join("short.json"),
        r#"{"status":"solved","method":"rrt","waypoints":[[0,0]],"stats":{"seconds":0}}"#,
    )
    .expect("writable");
    assert_bad_input(
        dir.path(),
        &[
            (
                &["verify", path_str(&fig), "short.json"],
                "waypoint 0 has 2 entries, but the world has 3 robots",
            ),
            (
                &["verify", path_str(&fig), "missing.json"],
                "missing.json: cannot read",
            ),
        ],
    );
}

#[test]
fn two_robots_that_cannot_pass_a_block_exhaust_the_budget_with_exit_code_4() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    std::fs::write(
        dir.path().join("wall.toml"),
        "[[robots]]\npath = [[0.0, 0.0], [10.0, 0.0]]\n[[robots]]\npath = [[0.0, 2.0], [10.0, 2.0]]\n\
         [[obstacles]]\npolygon = [[4.0, 0.5], [6.0, 0.5], [6.0, 1.5], [4.0, 1.5]]\n",
    )
    .expect("writable");
    for variant in ["thesis", "bidirectional"] {
        let out = camp(
            &[
                "plan",
                "wall.toml",
                "--variant",
                variant,
                "--max-nodes",
                "2000",
                "-o",
                "p.json",
                "--quiet",
            ],
            dir.path(),
        );
        assert_eq!(out.status.code(), Some(4), "{variant}: {}", stderr(&out));
        assert!(stderr(&out).contains("gave up after"), "{}", stderr(&out));
        let plan = written_json(dir.path(), "p.json");
        assert_eq!(plan["status"], "gave_up");
    }
}

#[test]
fn a_sweep_over_team_sizes_gives_the_same_trials_on_any_number_of_threads() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let run = |threads: &str| {
        let out = camp(
            &[
                "bench",
                "plan",
                "--suite",
                "large",
                "--paths",
                "3,6",
                "--trials",
                "4",
                "--max-nodes",
                "3000",
                "--threads",
                threads,
                "--cost-plot",
                "cost.svg",
                "--json",
                "--quiet",
            ],
            dir.path(),
        );
        assert!(out.status.success(), "{}", stderr(&out));
        json(&out)
    };
    let (one, two) = (run("1"), run("2"));
    let rows = |report: &Value| -> Vec<Value> {
        let mut rows = report["rows"].as_array().expect("rows").clone();
        for row in &mut rows {
            // Only the times may differ.
            for timing in ["seconds", "outage_seconds"] {
                row.as_object_mut().expect("a row").remove(timing);
            }
        }
        rows
    };
    assert_eq!(rows(&one), rows(&two));
    assert_eq!(rows(&one).len(), 8);
    let summaries = one["summaries"].as_array().expect("summaries");
    assert_eq!(summaries.len(), 2);
    for (s, paths) in summaries.iter().zip([3, 6]) {
        assert_eq!(s["paths"], paths);
        let links = s["links_per_query"].as_f64().expect("links per query");
        // A connected group of n robots needs at least n - 1 open links.
        assert!(links >= f64::from(paths - 1) && links.is_finite(), "{s}");
        assert!(s["median_query_us"].as_f64().expect("median") > 0.0, "{s}");
    }
    assert!(dir.path().join("cost.svg").exists());
    let refused = camp(
        &[
            "bench", "plan", "--paths", "3,6", "--trials", "1", "--plot", "h.svg",
        ],
        dir.path(),
    );
    assert_eq!(refused.status.code(), Some(2), "{}", stderr(&refused));
    assert!(
        stderr(&refused).contains("--cost-plot"),
        "{}",
        stderr(&refused)
    );
}

#[test]
fn the_default_search_shortcuts_and_the_thesis_variant_does_not() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let fig = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/fig6_7.toml");
    let waypoints = |extra: &[&str]| {
        let mut args = vec!["plan", fig, "-o", "p.json", "--quiet"];
        args.extend(extra);
        let out = camp(&args, dir.path());
        assert!(out.status.success(), "{extra:?}: {}", stderr(&out));
        let plan = written_json(dir.path(), "p.json");
        let kept = plan["waypoints"].as_array().expect("waypoints").len() as u64;
        (
            kept,
            plan["stats"]["tree_waypoints"]
                .as_u64()
                .expect("tree waypoints"),
        )
    };
    let (kept, tree) = waypoints(&[]);
    assert!(kept < tree, "the default shortcuts: {kept} of {tree}");
    for extra in [&["--variant", "thesis"][..], &["--no-shortcut"]] {
        let (kept, tree) = waypoints(extra);
        assert_eq!(kept, tree, "{extra:?}");
    }
}

#[test]
fn bad_scenario_files_are_named_with_the_field_and_exit_2() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let files = [
        ("syntax.toml", "[[robots]]\npath = [[0.0, 0.0], [1.0"),
        ("typo.toml", "[[robots]]\npaht = [[0.0, 0.0], [1.0, 0.0]]\n"),
        (
            "repeat.toml",
            "[[robots]]\npath = [[0.0, 0.0], [1.0, 0.0]]\n[[robots]]\npath = [[0.0, 2.0], [0.0, 2.0]]\n",
        ),
        (
            "enters.toml",
            "[[robots]]\npath = [[0.0, 0.0], [10.0, 0.0]]\n\
             [[obstacles]]\npolygon = [[4.0, -1.0], [6.0, -1.0], [5.0, 1.0]]\n",
        ),
        (
            "bowtie.toml",
            "[[robots]]\npath = [[0.0, 0.0], [10.0, 0.0]]\n\
             [[obstacles]]\npolygon = [[4.0, 1.0], [6.0, 3.0], [6.0, 1.0], [4.0, 3.0]]\n",
        ),
        (
            "cut.toml",
            "[[robots]]\npath = [[0.0, 0.0], [10.0, 0.0]]\n[[robots]]\npath = [[0.0, 2.0], [10.0, 2.0]]\n\
             [[obstacles]]\npolygon = [[-1.0, 0.5], [1.0, 0.5], [1.0, 1.5], [-1.0, 1.5]]\n",
        ),
        (
            "nan.json",
            r#"{"robots": [{"path": [[0.0, 0.0], [1.0, "x"]]}]}"#,
        ),
    ];
    for (name, text) in files {
        std::fs::write(dir.path().join(name), text).expect("writable");
    }
    assert_bad_input(
        dir.path(),
        &[
            (&["plan", "syntax.toml"], "syntax.toml:"),
            (&["plan", "typo.toml"], "paht"),
            (
                &["plan", "repeat.toml"],
                "robots[1].path: vertices 0 and 1 coincide",
            ),
            (
                &["plan", "enters.toml"],
                "robot 0's path enters obstacle 0 on its segment 0",
            ),
            (&["plan", "bowtie.toml"], "obstacles[0].polygon: edges"),
            (
                &["plan", "cut.toml"],
                "the start configuration (every robot at the start of its path) is disconnected",
            ),
            (&["plan", "nan.json"], "nan.json:"),
            (&["plan", "absent.toml"], "absent.toml: cannot read"),
            (
                &[
                    "plan",
                    path_str(&scenario("fig6_4.toml")),
                    "--time-limit=-1",
                ],
                "invalid value '-1' for '--time-limit",
            ),
        ],
    );
}

#[test]
fn mangled_scenarios_never_panic() {
    // Every prefix of a valid file, and each byte replaced in turn by a digit or a bracket:
    // parse errors, invalid geometry or a solvable world, but never a crash.
    let dir = tempfile::tempdir().expect("a temporary folder");
    let text = std::fs::read_to_string(scenario("fig6_4.toml")).expect("the scenario");
    let bytes = text.as_bytes();
    let mut variants: Vec<Vec<u8>> = (0..bytes.len())
        .step_by(37)
        .map(|n| bytes[..n].to_vec())
        .collect();
    for (k, at) in (0..bytes.len()).step_by(29).enumerate() {
        let mut v = bytes.to_vec();
        v[at] = [b'9', b']', b'-', b'"'][k % 4];
        variants.push(v);
    }
    for (k, v) in variants.iter().enumerate() {
        std::fs::write(dir.path().join("m.toml"), v).expect("writable");
        let out = camp(
            &["plan", "m.toml", "--max-nodes", "500", "--quiet"],
            dir.path(),
        );
        let code = out.status.code();
        assert!(
            matches!(code, Some(0 | 2 | 4)),
            "variant {k}: exit {code:?}: {}",
            stderr(&out)
        );
        assert!(
            !stderr(&out).contains("panicked"),
            "variant {k}: {}",
            stderr(&out)
        );
    }
}

#[test]
fn corridor_scenarios_are_written_and_benchmarked() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let out = camp(
        &[
            "scenario",
            "corridors",
            "--base",
            "0.5",
            "--seed",
            "4",
            "-o",
            "c.toml",
        ],
        dir.path(),
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let written = std::fs::read_to_string(dir.path().join("c.toml")).expect("written");
    assert_eq!(written.matches("[[obstacles]]").count(), 8);
    let plan = camp(
        &["plan", "c.toml", "--variant", "bidirectional", "--quiet"],
        dir.path(),
    );
    assert!(
        matches!(plan.status.code(), Some(0 | 4)),
        "{}",
        stderr(&plan)
    );
    let report = json(&camp(
        &[
            "bench",
            "plan",
            "--suite",
            "small",
            "--trials",
            "3",
            "--variant",
            "bidirectional",
            "--plot",
            "h.svg",
            "--json",
            "--quiet",
        ],
        dir.path(),
    ));
    let summary = &report["summaries"][0];
    for field in [
        "success_rate",
        "median_seconds",
        "mean_seconds",
        "p95_seconds",
        "mean_nodes",
        "outage_queries",
    ] {
        assert!(summary[field].is_number(), "{field}: {summary}");
    }
    assert_eq!(report["rows"].as_array().expect("rows").len(), 3);
    assert!(dir.path().join("h.svg").exists());
    assert_bad_input(
        dir.path(),
        &[
            (
                &["scenario", "corridors", "--base", "1.5"],
                "for '--base <BASE>'",
            ),
            (
                &["bench", "plan", "--trials", "0"],
                "for '--trials <TRIALS>'",
            ),
        ],
    );
}

#[test]
fn field_scenarios_follow_their_flags_repeat_by_seed_and_plan() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let write = |seed: &str, file: &str| {
        let args = [
            "scenario",
            "field",
            "--paths",
            "6",
            "--length",
            "8",
            "--spacing",
            "1.5",
            "--density",
            "0.25",
            "--seed",
            seed,
            "-o",
            file,
        ];
        let out = camp(&args, dir.path());
        assert!(out.status.success(), "{}", stderr(&out));
        std::fs::read_to_string(dir.path().join(file)).expect("written")
    };
    let first = write("3", "a.toml");
    assert_eq!(first, write("3", "b.toml"), "one seed, one scenario");
    assert_ne!(first, write("4", "c.toml"));
    let s = camp_coord::scenario::Scenario::parse(&first, camp_coord::scenario::Format::Toml)
        .expect("a scenario file");
    // 0.25 obstacles per m^2 on a field 8 m long and 6 x 1.5 m high.
    assert_eq!(s.obstacles.len(), (0.25_f64 * 8.0 * 9.0).round() as usize);
    assert_eq!(s.robots.len(), 6);
    assert!(s.world().is_ok());
    let plan = camp(
        &["plan", "a.toml", "--variant", "bidirectional", "--quiet"],
        dir.path(),
    );
    assert_eq!(plan.status.code(), Some(0), "{}", stderr(&plan));
    assert_bad_input(
        dir.path(),
        &[
            (
                &["scenario", "field", "--density", "2e6"],
                "for '--density <DENSITY>'",
            ),
            (
                &["scenario", "field", "--margin", "0"],
                "for '--margin <MARGIN>'",
            ),
            (
                &["scenario", "field", "--size", "20"],
                "size_m must be within [0.001, 8] m (the field's height, and its length less \
                 both margins), got 20 (set by --size)",
            ),
            (
                &[
                    "scenario",
                    "field",
                    "--paths",
                    "64",
                    "--spacing",
                    "0.1",
                    "--size",
                    "6.4",
                ],
                "do not fit between the paths (a smaller size_m or density_per_m2, or a larger \
                 spacing_m, leaves them room) (set by --size, --density and --spacing)",
            ),
            (
                &["scenario", "field", "--length", "1e6", "--paths", "64"],
                "density_per_m2 must be within [0, 0.00015625] per m^2 (at most 10000 obstacles",
            ),
        ],
    );
}

#[test]
fn the_exact_method_solves_fig_6_14_and_lists_its_topology_switches() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let fig = scenario("fig6_14.toml");
    let out = plan_exact(
        path_str(&fig),
        &["--explain", "cells.dot", "--quiet"],
        dir.path(),
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("solved in") && text.contains("gives up"),
        "{text}"
    );
    let plan = written_json(dir.path(), "p.json");
    assert_eq!(plan["method"], "exact");
    let switches = plan["switches"].as_array().expect("switches");
    // Three obstacles, one per corridor: each is passed in a cell without its corridor's link,
    // so every neighbour link is given up or established at some switch.
    for pair in [[0, 1], [1, 2], [2, 3]] {
        let pair = serde_json::json!([pair]);
        assert!(
            switches
                .iter()
                .any(|s| s["gives_up"] == pair || s["establishes"] == pair),
            "{pair} in {switches:?}"
        );
    }
    assert!(plan["stats"]["cells_explored"].as_u64().expect("cells") > 0);
    let dot = std::fs::read_to_string(dir.path().join("cells.dot")).expect("the graph");
    assert!(
        dot.starts_with("graph cells {") && dot.contains(" -- "),
        "{dot}"
    );
    let verdict = json(&camp(
        &["verify", path_str(&fig), "p.json", "--local", "--json"],
        dir.path(),
    ));
    assert_eq!(verdict["connected"], true);
}

#[test]
fn instances_infeasible_by_construction_exit_3_with_the_reason() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let paths = |n: usize| -> String {
        (0..n)
            .map(|k| format!("[[robots]]\npath = [[0.0, {k}.0], [10.0, {k}.0]]\n"))
            .collect()
    };
    // Two robots with a block between them; three robots, the lowest hugged by a wide block.
    let cases = [
        (
            "pair.toml",
            paths(2)
                + "[[obstacles]]\npolygon = [[4.0, 0.3], [6.0, 0.3], [6.0, 0.7], [4.0, 0.7]]\n",
            "no third robot",
        ),
        (
            "hug.toml",
            paths(3)
                + "[[obstacles]]\npolygon = [[2.0, 0.002], [8.0, 0.002], [8.0, 0.5], [2.0, 0.5]]\n",
            "can never get past obstacle 0",
        ),
    ];
    for (name, text, reason) in cases {
        std::fs::write(dir.path().join(name), text).expect("writable");
        let out = plan_exact(name, &["--explain", "g.json"], dir.path());
        assert_eq!(out.status.code(), Some(3), "{name}: {}", stderr(&out));
        assert!(
            stderr(&out).contains("infeasible, proved in"),
            "{}",
            stderr(&out)
        );
        let plan = written_json(dir.path(), "p.json");
        assert_eq!(plan["status"], "infeasible");
        assert!(plan["reason"].as_str().expect("a reason").contains(reason));
        let graph = written_json(dir.path(), "g.json");
        assert_eq!(graph["status"], "infeasible");
        assert!(graph["cells"].as_array().is_some_and(|c| !c.is_empty()));
    }
}

#[test]
fn a_start_out_of_local_connection_is_infeasible_for_every_method() {
    // Robot 0 sees robot 3 past the block, but neither neighbour: connected (a scenario must
    // be), not locally connected.
    let dir = tempfile::tempdir().expect("a temporary folder");
    let text = "[[robots]]\npath = [[0.0, 0.0], [10.0, 0.0]]\n\
                [[robots]]\npath = [[0.0, 1.0], [10.0, 1.0]]\n\
                [[robots]]\npath = [[0.0, 2.0], [10.0, 2.0]]\n\
                [[robots]]\npath = [[3.0, 3.0], [13.0, 3.0]]\n\
                [[obstacles]]\npolygon = [[-1.0, 0.3], [0.2, 0.3], [0.2, 0.7], [-1.0, 0.7]]\n";
    std::fs::write(dir.path().join("cut.toml"), text).expect("writable");
    for extra in [
        &["--method", "rrt", "--connectivity", "local"][..],
        &["--method", "exact"],
        &["--method", "exact", "--on-infeasible", "least-outage"],
        &["--method", "exact", "--explain", "g.json"],
    ] {
        let out = camp(
            &[&["plan", "cut.toml", "-o", "p.json"], extra].concat(),
            dir.path(),
        );
        assert_eq!(out.status.code(), Some(3), "{extra:?}: {}", stderr(&out));
        if extra.contains(&"--explain") {
            let text = stderr(&out);
            assert!(text.contains("--explain g.json: not written"), "{text}");
        }
        let plan = written_json(dir.path(), "p.json");
        assert_eq!(plan["status"], "infeasible", "{extra:?}");
        let reason = plan["reason"].as_str().expect("a reason");
        assert!(
            reason.starts_with("the start configuration is not locally connected")
                && reason.contains("obstacle 0")
                && reason.ends_with("so none keeps the connection"),
            "{extra:?}: {reason}"
        );
    }
    // Asked for the least outage, which needs connected ends, it is bad input.
    assert_bad_input(
        dir.path(),
        &[(
            &[
                "plan",
                "cut.toml",
                "--objective",
                "least-outage",
                "--method",
                "exact",
            ],
            "cut.toml: the start configuration is not locally connected",
        )],
    );
}

#[test]
fn a_relay_grazing_a_vertex_at_the_start_holds_its_robots_there() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let grazing = scenario("grazing_relay.toml");
    let out = plan_exact(path_str(&grazing), &["--explain", "g.json"], dir.path());
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let graph = written_json(dir.path(), "g.json");
    let held = serde_json::json!(["start", null, "start"]);
    assert!(
        graph["meetings"]
            .as_array()
            .is_some_and(|m| m.iter().any(|m| m["held"] == held)),
        "{graph}"
    );
    let plan = written_json(dir.path(), "p.json");
    // Robot 1 moves first while the grazing relay keeps robots 0 and 2 exactly at the start.
    let first = plan["waypoints"][1].as_array().expect("a waypoint");
    assert_eq!(
        (first[0].as_f64(), first[2].as_f64()),
        (Some(0.0), Some(0.0))
    );
    assert!(first[1].as_f64().is_some_and(|s| s > 0.5), "{first:?}");
    let verdict = json(&camp(
        &["verify", path_str(&grazing), "p.json", "--local", "--json"],
        dir.path(),
    ));
    assert_eq!(verdict["connected"], true);
}

#[test]
fn radio_margins_are_printed_per_link_and_radio_links_are_planned_and_verified() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let (walls, office) = (scenario("radio_walls.toml"), scenario("radio_relay.toml"));
    let at_start = json(&camp(
        &["radio", "margin", path_str(&walls), "--json"],
        dir.path(),
    ));
    let links = at_start["links"].as_array().expect("links");
    assert_eq!(links.len(), 3);
    // 0-1 through the 5 dB wall, open; 1-2 through the opaque one: infinite loss, null in JSON.
    assert_eq!(links[0]["walls"], serde_json::json!([0]));
    assert_eq!(links[0]["walls_db"], 5.0);
    assert!(links[0]["margin_db"].as_f64().is_some_and(|m| m > 0.0));
    assert_eq!(links[2]["walls"], serde_json::json!([1]));
    assert!(links[2]["margin_db"].is_null());
    assert_eq!(at_start["connected"], false);
    // Past the walls everyone hears everyone; the table says so too.
    let past = camp(
        &["radio", "margin", path_str(&walls), "--at", "5,5,5"],
        dir.path(),
    );
    let text = String::from_utf8(past.stdout).expect("UTF-8");
    assert!(
        text.contains("connected: yes; locally connected: yes"),
        "{text}"
    );
    assert!(text.starts_with("link ") && text.contains("0-2 "), "{text}");
    assert_bad_input(
        dir.path(),
        &[
            (
                &["radio", "margin", path_str(&walls), "--at", "5,5"],
                "--at 5,5: 2 values for 3 robots",
            ),
            (
                &["radio", "margin", path_str(&walls), "--at", "5,11,5"],
                "robot 1 at 11 m is off its path of 10 m",
            ),
            (
                &["radio", "margin", path_str(&scenario("fig6_4.toml"))],
                "there is no [radio] section",
            ),
            (
                &["plan", path_str(&walls)],
                "robots [2] cannot reach by radio robot 0",
            ),
            (
                &["plan", path_str(&office), "--method", "exact"],
                "its links are by radio ([radio]); the exact method decides links by line of \
                 sight only",
            ),
        ],
    );
    // Planned by radio, the plan verifies; a plan by sight alone leaves robot 1 out of range.
    let plan = camp(&["plan", path_str(&office), "-o", "radio.json"], dir.path());
    assert!(plan.status.success(), "{}", stderr(&plan));
    let verify = |plan: &str| camp(&["verify", path_str(&office), plan, "--json"], dir.path());
    assert_eq!(json(&verify("radio.json"))["connected"], true);
    let by_sight = std::fs::read_to_string(&office)
        .expect("readable")
        .replace("attenuation_db = 5.0\n", "");
    let by_sight = &by_sight[..by_sight.find("[radio]").expect("a radio section")];
    std::fs::write(dir.path().join("sight.toml"), by_sight).expect("writable");
    let plan = camp(&["plan", "sight.toml", "-o", "sight.json"], dir.path());
    assert!(plan.status.success(), "{}", stderr(&plan));
    let verdict = verify("sight.json");
    assert_eq!(verdict.status.code(), Some(3), "{}", stderr(&verdict));
    let verdict: serde_json::Value = serde_json::from_slice(&verdict.stdout).expect("JSON");
    let outages = verdict["outages"].as_array().expect("outages");
    assert!(outages.iter().all(|o| o["by_radio"] == true), "{verdict}");
    // Through 30 dB walls no plan stays connected; the least-outage plan's outages are the
    // verifier's, by radio.
    let thick = std::fs::read_to_string(&office)
        .expect("readable")
        .replace("attenuation_db = 5.0", "attenuation_db = 30.0");
    std::fs::write(dir.path().join("thick.toml"), thick).expect("writable");
    let least = camp(
        &[
            "plan",
            "thick.toml",
            "--objective",
            "least-outage",
            "--speeds",
            "1,1,1",
            "--max-nodes",
            "300",
            "-o",
            "least.json",
        ],
        dir.path(),
    );
    assert!(least.status.success(), "{}", stderr(&least));
    let plan = written_json(dir.path(), "least.json");
    assert_eq!(plan["status"], "least_outage");
    let verdict = camp(
        &["verify", "thick.toml", "least.json", "--json"],
        dir.path(),
    );
    let verdict: Value = serde_json::from_slice(&verdict.stdout).expect("JSON");
    assert_eq!(verdict["outages"], plan["outages"]);
    let outages = plan["outages"].as_array().expect("outages");
    assert!(!outages.is_empty() && outages.iter().all(|o| o["by_radio"] == true));
}

#[test]
fn scenarios_outside_the_restricted_problem_are_refused_with_what_breaks_it() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    std::fs::write(
        dir.path().join("across.toml"),
        "[[robots]]\npath = [[0.0, 0.0], [10.0, 0.0]]\n[[robots]]\npath = [[0.0, 1.0], [10.0, 1.0]]\n\
         [[obstacles]]\npolygon = [[12.0, 0.5], [13.0, 0.5], [13.0, 1.5], [12.0, 1.5]]\n",
    )
    .expect("writable");
    let fig = scenario("fig6_4.toml");
    assert_bad_input(
        dir.path(),
        &[
            (
                &["plan", path_str(&fig), "--method", "exact"],
                "robot 0's path is not straight",
            ),
            (
                &["plan", "across.toml", "--method", "exact"],
                "obstacle 0 reaches the line of robot 1's path",
            ),
            (
                &[
                    "plan",
                    path_str(&scenario("fig6_14.toml")),
                    "--method",
                    "exact",
                    "--connectivity",
                    "general",
                ],
                "local connectivity",
            ),
            (
                &["plan", path_str(&fig), "--explain", "g.json"],
                "belong to --method exact",
            ),
        ],
    );
}

#[test]
fn the_viewer_is_one_offline_file_and_refuses_plans_of_another_world() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let (fig4, fig14) = (scenario("fig6_4.toml"), scenario("fig6_14.toml"));
    let out = camp(
        &[
            "plan",
            path_str(&fig14),
            "--method",
            "exact",
            "-o",
            "p.json",
        ],
        dir.path(),
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let out = camp(
        &["view", path_str(&fig14), "p.json", "-o", "v.html"],
        dir.path(),
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let html = std::fs::read_to_string(dir.path().join("v.html")).expect("the page");
    // Self-contained: no scripts, styles or images fetched from anywhere.
    for fetch in ["src=", "href=", "http://", "https://", "@import", "url("] {
        let allowed = "http://www.w3.org/2000/svg";
        assert!(
            html.replace(allowed, "").matches(fetch).count() == 0,
            "the page refers to {fetch}"
        );
    }
    assert_bad_input(
        dir.path(),
        &[
            (
                &["view", path_str(&fig4), "p.json", "-o", "w.html"],
                "p.json: waypoint 0 has 4 entries, but the world has 3 robots",
            ),
            (
                &["view", path_str(&fig4), "-o", "w.html", "--grid", "1"],
                "--grid must be 2 to 100 for 3 robots, got 1",
            ),
            (
                &["view", path_str(&fig4), "-o", "w.html", "--speeds", "1,2"],
                "--speeds has 2 values for 3 robots",
            ),
            (&["view", path_str(&fig4)], "--output"),
        ],
    );
}

#[test]
fn plans_are_drawn_as_snapshots_and_in_configuration_space() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let (fig4, fig14) = (scenario("fig6_4.toml"), scenario("fig6_14.toml"));
    let out = camp(
        &[
            "plan",
            path_str(&fig4),
            "--seed",
            "1",
            "--quiet",
            "--plot",
            "shots.svg",
            "--plot",
            "shots.png",
            "--plot-cspace",
            "c.png",
        ],
        dir.path(),
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let svg = std::fs::read_to_string(dir.path().join("shots.svg")).expect("the SVG");
    // Eight panels, one caption each, from t = 0 to the end.
    assert_eq!(svg.matches("t = ").count(), 8, "{}", &svg[..200]);
    assert!(svg.contains("t = 0.0 s"));
    for png in ["shots.png", "c.png"] {
        let bytes = std::fs::read(dir.path().join(png)).expect("the PNG");
        assert_eq!(&bytes[1..4], b"PNG", "{png}");
    }
    let out = camp(
        &[
            "plan",
            path_str(&fig14),
            "--method",
            "exact",
            "--plot",
            "x.svg",
        ],
        dir.path(),
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let svg = std::fs::read_to_string(dir.path().join("x.svg")).expect("the SVG");
    // The start, one panel per switch (four for Fig 6.14's plan), the goal.
    let texts: Vec<&str> = svg.lines().map(str::trim).collect();
    assert!(texts.contains(&"start") && texts.contains(&"goal"));
    let switches = texts
        .iter()
        .filter(|t| t.contains(" -&gt; ") || t.contains(" -> "));
    assert_eq!(switches.count(), 4);
    assert_bad_input(
        dir.path(),
        &[
            (
                &["plan", path_str(&fig4), "--plot", "no/such/folder/x.svg"],
                "no/such/folder/x.svg: cannot write: there is no folder no/such/folder",
            ),
            (
                &["plan", path_str(&fig4), "--plot", "x.jpg"],
                "invalid value 'x.jpg' for '--plot <FILE>': figures are written as .svg or .png",
            ),
            (
                &["plan", path_str(&fig4), "--plot-cspace", "x.pdf"],
                "'--plot-cspace <FILE>'",
            ),
        ],
    );
    assert!(!dir.path().join("x.jpg").exists());
}

#[test]
fn a_configuration_space_it_cannot_draw_is_skipped_with_a_warning() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let fig14 = scenario("fig6_14.toml");
    let out = camp(
        &[
            "plan",
            path_str(&fig14),
            "--method",
            "exact",
            "-o",
            "p.json",
            "--plot",
            "x.svg",
            "--plot-cspace",
            "c.svg",
        ],
        dir.path(),
    );
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("warning: --plot-cspace draws 2 or 3 robots; this scenario has 4"),
        "{}",
        stderr(&out)
    );
    assert!(dir.path().join("p.json").exists() && dir.path().join("x.svg").exists());
    assert!(!dir.path().join("c.svg").exists());
}

/// `file`'s scenario with every coordinate multiplied by `factor`, written to `dir/name`.
fn scaled(file: &str, factor: f64, dir: &Path, name: &str) {
    use camp_coord::scenario::{Format, Scenario};
    let text = std::fs::read_to_string(scenario(file)).expect("the scenario");
    let mut s = Scenario::parse(&text, Format::Toml).expect("valid");
    let scale = |points: &mut Vec<[f64; 2]>| {
        points
            .iter_mut()
            .for_each(|p| *p = [p[0] * factor, p[1] * factor]);
    };
    s.robots.iter_mut().for_each(|r| scale(&mut r.path));
    s.obstacles.iter_mut().for_each(|o| scale(&mut o.polygon));
    std::fs::write(dir.join(name), s.to_toml()).expect("writable");
}

#[test]
fn numbers_too_large_for_a_flag_are_refused_naming_it() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let fig = scenario("fig6_4.toml");
    let huge = "99999999999999999999";
    let max = "18446744073709551615";
    assert_bad_input(
        dir.path(),
        &[
            (
                &["plan", path_str(&fig), "--time-limit", "1e308"],
                "for '--time-limit <TIME_LIMIT>'",
            ),
            (
                &["plan", path_str(&fig), "--time-limit", huge],
                "for '--time-limit <TIME_LIMIT>'",
            ),
            (
                &["bench", "plan", "--time-limit", "1e308"],
                "for '--time-limit <TIME_LIMIT>'",
            ),
            (
                &["bench", "exact", "--time-limit", huge],
                "for '--time-limit <TIME_LIMIT>'",
            ),
            (
                &["scenario", "corridors", "--triangles", max],
                "for '--triangles <TRIANGLES>'",
            ),
            (
                &["scenario", "corridors", "--obstacles", max],
                "for '--obstacles <OBSTACLES>'",
            ),
            (
                &["scenario", "corridors", "--spacing", "1e-6"],
                "for '--spacing <SPACING>'",
            ),
            (
                &["scenario", "corridors", "--spacing", "1e6"],
                "spacing_m must be within [0.001, 250000] m for 5 paths",
            ),
            (
                &[
                    "trajectory",
                    path_str(&fig),
                    "p.json",
                    "--speeds",
                    "1e-308,1,1",
                ],
                "for '--speeds <SPEEDS>'",
            ),
            (
                &["view", path_str(&fig), "-o", "v.html", "--speed", "1e-308"],
                "for '--speed <SPEED>'",
            ),
        ],
    );
}

#[test]
fn corridors_that_cannot_be_drawn_are_refused_with_the_count_of_draws() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let started = std::time::Instant::now();
    assert_bad_input(
        dir.path(),
        &[(
            &["scenario", "corridors", "--spacing", "100"],
            "none of 100000 random scenarios could be used: 100000 had the start or goal \
             configuration disconnected",
        )],
    );
    assert!(started.elapsed().as_secs() < 60, "{:?}", started.elapsed());
}

#[test]
fn coordinates_beyond_the_bound_are_refused_and_those_within_it_plan() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    std::fs::write(
        dir.path().join("far.toml"),
        "[[robots]]\npath = [[0.0, 0.0], [10.0, 1e15]]\n[[robots]]\npath = [[0.0, 2.0], [10.0, 2.0]]\n",
    )
    .expect("writable");
    scaled("fig6_4.toml", 1e80, dir.path(), "huge.toml");
    assert_bad_input(
        dir.path(),
        &[
            (
                &["plan", "far.toml"],
                "robots[0].path: vertex 1 at [10.0, 1000000000000000.0] lies beyond +-1e6 m",
            ),
            (&["plan", "huge.toml"], "lies beyond +-1e6 m"),
        ],
    );
    // Up to the bound both planners work: Fig 6.4 (9 m) and Fig 6.15 (10 m) scaled by 1e5.
    scaled("fig6_4.toml", 1e5, dir.path(), "big4.toml");
    scaled("fig6_15.toml", 1e5, dir.path(), "big15.toml");
    for args in [
        &["plan", "big4.toml", "-o", "p4.json", "--quiet"][..],
        &[
            "plan",
            "big15.toml",
            "--method",
            "exact",
            "-o",
            "p15.json",
            "--quiet",
        ],
    ] {
        let out = camp(args, dir.path());
        assert!(out.status.success(), "{args:?}: {}", stderr(&out));
    }
    let verdict = json(&camp(
        &["verify", "big15.toml", "p15.json", "--local", "--json"],
        dir.path(),
    ));
    assert_eq!(verdict["connected"], true);
}

#[test]
fn a_third_coordinate_is_refused_naming_file_field_and_value() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let fig = std::fs::read_to_string(scenario("fig6_4.toml")).expect("the scenario");
    std::fs::write(
        dir.path().join("z.toml"),
        fig.replacen("[6.0, 0.0]", "[6.0, 0.0, 5.0]", 1),
    )
    .expect("writable");
    std::fs::write(
        dir.path().join("z.json"),
        r#"{"robots": [{"path": [[0, 0, 1], [1, 0]]}]}"#,
    )
    .expect("writable");
    let office = include_str!("../../../scenarios/office.toml");
    std::fs::write(
        dir.path().join("station.toml"),
        office.replacen(
            "base_station = [-6.0, 5.0]",
            "base_station = [-6.0, 5.0, 2.0]",
            1,
        ),
    )
    .expect("writable");
    assert_bad_input(
        dir.path(),
        &[
            (
                &["plan", "z.toml"],
                "path[1]: a point is [x, y] in metres, got 3 numbers [6.0, 0.0, 5.0]",
            ),
            (&["plan", "z.json"], "z.json: "),
            (
                &["plan", "z.json"],
                "path[0]: a point is [x, y] in metres, got 3 numbers",
            ),
            (
                &["demo", "--scenario", "station.toml", "--out", "d"],
                "station.toml: TOML parse error at line 7",
            ),
            (
                &["demo", "--scenario", "station.toml", "--out", "d"],
                "base_station: a point is [x, y] in metres, got 3 numbers [-6.0, 5.0, 2.0]",
            ),
        ],
    );
}

#[test]
fn every_missing_field_of_a_file_is_reported_at_once_with_its_line() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    std::fs::write(
        dir.path().join("bare.toml"),
        "name = \"bare\"\n\n[radio]\nseed = 3\n\n[[robots]]\nbase_link = true\n\n[[robots]]\n\
         path = [[0.0, 0.0], [1.0, 0.0]]\n\n[[obstacles]]\n",
    )
    .expect("writable");
    std::fs::write(
        dir.path().join("holes.toml"),
        "[[robots]]\n[[robots]]\npath = [[0.0, 2.0], [1.0, 2.0]]\n[[obstacles]]\n",
    )
    .expect("writable");
    assert_bad_input(
        dir.path(),
        &[
            (
                &["demo", "--scenario", "bare.toml", "--out", "d"],
                "bare.toml: top level: missing base_station; robots[0] (line 6): missing path; \
                 obstacles[0] (line 12): missing polygon",
            ),
            (
                &["plan", "holes.toml"],
                "holes.toml: robots[0] (line 1): missing path; obstacles[0] (line 4): missing \
                 polygon",
            ),
        ],
    );
}

#[test]
fn outputs_never_overwrite_an_input_or_each_other() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let text = std::fs::read_to_string(scenario("fig6_4.toml")).expect("the scenario");
    std::fs::write(dir.path().join("s.toml"), &text).expect("writable");
    let out = camp(&["plan", "s.toml", "-o", "p.json", "--quiet"], dir.path());
    assert!(out.status.success(), "{}", stderr(&out));
    let plan = std::fs::read(dir.path().join("p.json")).expect("the plan");
    std::fs::write(dir.path().join("robot_1.csv"), &plan).expect("writable");
    std::fs::create_dir(dir.path().join("sub")).expect("a folder");
    assert_bad_input(
        dir.path(),
        &[
            (
                &["plan", "s.toml", "-o", "./s.toml"],
                "--output ./s.toml is the scenario, which this command reads",
            ),
            (
                &["plan", "s.toml", "-o", "x.svg", "--plot", "sub/../x.svg"],
                "--plot sub/../x.svg is also written by --output",
            ),
            (
                &["view", "s.toml", "p.json", "-o", "p.json"],
                "--output p.json is the plan, which this command reads",
            ),
            (
                &["trajectory", "s.toml", "robot_1.csv", "-o", "."],
                "--output ./robot_1.csv is the plan, which this command reads",
            ),
            (
                &["demo", "--scenario", "d/summary.json", "--out", "d"],
                "--out d/summary.json is the mission file",
            ),
        ],
    );
    assert_eq!(
        std::fs::read_to_string(dir.path().join("s.toml")).expect("kept"),
        text
    );
    assert_eq!(
        std::fs::read(dir.path().join("p.json")).expect("kept"),
        plan
    );
}

#[test]
fn a_local_outage_names_the_links_down_and_what_blocks_them() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let fig = scenario("fig6_14.toml");
    // The RRT keeps general connectivity only; somewhere it breaks local connectivity.
    let out = camp(
        &[
            "plan",
            path_str(&fig),
            "--seed",
            "1",
            "-o",
            "p.json",
            "--quiet",
        ],
        dir.path(),
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let out = camp(&["verify", path_str(&fig), "p.json", "--local"], dir.path());
    let text = stderr(&out);
    assert_eq!(out.status.code(), Some(3), "{text}");
    assert!(
        text.contains("neighbour links ") && text.contains("(blocked by obstacle "),
        "{text}"
    );
    assert!(!text.contains("robots []"), "{text}");
}

#[test]
fn plans_without_timing_are_identical_byte_for_byte() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let fig = scenario("fig6_4.toml");
    for name in ["a.json", "b.json"] {
        let out = camp(
            &[
                "plan",
                path_str(&fig),
                "--seed",
                "5",
                "--no-timing",
                "-o",
                name,
            ],
            dir.path(),
        );
        assert!(out.status.success(), "{}", stderr(&out));
    }
    let a = std::fs::read(dir.path().join("a.json")).expect("written");
    assert_eq!(
        a,
        std::fs::read(dir.path().join("b.json")).expect("written")
    );
    let plan: serde_json::Value = serde_json::from_slice(&a).expect("JSON");
    assert!(plan["stats"].get("seconds").is_none() && plan["stats"]["nodes"].is_number());
}

#[test]
fn without_an_output_file_the_plan_goes_to_stdout_and_the_summary_to_stderr() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let out = camp(
        &["plan", path_str(&scenario("fig6_4.toml")), "--quiet"],
        dir.path(),
    );
    let plan = json(&out);
    assert_eq!(plan["status"], "solved");
    assert!(stderr(&out).contains("solved in"), "{}", stderr(&out));
    let help = camp(&["plan", "--help"], dir.path());
    let help = String::from_utf8_lossy(&help.stdout);
    assert!(
        help.contains("without it the plan goes to stdout"),
        "{help}"
    );
}

#[test]
fn a_plan_of_another_tool_is_verified_and_shown_under_its_own_name() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let fig = scenario("fig6_4.toml");
    let plan = json(&camp(&["plan", path_str(&fig), "--quiet"], dir.path()));
    let foreign = serde_json::json!({
        "status": "solved",
        "method": "Their Planner 2.0",
        "waypoints": plan["waypoints"],
    });
    std::fs::write(dir.path().join("theirs.json"), foreign.to_string()).expect("writable");
    let verdict = json(&camp(
        &["verify", path_str(&fig), "theirs.json", "--json"],
        dir.path(),
    ));
    assert_eq!(verdict["connected"], true);
    let out = camp(
        &["view", path_str(&fig), "theirs.json", "-o", "v.html"],
        dir.path(),
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let html = std::fs::read_to_string(dir.path().join("v.html")).expect("the page");
    assert!(html.contains("Their Planner 2.0's plan"));
}

#[test]
fn the_help_documents_exit_codes_and_the_trajectory_columns() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let help = camp(&["--help"], dir.path());
    let help = String::from_utf8_lossy(&help.stdout);
    assert!(
        help.contains("Exit codes:") && help.contains("3  a proven negative answer"),
        "{help}"
    );
    let help = camp(&["trajectory", "--help"], dir.path());
    let help = String::from_utf8_lossy(&help.stdout);
    for column in [
        "time_s",
        "arc_length_m",
        "x_m",
        "y_m",
        "speed_m_per_s (its speed from this row until the next",
    ] {
        assert!(help.contains(column), "{column}: {help}");
    }
}

#[test]
fn the_time_limit_counts_the_verification_of_the_plan() {
    // 64 parallel paths with 300 triangles below them all: the exact planner ignores those
    // (one cell, a few milliseconds) but the verifier checks every pair of robots against each
    // of them, which takes far longer than the limit.
    let dir = tempfile::tempdir().expect("a temporary folder");
    let mut text: String = (0..64)
        .map(|k| format!("[[robots]]\npath = [[0.0, {k}.0], [10.0, {k}.0]]\n"))
        .collect();
    for i in 0..300 {
        let x = f64::from(i) * 0.03;
        text += &format!(
            "[[obstacles]]\npolygon = [[{x}, -2.0], [{}, -2.0], [{x}, -1.99]]\n",
            x + 0.01
        );
    }
    std::fs::write(dir.path().join("below.toml"), text).expect("writable");
    for method in ["exact", "rrt"] {
        let started = std::time::Instant::now();
        let out = camp(
            &[
                "plan",
                "below.toml",
                "--method",
                method,
                "--time-limit",
                "1",
                "-o",
                "p.json",
                "--quiet",
            ],
            dir.path(),
        );
        let elapsed = started.elapsed().as_secs_f64();
        assert_eq!(out.status.code(), Some(4), "{method}: {}", stderr(&out));
        assert!(
            stderr(&out).contains("ran out while verifying"),
            "{method}: {}",
            stderr(&out)
        );
        assert!(elapsed < 6.0, "{method}: {elapsed} s for a limit of 1 s");
        let plan = written_json(dir.path(), "p.json");
        assert_eq!(plan["status"], "gave_up");
    }
}

/// A `camp bench` JSON report without the times, which alone differ between two runs.
fn untimed(report: &Value) -> Value {
    let mut report = report.clone();
    let timings = [
        "seconds",
        "outage_seconds",
        "median_seconds",
        "mean_seconds",
        "p95_seconds",
        "max_seconds",
        "outage_queries_per_second",
        "mean_query_us",
        "median_query_us",
    ];
    for part in ["rows", "summaries"] {
        for item in report[part].as_array_mut().expect("rows and summaries") {
            let item = item.as_object_mut().expect("an object");
            let fields = item.len();
            item.retain(|key, _| !timings.contains(&key.as_str()));
            assert!(item.len() < fields, "times in {item:?}");
        }
    }
    report
}

/// Runs `camp args --shard I/4` for I = 1..4 in `dir`, writing `shard-I.json`; their names, out
/// of order.
fn four_shards(args: &[&str], dir: &Path) -> Vec<String> {
    let mut names = Vec::new();
    for i in [3, 1, 4, 2] {
        let shard = format!("{i}/4");
        let mut sharded = args.to_vec();
        sharded.extend(["--shard", &shard]);
        let out = camp(&sharded, dir);
        assert!(out.status.success(), "{shard}: {}", stderr(&out));
        let name = format!("shard-{i}.json");
        std::fs::write(dir.join(&name), &out.stdout).expect("writable");
        names.push(name);
    }
    names
}

/// `files` as arguments.
fn files_of(files: &[String]) -> Vec<&str> {
    files.iter().map(String::as_str).collect()
}

/// `camp bench merge` of `files` with `extra` flags.
fn merge(files: &[String], extra: &[&str], dir: &Path) -> std::process::Output {
    camp(
        &[&["bench", "merge"], &files_of(files)[..], extra].concat(),
        dir,
    )
}

#[test]
fn bench_plan_shards_merge_into_what_the_whole_run_prints() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let args = [
        "bench",
        "plan",
        "--suite",
        "large",
        "--paths",
        "3,4",
        "--trials",
        "3",
        "--max-nodes",
        "3000",
        "--quiet",
    ];
    let with = |extra: &[&'static str]| [&args[..], extra].concat();
    let whole = json(&camp(&with(&["--json", "--csv", "whole.csv"]), dir.path()));
    let files = four_shards(&args, dir.path());
    let merged = json(&merge(
        &files,
        &["--json", "--csv", "merged.csv", "--cost-plot", "cost.svg"],
        dir.path(),
    ));
    assert_eq!(untimed(&merged), untimed(&whole));
    assert_eq!(merged["rows"].as_array().expect("rows").len(), 6);
    assert!(dir.path().join("cost.svg").exists());
    // The CSV's columns but the two times (seconds, outage_seconds).
    let csv = |name: &str| -> Vec<String> {
        let text = std::fs::read_to_string(dir.path().join(name)).expect("written");
        text.lines()
            .map(|l| {
                let cells: Vec<&str> = l.split(',').collect();
                [&cells[..6], &cells[7..11], &cells[12..]]
                    .concat()
                    .join(",")
            })
            .collect()
    };
    assert_eq!(csv("merged.csv"), csv("whole.csv"));
    // The text: each team size's first line (trials solved) is free of times.
    let text = |out: std::process::Output| -> Vec<String> {
        assert!(out.status.success(), "{}", stderr(&out));
        let text = String::from_utf8_lossy(&out.stdout).into_owned();
        text.lines().step_by(3).map(String::from).collect()
    };
    let firsts = text(merge(&files, &[], dir.path()));
    assert_eq!(firsts, text(camp(&args, dir.path())));
    assert_eq!(firsts.len(), 2);
    // What the whole run refuses, the merge refuses too; a shard run refuses the whole's
    // outputs.
    let refused = merge(&files, &["--plot", "h.svg"], dir.path());
    assert_eq!(refused.status.code(), Some(2), "{}", stderr(&refused));
    assert!(stderr(&refused).contains("--cost-plot for a sweep"));
    assert_bad_input(
        dir.path(),
        &[
            (
                &with(&["--shard", "1/4", "--csv", "r.csv"]),
                "give --csv to `camp bench merge`",
            ),
            (&with(&["--shard", "5/4"]), "for '--shard <I/N>'"),
            (&with(&["--shard", "0/4"]), "within 1..=4"),
            (&with(&["--shard", "x"]), "expected I/N"),
            (
                &[
                    &["bench", "merge"],
                    &files_of(&files)[..],
                    &["--csv", "shard-1.json"],
                ]
                .concat(),
                "is a shard file, which this command reads",
            ),
        ],
    );
}

#[test]
fn bench_exact_shards_merge_into_what_the_whole_run_prints() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let args = [
        "bench",
        "exact",
        "--paths",
        "3",
        "--obstacles",
        "2,4",
        "--base",
        "0.7",
        "--trials",
        "3",
        "--crosscheck",
        "500",
        "--quiet",
    ];
    let whole = json(&camp(&[&args[..], &["--json"]].concat(), dir.path()));
    let files = four_shards(&args, dir.path());
    let merged = json(&merge(&files, &["--json"], dir.path()));
    assert_eq!(untimed(&merged), untimed(&whole));
    assert_eq!(merged["summaries"].as_array().expect("summaries").len(), 2);
    // The text: the header and the cross-checks' lines are free of times.
    let text = |out: std::process::Output| -> Vec<String> {
        assert!(out.status.success(), "{}", stderr(&out));
        let text = String::from_utf8_lossy(&out.stdout).into_owned();
        text.lines()
            .filter(|l| l.starts_with("paths") || l.contains("RRT"))
            .map(String::from)
            .collect()
    };
    let lines = text(merge(&files, &[], dir.path()));
    assert_eq!(lines, text(camp(&args, dir.path())));
    assert_eq!(lines.len(), 3);
    assert_bad_input(
        dir.path(),
        &[
            (
                &["bench", "merge", &files[0], "--plot", "h.svg"],
                "--plot draws `camp bench plan`'s results",
            ),
            (
                &[&args[..], &["--shard", "2/3", "--json"]].concat(),
                "give --json to `camp bench merge`",
            ),
        ],
    );
}

#[test]
fn bad_merges_exit_2_naming_the_file_and_what_is_wrong() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let args = ["bench", "plan", "--paths", "3", "--trials", "2", "--quiet"];
    four_shards(&args, dir.path());
    let other = camp(
        &[&args[..], &["--seed", "1", "--shard", "2/4"]].concat(),
        dir.path(),
    );
    std::fs::write(dir.path().join("seed-1.json"), &other.stdout).expect("writable");
    std::fs::copy(
        dir.path().join("shard-2.json"),
        dir.path().join("again.json"),
    )
    .expect("copy");
    std::fs::write(
        dir.path().join("garbage.json"),
        "{\"command\": \"bench plan\"",
    )
    .expect("w");
    let exact_shard = camp(
        &[
            "bench",
            "exact",
            "--paths",
            "3",
            "--obstacles",
            "2",
            "--trials",
            "1",
            "--shard",
            "1/1",
            "--quiet",
        ],
        dir.path(),
    );
    std::fs::write(dir.path().join("exact.json"), &exact_shard.stdout).expect("writable");
    let [one, two, three, four] = [
        "shard-1.json",
        "shard-2.json",
        "shard-3.json",
        "shard-4.json",
    ];
    assert_bad_input(
        dir.path(),
        &[
            (
                &["bench", "merge", one, two, four],
                "shard 3/4 missing: 3 of 4 given",
            ),
            (
                &["bench", "merge", one, two, three, four, "again.json"],
                "again.json is shard 2/4, and so is shard-2.json",
            ),
            (
                &["bench", "merge", one, "seed-1.json", three, four],
                "seed-1.json is a shard of another experiment than shard-1.json",
            ),
            (
                &["bench", "merge", one, "garbage.json"],
                "garbage.json: not a shard file",
            ),
            (
                &["bench", "merge", "absent.json"],
                "absent.json: cannot read",
            ),
            (
                &["bench", "merge", one, "exact.json"],
                "exact.json of `camp bench exact`",
            ),
        ],
    );
}

/// Two robots on y = 0 and y = 2, 9 m and `top` m long, with the square wall [4, 5] x
/// [0.5, 1.5] between them, and the straight dash to the goal, in `dir`.
fn walled_dash(dir: &Path, top: f64) {
    let scenario = format!(
        "[[robots]]\npath = [[0.0, 0.0], [9.0, 0.0]]\n\n[[robots]]\npath = [[0.0, 2.0], \
         [{top}, 2.0]]\n\n[[obstacles]]\npolygon = [[4.0, 0.5], [5.0, 0.5], [5.0, 1.5], \
         [4.0, 1.5]]\n"
    );
    std::fs::write(dir.join("walled.toml"), scenario).expect("writable");
    let plan = format!(r#"{{"status":"solved","method":"mine","waypoints":[[0,0],[9,{top}]]}}"#);
    std::fs::write(dir.join("dash.json"), plan).expect("writable");
}

#[test]
fn verify_measures_every_outage_at_the_speed_bounds() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    walled_dash(dir.path(), 9.0);
    // At 1 m/s the line from (t, 0) to (t, 2) crosses the wall for 4 s < t < 5 s.
    let out = camp(
        &["verify", "walled.toml", "dash.json", "--json"],
        dir.path(),
    );
    assert_eq!(out.status.code(), Some(3), "{}", stderr(&out));
    let v: Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    assert_eq!(
        (&v["connected"], &v["segments"], &v["tests"]),
        (&false.into(), &1.into(), &0.into())
    );
    assert!(
        v["outage"].as_str().is_some_and(|s| s.contains("cut off")),
        "{v}"
    );
    let outages = v["outages"].as_array().expect("a list");
    assert_eq!(outages.len(), 1, "{v}");
    let o = &outages[0];
    let close = |field: &str, x: f64| (o[field].as_f64().expect("a number") - x).abs() < 1e-9;
    assert!(close("start_s", 4.0) && close("duration_s", 1.0), "{o}");
    assert_eq!(o["cut_off"], serde_json::json!([1]));
    assert_eq!(o["down"], serde_json::json!([[0, 1]]));
    assert_eq!(o["obstacles"], serde_json::json!([0]));
    // At 2 m/s it lasts half as long; the text says so on one line per outage.
    let out = camp(
        &["verify", "walled.toml", "dash.json", "--speed", "2"],
        dir.path(),
    );
    assert_eq!(out.status.code(), Some(3), "{}", stderr(&out));
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        text,
        "outage from 2.000000 s to 2.500000 s (0.500000 s): robots [1] cut off from robot 0; \
         links 0-1 down, blocked by obstacle 0\n"
    );
    assert!(
        stderr(&out).contains("outage on segment 0"),
        "{}",
        stderr(&out)
    );
    // Staggered: robot 1 runs 18 m at 2 m/s, so it is at (2 t, 2), cut for 16/7 s < t < 4 s.
    walled_dash(dir.path(), 18.0);
    let out = camp(
        &[
            "verify",
            "walled.toml",
            "dash.json",
            "--json",
            "--speeds",
            "1,2",
        ],
        dir.path(),
    );
    let v: Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    let o = &v["outages"][0];
    let start = o["start_s"].as_f64().expect("a number");
    let duration = o["duration_s"].as_f64().expect("a number");
    assert!(
        (start - 16.0 / 7.0).abs() < 1e-9 && (duration - 12.0 / 7.0).abs() < 1e-9,
        "{o}"
    );
    assert_bad_input(
        dir.path(),
        &[
            (
                &["verify", "walled.toml", "dash.json", "--speeds", "1"],
                "--speeds has 1 values",
            ),
            (
                &["verify", "walled.toml", "dash.json", "--speed", "0"],
                "--speed",
            ),
        ],
    );
    // A connected plan: an empty list, exit 0.
    let fig = scenario("fig6_4.toml");
    let plan = [
        "plan",
        path_str(&fig),
        "--seed",
        "3",
        "-o",
        "p.json",
        "--quiet",
    ];
    assert!(camp(&plan, dir.path()).status.success());
    let v = json(&camp(
        &["verify", path_str(&fig), "p.json", "--json"],
        dir.path(),
    ));
    assert_eq!(
        (&v["connected"], &v["outages"]),
        (&true.into(), &serde_json::json!([]))
    );
}

#[test]
fn least_outage_plans_are_written_with_their_outages_and_keep_the_exit_codes() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    walled_dash(dir.path(), 9.0);
    let number = |v: &Value| v.as_f64().expect("a number");
    // Two robots behind a wall at 1 and 2 m/s: the least outage is 1 / 1.25 = 0.8 s (the
    // line of sight must clear both of the wall's edges, 1 m apart, while the robots' mean
    // weighted 3:1 moves at most 1.25 m/s). The exact method proves it optimal: exit 0.
    let out = camp(
        &[
            "plan",
            "walled.toml",
            "--method",
            "exact",
            "--objective",
            "least-outage",
            "--speeds",
            "1,2",
            "-o",
            "least.json",
        ],
        dir.path(),
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let plan = written_json(dir.path(), "least.json");
    assert_eq!(
        (&plan["status"], &plan["objective"], &plan["speeds"]),
        (
            &"least_outage".into(),
            &"least-outage".into(),
            &serde_json::json!([1.0, 2.0])
        )
    );
    let outages = plan["outages"].as_array().expect("a list");
    assert_eq!(outages.len(), 1, "{plan}");
    assert!(
        (number(&outages[0]["duration_s"]) - 0.8).abs() < 1e-7,
        "{plan}"
    );
    assert!(
        (number(&plan["lower_bound_s"]) - 0.8).abs() < 1e-7,
        "{plan}"
    );
    let summary = String::from_utf8_lossy(&out.stdout);
    assert!(summary.contains("longest outage 0.800000 s"), "{summary}");
    // camp verify measures the same outage on its own; camp trajectory times the plan.
    let out = camp(
        &[
            "verify",
            "walled.toml",
            "least.json",
            "--speeds",
            "1,2",
            "--json",
        ],
        dir.path(),
    );
    assert_eq!(out.status.code(), Some(3), "{}", stderr(&out));
    let verdict: Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert_eq!(verdict["outages"].as_array().map(Vec::len), Some(1));
    let measured = number(&verdict["outages"][0]["duration_s"]);
    assert!((measured - 0.8).abs() < 1e-7, "{verdict}");
    // Without speeds, verify times the plan at the plan's own.
    let out = camp(
        &["verify", "walled.toml", "least.json", "--json"],
        dir.path(),
    );
    let own: Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert_eq!(own["outages"], verdict["outages"]);
    let out = camp(&["trajectory", "walled.toml", "least.json"], dir.path());
    assert!(out.status.success(), "{}", stderr(&out));
    // Without the objective, the exact method proves infeasibility (exit 3); asked to, it
    // then writes the least-outage plan with the reason, and still exits 3.
    let out = camp(
        &[
            "plan",
            "walled.toml",
            "--method",
            "exact",
            "--on-infeasible",
            "least-outage",
            "-o",
            "after.json",
        ],
        dir.path(),
    );
    assert_eq!(out.status.code(), Some(3), "{}", stderr(&out));
    let after = written_json(dir.path(), "after.json");
    assert_eq!(after["status"], "least_outage");
    assert!(
        after["reason"]
            .as_str()
            .is_some_and(|r| r.contains("can never get past")),
        "{after}"
    );
    assert!(
        stderr(&out).contains("the least-outage plan (optimal)"),
        "{}",
        stderr(&out)
    );
    // The anytime search under general connectivity: the best plan within its node budget, whose
    // outages camp verify measures alike; a connected scenario gets a connected plan.
    let out = camp(
        &[
            "plan",
            "walled.toml",
            "--objective",
            "least-outage",
            "--max-nodes",
            "1500",
            "--speeds",
            "1,2",
            "-o",
            "rrt.json",
        ],
        dir.path(),
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let rrt = written_json(dir.path(), "rrt.json");
    assert_eq!(
        (&rrt["method"], &rrt["status"]),
        (&"rrt".into(), &"least_outage".into())
    );
    let longest = rrt["outages"]
        .as_array()
        .expect("a list")
        .iter()
        .map(|o| number(&o["duration_s"]))
        .fold(0.0, f64::max);
    assert!((0.8 - 1e-7..0.88).contains(&longest), "{rrt}");
    let out = camp(
        &[
            "verify",
            "walled.toml",
            "rrt.json",
            "--speeds",
            "1,2",
            "--json",
        ],
        dir.path(),
    );
    let verdict: Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert_eq!(verdict["outages"], rrt["outages"]);
    let fig = scenario("fig6_4.toml");
    let out = camp(
        &[
            "plan",
            path_str(&fig),
            "--objective",
            "least-outage",
            "--max-nodes",
            "300",
        ],
        dir.path(),
    );
    let connected = json(&out);
    assert_eq!(
        (&connected["status"], &connected["outages"]),
        (&"solved".into(), &serde_json::json!([]))
    );
    assert_bad_input(
        dir.path(),
        &[(
            &[
                "plan",
                "walled.toml",
                "--method",
                "exact",
                "--objective",
                "least-outage",
                "--explain",
                "g.dot",
            ],
            "--explain writes the exact method's cell graph",
        )],
    );
}
