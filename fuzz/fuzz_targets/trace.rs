//! RSS traces (CSV): reading one and fitting it, as `camp radio fit` does, must refuse bad
//! input with an error, never panic or hang.
#![no_main]

use camp_radio::trace::{FitOptions, RssTrace};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|bytes: &[u8]| {
    if let Ok(trace) = RssTrace::from_reader(bytes, "fuzz") {
        let _ = trace.fit(&FitOptions::default());
    }
});
