//! The pruning test of Algorithm 5.1, step 8: is some convex combination of the kept matrices
//! below the candidate's upper matrix, `sum_j lambda_j P_j <= P_hi`?
//!
//! Equivalently, is `max_lambda lambda_min(P_hi - sum_j lambda_j P_j) >= 0` over the simplex?
//! The function maximized is concave, so Kelley's cutting planes solve it with a certificate
//! either way: every minimum eigenvector `v` at a trial `lambda` bounds the function from above
//! by the linear cut `v' P_hi v - sum_j lambda_j v' P_j v`, the cuts form a small LP whose value
//! is an upper bound, and the trial points give lower bounds. The test stops when a bound
//! settles the sign. With the `sdp` feature the same problem can be handed whole to Clarabel's
//! PSD cone, to cross-check the default.
//!
//! Both work on the congruence `D (.) D` with `D = diag(P_hi)^(-1/2)`, so the tolerance is
//! relative: the value matrices are badly conditioned, and the test must not
//! depend on the units of the state.

use nalgebra::SVector;
use serde::Serialize;

use super::game::{self, Game};
use super::{Matrix, STATE};
use crate::MotionError;

/// How the pruning test is decided.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PruneMethod {
    /// Kelley's cutting planes with an LP per cut (pure Rust; the default).
    CuttingPlanes,
    /// One semidefinite program in Clarabel's PSD cone (needs the `sdp` feature and BLAS).
    #[cfg(feature = "sdp")]
    Sdp,
}

/// The pruning test's settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Pruning {
    /// The method.
    pub method: PruneMethod,
    /// A candidate is dominated when the best margin `lambda_min(D (P_hi - sum lambda_j P_j) D)`
    /// is at least `-tolerance`.
    pub tolerance: f64,
    /// Cutting planes to try before giving up; an undecided candidate is kept, which is sound.
    pub max_cuts: usize,
}

impl Default for Pruning {
    fn default() -> Self {
        Pruning {
            method: PruneMethod::CuttingPlanes,
            tolerance: 1e-9,
            max_cuts: 60,
        }
    }
}

/// The outcome of one pruning test.
#[derive(Debug, Clone, PartialEq)]
pub enum Verdict {
    /// A convex combination of the kept matrices is below the candidate: it is not needed.
    Dominated {
        /// The combination's weights, in the order of the kept matrices.
        weights: Vec<f64>,
        /// Its margin, `>= -tolerance`.
        margin: f64,
    },
    /// No combination is (an upper bound on the margin is below `-tolerance`): keep it.
    Needed {
        /// The upper bound on the best margin.
        bound: f64,
    },
    /// The cut budget ran out first; the candidate is kept.
    Undecided {
        /// Bounds on the best margin.
        lower: f64,
        /// See `lower`.
        upper: f64,
    },
}

impl Verdict {
    /// Whether the candidate may be discarded.
    pub fn dominated(&self) -> bool {
        matches!(self, Verdict::Dominated { .. })
    }
}

impl Pruning {
    /// Checks the settings.
    pub fn validated(self) -> Result<Self, MotionError> {
        MotionError::check(
            self.tolerance >= 0.0 && self.tolerance < 1.0,
            "tolerance",
            self.tolerance,
            "a relative tolerance in [0, 1)",
        )?;
        MotionError::check(
            self.max_cuts > 0,
            "max_cuts",
            self.max_cuts as f64,
            "at least one cut",
        )?;
        Ok(self)
    }

    /// Decides whether `upper` is dominated by a convex combination of `kept`.
    pub fn test(&self, upper: &Matrix, kept: &[&Matrix]) -> Verdict {
        if kept.is_empty() {
            return Verdict::Needed {
                bound: f64::NEG_INFINITY,
            };
        }
        let scale = jacobi_scale(upper);
        let h = scale_by(upper, &scale);
        match self.method {
            PruneMethod::CuttingPlanes => self.cutting_planes(&h, &scale, kept),
            #[cfg(feature = "sdp")]
            PruneMethod::Sdp => {
                let m: Vec<Matrix> = kept.iter().map(|p| scale_by(p, &scale)).collect();
                self.semidefinite(&h, &m)
            }
        }
    }

