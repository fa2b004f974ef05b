//! Whether cells meet: a linear program over both cells' rows (docs/coord.md). The cells'
//! inequalities (6.2) are strict, so their common interior is tested by maximising a slack `t`
//! shared by every line-of-sight row over the box of configurations, and it is nonempty when
//! `t > 0`.
//! The program is always feasible (`t` may be negative) and bounded (`t <= CAP`), so the
//! solver never has to prove infeasibility, which is where interior-point methods are weakest.
//! The answer is certified: the maximiser is clamped into the box and its slack recomputed
//! from the rows, so a meeting claimed is a configuration that really is inside both cells.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus};

use super::restricted::Row;

/// Cells meet when a configuration keeps every line of sight of their inequalities at least
/// this far (horizontally, m) from every obstacle vertex. Narrower passages count as closed:
/// the fine solve is accurate to 1e-8 of the problem's scale or better (or the planner stops
/// with a [`SolverFailure`]), and a plan through a passage this narrow could not be told from an
/// outage.
pub const MIN_SLACK: f64 = 1e-7;

/// A configuration inside a set of inequalities, with its certified slack.
#[derive(Debug, Clone, PartialEq)]
pub struct Witness {
    /// The configuration, robots from below, m.
    pub point: Vec<f64>,
    /// Its smallest slack over the rows, m (the cap when there are none).
    pub slack: f64,
}

/// The solver did not converge on a program that always has a solution: a numerical failure.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("the slack program of {rows} rows did not converge: {status}")]
pub struct SolverFailure {
    /// Rows of the program.
    pub rows: usize,
    /// What Clarabel said.
    pub status: String,
}

/// Accuracy of the first, quick solve (relative gap and feasibility). Most programs are far
/// from the threshold either way; one that is not is solved again to [`FINE`].
const COARSE: f64 = 1e-5;
/// Accuracy of the second solve, well below [`MIN_SLACK`]; the solver's "almost solved" must
/// still reach [`ALMOST`].
const FINE: f64 = 1e-10;
/// The least accuracy of a fine solve the answer may rest on.
const ALMOST: f64 = 1e-8;
/// A quick solve whose optimum is above this fraction of the cap (the longest path), yet whose
/// certified slack is not above [`MIN_SLACK`], is too close to call and is solved again finely.
const BORDER: f64 = -1e-3;

/// The most interior configuration of `rows` within `0 <= s <= length`, if its slack exceeds
/// [`MIN_SLACK`]. The slack is capped at the longest path: beyond that, a larger clearance says
/// nothing more.
pub fn max_slack(rows: &[Row], length: &[f64]) -> Result<Option<Witness>, SolverFailure> {
    if let Ok((witness, optimum)) = solve(rows, length, COARSE)
        && (witness.is_some() || optimum <= BORDER * cap(length))
    {
        return Ok(witness);
    }
    Ok(solve(rows, length, FINE)?.0)
}

/// The cap on the slack: the longest path, or 1 m.
fn cap(length: &[f64]) -> f64 {
    length.iter().fold(1.0_f64, |a, &b| a.max(b))
}

/// One solve to `accuracy`: the certified witness, if any, and the solver's optimum.
fn solve(
    rows: &[Row],
    length: &[f64],
    accuracy: f64,
) -> Result<(Option<Witness>, f64), SolverFailure> {
    let n = length.len();
    let cap = cap(length);
    let t = n;
    let m = rows.len() + 2 * n + 1;
    let (mut i, mut j, mut v) = (
        Vec::with_capacity(3 * m),
        Vec::with_capacity(3 * m),
        Vec::with_capacity(3 * m),
    );
    let mut b = Vec::with_capacity(m);
    let mut entry = |row: usize, col: usize, value: f64| {
        i.push(row);
        j.push(col);
        v.push(value);
    };
    for (r, row) in rows.iter().enumerate() {
        entry(r, row.i, row.a);
        entry(r, row.j, row.b);
        entry(r, t, 1.0);
        b.push(row.c);
    }
    for (k, &l) in length.iter().enumerate() {
        entry(rows.len() + 2 * k, k, -1.0);
        b.push(0.0);
        entry(rows.len() + 2 * k + 1, k, 1.0);
        b.push(l);
    }
    entry(m - 1, t, 1.0);
    b.push(cap);
    let failure = |status: String| SolverFailure {
        rows: rows.len(),
        status,
    };
    let mut q = vec![0.0; n + 1];
    q[t] = -1.0;
    let x = minimise(&q, (i, j, v), &b, accuracy).map_err(failure)?;
    let point: Vec<f64> = x[..n]
        .iter()
        .zip(length)
        .map(|(&s, &l)| s.clamp(0.0, l))
        .collect();
    let slack = rows.iter().map(|r| r.slack(&point)).fold(cap, f64::min);
    let witness = (slack > MIN_SLACK).then_some(Witness { point, slack });
    Ok((witness, x[t]))
}

