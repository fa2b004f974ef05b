use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};

use crate::MotionError;

/// The state dimension: `x = (Delta, v, Delta_I, z, 1)`.
pub const STATE: usize = 5;
/// A state vector.
pub type State = SVector<f64, STATE>;
/// A state matrix.
pub type Matrix = SMatrix<f64, STATE, STATE>;

/// The robot's two modes (L1305-1318): standing (`sigma = 0`, braking with `-k_v v`, the buffer
/// draining at the stop throughput) or driving (`sigma = 1`, acceleration `u`, draining at the
/// mean throughput).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Mode {
    /// `sigma = 0`.
    Stand,
    /// `sigma = 1`.
    Drive,
}

impl Mode {
    /// Both modes, standing first.
    pub const BOTH: [Mode; 2] = [Mode::Stand, Mode::Drive];
}

/// The switched affine system of chapter 5 with its buffer (L1330-1354), as a linear system in
/// the augmented state `(Delta, v, Delta_I, z, 1)`.
///
/// The printed `A_0`, `A_1` lack the `-v_ref` of `d Delta / dt = v - v_ref` although the text
/// says `v` is the absolute speed (it decays to 0 when standing); camp puts `-v_ref` in column 5
/// of row 1.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BufferRobot {
    /// Braking rate `k_v`, 1/s.
    pub braking: f64,
    /// Reference speed `v_ref`, m/s.
    pub v_ref: f64,
    /// Data inflow `R_in`.
    pub inflow: f64,
    /// Throughput when standing at a good spot, `U_hat`.
    pub stand_throughput: f64,
    /// Mean throughput when driving, `U_bar`.
    pub drive_throughput: f64,
}

impl BufferRobot {
    /// The largest braking rate `k_v`, 1/s: a robot that stops within 0.1 ms. Beyond it the
    /// matrix exponential only costs more time and says nothing new.
    pub const MAX_BRAKING: f64 = 1e4;
    /// The largest reference speed, rate or throughput taken: larger values are typing errors.
    pub const MAX_RATE: f64 = 1e6;

    /// The thesis' braking rate `k_v`, 1/s (L1483).
    pub const THESIS_BRAKING: f64 = 100.0;
    /// The thesis' data inflow `R_in`.
    pub const THESIS_INFLOW: f64 = 2.0;
    /// The thesis' throughput standing at a good spot, `U_hat`.
    pub const THESIS_STAND_THROUGHPUT: f64 = 3.0;
    /// The thesis' mean throughput while driving, `U_bar`.
    pub const THESIS_DRIVE_THROUGHPUT: f64 = 1.0;

    /// The thesis' robot (L1483) at reference speed `v_ref`, m/s.
    pub fn thesis(v_ref: f64) -> Result<Self, MotionError> {
        BufferRobot::new(
            Self::THESIS_BRAKING,
            v_ref,
            Self::THESIS_INFLOW,
            Self::THESIS_STAND_THROUGHPUT,
            Self::THESIS_DRIVE_THROUGHPUT,
        )
    }

    /// The system with the given parameters: `0 < k_v <=` [`Self::MAX_BRAKING`], a reference
    /// speed `v_ref > 0` (the robot drives forward along its path), and an inflow and
    /// throughputs `>= 0`, all at most [`Self::MAX_RATE`].
    pub fn new(
        braking: f64,
        v_ref: f64,
        inflow: f64,
        stand_throughput: f64,
        drive_throughput: f64,
    ) -> Result<Self, MotionError> {
        MotionError::check(
            braking > 0.0 && braking <= Self::MAX_BRAKING,
            "k_v",
            braking,
            format!("a braking rate in (0, {:e}] 1/s", Self::MAX_BRAKING),
        )?;
        MotionError::check(
            v_ref > 0.0 && v_ref <= Self::MAX_RATE,
            "v_ref",
            v_ref,
            format!("a reference speed in (0, {:e}] m/s", Self::MAX_RATE),
        )?;
        for (name, v) in [
            ("R_in", inflow),
            ("U_hat", stand_throughput),
            ("U_bar", drive_throughput),
        ] {
            MotionError::check(
                (0.0..=Self::MAX_RATE).contains(&v),
                name,
                v,
                format!("a rate in [0, {:e}]", Self::MAX_RATE),
            )?;
        }
        Ok(BufferRobot {
            braking,
            v_ref,
            inflow,
            stand_throughput,
            drive_throughput,
        })
    }