    /// Kelley's method on the scaled problem `H = D P_hi D` (unit diagonal) against the kept
    /// matrices scaled by `d`. The kept matrices are never scaled whole: a cut only needs the
    /// forms `(D v)' P_j (D v)`.
    fn cutting_planes(&self, h: &Matrix, d: &SVector<f64, STATE>, kept: &[&Matrix]) -> Verdict {
        let n = kept.len();
        let tol = self.tolerance;
        let scaled = |j: usize| scale_by(kept[j], d);
        // A kept matrix alone can only lie below H if its scaled diagonal is at most 1; those
        // that pass get a Cholesky test of H - M_j + tol I, which is positive definite exactly
        // when the margin exceeds -tol. The closest by trace seed the LP.
        let mut near: Vec<(usize, f64)> = Vec::new();
        for j in 0..n {
            let diagonal = SVector::<f64, STATE>::from_fn(|i, _| kept[j][(i, i)] * d[i] * d[i]);
            if diagonal.iter().all(|&x| x <= 1.0 + tol) {
                let gap = h - scaled(j);
                if (gap + Matrix::identity() * tol).cholesky().is_some() {
                    let mut weights = vec![0.0; n];
                    weights[j] = 1.0;
                    let margin = min_eigen(&gap).0;
                    return Verdict::Dominated { weights, margin };
                }
                near.push((j, diagonal.sum()));
            }
        }
        if near.len() < INITIAL_COLUMNS.min(n) {
            let mut rest: Vec<(usize, f64)> = (0..n)
                .filter(|j| near.iter().all(|s| s.0 != *j))
                .map(|j| (j, (0..STATE).map(|i| kept[j][(i, i)] * d[i] * d[i]).sum()))
                .collect();
            rest.sort_by(|a, b| a.1.total_cmp(&b.1));
            near.extend(rest.into_iter().take(INITIAL_COLUMNS));
        }
        near.sort_by(|a, b| a.1.total_cmp(&b.1));
        near.truncate(INITIAL_COLUMNS);
        let seeds: Vec<(usize, f64, SVector<f64, STATE>)> = near
            .iter()
            .map(|&(j, _)| {
                let (margin, v) = min_eigen(&(h - scaled(j)));
                (j, margin, v)
            })
            .collect();
        let mut lower = seeds.iter().map(|s| s.1).fold(f64::NEG_INFINITY, f64::max);
        let mut columns: Vec<usize> = seeds.iter().map(|s| s.0).collect();
        let mut cuts: Vec<Cut> = seeds.iter().map(|s| Cut::new(h, d, kept, &s.2)).collect();
        // A single cut vector v with v' H v < min_j v' M_j v already witnesses that no
        // combination is below H; this settles most needed candidates without an LP.
        let mut upper = cuts.iter().map(Cut::bound).fold(f64::INFINITY, f64::min);
        for _ in 0..self.max_cuts {
            if upper < -tol {
                return Verdict::Needed { bound: upper };
            }
            let Some(lp) = best_on_cuts(&cuts, &columns) else {
                break;
            };
            // Weak duality over all columns: any prices mu of the cuts bound the margin by
            // sum_c mu_c a_c - min_j sum_c mu_c s_cj; the minimizing column enters the LP.
            let price = |j: usize| -> f64 {
                cuts.iter()
                    .zip(&lp.rows)
                    .map(|(c, p)| p * c.slopes[j])
                    .sum()
            };
            let prices: Vec<f64> = (0..n).map(price).collect();
            let lowest = prices.iter().copied().fold(f64::INFINITY, f64::min);
            let offset: f64 = cuts.iter().zip(&lp.rows).map(|(c, p)| p * c.constant).sum();
            upper = upper.min(offset - lowest);
            if upper < -tol {
                return Verdict::Needed { bound: upper };
            }
            let mut entering: Vec<usize> = (0..n)
                .filter(|j| !columns.contains(j) && offset - prices[*j] > lp.value + tol)
                .collect();
            if !entering.is_empty() {
                entering.sort_by(|&a, &b| prices[a].total_cmp(&prices[b]));
                columns.extend(entering.into_iter().take(ENTERING_COLUMNS));
                continue;
            }
            let mut weights = vec![0.0; n];
            let mut combination = Matrix::zeros();
            for (&j, &w) in columns.iter().zip(&lp.columns) {
                weights[j] = w;
                combination += kept[j] * w;
            }
            let (margin, v) = min_eigen(&(h - scale_by(&combination, d)));
            if margin >= -tol {
                return Verdict::Dominated { weights, margin };
            }
            lower = lower.max(margin);
            let cut = Cut::new(h, d, kept, &v);
            upper = upper.min(cut.bound());
            cuts.push(cut);
        }
        Verdict::Undecided { lower, upper }
    }

