//! The team in closed loop: every robot's motion controller picks a speed along its path at
//! each sample, a guard keeps the group connected, the differential-drive bodies track the
//! points at those distances, and every step is checked exactly.
//!
//! Between samples each robot holds its speed, so the team moves on a straight piece of
//! configuration space, which [`Verifier::segment`] checks exactly (the verifier's own code
//! path, not a sample). Steps end exactly at the reference's waypoint times, and a robot that
//! ends a step within 1e-9 m of its reference is put on it, so a robot that follows its
//! reference traces the coordinator's verified plan exactly. Connectivity and the SNR are those
//! of the path points; the bodies follow them within [`Run::max_body_error_m`].
//!
//! **The guard.** A controller may stand where the channel is good and catch up later, but
//! the group must stay connected meanwhile. The guard keeps one promise at every sample:
//! from the team's configuration, every robot following its reference with [`Follow`]
//! (closing its error at its top speed's margin) is connected at every step until all are
//! back on their references, and from there on the plan is verified. A proposed step is taken
//! only if it keeps the promise (the step, and the escape from where it ends, pass
//! [`Verifier::segment`], and the base robot stays within its tracking bound); otherwise the
//! team takes the first step of the escape, which the promise already covers. The promise
//! holds at the start (everyone on the plan), so by induction the group is connected at every
//! step, with no waiting: the escape always exists. Once the plan is over, everyone takes the
//! escape to their goals, which closes every error in finite time, so every run arrives.

use camp_coord::connectivity::Connectivity;
use camp_coord::geometry::Point;
use camp_coord::plan::TimedPlan;
use camp_coord::verify::Verifier;
use camp_radio::field::Field;

use camp_motion::control::{Follow, MotionController, Sense};

use crate::office::{Office, RadioMap};
use crate::robot::{Chassis, DifferentialDrive, Tracker};

/// One sample of the run.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// Since the start, s.
    pub time_s: f64,
    /// Each robot's distance along its path, m.
    pub positions_m: Vec<f64>,
    /// Each robot's reference at this time, m.
    pub references_m: Vec<f64>,
    /// Where each robot's body is (its offset point), m.
    pub bodies: Vec<Point>,
    /// The SNR of the base-station link at the base robot (linear).
    pub snr: f64,
    /// Whether the step that ended here kept the group connected throughout: the verifier's
    /// exact test of the executed step, whatever the guard decided.
    pub connected: bool,
    /// Why the guard refused the controllers' step that ended here, if it did.
    pub veto: Option<Veto>,
}

/// Why the guard refused a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Veto {
    /// It would take the base robot beyond its tracking bound.
    Bound,
    /// The step, or the escape from where it ends, would break the group's connectivity.
    Connectivity,
}

/// What a run did.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    /// Every sample, the start included.
    pub frames: Vec<Frame>,
    /// Each robot's largest distance between its body and the point of its path it should be
    /// at, at the same instant, m.
    pub max_body_error_m: Vec<f64>,
    /// Each robot's largest lead on or lag behind its reference at a sample, m.
    pub max_tracking_error_m: Vec<f64>,
}

impl Run {
    /// The fraction of steps during which the group stayed connected throughout.
    pub fn connected_fraction(&self) -> f64 {
        let steps = self.frames.len().saturating_sub(1).max(1);
        self.frames[1..].iter().filter(|f| f.connected).count() as f64 / steps as f64
    }

    /// How many of the controllers' steps the guard refused for `why`.
    pub fn vetoes(&self, why: Veto) -> usize {
        self.frames.iter().filter(|f| f.veto == Some(why)).count()
    }

    /// How long the mission took, s.
    pub fn duration_s(&self) -> f64 {
        self.frames.last().map_or(0.0, |f| f.time_s)
    }

