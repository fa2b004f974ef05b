//! The team in closed loop: every robot's motion controller picks a speed along its path at
//! each sample, the differential-drive bodies track the points at those distances, and the
//! group's connectivity is checked exactly on every step.
//!
//! Between samples each robot holds its speed, so the team moves on a straight piece of
//! configuration space, which [`Verifier::segment`] checks exactly (the verifier's own code
//! path, not a sample). Steps end at the reference's waypoint times, so a robot that follows
//! its reference exactly traces the coordinator's verified plan.

use camp_coord::connectivity::Connectivity;
use camp_coord::geometry::Point;
use camp_coord::verify::Verifier;
use camp_radio::field::Field;

use crate::layers::{MotionController, Reference, Sense};
use crate::office::{Office, RadioMap};
use crate::robot::{Chassis, DifferentialDrive, Tracker};

/// One sample of the run.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// Since the start, s.
    pub time_s: f64,
    /// Each robot's distance along its path, m.
    pub positions_m: Vec<f64>,
    /// Where each robot's body is (its offset point), m.
    pub bodies: Vec<Point>,
    /// The SNR of the base-station link at the base robot (linear).
    pub snr: f64,
    /// Whether the step that ended here kept the group connected throughout.
    pub connected: bool,
}

/// What a run did.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    /// Every sample, the start included.
    pub frames: Vec<Frame>,
    /// Each robot's largest distance between its body and the point of its path it was
    /// driving to, m.
    pub max_body_error_m: Vec<f64>,
    /// Each robot's largest lag behind or lead ahead of its reference, m.
    pub max_tracking_error_m: Vec<f64>,
}

impl Run {
    /// The fraction of steps during which the group stayed connected throughout.
    pub fn connected_fraction(&self) -> f64 {
        let steps = self.frames.len().saturating_sub(1).max(1);
        self.frames[1..].iter().filter(|f| f.connected).count() as f64 / steps as f64
    }
}

/// How a run is stepped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stepping {
    /// The longest step, s.
    pub dt_s: f64,
    /// Extra time after the reference ends, for robots that lag to arrive, s.
    pub overtime_s: f64,
    /// The bodies' chassis.
    pub chassis: Chassis,
    /// The bodies' tracker.
    pub tracker: Tracker,
}

impl Default for Stepping {
    fn default() -> Self {
        Stepping {
            dt_s: 0.1,
            overtime_s: 30.0,
            chassis: Chassis::INDOOR,
            tracker: Tracker { gain: 4.0 },
        }
    }
}

