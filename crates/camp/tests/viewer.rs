//! `camp view` in a real browser: the page is driven in headless Chromium, its slider moved,
//! and what it draws compared with what `camp-coord` computes for the same instants.
//! Without Chromium the test says so and passes; CI sets `CAMP_REQUIRE_BROWSER`.

mod browser;
mod common;

use std::path::{Path, PathBuf};

use browser::Browser;
use camp_coord::plan::{Plan, TimedPlan};
use camp_coord::scenario::{Format, Scenario};
use camp_coord::world::World;
use common::camp;
use serde_json::Value;

fn scenario(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../scenarios/{name}"))
}

fn world(path: &Path) -> World {
    let text = std::fs::read_to_string(path).expect("the scenario exists");
    Scenario::parse(&text, Format::Toml)
        .expect("a valid scenario")
        .world()
        .expect("a valid world")
}

/// Where the plan puts the robots at time `t`, computed here from the waypoint times.
fn configuration(w: &[Vec<f64>], times: &[f64], t: f64) -> Vec<f64> {
    let k = (1..w.len()).find(|&k| times[k] >= t).unwrap_or(w.len() - 1);
    let (t0, t1) = (times[k - 1], times[k]);
    let g = if t1 > t0 {
        ((t - t0) / (t1 - t0)).clamp(0.0, 1.0)
    } else {
        1.0
    };
    w[k - 1]
        .iter()
        .zip(&w[k])
        .map(|(a, b)| a + g * (b - a))
        .collect()
}

/// What the page shows after its slider is set to `t`.
struct Shown {
    robots: Vec<[f64; 2]>,
    open: Vec<((usize, usize), bool)>,
    connected: bool,
}

fn show(browser: &mut Browser, t: f64) -> Shown {
    let state = browser.eval(&format!(
        "(() => {{
            const s = document.getElementById('time');
            s.value = '{t}';
            s.dispatchEvent(new Event('input'));
            return {{
                robots: [...document.querySelectorAll('circle.robot')]
                    .map(c => [Number(c.getAttribute('cx')), -Number(c.getAttribute('cy'))]),
                links: [...document.querySelectorAll('line.link')]
                    .map(l => [l.id, l.classList.contains('open'), l.getAttribute('stroke-dasharray')]),
                status: document.getElementById('status').textContent,
            }};
        }})()"
    ));
    let robots = state["robots"]
        .as_array()
        .expect("robots")
        .iter()
        .map(|p| [p[0].as_f64().expect("x"), p[1].as_f64().expect("y")])
        .collect();
    let open = state["links"]
        .as_array()
        .expect("links")
        .iter()
        .map(|l| {
            let id = l[0].as_str().expect("an id");
            let mut ends = id
                .trim_start_matches("link-")
                .split('-')
                .map(|s| s.parse::<usize>().expect("link ids name two robots"));
            let pair = (ends.next().expect("i"), ends.next().expect("j"));
            let open = l[1].as_bool().expect("a class");
            // Blocked links are dashed, open ones solid.
            assert_eq!(l[2].is_null(), open, "{l}");
            (pair, open)
        })
        .collect();
    Shown {
        robots,
        open,
        connected: state["status"] == "connected",
    }
}

/// Instants to look at: evenly spread ones, and both sides of the first few instants at which
/// `camp-coord` says some link changes state.
fn probes(world: &World, plan: &[Vec<f64>], times: &[f64]) -> (Vec<f64>, Vec<[f64; 2]>) {
    let end = *times.last().expect("a duration");
    let steps = 4000;
    let links_at = |t: f64| world.links(&configuration(plan, times, t));
    let mut changes = Vec::new();
    let mut before = links_at(0.0);
    for s in 1..=steps {
        let t = end * s as f64 / steps as f64;
        let now = links_at(t);
        if now != before && changes.len() < 6 {
            changes.push([end * (s - 1) as f64 / steps as f64, t]);
        }
        before = now;
    }
    let even = (0..=10).map(|k| end * k as f64 / 10.0).collect();
    (even, changes)
}

/// What the page showed over the probes.
struct Seen {
    /// Link changes between the two sides of an instant the library says one happens.
    flips: usize,
    /// Whether the page ever said the group is disconnected.
    disconnected: bool,
    /// Link changes in the page's data checked on both sides.
    located: usize,
}