    /// The mean of `value` (a function of robot `robot`'s distance along its path) over each
    /// step: where the robot stood, the value there; where it moved, the mean over the
    /// midpoints of pieces at most `spacing` long. Never the ends of a move alone: a
    /// controller that stops where the value peaks must not be credited with the peak while
    /// it drives to it and away.
    pub fn step_means(&self, robot: usize, value: impl Fn(f64) -> f64, spacing: f64) -> Vec<f64> {
        self.frames
            .windows(2)
            .map(|w| {
                let (a, b) = (w[0].positions_m[robot], w[1].positions_m[robot]);
                if a == b {
                    return value(a);
                }
                let pieces = ((b - a).abs() / spacing).ceil().max(1.0);
                let n = pieces as usize;
                (0..n)
                    .map(|i| value(a + (b - a) * (i as f64 + 0.5) / pieces))
                    .fold(0.0, |sum, v| sum + v)
                    / pieces
            })
            .collect()
    }

    /// `value` of robot `robot`'s position averaged over the run's time, as
    /// [`Run::step_means`] takes it over each step.
    pub fn time_average(&self, robot: usize, value: impl Fn(f64) -> f64, spacing: f64) -> f64 {
        let means = self.step_means(robot, value, spacing);
        let total = self
            .frames
            .windows(2)
            .zip(means)
            .fold(0.0, |sum, (w, m)| sum + m * (w[1].time_s - w[0].time_s));
        total / self.duration_s()
    }
}

/// How a run is stepped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stepping {
    /// The longest step, s (positive).
    pub dt_s: f64,
    /// The bodies' chassis.
    pub chassis: Chassis,
    /// The bodies' tracker.
    pub tracker: Tracker,
    /// What the guard enforces.
    pub guard: Guarding,
}

/// What the guard enforces. Anything less than [`Guarding::Full`] is a counterfactual, to
/// show what the guard does: connectivity is still measured at every step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Guarding {
    /// The tracking bound and the group's connectivity (the promise).
    Full,
    /// The tracking bound only.
    Bound,
    /// Nothing: the controllers have their way until the plan is over.
    Off,
}

impl Default for Stepping {
    fn default() -> Self {
        Stepping {
            dt_s: 0.1,
            chassis: Chassis::INDOOR,
            tracker: Tracker { gain: 4.0 },
            guard: Guarding::Full,
        }
    }
}

/// Errors below this are rounding: a robot this close to its reference at the end of a step
/// is put on it, m.
const ON_REFERENCE_M: f64 = 1e-9;

/// A step that would end this close before a waypoint time ends at it, s.
const AT_WAYPOINT_S: f64 = 1e-9;

/// What the guard knows of the team: the reference, the verifier, the speeds and the bounds.
struct Guard<'a> {
    reference: &'a TimedPlan,
    verifier: Verifier<'a>,
    goal: Vec<f64>,
    nominal: &'a [f64],
    top: &'a [f64],
    /// How far each robot may stray from its reference, m.
    slack: Vec<f64>,
    dt: f64,
}