    #[cfg(feature = "sdp")]
    fn semidefinite(&self, h: &Matrix, m: &[Matrix]) -> Verdict {
        match sdp::best_margin(h, m) {
            Some((weights, margin)) if margin >= -self.tolerance => {
                Verdict::Dominated { weights, margin }
            }
            Some((_, margin)) => Verdict::Needed { bound: margin },
            None => Verdict::Undecided {
                lower: f64::NEG_INFINITY,
                upper: f64::INFINITY,
            },
        }
    }
}

#[derive(Clone)]
/// One cutting plane: `t <= constant - sum_j lambda_j slopes[j]` for `v' (H - sum lambda_j M_j) v`.
struct Cut {
    constant: f64,
    slopes: Vec<f64>,
}

impl Cut {
    /// The cut's own bound on the margin over the whole simplex, at its best vertex.
    fn bound(&self) -> f64 {
        self.constant - self.slopes.iter().copied().fold(f64::INFINITY, f64::min)
    }

    /// The cut of the unit vector `v` of the scaled problem.
    fn new(h: &Matrix, d: &SVector<f64, STATE>, kept: &[&Matrix], v: &SVector<f64, STATE>) -> Self {
        let w = v.component_mul(d);
        Cut {
            constant: (v.transpose() * h * v)[(0, 0)],
            slopes: kept
                .iter()
                .map(|p| (w.transpose() * *p * w)[(0, 0)])
                .collect(),
        }
    }
}

/// Columns the cutting-plane LP starts with (measured: 1-3 are alike, 6 and 12 slower).
const INITIAL_COLUMNS: usize = 2;
/// Columns that may enter the LP per round, the lowest priced first.
const ENTERING_COLUMNS: usize = 2;

/// The LP `max t` s.t. `t <= a_c - sum_{j in columns} lambda_j s_cj` for every cut `c`,
/// `lambda` in the simplex: the matrix game with payoffs `a_c - s_cj`.
fn best_on_cuts(cuts: &[Cut], columns: &[usize]) -> Option<Game> {
    let payoffs: Vec<Vec<f64>> = cuts
        .iter()
        .map(|c| columns.iter().map(|&j| c.constant - c.slopes[j]).collect())
        .collect();
    game::solve(&payoffs)
}

/// The smallest eigenvalue of a symmetric matrix and its unit eigenvector.
fn min_eigen(a: &Matrix) -> (f64, SVector<f64, STATE>) {
    let e = a.symmetric_eigen();
    let (i, &value) = e
        .eigenvalues
        .iter()
        .enumerate()
        .min_by(|x, y| x.1.total_cmp(y.1))
        .expect("a 5x5 matrix has eigenvalues");
    (value, e.eigenvectors.column(i).into_owned())
}

