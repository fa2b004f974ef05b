//! The team in closed loop: every robot's motion controller picks a speed along its path at
//! each sample, a guard keeps the group connected, the differential-drive bodies track the
//! points at those distances, and every step is checked exactly.
//!
//! Between samples each robot holds its speed, so the team moves on a straight piece of
//! configuration space, which [`Verifier::segment`] checks exactly (the verifier's own code
//! path, not a sample). Steps end at the reference's waypoint times, so a robot that follows
//! its reference exactly traces the coordinator's verified plan.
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
//! step, with no waiting: the escape always exists.

use camp_coord::connectivity::Connectivity;
use camp_coord::geometry::Point;
use camp_coord::verify::Verifier;
use camp_radio::field::Field;

use crate::layers::{Follow, MotionController, Reference, Sense};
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
    /// Whether the step that ended here kept the group connected throughout (the verifier's
    /// exact test, independent of the guard's).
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

    /// `value` averaged over the run's time, each step by the mean of its two ends (exact
    /// for a robot standing in a static field, unbiased for one driving over a continuous
    /// field).
    pub fn time_average(&self, value: impl Fn(&Frame) -> f64) -> f64 {
        let values: Vec<f64> = self.frames.iter().map(value).collect();
        let total = self
            .frames
            .windows(2)
            .zip(values.windows(2))
            .map(|(f, v)| 0.5 * (v[0] + v[1]) * (f[1].time_s - f[0].time_s))
            .fold(0.0, |sum, piece| sum + piece);
        total / self.duration_s()
    }
}

/// How a run is stepped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stepping {
    /// The longest step, s.
    pub dt_s: f64,
    /// The longest a run may go on after the reference ends, while lagging robots arrive
    /// (they drive straight to their goals then), s.
    pub overtime_s: f64,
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
    /// Nothing: the controllers have their way.
    Off,
}

impl Default for Stepping {
    fn default() -> Self {
        Stepping {
            dt_s: 0.1,
            overtime_s: 30.0,
            chassis: Chassis::INDOOR,
            tracker: Tracker { gain: 4.0 },
            guard: Guarding::Full,
        }
    }
}

/// What the guard knows of the team: the reference, the verifier, the speeds and the bounds.
struct Team<'a> {
    reference: &'a Reference,
    verifier: Verifier<'a>,
    goal: Vec<f64>,
    nominal: &'a [f64],
    top: &'a [f64],
    /// How far each robot may stray from its reference, m.
    slack: Vec<f64>,
    dt: f64,
    end: f64,
}

/// Errors below this are rounding: a robot this close is on its reference, m.
const ON_REFERENCE_M: f64 = 1e-9;

impl Team<'_> {
    /// When the step from `t` ends: after `dt`, or at the next waypoint time.
    fn step_end(&self, t: f64) -> f64 {
        let next = self
            .reference
            .times
            .iter()
            .find(|&&w| w > t + 1e-12)
            .copied()
            .unwrap_or(f64::INFINITY);
        (t + self.dt).min(next)
    }

    /// What robot `r` senses at `t` before a step of `dt`.
    fn sense(&self, r: usize, t: f64, dt: f64, x: &[f64], speed: f64, snr: f64) -> Sense {
        let (target, speeds) = self.reference.at(t);
        Sense {
            time_s: t,
            dt_s: dt,
            position_m: x[r],
            speed,
            reference_m: target[r],
            reference_speed: speeds[r],
            nominal_speed: self.nominal[r],
            max_speed: self.top[r],
            snr,
        }
    }

    /// Where `speeds` held from `t` to `end` take the team from `x`, within the paths.
    fn advance(&self, x: &[f64], speeds: &[f64], dt: f64) -> Vec<f64> {
        (0..x.len())
            .map(|r| (x[r] + speeds[r] * dt).clamp(0.0, self.goal[r]))
            .collect()
    }

    /// The escape's speeds at `t`: every robot following its reference.
    fn escape_speeds(&self, t: f64, dt: f64, x: &[f64]) -> Vec<f64> {
        (0..x.len())
            .map(|r| Follow.speed(&self.sense(r, t, dt, x, 0.0, 0.0)))
            .collect()
    }

    /// Whether the step from `x` to `y` ending at `t` keeps the promise: every robot within
    /// its slack at `y`, the step connected, and the escape from `y` connected at every step
    /// until all are on their references. (The escape only shrinks errors, so the slack needs
    /// checking once.)
    fn promise(
        &self,
        x: &[f64],
        mut t: f64,
        mut y: Vec<f64>,
        guarding: Guarding,
    ) -> Result<(), Veto> {
        let (target, _) = self.reference.at(t);
        if (0..y.len()).any(|r| (y[r] - target[r]).abs() > self.slack[r] + ON_REFERENCE_M) {
            return Err(Veto::Bound);
        }
        if guarding == Guarding::Bound {
            return Ok(());
        }
        self.verifier
            .segment(x, &y)
            .map_err(|_| Veto::Connectivity)?;
        loop {
            let (target, _) = self.reference.at(t);
            if y.iter()
                .zip(&target)
                .all(|(y, r)| (y - r).abs() <= ON_REFERENCE_M)
            {
                return Ok(());
            }
            let end = self.step_end(t);
            let z = self.advance(&y, &self.escape_speeds(t, end - t, &y), end - t);
            if t >= self.end || self.verifier.segment(&y, &z).is_err() {
                return Err(Veto::Connectivity);
            }
            (t, y) = (end, z);
        }
    }
}