impl Guard<'_> {
    /// When the step from `t` ends: after `dt`, or exactly at the next waypoint time if that
    /// comes first (or within [`AT_WAYPOINT_S`] after).
    fn step_end(&self, t: f64) -> f64 {
        let times = self.reference.times();
        let end = t + self.dt;
        match times.get(times.partition_point(|&w| w <= t)) {
            Some(&next) if end >= next - AT_WAYPOINT_S => next,
            _ => end,
        }
    }

    /// What each robot senses at `t` before a step of `dt`.
    fn senses(&self, t: f64, dt: f64, x: &[f64], held: &[f64], snrs: &[f64]) -> Vec<Sense> {
        let (target, speeds) = self.reference.at(t);
        (0..x.len())
            .map(|r| Sense {
                time_s: t,
                dt_s: dt,
                position_m: x[r],
                speed: held[r],
                reference_m: target[r],
                reference_speed: speeds[r],
                nominal_speed: self.nominal[r],
                max_speed: self.top[r],
                snr: snrs[r],
            })
            .collect()
    }

    /// The escape's speeds: every robot following its reference.
    fn escape(senses: &[Sense]) -> Vec<f64> {
        senses.iter().map(|s| Follow.speed(s)).collect()
    }

    /// Where `speeds` held for `dt` take the team from `x`, within the paths, with a robot
    /// that ends within [`ON_REFERENCE_M`] of its reference `target` put on it.
    fn advance(&self, x: &[f64], speeds: &[f64], dt: f64, target: &[f64]) -> Vec<f64> {
        (0..x.len())
            .map(|r| {
                let y = (x[r] + speeds[r] * dt).clamp(0.0, self.goal[r]);
                if (y - target[r]).abs() <= ON_REFERENCE_M {
                    target[r]
                } else {
                    y
                }
            })
            .collect()
    }

    /// Whether the step from `x` to `y` ending at `t` keeps the promise: every robot within
    /// its slack at `y`, the step connected, and the escape from `y` connected at every step
    /// until all are on their references. (The escape only shrinks errors, by its margin
    /// every step or to nothing, so the slack needs checking once, and it ends.)
    fn promise(
        &self,
        x: &[f64],
        mut t: f64,
        mut y: Vec<f64>,
        guarding: Guarding,
    ) -> Result<(), Veto> {
        let (target, _) = self.reference.at(t);
        let within = |r: usize| (y[r] - target[r]).abs() <= self.slack[r];
        // A NaN position is out of bounds too.
        if !(0..y.len()).all(within) {
            return Err(Veto::Bound);
        }
        if guarding == Guarding::Bound {
            return Ok(());
        }
        self.verifier
            .segment(x, &y)
            .map_err(|_| Veto::Connectivity)?;
        // The escape ignores speeds held and SNRs.
        let zeros = vec![0.0; y.len()];
        let mut target = target;
        while y != target {
            let end = self.step_end(t);
            let dt = end - t;
            let speeds = Self::escape(&self.senses(t, dt, &y, &zeros, &zeros));
            let next = self.reference.at(end).0;
            let z = self.advance(&y, &speeds, dt, &next);
            self.verifier
                .segment(&y, &z)
                .map_err(|_| Veto::Connectivity)?;
            (t, y, target) = (end, z, next);
        }
        Ok(())
    }
}