    /// The continuous-time `(A_sigma, B_sigma)`.
    pub fn continuous(&self, mode: Mode) -> (Matrix, State) {
        let mut a = Matrix::zeros();
        a[(0, 1)] = 1.0;
        a[(0, 4)] = -self.v_ref;
        a[(2, 0)] = 1.0;
        let mut b = State::zeros();
        match mode {
            Mode::Stand => {
                a[(1, 1)] = -self.braking;
                a[(3, 4)] = self.inflow - self.stand_throughput;
            }
            Mode::Drive => {
                b[1] = 1.0;
                a[(3, 4)] = self.inflow - self.drive_throughput;
            }
        }
        (a, b)
    }

    /// The exact zero-order-hold discretization at sample time `tau`:
    /// `Phi = e^(A tau)`, `Gamma = int_0^tau e^(A s) B ds`, both read off
    /// `exp([[A, B], [0, 0]] tau)`.
    pub fn discretize(&self, mode: Mode, tau: f64) -> (Matrix, State) {
        let (a, b) = self.continuous(mode);
        let mut augmented = SMatrix::<f64, 6, 6>::zeros();
        augmented.fixed_view_mut::<5, 5>(0, 0).copy_from(&(a * tau));
        augmented.fixed_view_mut::<5, 1>(0, 5).copy_from(&(b * tau));
        let e = augmented.exp();
        (
            e.fixed_view::<5, 5>(0, 0).into_owned(),
            e.fixed_view::<5, 1>(0, 5).into_owned(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The parameters of L1483-1490: k_v = 100, U_hat = 3, U_bar = 1, R_in = 2.
    fn robot() -> BufferRobot {
        BufferRobot::thesis(0.1).unwrap()
    }

    /// Fourth-order Runge-Kutta on x' = A x + B u with u held, in `steps` steps over `tau`.
    fn integrate(a: &Matrix, b: &State, x: State, u: f64, tau: f64, steps: usize) -> State {
        let h = tau / steps as f64;
        let f = |x: &State| a * x + b * u;
        (0..steps).fold(x, |x, _| {
            let k1 = f(&x);
            let k2 = f(&(x + k1 * (h / 2.0)));
            let k3 = f(&(x + k2 * (h / 2.0)));
            let k4 = f(&(x + k3 * h));
            x + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0)
        })
    }

    #[test]
    fn exact_discretization_matches_the_integrated_ode() {
        let r = robot();
        let x0 = State::from([0.3, 0.05, -0.2, 1.5, 1.0]);
        for mode in Mode::BOTH {
            let (a, b) = r.continuous(mode);
            let (phi, gamma) = r.discretize(mode, 0.1);
            let exact = phi * x0 + gamma * 0.7;
            let numeric = integrate(&a, &b, x0, 0.7, 0.1, 10_000);
            assert!(
                (exact - numeric).norm() < 1e-10,
                "{mode:?}: {}",
                (exact - numeric).norm()
            );
        }
    }

    #[test]
    fn the_tracking_error_includes_the_reference_speed() {
        // Standing still, Delta falls at v_ref while v decays; the buffer grows at R_in - U_hat < 0.
        let (phi, _) = robot().discretize(Mode::Stand, 0.1);
        let x = phi * State::from([0.0, 0.0, 0.0, 1.0, 1.0]);
        assert!((x[0] + 0.1 * 0.1).abs() < 1e-12, "Delta = {}", x[0]);
        assert!((x[3] - (1.0 - 0.1)).abs() < 1e-12, "z = {}", x[3]);
    }
}
