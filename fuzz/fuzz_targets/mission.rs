//! Mission files (TOML): parsing and building the office must refuse bad input with an error,
//! never panic or hang.
#![no_main]

use camp_mission::office::MissionFile;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|text: &str| {
    if let Ok(file) = MissionFile::parse(text) {
        let _ = file.office();
    }
});