/// Drives the page of `world` and `waypoints` through `probes` and checks what it draws
/// against the library.
fn check_page(browser: &mut Browser, world: &World, waypoints: Vec<Vec<f64>>, page: &Path) -> Seen {
    let n = world.paths().len();
    let timed = TimedPlan::new(world.clone(), waypoints.clone(), &vec![1.0; n]).expect("a plan");
    let times = timed.times();
    browser.events.clear();
    browser.open(&format!("file://{}", page.display()));
    let max = browser.eval("Number(document.getElementById('time').max)");
    let end = timed.duration();
    assert!(
        (max.as_f64().expect("a number") - end).abs() < 1e-9,
        "{max} vs {end}"
    );

    let expect = |shown: &Shown, t: f64| {
        let x = configuration(&waypoints, times, t);
        let positions = world.positions(&x);
        assert_eq!(shown.robots.len(), n);
        for (r, (p, q)) in shown.robots.iter().zip(&positions).enumerate() {
            let off = (p[0] - q[0]).hypot(p[1] - q[1]);
            assert!(off < 1e-9, "robot {r} at t = {t}: page {p:?}, plan {q:?}");
        }
        let links = world.links(&x);
        assert_eq!(shown.open.len(), n * (n - 1) / 2);
        for &((i, j), open) in &shown.open {
            assert_eq!(open, links.has(i, j), "link {i}-{j} at t = {t}");
        }
        assert_eq!(
            shown.connected,
            links.connected(),
            "connectivity at t = {t}"
        );
    };
    let (even, changes) = probes(world, &waypoints, times);
    let shown: Vec<Shown> = even.iter().map(|&t| show(browser, t)).collect();
    for (s, &t) in shown.iter().zip(&even) {
        expect(s, t);
    }
    assert_ne!(
        shown[0].robots,
        shown[shown.len() - 1].robots,
        "the robots moved"
    );
    let mut seen = Seen {
        flips: 0,
        disconnected: shown.iter().any(|s| !s.connected),
        located: 0,
    };
    for [a, b] in changes {
        let (before, after) = (show(browser, a), show(browser, b));
        expect(&before, a);
        expect(&after, b);
        seen.flips += usize::from(before.open != after.open);
        seen.disconnected |= !before.connected || !after.connected;
    }
    // The page's own change times, found by bisection: the library agrees that the link
    // changes within a microsecond of each, and the page shows both sides.
    let located = browser.eval(
        "JSON.parse(document.getElementById('movie').textContent).links
            .flatMap(l => l.changes.slice(1).map(c => [l.robots[0], l.robots[1], c[0]]))
            .slice(0, 8)",
    );
    for change in located.as_array().expect("a list") {
        let (i, j) = (
            change[0].as_u64().expect("i") as usize,
            change[1].as_u64().expect("j") as usize,
        );
        let t = change[2].as_f64().expect("a time");
        let (a, b) = ((t - 1e-6).max(0.0), (t + 1e-6).min(end));
        let at = |t: f64| world.links(&configuration(&waypoints, times, t)).has(i, j);
        assert_ne!(at(a), at(b), "link {i}-{j} does not change at {t}");
        let (before, after) = (show(browser, a), show(browser, b));
        expect(&before, a);
        expect(&after, b);
        seen.located += 1;
    }
    assert!(browser.errors().is_empty(), "{:?}", browser.errors());
    let page_url = format!("file://{}", page.display());
    for url in browser.requests() {
        assert!(url == page_url, "the page fetched {url}");
    }
    seen
}

/// By radio, every link's label is its margin as `camp-coord` computes it at eleven instants,
/// to the label's 0.1 dB (empty through an opaque wall).
fn check_margins(browser: &mut Browser, world: &World, waypoints: &[Vec<f64>]) {
    let n = world.paths().len();
    let timed = TimedPlan::new(world.clone(), waypoints.to_vec(), &vec![1.0; n]).expect("a plan");
    let radio = world.radio().expect("links by radio");
    let mut labelled = 0;
    for k in 0..=10 {
        let t = timed.duration() * f64::from(k) / 10.0;
        show(browser, t);
        let labels = browser.eval(
            "[...document.querySelectorAll('text[id^=margin-]')].map(e => [e.id, e.textContent])",
        );
        let x = configuration(waypoints, timed.times(), t);
        let margins = radio.margins(world.obstacles(), &world.positions(&x));
        let labels = labels.as_array().expect("a list");
        assert_eq!(labels.len(), margins.len());
        for (label, m) in labels.iter().zip(&margins) {
            let [i, j] = m.robots;
            assert_eq!(label[0], format!("margin-{i}-{j}"));
            let text = label[1].as_str().expect("a label");
            if m.margin_db.is_finite() {
                let shown: f64 = text.trim_end_matches(" dB").parse().expect("a number");
                assert!(
                    (shown - m.margin_db).abs() <= 0.051,
                    "{i}-{j} at {t}: {text} vs {m:?}"
                );
                labelled += 1;
            } else {
                assert_eq!(text, "", "{i}-{j} at {t}: through an opaque wall");
            }
        }
    }
    assert!(labelled > 20, "{labelled} margins labelled");
}