/// Runs the team of `office` along `reference`, robot `i` driven by `controllers[i]`.
pub fn run(
    office: &Office,
    reference: &Reference,
    controllers: &mut [Box<dyn MotionController>],
    map: &RadioMap,
    stepping: &Stepping,
) -> Run {
    let world = &reference.world;
    let paths = world.paths();
    let goal = world.goal();
    let verifier = Verifier::new(world, Connectivity::General);
    let mut x = vec![0.0; paths.len()];
    let heading = |r: usize, s: f64| {
        let (a, b) = (paths[r].at(s), paths[r].at((s + 1e-3).min(goal[r])));
        (b[1] - a[1]).atan2(b[0] - a[0])
    };
    let mut bodies: Vec<DifferentialDrive> = (0..paths.len())
        .map(|r| {
            DifferentialDrive::with_offset_point_at(
                paths[r].at(0.0),
                heading(r, 0.0),
                stepping.chassis,
            )
        })
        .collect();
    let base = office.base_robot;
    let snr_at = |x: &[f64]| map.snr(paths[base].at(x[base]));
    let frame = |t: f64, x: &[f64], bodies: &[DifferentialDrive], connected| Frame {
        time_s: t,
        positions_m: x.to_vec(),
        bodies: bodies.iter().map(DifferentialDrive::offset_point).collect(),
        snr: snr_at(x),
        connected,
    };
    let mut frames = vec![frame(0.0, &x, &bodies, verifier.free(&x))];
    let mut max_body = vec![0.0_f64; paths.len()];
    let mut max_tracking = vec![0.0_f64; paths.len()];
    let end = reference.duration() + stepping.overtime_s;
    let mut t = 0.0;
    while t < end && x != goal {
        // End the step at the next waypoint time, so that following the reference traces it.
        let next = reference
            .times
            .iter()
            .find(|&&w| w > t + 1e-12)
            .copied()
            .unwrap_or(f64::INFINITY);
        let dt = stepping.dt_s.min(next - t).max(1e-9);
        let (target, speeds) = reference.at(t);
        let snr = snr_at(&x);
        let mut y = x.clone();
        for (r, controller) in controllers.iter_mut().enumerate() {
            let sense = Sense {
                time_s: t,
                dt_s: dt,
                position_m: x[r],
                reference_m: target[r],
                reference_speed: speeds[r],
                max_speed: office.speeds[r],
                snr,
            };
            let top = office.speeds[r];
            let v = controller.speed(&sense).clamp(-top, top);
            y[r] = (x[r] + v * dt).clamp(0.0, goal[r]);
            max_tracking[r] = max_tracking[r].max((x[r] - target[r]).abs());
        }
        let connected = verifier.segment(&x, &y).is_ok();
        for (r, body) in bodies.iter_mut().enumerate() {
            let (from, to) = (paths[r].at(x[r]), paths[r].at(y[r]));
            let velocity = [(to[0] - from[0]) / dt, (to[1] - from[1]) / dt];
            stepping.tracker.step(body, to, velocity, dt);
            let q = body.offset_point();
            max_body[r] = max_body[r].max((q[0] - to[0]).hypot(q[1] - to[1]));
        }
        t += dt;
        x = y;
        frames.push(frame(t, &x, &bodies, connected));
    }
    Run {
        frames,
        max_body_error_m: max_body,
        max_tracking_error_m: max_tracking,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::layers::{Coordinator, FileRoutes, Follow, MissionPlanner, RrtCoordinator};
    use crate::office::MissionFile;

    #[test]
    fn a_team_that_follows_its_references_stays_connected_at_every_step() {
        let office = MissionFile::parse(include_str!("../../../scenarios/office.toml"))
            .expect("TOML")
            .office()
            .expect("a valid mission");
        let waypoints = FileRoutes.waypoints(&office);
        let reference = RrtCoordinator::default()
            .coordinate(&office, &waypoints)
            .expect("a plan");
        let stepping = Stepping::default();
        // Gain 1 / dt: each step lands on the reference, so the team traces the plan.
        let mut controllers: Vec<Box<dyn MotionController>> = (0..3)
            .map(|_| {
                Box::new(Follow {
                    gain: 1.0 / stepping.dt_s,
                }) as Box<dyn MotionController>
            })
            .collect();
        let map = office.radio_map().expect("a map");
        let run = run(&office, &reference, &mut controllers, &map, &stepping);
        let last = run.frames.last().expect("frames");
        assert_eq!(last.positions_m, reference.world.goal(), "the team arrives");
        assert_eq!(run.connected_fraction(), 1.0);
        // Every step again, independently: the straight piece between two frames.
        let verifier = Verifier::new(&reference.world, Connectivity::General);
        for pair in run.frames.windows(2) {
            verifier
                .segment(&pair[0].positions_m, &pair[1].positions_m)
                .expect("connected throughout the step");
        }
        for r in 0..3 {
            let lag = run.max_tracking_error_m[r];
            assert!(lag < 1e-9, "robot {r} strays {lag} m from its reference");
            // Bodies turn on the spot at corners of the paths, where the point they follow
            // changes direction within one 0.1 s step at up to 0.6 m/s.
            assert!(
                run.max_body_error_m[r] < 0.09,
                "robot {r}: {}",
                run.max_body_error_m[r]
            );
        }
        assert!(last.time_s <= reference.duration() + 1e-9);
        assert!(run.frames.iter().all(|f| f.snr > 0.0 && f.snr.is_finite()));
    }
}