/// `diag(p)^(-1/2)`, with zero diagonal entries (a state the cost ignores) scaled like the
/// largest so that they stay comparable.
fn jacobi_scale(p: &Matrix) -> SVector<f64, STATE> {
    let largest = p.diagonal().max().max(f64::MIN_POSITIVE);
    p.diagonal().map(|d| 1.0 / d.max(1e-12 * largest).sqrt())
}

fn scale_by(p: &Matrix, d: &SVector<f64, STATE>) -> Matrix {
    Matrix::from_fn(|i, j| p[(i, j)] * d[i] * d[j])
}

#[cfg(feature = "sdp")]
mod sdp {
    use clarabel::algebra::CscMatrix;
    use clarabel::solver::{
        DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, PSDTriangleConeT, SolverStatus,
        ZeroConeT,
    };

    use super::{Matrix, STATE};

    /// `svec`: the upper triangle column by column, off-diagonal entries times `sqrt 2`
    /// (Clarabel's scaled triangle, which keeps inner products).
    fn svec(a: &Matrix) -> Vec<f64> {
        let mut out = Vec::with_capacity(STATE * (STATE + 1) / 2);
        for j in 0..STATE {
            for i in 0..=j {
                let scale = if i == j {
                    1.0
                } else {
                    std::f64::consts::SQRT_2
                };
                out.push(a[(i, j)] * scale);
            }
        }
        out
    }