fn path_str(p: &Path) -> &str {
    p.to_str().expect("a UTF-8 path")
}

#[test]
fn the_viewer_animates_plans_of_both_planners_in_chromium() {
    let Some(mut browser) = Browser::launch() else {
        return;
    };
    let dir = tempfile::tempdir().expect("a temporary folder");
    // (scenario, planner flags or none for the unplanned motion)
    let runs: [(&str, Option<&[&str]>); 5] = [
        ("fig6_4.toml", Some(&["--seed", "1", "--shortcut"])),
        ("radio_relay.toml", Some(&["--seed", "1"])),
        ("fig6_14.toml", Some(&["--method", "exact"])),
        ("two_robots.toml", Some(&["--seed", "1"])),
        ("fig6_4.toml", None),
    ];
    for (k, (name, flags)) in runs.into_iter().enumerate() {
        let file = scenario(name);
        let world = world(&file);
        let page = dir.path().join(format!("{k}.html"));
        let mut view = vec!["view", path_str(&file)];
        let plan_file = dir.path().join(format!("{k}.plan.json"));
        let waypoints = match flags {
            Some(flags) => {
                let mut args = vec![
                    "plan",
                    path_str(&file),
                    "--quiet",
                    "-o",
                    path_str(&plan_file),
                ];
                args.extend(flags);
                let out = camp(&args, dir.path());
                assert!(out.status.success(), "{}", common::stderr(&out));
                view.push(path_str(&plan_file));
                let text = std::fs::read_to_string(&plan_file).expect("the plan was written");
                serde_json::from_str::<Plan>(&text)
                    .expect("a plan")
                    .waypoints
            }
            None => vec![vec![0.0; world.paths().len()], world.goal()],
        };
        view.extend(["-o", path_str(&page)]);
        let out = camp(&view, dir.path());
        assert!(out.status.success(), "{}", common::stderr(&out));

        let seen = check_page(&mut browser, &world, waypoints.clone(), &page);
        let robots = world.paths().len();
        if robots > 2 {
            assert!(seen.flips > 0, "{name}: no link changed state on the page");
            assert!(
                seen.located > 0,
                "{name}: the page's data has no link changes"
            );
        }
        if world.radio().is_some() {
            check_margins(&mut browser, &world, &waypoints);
        }
        // Plans keep the group connected; the unplanned motion of Fig 6.4 does not.
        assert_eq!(seen.disconnected, flags.is_none(), "{name}");
        // Its outages are marked under the slider, and the page says so inside each.
        let marks = browser.eval(
            "[...document.querySelectorAll('#outages .outage')]
                .map(m => [parseFloat(m.style.left), parseFloat(m.style.width),
                           Number(document.getElementById('time').max)])",
        );
        let marks = marks.as_array().expect("a list");
        assert_eq!(marks.is_empty(), flags.is_some(), "{name}: {marks:?}");
        for mark in marks {
            let [left, width, end] = [0, 1, 2].map(|i| mark[i].as_f64().expect("a number"));
            if width > 0.0 {
                let shown = show(&mut browser, (left + width / 2.0) / 100.0 * end);
                assert!(!shown.connected, "{name}: connected inside outage {mark}");
            }
        }

        // Two or three robots get the configuration space, drawn; more get none.
        let cspace: Value = browser.eval(
            "(() => {
                const c = document.getElementById('cspace');
                const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
                let inked = 0;
                for (let i = 3; i < d.length; i += 4) if (d[i] > 0) inked++;
                return [document.getElementById('cspace-panel').hidden, inked];
            })()",
        );
        assert_eq!(cspace[0], Value::Bool(robots > 3), "{name}: {cspace}");
        if robots <= 3 {
            assert!(
                cspace[1].as_u64().expect("a count") > 5000,
                "{name}: {cspace}"
            );
        }

        // Play runs the clock forward; pause stops it.
        browser.eval(
            "document.getElementById('time').value = '0'; document.getElementById('play').click()",
        );
        std::thread::sleep(std::time::Duration::from_millis(400));
        let t = browser.eval(
            "document.getElementById('play').click(); Number(document.getElementById('time').value)",
        );
        let t = t.as_f64().expect("a time");
        assert!(t > 0.0, "{name}: play did not move the clock");
        std::thread::sleep(std::time::Duration::from_millis(200));
        let paused = browser.eval("Number(document.getElementById('time').value)");
        assert_eq!(
            paused.as_f64(),
            Some(t),
            "{name}: pause did not stop the clock"
        );
        assert!(browser.errors().is_empty(), "{:?}", browser.errors());
    }
}

