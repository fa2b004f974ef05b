//! The scenario loader on mangled input: whatever the bytes, it answers with a scenario or an
//! error, never a panic, and a world it accepts satisfies what the planners assume.

use camp_coord::connectivity::Connectivity;
use camp_coord::scenario::{Format, Scenario};
use proptest::prelude::*;

const FIG_6_4: &str = include_str!("../../../scenarios/fig6_4.toml");

/// A valid scenario with some bytes replaced, inserted or cut away.
fn mangled() -> impl Strategy<Value = Vec<u8>> {
    let edit = (
        0usize..FIG_6_4.len(),
        0u8..4,
        proptest::sample::select(b"0123456789.-e[],\"=\n abcNnIi#".to_vec()),
    );
    proptest::collection::vec(edit, 1..6).prop_map(|edits| {
        let mut bytes = FIG_6_4.as_bytes().to_vec();
        for (at, kind, byte) in edits {
            if bytes.is_empty() {
                break;
            }
            let at = at.min(bytes.len().saturating_sub(1));
            match kind {
                0 => bytes[at] = byte,
                1 => bytes.insert(at, byte),
                2 => {
                    bytes.remove(at);
                }
                _ => bytes.truncate(at),
            }
        }
        bytes
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn mangled_scenarios_load_or_are_refused(bytes in mangled()) {
        let text = String::from_utf8_lossy(&bytes);
        for format in [Format::Toml, Format::Json] {
            if let Ok(world) = Scenario::parse(&text, format).and_then(|s| s.world()) {
                let start = vec![0.0; world.paths().len()];
                prop_assert!(world.free(&start, Connectivity::General));
                prop_assert!(world.free(&world.goal(), Connectivity::General));
            }
        }
    }
}