    /// `max t` s.t. `H - sum lambda_j M_j - t I` PSD, `lambda` in the simplex.
    pub(super) fn best_margin(h: &Matrix, m: &[Matrix]) -> Option<(Vec<f64>, f64)> {
        let n = m.len();
        let (mut rows, mut cols, mut vals) = (Vec::new(), Vec::new(), Vec::new());
        let mut b = vec![1.0];
        for j in 0..n {
            rows.push(0);
            cols.push(j);
            vals.push(1.0);
        }
        for j in 0..n {
            rows.push(1 + j);
            cols.push(j);
            vals.push(-1.0);
            b.push(0.0);
        }
        // s = svec(H) - sum lambda_j svec(M_j) - t svec(I) in the PSD cone.
        let base = 1 + n;
        for (j, mj) in m.iter().enumerate() {
            for (r, v) in svec(mj).into_iter().enumerate() {
                if v != 0.0 {
                    rows.push(base + r);
                    cols.push(j);
                    vals.push(v);
                }
            }
        }
        for (r, v) in svec(&Matrix::identity()).into_iter().enumerate() {
            if v != 0.0 {
                rows.push(base + r);
                cols.push(n);
                vals.push(v);
            }
        }
        b.extend(svec(h));
        let a = CscMatrix::new_from_triplets(b.len(), n + 1, rows, cols, vals);
        let mut q = vec![0.0; n + 1];
        q[n] = -1.0;
        let cones = [ZeroConeT(1), NonnegativeConeT(n), PSDTriangleConeT(STATE)];
        let settings = DefaultSettings {
            verbose: false,
            tol_gap_abs: 1e-12,
            tol_gap_rel: 1e-12,
            tol_feas: 1e-12,
            ..DefaultSettings::default()
        };
        let p = CscMatrix::zeros((n + 1, n + 1));
        let mut solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings).ok()?;
        solver.solve();
        if !matches!(
            solver.solution.status,
            SolverStatus::Solved | SolverStatus::AlmostSolved
        ) {
            return None;
        }
        let x = &solver.solution.x;
        Some((x[..n].to_vec(), x[n]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spd(seed: u64) -> Matrix {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let a = Matrix::from_fn(|_, _| rng.random_range(-1.0..1.0));
        a * a.transpose() + Matrix::identity() * 0.1
    }

    #[test]
    fn a_single_smaller_matrix_dominates() {
        let p = spd(1);
        let verdict = Pruning::default().test(&(p * 1.01), &[&p]);
        assert!(verdict.dominated(), "{verdict:?}");
        let verdict = Pruning::default().test(&(p * 0.99), &[&p]);
        assert!(matches!(verdict, Verdict::Needed { .. }), "{verdict:?}");
    }

    #[test]
    fn a_combination_can_dominate_where_no_member_does() {
        // diag(1, 0) and diag(0, 1) each exceed diag(0.6, 0.6) somewhere, but their average
        // diag(0.5, 0.5) lies below it.
        let (mut a, mut b, mut h) = (Matrix::identity(), Matrix::identity(), Matrix::identity());
        a[(0, 0)] = 1.0;
        a[(1, 1)] = 0.0;
        b[(0, 0)] = 0.0;
        b[(1, 1)] = 1.0;
        h[(0, 0)] = 0.6;
        h[(1, 1)] = 0.6;
        let verdict = Pruning::default().test(&h, &[&a, &b]);
        let Verdict::Dominated { weights, .. } = &verdict else {
            panic!("{verdict:?}");
        };
        assert!((weights[0] - 0.5).abs() < 0.1, "{weights:?}");
        h[(0, 0)] = 0.4;
        h[(1, 1)] = 0.4;
        let verdict = Pruning::default().test(&h, &[&a, &b]);
        assert!(matches!(verdict, Verdict::Needed { .. }), "{verdict:?}");
    }

    #[test]
    fn the_verdict_does_not_depend_on_the_units_of_the_state() {
        let kept: Vec<Matrix> = (2..6).map(spd).collect();
        let upper = kept.iter().fold(Matrix::zeros(), |acc, p| acc + p * 0.25) * 1.05;
        let d = SVector::<f64, STATE>::from([1e3, 1.0, 1e-2, 10.0, 1e-3]);
        let units = |p: &Matrix| scale_by(p, &d);
        let scaled: Vec<Matrix> = kept.iter().map(units).collect();
        let plain = Pruning::default().test(&upper, &kept.iter().collect::<Vec<_>>());
        let converted = Pruning::default().test(&units(&upper), &scaled.iter().collect::<Vec<_>>());
        assert!(
            plain.dominated() && converted.dominated(),
            "{plain:?} {converted:?}"
        );
    }

    #[test]
    fn needed_and_dominated_verdicts_carry_checkable_certificates() {
        for seed in 0..40 {
            let kept: Vec<Matrix> = (0..4).map(|j| spd(100 * seed + j)).collect();
            let refs: Vec<&Matrix> = kept.iter().collect();
            let upper = spd(100 * seed + 50) * 0.8;
            match Pruning::default().test(&upper, &refs) {
                Verdict::Dominated { weights, .. } => {
                    let total: f64 = weights.iter().sum();
                    assert!((total - 1.0).abs() < 1e-12 && weights.iter().all(|&w| w >= 0.0));
                    let gap = kept
                        .iter()
                        .zip(&weights)
                        .fold(upper, |acc, (p, &w)| acc - p * w);
                    let scale = jacobi_scale(&upper);
                    assert!(min_eigen(&scale_by(&gap, &scale)).0 >= -1e-9);
                }
                Verdict::Needed { bound } => assert!(bound < -1e-9),
                Verdict::Undecided { lower, upper } => panic!("undecided: [{lower}, {upper}]"),
            }
        }
    }

    #[cfg(feature = "sdp")]
    #[test]
    fn the_sdp_and_the_cutting_planes_agree_on_random_instances() {
        let sdp = Pruning {
            method: PruneMethod::Sdp,
            ..Pruning::default()
        };
        for seed in 0..40 {
            let kept: Vec<Matrix> = (0..4).map(|j| spd(100 * seed + j)).collect();
            let refs: Vec<&Matrix> = kept.iter().collect();
            let upper = spd(100 * seed + 50) * 0.8;
            let a = Pruning::default().test(&upper, &refs);
            let b = sdp.test(&upper, &refs);
            assert_eq!(a.dominated(), b.dominated(), "seed {seed}: {a:?} vs {b:?}");
        }
    }
}