#[test]
fn the_demo_pages_show_the_base_robot_where_the_run_had_it_and_the_team_connected() {
    let Some(mut browser) = Browser::launch() else {
        return;
    };
    let dir = tempfile::tempdir().expect("a temporary folder");
    let out = camp(
        &["demo", "--quiet", "--controller", "channel", "--out", "d"],
        dir.path(),
    );
    assert!(out.status.success(), "{}", common::stderr(&out));
    let text = std::fs::read_to_string(scenario("office.toml")).expect("the office");
    let office = camp_mission::office::MissionFile::parse(&text)
        .expect("TOML")
        .office()
        .expect("a valid mission");
    let path = &office.world.paths()[office.base_robot];
    let csv = std::fs::read_to_string(dir.path().join("d/runs.csv")).expect("the runs");
    // (time, where the base robot is along its path, its SNR in dB) of the channel-triggered
    // run.
    let rows: Vec<(f64, f64, f64)> = csv
        .lines()
        .skip(1)
        .filter(|l| l.starts_with("channel-triggered,"))
        .map(|l| {
            let cells: Vec<&str> = l.split(',').collect();
            let number = |i: usize| -> f64 { cells[i].parse().expect("a number") };
            (number(1), number(2), number(5))
        })
        .collect();
    assert!(rows.len() > 100);
    let page = dir.path().join("d/view-channel-triggered.html");
    browser.open(&format!("file://{}", page.display()));
    for k in (0..rows.len()).step_by(rows.len() / 40) {
        let (t, s, snr_db) = rows[k];
        let shown = show(&mut browser, t);
        let (p, q) = (shown.robots[office.base_robot], path.at(s));
        assert!(
            (p[0] - q[0]).hypot(p[1] - q[1]) < 1e-9,
            "t = {t}: page {p:?}, run {q:?}"
        );
        assert!(shown.connected, "t = {t}: the page says disconnected");
        // The clock reads out the frame's SNR, to its one decimal.
        let clock = browser.eval("document.getElementById('clock').textContent");
        let clock = clock.as_str().expect("text");
        let shown_db: f64 = clock
            .split("SNR ")
            .nth(1)
            .and_then(|rest| rest.split(' ').next())
            .and_then(|v| v.parse().ok())
            .unwrap_or_else(|| panic!("no SNR in {clock:?}"));
        assert!(
            (shown_db - snr_db).abs() <= 0.05 + 1e-9,
            "t = {t}: {clock:?} vs {snr_db} dB"
        );
    }
    // The base station where the mission has it, and the radio link to the base robot.
    let station = browser.eval(
        "(() => { const r = document.getElementById('station');
            return [Number(r.getAttribute('x')) + Number(r.getAttribute('width')) / 2,
                    -(Number(r.getAttribute('y')) + Number(r.getAttribute('height')) / 2),
                    Number(document.getElementById('radio').getAttribute('x1'))]; })()",
    );
    let at = office.base_station;
    assert!(
        (station[0].as_f64().expect("x") - at[0]).abs() < 1e-9,
        "{station}"
    );
    assert!(
        (station[1].as_f64().expect("y") - at[1]).abs() < 1e-9,
        "{station}"
    );
    assert!(
        (station[2].as_f64().expect("x1") - at[0]).abs() < 1e-9,
        "{station}"
    );
    assert!(browser.errors().is_empty(), "{:?}", browser.errors());
}
