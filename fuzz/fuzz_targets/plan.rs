//! Plan files (JSON): reading one and checking it against the scenario of Fig 6.4, as
//! `camp verify` and `camp trajectory` do, must refuse bad input with an error, never panic or
//! hang.
#![no_main]

use std::sync::LazyLock;

use camp_coord::connectivity::Connectivity;
use camp_coord::plan::Plan;
use camp_coord::scenario::{Format, Scenario};
use camp_coord::verify::{Verifier, check_shape};
use camp_coord::world::World;
use libfuzzer_sys::fuzz_target;

static WORLD: LazyLock<World> = LazyLock::new(|| {
    Scenario::parse(include_str!("../../scenarios/fig6_4.toml"), Format::Toml)
        .and_then(|s| s.world())
        .expect("the shipped scenario")
});

fuzz_target!(|text: &str| {
    let Ok(plan) = serde_json::from_str::<Plan>(text) else {
        return;
    };
    if check_shape(&WORLD, &plan.waypoints).is_ok() {
        let _ = Verifier::new(&WORLD, Connectivity::General).plan(&plan.waypoints);
    }
});
