//! `camp radio` as a user meets it, and the numeric flags of the chapter 2-4 commands (`radio`,
//! `stopping`, `timed`) against values no run should take.

mod common;

use std::path::Path;
use std::time::{Duration, Instant};

use common::{assert_bad_input, camp, json, stderr};

/// One sample every lambda/12 over 100 m, lambda = c / 2.4 GHz.
fn default_rows() -> u64 {
    let spacing = 299_792_458.0 / 2.4e9 / 12.0;
    (100.0_f64 / spacing).floor() as u64 + 1
}

/// Writes a simulated trace `name` into `dir` with `radio field` and `more` flags.
fn field(dir: &Path, name: &str, more: &[&str]) {
    let args = [&["radio", "field", "-o", name], more].concat();
    let out = camp(&args, dir);
    assert!(out.status.success(), "{}", stderr(&out));
}

#[test]
fn field_then_fit_round_trip_with_the_documented_json() {
    let dir = tempfile::tempdir().unwrap();
    field(
        dir.path(),
        "t.csv",
        &[
            "--kind",
            "iid",
            "--m",
            "1.5",
            "--path-loss",
            "--stops",
            "2",
            "--stop-samples",
            "300",
            "--measurement-noise-db",
            "0.5",
        ],
    );
    let json = json(&camp(&["radio", "fit", "t.csv", "--json"], dir.path()));
    for field in [
        "samples",
        "m",
        "omega_db",
        "ks_distance",
        "samples_per_window",
        "mean_spacing_m",
        "warnings",
        "stops",
        "m_total",
    ] {
        assert!(json.get(field).is_some(), "missing `{field}` in {json}");
    }
    assert_eq!(json["samples"], default_rows());
    assert_eq!(json["stops"].as_array().unwrap().len(), 2);
    assert!(json["stops"][0]["m"].as_f64().unwrap() > 20.0);
    let m = json["m"].as_f64().unwrap();
    assert!((1.3..1.7).contains(&m), "m = {m}");
    // About 96 samples per 1 m window, lambda/12 apart: a sound fit, nothing to warn about.
    assert!(json["samples_per_window"].as_f64().unwrap() > 90.0);
    assert_eq!(json["warnings"].as_array().unwrap().len(), 0);
    // Omega: the fading's mean power above the local mean of the RSS in dB, a Jensen gap
    // of up to 2.5 dB (Rayleigh).
    let omega_db = json["omega_db"].as_f64().unwrap();
    assert!((0.5..3.0).contains(&omega_db), "{omega_db}");

    let table = camp(&["radio", "fit", "t.csv"], dir.path());
    let text = String::from_utf8(table.stdout.clone()).unwrap();
    assert!(
        text.contains("driving") && text.contains("m_total"),
        "{text}"
    );
    assert!(
        text.contains(&format!("Omega = {omega_db:+.2} dB")),
        "{text}"
    );
    assert!(stderr(&table).is_empty(), "{}", stderr(&table));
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
    let cases: [(&[&str], &str); 10] = [
        (
            &["radio", "field", "--spacing", "two"],
            "`two` is not a length",
        ),
        (
            &["radio", "field", "--spacing", "-1"],
            "--spacing must be a length in (0, 1000000] m, got -1 m",
        ),
        (
            &["radio", "field", "--kind", "sos", "--m", "2"],
            "use --kind nakagami",
        ),
        (&["radio", "field", "--m", "0"], "'--m <M>'"),
        (
            &["radio", "fit", "t.csv", "--window", "0"],
            "--window must be a length in (0, 1000000] m",
        ),
        // Flags that did nothing without the flag they belong to.
        (
            &["radio", "field", "--path-loss-exponent", "2"],
            "--path-loss",
        ),
        (
            &["radio", "field", "--shadowing-decorrelation", "5"],
            "--shadowing-db",
        ),
        (&["radio", "field", "--stop-samples", "5"], "--stops"),
        (
            &["radio", "field", "--kind", "iid", "--scatterers", "10"],
            "--scatterers sets the sum of sinusoids",
        ),
        (
            &[
                "radio",
                "field",
                "--frequency-hz",
                "5e9",
                "--wavelength",
                "0.06",
            ],
            "cannot be used with",
        ),
    ];
    assert_bad_input(dir.path(), &cases);
    let usage = camp(&["radio", "fly"], dir.path());
    assert_eq!(usage.status.code(), Some(2));
}

