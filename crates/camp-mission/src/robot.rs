//! Robots in the plane: the differential-drive robot of the thesis (L255-276), driven through
//! an offset point so that it behaves as a single integrator, and the tracker that makes that
//! point follow a reference.
//!
//! The wheel centre `q` cannot move sideways, but the point `q' = q + d (cos θ, sin θ)` can:
//! `q̇' = R(θ) A (ω_r, ω_l)` with `A = [[r/2, r/2], [d r / L, -d r / L]]`, and both `R(θ)` and
//! `A` are invertible, so any desired velocity `u` of `q'` is met by the wheel speeds
//! `A⁻¹ R(θ)ᵀ u`. The simulation holds the wheel speeds over each step and integrates the
//! unicycle exactly (an arc of a circle), so the only error is that `q'`'s velocity turns with
//! the robot during a step.

use camp_coord::geometry::Point;

/// A differential-drive robot's geometry and limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Chassis {
    /// Wheel radius r, m.
    pub wheel_radius_m: f64,
    /// Distance between the wheels L, m.
    pub wheel_base_m: f64,
    /// How far ahead of the wheel axle the controlled point q' is, d > 0, m.
    pub offset_m: f64,
    /// The fastest a wheel turns, rad/s (both are scaled down together beyond it).
    pub max_wheel_speed: f64,
}

impl Chassis {
    /// A small indoor robot: 3.5 cm wheels 23 cm apart (about a Pioneer-class base at half
    /// size), the controlled point 10 cm ahead, wheels up to 30 rad/s (1.05 m/s).
    pub const INDOOR: Chassis = Chassis {
        wheel_radius_m: 0.035,
        wheel_base_m: 0.23,
        offset_m: 0.1,
        max_wheel_speed: 30.0,
    };

    /// The wheel speeds `(ω_r, ω_l)` that give the offset point the velocity `u` at heading
    /// `theta`, scaled down together if a wheel would exceed its limit.
    pub fn wheel_speeds(&self, theta: f64, u: Point) -> (f64, f64) {
        let (sin, cos) = theta.sin_cos();
        // R(θ)ᵀ u: the velocity in the robot's frame, forward and to the left.
        let forward = cos * u[0] + sin * u[1];
        let left = -sin * u[0] + cos * u[1];
        let r = self.wheel_radius_m;
        let turn = left * self.wheel_base_m / (2.0 * self.offset_m * r);
        let (right_wheel, left_wheel) = (forward / r + turn, forward / r - turn);
        let fastest = right_wheel.abs().max(left_wheel.abs());
        let scale = if fastest > self.max_wheel_speed {
            self.max_wheel_speed / fastest
        } else {
            1.0
        };
        (right_wheel * scale, left_wheel * scale)
    }
}

/// A differential-drive robot: its pose and chassis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DifferentialDrive {
    /// The wheel centre q, m.
    pub position: Point,
    /// The heading θ, rad.
    pub heading: f64,
    /// Its geometry.
    pub chassis: Chassis,
}

impl DifferentialDrive {
    /// A robot whose offset point is at `point`, heading `heading`.
    pub fn with_offset_point_at(point: Point, heading: f64, chassis: Chassis) -> Self {
        let d = chassis.offset_m;
        DifferentialDrive {
            position: [point[0] - d * heading.cos(), point[1] - d * heading.sin()],
            heading,
            chassis,
        }
    }

    /// The controlled point q'.
    pub fn offset_point(&self) -> Point {
        let d = self.chassis.offset_m;
        [
            self.position[0] + d * self.heading.cos(),
            self.position[1] + d * self.heading.sin(),
        ]
    }

    /// Turns the wheels at `(ω_r, ω_l)` for `dt` seconds: an exact arc of the unicycle.
    pub fn drive(&mut self, (right, left): (f64, f64), dt: f64) {
        let r = self.chassis.wheel_radius_m;
        let v = r * (right + left) / 2.0;
        let w = r * (right - left) / self.chassis.wheel_base_m;
        let (theta, turned) = (self.heading, w * dt);
        if turned.abs() < 1e-9 {
            // The chord of a nearly straight arc, to second order in the turn.
            let mid = theta + 0.5 * turned;
            self.position[0] += v * dt * mid.cos();
            self.position[1] += v * dt * mid.sin();
        } else {
            self.position[0] += v / w * ((theta + turned).sin() - theta.sin());
            self.position[1] -= v / w * ((theta + turned).cos() - theta.cos());
        }
        self.heading = theta + turned;
    }
}

/// Makes a robot's offset point follow a moving reference: `u = v_ref + k (p_ref - q')`, so
/// that `e = p_ref - q'` obeys `ė = -k e` while the wheels can deliver `u`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tracker {
    /// The feedback gain k, 1/s.
    pub gain: f64,
}