/// A set of configurations a crossing leaves or reaches: the closure of a cell (its rows
/// within the box), or one configuration.
#[derive(Debug, Clone, Copy)]
pub enum Region<'a> {
    /// The configurations that keep every row's slack at least 0.
    Closure(&'a [Row]),
    /// This configuration, robots from below, m.
    At(&'a [f64]),
}

/// The quickest straight move between two regions.
#[derive(Debug, Clone, PartialEq)]
pub struct Crossing {
    /// Where it leaves, robots from below, m.
    pub from: Vec<f64>,
    /// Where it arrives.
    pub to: Vec<f64>,
    /// How long it takes with every robot `r` at most at `speeds[r]`, s: the largest
    /// `|to_r - from_r| / speeds_r`.
    pub seconds: f64,
}

/// The least time between a configuration of region `a` and one of `b` in the box
/// `0 <= s <= length`, each robot `r` moving at most at `speeds[r]`: the linear program
/// `min tau` subject to both regions and `|x_r - y_r| <= speeds_r tau`. A timed move is
/// straight and takes the largest of its robots' times, so no motion between the regions is
/// quicker, and the straight move between the minimisers takes exactly that long. The
/// minimisers are clamped into the box and the time recomputed from them; they may miss a
/// row by about the solver's accuracy ([`FINE`], relative to the problem's scale).
pub fn crossing(
    a: Region<'_>,
    b: Region<'_>,
    length: &[f64],
    speeds: &[f64],
) -> Result<Crossing, SolverFailure> {
    let n = length.len();
    let regions = [a, b];
    // A closure's configuration is a block of variables; a given one enters as constants, so
    // that every constraint left has room (interior-point methods need it).
    let mut columns = 0;
    let blocks = regions.map(|region| match region {
        Region::Closure(_) => {
            columns += n;
            Some(columns - n)
        }
        Region::At(_) => None,
    });
    let tau = columns;
    let (mut i, mut j, mut v, mut bound) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut entry = |row: usize, col: usize, value: f64| {
        i.push(row);
        j.push(col);
        v.push(value);
    };
    for (region, block) in regions.iter().zip(blocks) {
        if let (Region::Closure(cell), Some(at)) = (region, block) {
            for row in *cell {
                entry(bound.len(), at + row.i, row.a);
                entry(bound.len(), at + row.j, row.b);
                bound.push(row.c);
            }
            for (k, &l) in length.iter().enumerate() {
                entry(bound.len(), at + k, -1.0);
                bound.push(0.0);
                entry(bound.len(), at + k, 1.0);
                bound.push(l);
            }
        }
    }
    // sign (x_k - y_k) - speed_k tau <= 0, a given configuration's term on the right.
    for (k, &speed) in speeds.iter().enumerate() {
        for sign in [1.0, -1.0] {
            let mut right = 0.0;
            for (side, coefficient) in [(0, sign), (1, -sign)] {
                match (regions[side], blocks[side]) {
                    (_, Some(at)) => entry(bound.len(), at + k, coefficient),
                    (Region::At(x), None) => right -= coefficient * x[k],
                    (Region::Closure(_), None) => unreachable!("a closure has a block"),
                }
            }
            entry(bound.len(), tau, -speed);
            bound.push(right);
        }
    }
    let mut q = vec![0.0; columns + 1];
    q[tau] = 1.0;
    let rows = bound.len();
    let z =
        minimise(&q, (i, j, v), &bound, FINE).map_err(|status| SolverFailure { rows, status })?;
    let [from, to] = [0, 1].map(|side| match (regions[side], blocks[side]) {
        (Region::At(x), _) => x.to_vec(),
        (Region::Closure(_), at) => {
            let at = at.expect("a closure has a block");
            z[at..at + n]
                .iter()
                .zip(length)
                .map(|(&s, &l)| s.clamp(0.0, l))
                .collect()
        }
    });
    let seconds = from
        .iter()
        .zip(&to)
        .zip(speeds)
        .map(|((x, y), v)| (y - x).abs() / v)
        .fold(0.0, f64::max);
    Ok(Crossing { from, to, seconds })
}

/// The minimiser of `q . x` subject to `A x <= b`, `A` given by its triplets (row, column,
/// value), solved to `accuracy`; the solver's status unless it converged.
fn minimise(
    q: &[f64],
    (i, j, v): (Vec<usize>, Vec<usize>, Vec<f64>),
    b: &[f64],
    accuracy: f64,
) -> Result<Vec<f64>, String> {
    let (m, n) = (b.len(), q.len());
    let a = CscMatrix::new_from_triplets(m, n, i, j, v);
    let p = CscMatrix::zeros((n, n));
    // The rows are already in metres (or seconds), so equilibration only costs time.
    let settings = DefaultSettings {
        verbose: false,
        tol_gap_abs: accuracy,
        tol_gap_rel: accuracy,
        tol_feas: accuracy,
        equilibrate_enable: false,
        reduced_tol_gap_abs: accuracy.max(ALMOST),
        reduced_tol_gap_rel: accuracy.max(ALMOST),
        reduced_tol_feas: accuracy.max(ALMOST),
        max_iter: 400,
        ..DefaultSettings::default()
    };
    let mut solver = DefaultSolver::new(&p, q, &a, b, &[NonnegativeConeT(m)], settings)
        .map_err(|e| format!("{e:?}"))?;
    solver.solve();
    let status = solver.solution.status;
    if !matches!(status, SolverStatus::Solved | SolverStatus::AlmostSolved) {
        return Err(format!("{status:?}"));
    }
    Ok(solver.solution.x)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `s_0 - s_1 + t <= c`: robot 0 at least `t - c` behind robot 1.
    fn behind(c: f64) -> Row {
        Row {
            i: 0,
            a: 1.0,
            j: 1,
            b: -1.0,
            c,
        }
    }

    #[test]
    fn the_slack_is_the_distance_to_the_nearest_row() {
        // s_0 <= s_1 - 1 and s_1 <= s_0 + 3 in [0, 10]^2: the widest gap is 1 either side.
        let rows = [behind(-1.0), {
            let mut r = behind(3.0);
            (r.a, r.b) = (-1.0, 1.0);
            r
        }];
        // The quick solve is accurate to COARSE, and the certified slack never exceeds the true.
        let w = max_slack(&rows, &[10.0, 10.0]).unwrap().unwrap();
        assert!(w.slack <= 1.0 && 1.0 - w.slack < 10.0 * COARSE, "{w:?}");
        assert!((w.point[1] - w.point[0] - 2.0).abs() < 10.0 * COARSE);
        // Without room, no witness: s_0 <= s_1 - 1 and s_1 <= s_0 + 1 leaves a line.
        let rows = [behind(-1.0), {
            let mut r = behind(1.0);
            (r.a, r.b) = (-1.0, 1.0);
            r
        }];
        assert_eq!(max_slack(&rows, &[10.0, 10.0]).unwrap(), None);
        // A passage 1e-6 m wide (slack 5e-7) is close to the threshold: found by the fine solve.
        let rows = [behind(-1.0), {
            let mut r = behind(1.0 + 1e-6);
            (r.a, r.b) = (-1.0, 1.0);
            r
        }];
        let w = max_slack(&rows, &[10.0, 10.0]).unwrap().expect("open");
        assert!(w.slack > MIN_SLACK && w.slack <= 5e-7, "{w:?}");
        // The box counts: robot 0 eleven metres behind robot 1 cannot be on 10 m paths.
        assert_eq!(max_slack(&[behind(-11.0)], &[10.0, 10.0]).unwrap(), None);
        // No rows: any configuration, at the cap.
        assert_eq!(max_slack(&[], &[4.0, 2.0]).unwrap().unwrap().slack, 4.0);
    }
}
