//! `camp plan`, `verify`, `trajectory`, `scenario` and `bench plan`: the plan file contract,
//! exit codes, and clear refusals of bad scenario files.

mod common;

use std::path::{Path, PathBuf};

use common::{assert_bad_input, camp, json, stderr};

fn scenario(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../scenarios/{name}"))
}

fn path_str(p: &Path) -> &str {
    p.to_str().expect("a UTF-8 path")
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
    let out = camp(&["verify", path_str(&fig), "straight.json"], dir.path());
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("outage on segment 0"),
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
        let plan: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(dir.path().join("p.json")).expect("the plan is written"),
        )
        .expect("JSON");
        assert_eq!(plan["status"], "gave_up");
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
                "--time-limit must be positive",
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
    let summary = &report["summary"];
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
                "--base must be a fraction",
            ),
            (
                &["bench", "plan", "--trials", "0"],
                "--trials must be at least 1",
            ),
        ],
    );
}

#[test]
fn the_exact_method_solves_fig_6_14_and_lists_its_topology_switches() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let fig = scenario("fig6_14.toml");
    let out = camp(
        &[
            "plan",
            path_str(&fig),
            "--method",
            "exact",
            "-o",
            "p.json",
            "--explain",
            "cells.dot",
            "--quiet",
        ],
        dir.path(),
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("solved in") && text.contains("gives up"),
        "{text}"
    );
    let plan: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("p.json")).expect("the plan is written"),
    )
    .expect("JSON");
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
        let out = camp(
            &[
                "plan",
                name,
                "--method",
                "exact",
                "-o",
                "p.json",
                "--explain",
                "g.json",
            ],
            dir.path(),
        );
        assert_eq!(out.status.code(), Some(3), "{name}: {}", stderr(&out));
        assert!(
            stderr(&out).contains("infeasible, proved in"),
            "{}",
            stderr(&out)
        );
        let plan: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(dir.path().join("p.json")).expect("the plan is written"),
        )
        .expect("JSON");
        assert_eq!(plan["status"], "infeasible");
        assert!(plan["reason"].as_str().expect("a reason").contains(reason));
        let graph: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(dir.path().join("g.json")).expect("the graph is written"),
        )
        .expect("JSON");
        assert_eq!(graph["status"], "infeasible");
        assert!(graph["cells"].as_array().is_some_and(|c| !c.is_empty()));
    }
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
                &["plan", path_str(&fig14), "--plot-cspace", "c.svg"],
                "--plot-cspace draws 2 or 3 robots; this scenario has 4",
            ),
            (
                &["plan", path_str(&fig4), "--plot", "no/such/folder/x.svg"],
                "no/such/folder/x.svg: cannot write: there is no folder no/such/folder",
            ),
        ],
    );
}