impl Tracker {
    /// Drives `robot` for `dt` towards the reference at `target`, moving at `velocity`.
    pub fn step(&self, robot: &mut DifferentialDrive, target: Point, velocity: Point, dt: f64) {
        let q = robot.offset_point();
        let u = [
            velocity[0] + self.gain * (target[0] - q[0]),
            velocity[1] + self.gain * (target[1] - q[1]),
        ];
        let wheels = robot.chassis.wheel_speeds(robot.heading, u);
        robot.drive(wheels, dt);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol
    }

    #[test]
    fn the_wheel_speeds_give_the_offset_point_the_asked_velocity() {
        // Over a tiny step the offset point's displacement divided by the step is u.
        let chassis = Chassis {
            max_wheel_speed: f64::INFINITY,
            ..Chassis::INDOOR
        };
        for (theta, u) in [
            (0.0, [0.3, 0.0]),
            (0.7, [0.0, 0.4]),
            (-2.0, [-0.2, 0.1]),
            (3.0, [0.25, -0.35]),
        ] {
            let mut robot = DifferentialDrive::with_offset_point_at([1.0, 2.0], theta, chassis);
            let before = robot.offset_point();
            let dt = 1e-6;
            robot.drive(chassis.wheel_speeds(theta, u), dt);
            let after = robot.offset_point();
            let got = [(after[0] - before[0]) / dt, (after[1] - before[1]) / dt];
            assert!(
                close(got[0], u[0], 1e-5) && close(got[1], u[1], 1e-5),
                "{got:?} vs {u:?}"
            );
        }
    }

    #[test]
    fn constant_wheel_speeds_drive_an_exact_circle() {
        // ω_r != ω_l: a circle of radius v / w about a fixed centre; after a full turn the
        // robot is back where it started.
        let mut robot = DifferentialDrive {
            position: [0.0, 0.0],
            heading: 0.0,
            chassis: Chassis::INDOOR,
        };
        let wheels = (12.0, 8.0);
        let r = Chassis::INDOOR.wheel_radius_m;
        let (v, w) = (r * 10.0, r * 4.0 / Chassis::INDOOR.wheel_base_m);
        let centre = [0.0, v / w];
        let period = std::f64::consts::TAU / w;
        for _ in 0..1000 {
            robot.drive(wheels, period / 1000.0);
            let radius = (robot.position[0] - centre[0]).hypot(robot.position[1] - centre[1]);
            assert!(close(radius, v / w, 1e-12), "{radius}");
        }
        assert!(robot.position[0].abs() < 1e-12 && robot.position[1].abs() < 1e-12);
    }

    #[test]
    fn wheel_limits_scale_both_wheels_and_keep_the_direction() {
        let chassis = Chassis::INDOOR;
        let (right, left) = chassis.wheel_speeds(0.3, [3.0, 1.0]);
        assert!(close(
            right.abs().max(left.abs()),
            chassis.max_wheel_speed,
            1e-12
        ));
        let free = Chassis {
            max_wheel_speed: f64::INFINITY,
            ..chassis
        }
        .wheel_speeds(0.3, [3.0, 1.0]);
        assert!(close(right / left, free.0 / free.1, 1e-12));
    }

    #[test]
    fn the_tracker_follows_a_square_corner_within_millimetres() {
        // The reference runs at 0.5 m/s east for 4.01 s, then north: at the corner, half-way
        // through a 20 ms step, its velocity jumps by 0.71 m/s, which the held control misses
        // for 10 ms (7 mm), and the offset point's velocity turns with the robot within each
        // step (under a millimetre). The feedback then halves the error every 0.17 s.
        let (speed, corner) = (0.5, 4.01);
        let reference = |t: f64| -> (Point, Point) {
            if t < corner {
                ([speed * t, 0.0], [speed, 0.0])
            } else {
                ([speed * corner, speed * (t - corner)], [0.0, speed])
            }
        };
        let mut robot = DifferentialDrive::with_offset_point_at([0.0, 0.0], 0.0, Chassis::INDOOR);
        let tracker = Tracker { gain: 4.0 };
        let dt = 0.02;
        let mut worst: f64 = 0.0;
        for k in 0..400 {
            let t = k as f64 * dt;
            let (p, v) = reference(t);
            tracker.step(&mut robot, p, v, dt);
            let (next, _) = reference(t + dt);
            let q = robot.offset_point();
            worst = worst.max((q[0] - next[0]).hypot(q[1] - next[1]));
        }
        // The corner's 7.07 mm, and what turning adds stays below 0.9 mm.
        let corner_miss = speed * std::f64::consts::SQRT_2 * 0.01;
        assert!(
            worst >= corner_miss - 1e-9,
            "worst tracking error {worst} m"
        );
        assert!(worst < corner_miss + 9e-4, "worst tracking error {worst} m");
    }
}
