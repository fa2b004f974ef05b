//! Scenario files (TOML and JSON): parsing and building the checked world must refuse bad
//! input with an error, never panic or hang.
#![no_main]

use camp_coord::scenario::{Format, Scenario};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|text: &str| {
    for format in [Format::Toml, Format::Json] {
        if let Ok(scenario) = Scenario::parse(text, format) {
            let _ = scenario.world();
        }
    }
});
