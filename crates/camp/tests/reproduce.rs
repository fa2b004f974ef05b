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
