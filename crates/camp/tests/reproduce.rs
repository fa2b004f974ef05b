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

/// Every file under `dir` with its size and modification time.
fn snapshot(dir: &std::path::Path) -> Vec<(std::path::PathBuf, u64, std::time::SystemTime)> {
    let mut files = Vec::new();
    let mut folders = vec![dir.to_path_buf()];
    while let Some(folder) = folders.pop() {
        for entry in std::fs::read_dir(&folder).into_iter().flatten().flatten() {
            let meta = entry.metadata().expect("a file's metadata");
            if meta.is_dir() {
                folders.push(entry.path());
            } else {
                let modified = meta.modified().expect("a modification time");
                files.push((entry.path(), meta.len(), modified));
            }
        }
    }
    files.sort();
    files
}

#[test]
fn an_interrupt_ends_the_run_at_once() {
    // SIGINT to camp reproduce (as `kill -INT` sends it): it exits as interrupted, and nothing
    // goes on writing into the report afterwards.
    let dir = tempfile::tempdir().expect("a temporary folder");
    let out = dir.path().join("interrupted");
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut run = std::process::Command::new(env!("CARGO_BIN_EXE_camp"))
        .args(["reproduce", "--quick", "--quiet", "--out"])
        .arg(&out)
        .current_dir(&root)
        .spawn()
        .expect("camp runs");
    // Wait until steps are writing figures.
    let started = std::time::Instant::now();
    while std::fs::read_dir(out.join("figures")).map_or(0, |d| d.count()) == 0 {
        assert!(started.elapsed().as_secs() < 60, "no step wrote a figure");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let killed = std::process::Command::new("kill")
        .args(["-INT", &run.id().to_string()])
        .status()
        .expect("kill runs");
    assert!(killed.success());
    let status = run.wait().expect("camp ends");
    assert_eq!(status.code(), Some(130), "{status:?}");
    let after = snapshot(&out);
    std::thread::sleep(std::time::Duration::from_secs(2));
    assert_eq!(snapshot(&out), after, "files changed after the interrupt");
    assert!(!out.join("REPRODUCTION.md").exists());
}