#[test]
fn a_window_of_too_few_samples_is_refused_at_once_saying_how_many_it_holds() {
    // 0.02 m held ~2 samples of a lambda/12 trace and ran over a minute; 1e-308 over 300 s.
    let dir = tempfile::tempdir().unwrap();
    field(dir.path(), "t.csv", &[]);
    for window in ["0.02", "1e-308"] {
        let start = Instant::now();
        let out = camp(&["radio", "fit", "t.csv", "--window", window], dir.path());
        assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
        assert!(
            stderr(&out).contains("driving samples on average; the fit needs at least 10"),
            "{}",
            stderr(&out)
        );
        assert!(stderr(&out).contains("--window"), "{}", stderr(&out));
        assert!(start.elapsed() < Duration::from_secs(10));
    }
    // 0.2 m holds about 20: fitted, with a warning on stderr.
    let few = camp(&["radio", "fit", "t.csv", "--window", "0.2"], dir.path());
    assert!(few.status.success(), "{}", stderr(&few));
    assert!(
        stderr(&few).contains("warning") && stderr(&few).contains("holds 19"),
        "{}",
        stderr(&few)
    );
}

#[test]
fn sparse_samples_are_warned_about_against_the_carrier_wavelength() {
    // 0.5 m apart at 2.4 GHz (lambda = 0.125 m) gave m = 0.18 in silence.
    let dir = tempfile::tempdir().unwrap();
    field(
        dir.path(),
        "sparse.csv",
        &["--kind", "iid", "--spacing", "0.5", "--length", "2000"],
    );
    let fit = |more: &[&str]| {
        let args = [
            &["radio", "fit", "sparse.csv", "--window", "20", "--json"],
            more,
        ]
        .concat();
        camp(&args, dir.path())
    };
    let at_2_4_ghz = fit(&[]);
    let warnings = json(&at_2_4_ghz)["warnings"].clone();
    assert!(
        warnings
            .as_array()
            .unwrap()
            .iter()
            .any(|w| w["kind"] == "sparse_samples"),
        "{warnings}"
    );
    assert!(
        stderr(&at_2_4_ghz).contains("well under lambda/2 apart"),
        "{}",
        stderr(&at_2_4_ghz)
    );
    // At 100 MHz (lambda = 3 m) the same trace samples the fading densely.
    let at_100_mhz = fit(&["--frequency-hz", "1e8"]);
    assert!(
        !stderr(&at_100_mhz).contains("lambda/2"),
        "{}",
        stderr(&at_100_mhz)
    );
}

#[test]
fn columns_by_name_or_place_and_time_stamped_logs() {
    let dir = tempfile::tempdir().unwrap();
    field(dir.path(), "t.csv", &["--kind", "iid", "--m", "2"]);
    let reference = json(&camp(&["radio", "fit", "t.csv", "--json"], dir.path()));
    // The same data as `t,rssi,x` (time, RSS, position), and as a log without positions.
    let trace = std::fs::read_to_string(dir.path().join("t.csv")).unwrap();
    let mut renamed = String::from("t,rssi,x\n");
    let mut log = String::from("t,rssi\n");
    for line in trace.lines().skip(1) {
        let cells: Vec<&str> = line.split(',').collect();
        renamed += &format!("{},{},{}\n", cells[1], cells[3], cells[0]);
        log += &format!("{},{}\n", cells[1], cells[3]);
    }
    std::fs::write(dir.path().join("renamed.csv"), renamed).unwrap();
    std::fs::write(dir.path().join("log.csv"), log).unwrap();
    let m_of = |args: &[&str]| {
        let v = json(&camp(
            &[&["radio", "fit", "--json"], args].concat(),
            dir.path(),
        ));
        (v["m"].as_f64().unwrap(), v["samples"].as_u64().unwrap())
    };
    let expected = (
        reference["m"].as_f64().unwrap(),
        reference["samples"].as_u64().unwrap(),
    );
    let close = |(m, n): (f64, u64)| (m / expected.0 - 1.0).abs() < 1e-3 && n == expected.1;
    assert!(close(m_of(&[
        "renamed.csv",
        "--position-col",
        "x",
        "--rss-col",
        "rssi"
    ])));
    assert!(close(m_of(&[
        "renamed.csv",
        "--position-col",
        "3",
        "--rss-col",
        "2"
    ])));
    // `radio field` drives at 0.125 m/s: position = 0.125 m/s x time.
    assert!(close(m_of(&[
        "log.csv",
        "--rss-col",
        "rssi",
        "--time-col",
        "t",
        "--speed",
        "0.125"
    ])));
    let cases: [(&[&str], &str); 3] = [
        (
            &["radio", "fit", "log.csv", "--rss-col", "rssi"],
            "log.csv: the header has no `position_m` column",
        ),
        (
            &[
                "radio",
                "fit",
                "log.csv",
                "--rss-col",
                "rssi",
                "--speed",
                "0.125",
            ],
            "log.csv: the header has no `time_s` column",
        ),
        (
            &[
                "radio",
                "fit",
                "renamed.csv",
                "--position-col",
                "x",
                "--speed",
                "1",
            ],
            "cannot be used with",
        ),
    ];
    assert_bad_input(dir.path(), &cases);
}

