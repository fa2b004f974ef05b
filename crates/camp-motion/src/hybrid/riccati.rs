use nalgebra::SMatrix;

use super::{Matrix, State};

/// One step of the discounted Riccati recursion (5.3) with discount `eta`:
/// `P' = Q + eta Phi' P Phi - eta^2 Phi' P Gamma (R + eta Gamma' P Gamma)^-1 Gamma' P Phi`,
/// and the gain of (5.4), `u = -K x`, `K = eta (R + eta Gamma' P Gamma)^-1 Gamma' P Phi`. A mode
/// without input (`Gamma = 0`) gives `P' = Q + eta Phi' P Phi` and `K = 0`.
pub fn riccati_step(
    p: &Matrix,
    phi: &Matrix,
    gamma: &State,
    q: &Matrix,
    r: f64,
    eta: f64,
) -> (Matrix, SMatrix<f64, 1, 5>) {
    let p_phi = p * phi;
    let propagated = q + phi.transpose() * p_phi * eta;
    if gamma.norm() == 0.0 {
        return (symmetric(&propagated), SMatrix::<f64, 1, 5>::zeros());
    }
    let g_p_phi = gamma.transpose() * p_phi; // 1 x 5
    let denominator = r + eta * (gamma.transpose() * p * gamma)[(0, 0)];
    let gain = g_p_phi * (eta / denominator);
    let correction = g_p_phi.transpose() * g_p_phi * (eta * eta / denominator);
    (symmetric(&(propagated - correction)), gain)
}

/// `(M + M') / 2`: keeps rounding from breaking the symmetry the recursion preserves.
fn symmetric(m: &Matrix) -> Matrix {
    (m + m.transpose()) * 0.5
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hybrid::{BufferRobot, Mode};

    #[test]
    fn a_single_mode_converges_to_the_discounted_lqr_fixed_point() {
        let robot = BufferRobot::thesis(0.1).unwrap();
        let (phi, gamma) = robot.discretize(Mode::Drive, 0.1);
        let q = Matrix::from_diagonal(&State::from([1.0, 0.0, 1.0, 5.0, 0.0]));
        let (r, eta) = (1.0, 0.9);
        let mut p = Matrix::zeros();
        for _ in 0..3000 {
            p = riccati_step(&p, &phi, &gamma, &q, r, eta).0;
        }
        let (next, gain) = riccati_step(&p, &phi, &gamma, &q, r, eta);
        assert!(
            (next - p).norm() <= 1e-9 * p.norm(),
            "not a fixed point: {}",
            (next - p).norm()
        );
        // The fixed point is the cost of its own policy: P = Q + K'RK + eta (Phi - Gamma K)' P (Phi - Gamma K).
        let closed = phi - gamma * gain;
        let lyapunov = q + gain.transpose() * gain * r + closed.transpose() * p * closed * eta;
        assert!(
            (lyapunov - p).norm() <= 1e-8 * p.norm(),
            "{}",
            (lyapunov - p).norm()
        );
        // And it is positive semidefinite.
        assert!(
            p.symmetric_eigenvalues()
                .iter()
                .all(|&l| l > -1e-9 * p.norm())
        );
    }
}