/// Runs the team of `office` along `reference`, robot `i` driven by `controllers[i]` (one
/// per robot), under the connectivity guard, until every robot is at its goal.
pub fn run(
    office: &Office,
    reference: &TimedPlan,
    controllers: &mut [Box<dyn MotionController>],
    map: &RadioMap,
    stepping: &Stepping,
) -> Run {
    let world = reference.world();
    let paths = world.paths();
    let n = paths.len();
    assert_eq!(controllers.len(), n, "one motion controller per robot");
    assert!(stepping.dt_s > 0.0, "steps of a positive length");
    let guard = Guard {
        reference,
        verifier: Verifier::new(world, Connectivity::General),
        goal: world.goal(),
        nominal: &office.speeds,
        top: &office.top_speeds,
        slack: (0..n)
            .map(|r| {
                if r == office.base_robot {
                    office.tracking_bound_m
                } else {
                    0.0
                }
            })
            .collect(),
        dt: stepping.dt_s,
    };
    let heading = |r: usize, s: f64| {
        let (a, b) = (paths[r].at(s), paths[r].at((s + 1e-3).min(guard.goal[r])));
        (b[1] - a[1]).atan2(b[0] - a[0])
    };
    let mut bodies: Vec<DifferentialDrive> = (0..n)
        .map(|r| {
            DifferentialDrive::with_offset_point_at(
                paths[r].at(0.0),
                heading(r, 0.0),
                stepping.chassis,
            )
        })
        .collect();
    let base = office.base_robot;
    let snrs = |x: &[f64]| -> Vec<f64> { (0..n).map(|r| map.snr(paths[r].at(x[r]))).collect() };
    let frame =
        |t: f64, x: &[f64], snr: f64, bodies: &[DifferentialDrive], connected, veto| Frame {
            time_s: t,
            positions_m: x.to_vec(),
            references_m: reference.at(t).0,
            bodies: bodies.iter().map(DifferentialDrive::offset_point).collect(),
            snr,
            connected,
            veto,
        };
    let mut x = vec![0.0; n];
    let mut here = snrs(&x);
    let mut frames = vec![frame(
        0.0,
        &x,
        here[base],
        &bodies,
        guard.verifier.free(&x),
        None,
    )];
    let mut max_body = vec![0.0_f64; n];
    let mut max_tracking = vec![0.0_f64; n];
    let mut held = vec![0.0; n];
    let mut t = 0.0;
    while x != guard.goal {
        let end = guard.step_end(t);
        let dt = end - t;
        let senses = guard.senses(t, dt, &x, &held, &here);
        let escape = Guard::escape(&senses);
        // Once the plan is over, the mission is too: everyone drives to their goal.
        let proposed: Vec<f64> = if t >= reference.duration() {
            escape.clone()
        } else {
            controllers
                .iter_mut()
                .zip(&senses)
                .enumerate()
                .map(|(r, (c, sense))| {
                    let v = c.speed(sense);
                    if v.is_finite() {
                        v.clamp(-sense.max_speed, sense.max_speed)
                    } else {
                        escape[r]
                    }
                })
                .collect()
        };
        let (target, _) = reference.at(end);
        let wanted = guard.advance(&x, &proposed, dt, &target);
        let fallback = guard.advance(&x, &escape, dt, &target);
        let veto = if wanted == fallback || stepping.guard == Guarding::Off {
            None
        } else {
            guard.promise(&x, end, wanted.clone(), stepping.guard).err()
        };
        let (y, speeds) = match veto {
            None => (wanted, proposed),
            Some(_) => (fallback, escape),
        };
        let connected = guard.verifier.segment(&x, &y).is_ok();
        for (r, body) in bodies.iter_mut().enumerate() {
            let (from, to) = (paths[r].at(x[r]), paths[r].at(y[r]));
            let velocity = [(to[0] - from[0]) / dt, (to[1] - from[1]) / dt];
            stepping.tracker.step(body, from, velocity, dt);
            let q = body.offset_point();
            max_body[r] = max_body[r].max((q[0] - to[0]).hypot(q[1] - to[1]));
            max_tracking[r] = max_tracking[r].max((y[r] - target[r]).abs());
        }
        held = speeds;
        t = end;
        x = y;
        here = snrs(&x);
        frames.push(frame(t, &x, here[base], &bodies, connected, veto));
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
    use crate::layers::{Coordinator, FileRoutes, MissionPlanner, RrtCoordinator};
    use crate::office::MissionFile;

    /// The office patrolled with `base` as the base robot's controller, the others following.
    fn patrol(base: Box<dyn MotionController>) -> (Office, TimedPlan, Run) {
        let office = MissionFile::parse(include_str!("../../../scenarios/office.toml"))
            .expect("TOML")
            .office()
            .expect("a valid mission");
        let reference = RrtCoordinator::default()
            .coordinate(&office, &FileRoutes.waypoints(&office))
            .expect("a plan");
        let run = drive(&office, &reference, base);
        (office, reference, run)
    }

    /// A run of `office` along `reference`, `base` driving the base robot and the others
    /// following.
    fn drive(office: &Office, reference: &TimedPlan, base: Box<dyn MotionController>) -> Run {
        let mut controllers: Vec<Box<dyn MotionController>> = (0..office.speeds.len())
            .map(|_| Box::new(Follow) as _)
            .collect();
        controllers[office.base_robot] = base;
        let map = office.radio_map().expect("a map");
        run(
            office,
            reference,
            &mut controllers,
            &map,
            &Stepping::default(),
        )
    }

    /// Stands whenever it may: the guard must do all the work.
    struct Lazy;

    impl MotionController for Lazy {
        fn speed(&mut self, _: &Sense) -> f64 {
            0.0
        }
    }

    fn check(run: &Run, reference: &TimedPlan, bound: f64, base: usize) {
        let last = run.frames.last().expect("frames");
        assert_eq!(
            last.positions_m,
            reference.world().goal(),
            "the team arrives"
        );
        assert_eq!(run.connected_fraction(), 1.0);
        // Every step again, independently: the straight piece between two frames.
        let verifier = Verifier::new(reference.world(), Connectivity::General);
        for pair in run.frames.windows(2) {
            verifier
                .segment(&pair[0].positions_m, &pair[1].positions_m)
                .expect("connected throughout the step");
        }
        for (r, &e) in run.max_tracking_error_m.iter().enumerate() {
            let allowed = if r == base { bound } else { 0.0 };
            assert!(
                e <= allowed + 1e-9,
                "robot {r} strays {e} m from its reference"
            );
        }
    }

    #[test]
    fn a_team_that_follows_its_references_traces_the_plan() {
        let (office, reference, run) = patrol(Box::new(Follow));
        check(&run, &reference, 0.0, office.base_robot);
        assert_eq!(run.vetoes(Veto::Bound) + run.vetoes(Veto::Connectivity), 0);
        assert!(run.duration_s() <= reference.duration() + 1e-9);
        // The bodies track their path points at the same instant; they turn on the spot at
        // the paths' corners, where the point changes direction within one step.
        for (r, e) in run.max_body_error_m.iter().enumerate() {
            assert!(*e < 0.05, "robot {r}'s body strays {e} m");
        }
        assert!(run.frames.iter().all(|f| f.snr > 0.0 && f.snr.is_finite()));
    }

    #[test]
    fn steps_end_exactly_at_round_waypoint_times() {
        // Sums of 0.1 s steps miss 0.8 s and 1.0 s by an ulp; the steps must still end there,
        // so that followers stay exactly on the plan.
        let office = MissionFile::parse(
            "base_station = [-5.0, 0.0]\n\
             [[robots]]\npath = [[0.0, 0.0], [2.0, 0.0]]\nbase_link = true\n\
             [[robots]]\npath = [[0.0, 1.0], [2.0, 1.0]]\nspeed_m_per_s = 0.5",
        )
        .expect("TOML")
        .office()
        .expect("a valid mission");
        let waypoints = vec![
            vec![0.0, 0.0],
            vec![0.24, 0.4],
            vec![0.24, 0.5],
            vec![0.54, 1.0],
            vec![2.0, 2.0],
        ];
        let reference = TimedPlan::new(office.world.clone(), waypoints, &office.speeds)
            .expect("a plan for the office");
        let run = drive(&office, &reference, Box::new(Follow));
        for w in reference.times() {
            assert!(
                run.frames.iter().any(|f| f.time_s == *w),
                "no step ends at {w} s"
            );
        }
        assert!(run.max_tracking_error_m.iter().all(|&e| e == 0.0));
        assert_eq!(run.duration_s(), reference.duration());
    }

    #[test]
    fn the_guard_keeps_a_robot_that_would_stand_forever_connected_and_within_its_bound() {
        let (office, reference, run) = patrol(Box::new(Lazy));
        check(&run, &reference, office.tracking_bound_m, office.base_robot);
        assert!(run.vetoes(Veto::Bound) > 0, "the guard had to act");
        // Standing is allowed as far as the bound: the lag reaches it.
        let lag = run.max_tracking_error_m[office.base_robot];
        assert!(lag > 0.5 * office.tracking_bound_m, "lag {lag} m");
    }
}