#[test]
fn the_wavelength_sets_every_length_in_lambdas() {
    let dir = tempfile::tempdir().unwrap();
    // lambda/12 at 0.25 m is 0.0208 m: half as many rows as at 2.4 GHz.
    field(dir.path(), "long.csv", &["--wavelength", "0.25"]);
    let rows = std::fs::read_to_string(dir.path().join("long.csv"))
        .unwrap()
        .lines()
        .count()
        - 1;
    assert_eq!(rows as u64, (100.0_f64 / (0.25 / 12.0)).floor() as u64 + 1);
    let at_5_ghz = json(&camp(
        &[
            "stopping",
            "thresholds",
            "--frequency-hz",
            "5e9",
            "--delta-max",
            "2lambda",
            "--json",
        ],
        dir.path(),
    ));
    let lambda = 299_792_458.0 / 5e9;
    assert!((at_5_ghz["delta_max_m"].as_f64().unwrap() - 2.0 * lambda).abs() < 1e-12);
    assert!((at_5_ghz["spacing_m"].as_f64().unwrap() - lambda / 2.0).abs() < 1e-12);
}

/// The flags of `command` that take a value, from its help.
fn value_flags(command: &[&str], dir: &Path) -> Vec<String> {
    let help = camp(&[command, &["--help"]].concat(), dir);
    let text = String::from_utf8(help.stdout).expect("help is text");
    text.lines()
        .filter_map(|line| {
            let line = line.trim_start().trim_start_matches("-o, ");
            let flag = line.strip_prefix("--")?;
            let (name, rest) = flag.split_once(' ')?;
            rest.starts_with('<').then(|| format!("--{name}"))
        })
        .filter(|flag| !["--output", "--plot"].contains(&flag.as_str()))
        .collect()
}

/// Every numeric flag of the chapter 2-4 commands refuses NaN, infinities, 1e308 and a
/// whole number beyond u64 with exit 2, at once (m = 1e17 ran for minutes, NaN offsets wrote
/// NaN columns, a start of 1e308 an empty CSV).
#[test]
fn every_value_flag_refuses_what_is_not_a_sensible_number() {
    let dir = tempfile::tempdir().unwrap();
    field(dir.path(), "t.csv", &[]);
    let commands: [&[&str]; 9] = [
        &["radio", "fit", "t.csv"],
        &["radio", "field"],
        &["stopping", "thresholds"],
        &["stopping", "curve"],
        &["stopping", "simulate"],
        &["stopping", "pdf"],
        &["timed", "policy"],
        &["timed", "table"],
        &["timed", "step"],
    ];
    for command in commands {
        let flags = value_flags(&command[..2], dir.path());
        assert!(flags.len() >= 3, "{command:?}: {flags:?}");
        for flag in &flags {
            if flag.ends_with("-col")
                || ["--case", "--cases", "--utility", "--kind"].contains(&flag.as_str())
            {
                continue; // not numbers
            }
            for value in ["nan", "inf", "-inf", "1e308", "18446744073709551616"] {
                let arg = format!("{flag}={value}");
                let start = Instant::now();
                let out = camp(&[command, &[arg.as_str()]].concat(), dir.path());
                assert_eq!(
                    out.status.code(),
                    Some(2),
                    "{command:?} {arg}: {}",
                    stderr(&out)
                );
                assert!(!stderr(&out).contains("panicked"), "{command:?} {arg}");
                assert!(
                    start.elapsed() < Duration::from_secs(10),
                    "{command:?} {arg}"
                );
            }
        }
    }
}