/// Runs the team of `office` along `reference`, robot `i` driven by `controllers[i]`, under
/// the connectivity guard.
pub fn run(
    office: &Office,
    reference: &Reference,
    controllers: &mut [Box<dyn MotionController>],
    map: &RadioMap,
    stepping: &Stepping,
) -> Run {
    let world = &reference.world;
    let paths = world.paths();
    let n = paths.len();
    let guard = Team {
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
        end: reference.duration() + stepping.overtime_s,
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
    let snr_at = |x: &[f64]| map.snr(paths[base].at(x[base]));
    let frame = |t: f64, x: &[f64], bodies: &[DifferentialDrive], connected, veto| Frame {
        time_s: t,
        positions_m: x.to_vec(),
        references_m: reference.at(t).0,
        bodies: bodies.iter().map(DifferentialDrive::offset_point).collect(),
        snr: snr_at(x),
        connected,
        veto,
    };
    let mut x = vec![0.0; n];
    let mut frames = vec![frame(0.0, &x, &bodies, guard.verifier.free(&x), None)];
    let mut max_body = vec![0.0_f64; n];
    let mut max_tracking = vec![0.0_f64; n];
    let mut held = vec![0.0; n];
    let mut t = 0.0;
    while t < guard.end && x != guard.goal {
        let end = guard.step_end(t);
        let dt = end - t;
        let snr = snr_at(&x);
        let escape = guard.escape_speeds(t, dt, &x);
        // Once the plan is over, the mission is too: everyone drives to their goal.
        let proposed: Vec<f64> = if t >= reference.duration() {
            escape.clone()
        } else {
            controllers
                .iter_mut()
                .enumerate()
                .map(|(r, c)| {
                    let top = office.top_speeds[r];
                    c.speed(&guard.sense(r, t, dt, &x, held[r], snr))
                        .clamp(-top, top)
                })
                .collect()
        };
        let wanted = guard.advance(&x, &proposed, dt);
        let fallback = guard.advance(&x, &escape, dt);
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
        }
        held = speeds;
        t = end;
        x = y;
        let (target, _) = reference.at(t);
        for r in 0..n {
            max_tracking[r] = max_tracking[r].max((x[r] - target[r]).abs());
        }
        frames.push(frame(t, &x, &bodies, connected, veto));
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

    fn office() -> Office {
        MissionFile::parse(include_str!("../../../scenarios/office.toml"))
            .expect("TOML")
            .office()
            .expect("a valid mission")
    }

    /// Stands whenever it may: the guard must do all the work.
    struct Lazy;

    impl MotionController for Lazy {
        fn speed(&mut self, _: &Sense) -> f64 {
            0.0
        }
    }

    fn check(run: &Run, reference: &Reference, bound: f64, base: usize) {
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
        let office = office();
        let reference = RrtCoordinator::default()
            .coordinate(&office, &FileRoutes.waypoints(&office))
            .expect("a plan");
        let stepping = Stepping::default();
        let mut controllers: Vec<Box<dyn MotionController>> =
            (0..3).map(|_| Box::new(Follow) as _).collect();
        let map = office.radio_map().expect("a map");
        let run = run(&office, &reference, &mut controllers, &map, &stepping);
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
    fn the_guard_keeps_a_robot_that_would_stand_forever_connected_and_within_its_bound() {
        let office = office();
        let reference = RrtCoordinator::default()
            .coordinate(&office, &FileRoutes.waypoints(&office))
            .expect("a plan");
        let mut controllers: Vec<Box<dyn MotionController>> =
            (0..3).map(|_| Box::new(Follow) as _).collect();
        controllers[office.base_robot] = Box::new(Lazy);
        let map = office.radio_map().expect("a map");
        let run = run(
            &office,
            &reference,
            &mut controllers,
            &map,
            &Stepping::default(),
        );
        check(&run, &reference, office.tracking_bound_m, office.base_robot);
        assert!(run.vetoes(Veto::Bound) > 0, "the guard had to act");
        // Standing is allowed as far as the bound: the lag reaches it.
        let lag = run.max_tracking_error_m[office.base_robot];
        assert!(lag > 0.5 * office.tracking_bound_m, "lag {lag} m");
    }
}
