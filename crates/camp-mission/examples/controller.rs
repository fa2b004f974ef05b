//! A motion controller of your own in the layered stack: the base robot of the office patrol
//! stands wherever its SNR is above 10 dB and otherwise follows its reference. The guard keeps
//! the team connected and the robot within its tracking bound whatever it asks; the packets
//! it delivers are compared with the constant-speed nominal's.
//!
//! `cargo run --release -p camp-mission --example controller`

#![allow(clippy::print_stdout)] // an example shows its results

use camp_mission::layers::{FileRoutes, RrtCoordinator};
use camp_mission::mission::Mission;
use camp_mission::office::MissionFile;
use camp_mission::sim;
use camp_motion::control::{Follow, MotionController, Sense};
use camp_radio::field::Field;
use camp_radio::utility::Utility;

struct StandAbove10Db;

impl MotionController for StandAbove10Db {
    fn speed(&mut self, s: &Sense) -> f64 {
        if s.snr > 10.0 { 0.0 } else { Follow.speed(s) }
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let file = MissionFile::parse(include_str!("../../../scenarios/office.toml"))?;
    let mission = Mission::plan(file.office()?, &FileRoutes, &RrtCoordinator::default())?;
    let base = mission.office.base_robot;
    for (name, controller) in [
        ("follow", Box::new(Follow) as Box<dyn MotionController>),
        ("stand above 10 dB", Box::new(StandAbove10Db)),
    ] {
        let mut controllers: Vec<Box<dyn MotionController>> = (0..mission.office.speeds.len())
            .map(|_| Box::new(Follow) as Box<dyn MotionController>)
            .collect();
        controllers[base] = controller;
        let run = sim::run(
            &mission.office,
            &mission.reference,
            &mut controllers,
            &mission.map,
            &mission.stepping,
        );
        let utility = mission.office.throughput();
        let throughput = mission.base_average(&run, |p| utility.value(mission.map.snr(p)));
        println!(
            "{name:>17}: {throughput:.2} packets/s over {:.1} s, connected {:.0} % of the time, \
             base robot at most {:.2} m from its reference (bound {} m)",
            run.duration_s(),
            100.0 * run.connected_fraction(),
            run.max_tracking_error_m[base],
            mission.office.tracking_bound_m
        );
    }
    Ok(())
}
