//! `camp reproduce --quick`: every chapter's numbers, each with the thesis' value, a
//! difference and a reason, and every figure in both formats.

mod common;

use common::{camp, stderr};

#[test]
fn the_quick_reproduction_reports_every_chapter_with_reasons_and_figures() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let out = dir.path().join("report");
    let run = camp(
        &[
            "reproduce",
            "--quick",
            "--quiet",
            "--out",
            out.to_str().expect("a UTF-8 path"),
        ],
        &root,
    );
    assert!(run.status.success(), "{}", stderr(&run));
    let md = std::fs::read_to_string(out.join("REPRODUCTION.md")).expect("the report");
    for chapter in ["Chapter 3", "Chapter 4", "Chapter 5", "Chapter 6"] {
        assert!(md.contains(&format!("## {chapter}")), "{chapter} missing");
    }
    assert!(!md.contains("failed"), "a command failed:\n{md}");
    // Every number row: six cells, none empty, the camp and difference cells computed.
    let rows: Vec<&str> = md
        .lines()
        .filter(|l| l.starts_with("| ") && l.ends_with("` |") && !l.starts_with("| `"))
        .collect();
    assert!(rows.len() >= 25, "{} rows", rows.len());
    for row in &rows {
        let cells: Vec<&str> = row.trim_matches('|').split(" | ").collect();
        assert_eq!(cells.len(), 6, "{row}");
        assert!(cells.iter().all(|c| !c.trim().is_empty()), "{row}");
        assert!(!cells[2].contains('?') && !cells[3].contains('?'), "{row}");
        assert!(cells[4].len() > 40, "no reason given: {row}");
    }
    // The figures the report shows exist, as SVG and PNG.
    let figures: Vec<&str> = md
        .lines()
        .filter_map(|l| l.split("](figures/").nth(1))
        .map(|rest| rest.trim_end_matches(".svg)"))
        .collect();
    assert!(figures.len() >= 19, "{figures:?}");
    for name in figures {
        for ext in ["svg", "png"] {
            let file = out.join(format!("figures/{name}.{ext}"));
            let size = std::fs::metadata(&file).map_or(0, |m| m.len());
            assert!(size > 1000, "{} is missing or empty", file.display());
        }
    }
    let index = std::fs::read_to_string(out.join("index.html")).expect("the index");
    assert!(index.contains("<table>") && index.contains("figures/fig6_8_small.svg"));
    for page in ["fig6_4.html", "fig6_14.html"] {
        assert!(out.join(page).is_file(), "{page}");
    }
}

/// The processes whose command line mentions `needle`, by /proc (Linux).
fn processes_mentioning(needle: &str) -> Vec<String> {
    let Ok(entries) = std::fs::read_dir("/proc") else {
        return Vec::new();
    };
    entries
        .filter_map(Result::ok)
        .filter(|e| {
            e.file_name()
                .to_string_lossy()
                .bytes()
                .all(|b| b.is_ascii_digit())
        })
        .filter_map(|e| std::fs::read(e.path().join("cmdline")).ok())
        .map(|bytes| String::from_utf8_lossy(&bytes).replace('\0', " "))
        .filter(|line| line.contains(needle))
        .collect()
}

#[test]
fn an_interrupt_stops_the_running_steps_too() {
    // SIGINT to camp reproduce alone (as `kill -INT` sends it, not a terminal's Ctrl-C to the
    // whole group): its steps must stop with it, not write into the report afterwards.
    let dir = tempfile::tempdir().expect("a temporary folder");
    let out = dir.path().join("interrupted");
    let out_text = out.to_str().expect("a UTF-8 path").to_string();
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut parent = std::process::Command::new(env!("CARGO_BIN_EXE_camp"))
        .args(["reproduce", "--quick", "--quiet", "--out", &out_text])
        .current_dir(&root)
        .spawn()
        .expect("camp runs");
    // Wait until steps are running (each names the report's folder in its arguments).
    let started = std::time::Instant::now();
    while processes_mentioning(&out_text).len() < 2 {
        assert!(started.elapsed().as_secs() < 60, "no step started");
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    let killed = std::process::Command::new("kill")
        .args(["-INT", &parent.id().to_string()])
        .status()
        .expect("kill runs");
    assert!(killed.success());
    let status = parent.wait().expect("camp ends");
    assert_eq!(status.code(), Some(130), "{status:?}");
    let ended = std::time::Instant::now();
    while !processes_mentioning(&out_text).is_empty() {
        assert!(
            ended.elapsed().as_secs() < 5,
            "steps still running: {:?}",
            processes_mentioning(&out_text)
        );
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
}
