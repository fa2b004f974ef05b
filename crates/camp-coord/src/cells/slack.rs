//! Whether cells meet: a linear program over both cells' rows (docs/coord.md). Cells are
//! closed (6.2 with grazing allowed), and their common part is tested by maximising a slack
//! `t` shared by every line-of-sight row over the box of configurations: it is nonempty when
//! `t` is certified above the instance's resolution, or, with no such interior, when robots
//! held at an end leave room for the others ([`max_slack`]).
//! The program is always feasible (`t` may be negative) and bounded (`t` at most the longest
//! path), so the solver never has to prove infeasibility, which is where interior-point
//! methods are weakest. The answer is certified: the maximiser is clamped into the box and its
//! slack recomputed from the rows, so a meeting claimed is a configuration that really is
//! inside both cells.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus};

use super::restricted::{Restricted, Row};

/// A configuration inside a set of inequalities, with its certified slack.
#[derive(Debug, Clone, PartialEq)]
pub struct Witness {
    /// The configuration, robots from below, m.
    pub point: Vec<f64>,
    /// Its smallest slack over the rows of a robot not held, m (the cap when there are none).
    pub slack: f64,
    /// The robots it holds at an end of their paths: `held[k]` is 0 for the start, 1 for the
    /// goal, where `point[k]` is exactly 0 or the path's length.
    pub held: Held,
}

/// Robots held at an end of their paths, from below: `Some(0)` at the start, `Some(1)` at
/// the goal, `None` free.
pub type Held = Vec<Option<usize>>;

/// The solver did not converge on a program that always has a solution: a numerical failure.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("the slack program of {rows} rows did not converge: {status}")]
pub struct SolverFailure {
    /// Rows of the program.
    pub rows: usize,
    /// What Clarabel said.
    pub status: String,
}

/// Accuracy of the first, quick solve (relative gap and feasibility, the problem in units of
/// the longest path). Most programs are far from zero slack either way; one that is not is
/// solved again to [`FINE`].
const COARSE: f64 = 1e-5;
/// Accuracy of the second solve; the solver's "almost solved" must still reach [`ALMOST`].
const FINE: f64 = 1e-11;
/// The least accuracy of a fine solve the answer may rest on.
const ALMOST: f64 = 1e-8;
/// A quick solve whose optimum is above this fraction of the cap (the longest path), yet whose
/// certified slack is not above the resolution, is too close to call and is solved again
/// finely.
const BORDER: f64 = -1e-3;
/// A row whose slack at an end of the box is within this fraction of the longest path, and
/// which shrinks as its robots leave that end, may hold them there ([`held`]).
const NEAR: f64 = 1e-6;

/// The most interior configuration of `rows` within the box `0 <= s <= r.length`, if its
/// certified slack exceeds [`Restricted::resolution`]. The slack is capped at the longest
/// path: beyond that, a larger clearance says nothing more.
///
/// Cells are closed (a line of sight grazing an obstacle is open, as the verifier says), so
/// where rows pin robots at the start or goal, no interior is needed: when there is none, the
/// robots such rows hold ([`held`]) stay exactly at that end, the rows among held robots are
/// decided exactly there ([`Restricted::holds_at`]), and the slack is sought over the rest.
/// A grazing line of sight at an end thus keeps its robots where they are until the cell
/// gives it up, which no threshold on a floating-point slack can decide.
pub fn max_slack(rows: &[Row], r: &Restricted) -> Result<Option<Witness>, SolverFailure> {
    let free = vec![None; r.robots()];
    if let Some(w) = interior(rows, r, &free)? {
        return Ok(Some(w));
    }
    let held = held(rows, r);
    let holds = |row: &Row| match (held[row.i], held[row.j]) {
        (Some(a), Some(b)) => r.holds_at(row, [a, b]),
        _ => true,
    };
    if held == free || !rows.iter().all(holds) {
        return Ok(None);
    }
    interior(rows, r, &held)
}

/// The robots that rows hold at an end: a row whose slack there is about zero (within
/// [`NEAR`]) and shrinks as each of its robots not yet held leaves that end pins them there,
/// and so on until no row pins more. A held robot enters the other rows at its end.
fn held(rows: &[Row], r: &Restricted) -> Held {
    let mut held: Held = vec![None; r.robots()];
    let band = NEAR * r.scale();
    // Only the entries of a row's robots are read.
    let mut point = vec![0.0; r.robots()];
    let mut changed = true;
    while changed {
        changed = false;
        for row in rows {
            let terms = [(row.i, row.a), (row.j, row.b)];
            if terms.iter().all(|&(k, _)| held[k].is_some()) {
                continue;
            }
            for end in [0, 1] {
                // Leaving the start raises s, leaving the goal lowers it.
                let shrinks = |&(k, c): &(usize, f64)| held[k].is_some() || (c > 0.0) == (end == 0);
                for &(k, _) in &terms {
                    point[k] = at_end(held[k].unwrap_or(end), r.length[k]);
                }
                if terms.iter().all(shrinks) && row.slack(&point).abs() <= band {
                    for &(k, _) in &terms {
                        held[k].get_or_insert(end);
                    }
                    changed = true;
                    break;
                }
            }
        }
    }
    held
}

/// A robot's distance along its path of `length` at `end`: 0 at the start, the length at the
/// goal.
fn at_end(end: usize, length: f64) -> f64 {
    if end == 0 { 0.0 } else { length }
}

/// The coarse and, if needed, the fine solve of [`max_slack`] with the `held` robots fixed.
fn interior(rows: &[Row], r: &Restricted, held: &Held) -> Result<Option<Witness>, SolverFailure> {
    if let Ok((witness, optimum)) = solve(rows, r, held, COARSE)
        && (witness.is_some() || optimum <= BORDER)
    {
        return Ok(witness);
    }
    Ok(solve(rows, r, held, FINE)?.0)
}

/// One solve to `accuracy`, in units of the longest path with the `held` robots as
/// constants: the certified witness, if any, and the solver's optimum (as a fraction of the
/// cap).
fn solve(
    rows: &[Row],
    r: &Restricted,
    held: &Held,
    accuracy: f64,
) -> Result<(Option<Witness>, f64), SolverFailure> {
    let unit = r.scale();
    let mut columns = 0;
    let terms = Term::of(held, &r.length, &mut columns);
    let t = Term::Column(columns);
    let mut program = Program::new(unit);
    // The rows among held robots were decided exactly; each other row keeps the slack.
    let mut kept = Vec::with_capacity(rows.len());
    for row in rows {
        if held[row.i].is_none() || held[row.j].is_none() {
            program.constrain(
                &[(terms[row.i], row.a), (terms[row.j], row.b), (t, 1.0)],
                row.c,
            );
            kept.push(row);
        }
    }
    for (k, &l) in r.length.iter().enumerate() {
        program.constrain(&[(terms[k], -1.0)], 0.0);
        program.constrain(&[(terms[k], 1.0)], l);
    }
    program.constrain(&[(t, 1.0)], unit);
    let mut q = vec![0.0; columns + 1];
    q[columns] = -1.0;
    let x = program
        .minimise(&q, accuracy)
        .map_err(|status| SolverFailure {
            rows: kept.len(),
            status,
        })?;
    let point: Vec<f64> = terms
        .iter()
        .zip(&r.length)
        .map(|(&term, &l)| match term {
            Term::Fixed(value) => value,
            Term::Column(col) => (x[col] * unit).clamp(0.0, l),
        })
        .collect();
    let slack = kept
        .iter()
        .map(|row| row.slack(&point))
        .fold(unit, f64::min);
    let witness = (slack > r.resolution).then(|| Witness {
        point,
        slack,
        held: held.clone(),
    });
    Ok((witness, x[columns]))
}

/// A robot's coordinate in a program: a column, or a value fixed (in the problem's units
/// before [`Program::new`]'s scaling).
#[derive(Debug, Clone, Copy)]
enum Term {
    Column(usize),
    Fixed(f64),
}

impl Term {
    /// Each robot's term: fixed at its end where `held`, else the next of `columns`.
    fn of(held: &Held, length: &[f64], columns: &mut usize) -> Vec<Term> {
        held.iter()
            .zip(length)
            .map(|(end, &l)| match *end {
                Some(end) => Term::Fixed(at_end(end, l)),
                None => {
                    *columns += 1;
                    Term::Column(*columns - 1)
                }
            })
            .collect()
    }
}

/// A linear program `A x <= b` being written row by row, with the fixed terms moved to the
/// right and every bound divided by `unit`.
struct Program {
    unit: f64,
    triplets: (Vec<usize>, Vec<usize>, Vec<f64>),
    bound: Vec<f64>,
}

impl Program {
    fn new(unit: f64) -> Self {
        Program {
            unit,
            triplets: (Vec::new(), Vec::new(), Vec::new()),
            bound: Vec::new(),
        }
    }

    /// Adds `sum coefficient * term <= right`, unless no term of it is a column: a constant
    /// row, which the caller has decided.
    fn constrain(&mut self, sum: &[(Term, f64)], mut right: f64) {
        let row = self.bound.len();
        let mut any = false;
        for &(term, coefficient) in sum {
            match term {
                Term::Column(col) => {
                    let (i, j, v) = &mut self.triplets;
                    i.push(row);
                    j.push(col);
                    v.push(coefficient);
                    any = true;
                }
                Term::Fixed(value) => right -= coefficient * value,
            }
        }
        if any {
            self.bound.push(right / self.unit);
        }
    }

    /// The rows written so far.
    fn rows(&self) -> usize {
        self.bound.len()
    }

    /// The minimiser of `q . x`, solved to `accuracy`.
    fn minimise(self, q: &[f64], accuracy: f64) -> Result<Vec<f64>, String> {
        minimise(q, self.triplets, &self.bound, accuracy)
    }
}

/// A set of configurations a crossing leaves or reaches: the closure of a cell (its rows
/// within the box, with the robots its witness holds at an end kept there), or one
/// configuration.
#[derive(Debug, Clone, Copy)]
pub enum Region<'a> {
    /// The configurations that keep every row's slack at least 0, the robots `held` fixed.
    Closure(&'a [Row], &'a Held),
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
    // A closure's free robots are columns; a fixed coordinate enters as a constant, so that
    // every constraint left has room (interior-point methods need it).
    let mut columns = 0;
    let terms = [a, b].map(|region| match region {
        Region::At(x) => x.iter().map(|&v| Term::Fixed(v)).collect(),
        Region::Closure(_, held) => Term::of(held, length, &mut columns),
    });
    let tau = Term::Column(columns);
    let mut program = Program::new(1.0);
    for (region, terms) in [a, b].iter().zip(&terms) {
        if let Region::Closure(cell, _) = region {
            for row in *cell {
                program.constrain(&[(terms[row.i], row.a), (terms[row.j], row.b)], row.c);
            }
            for (k, &l) in length.iter().enumerate() {
                program.constrain(&[(terms[k], -1.0)], 0.0);
                program.constrain(&[(terms[k], 1.0)], l);
            }
        }
    }
    // sign (x_k - y_k) - speed_k tau <= 0.
    for (k, &speed) in speeds.iter().enumerate() {
        for sign in [1.0, -1.0] {
            program.constrain(
                &[(terms[0][k], sign), (terms[1][k], -sign), (tau, -speed)],
                0.0,
            );
        }
    }
    let mut q = vec![0.0; columns + 1];
    q[columns] = 1.0;
    let rows = program.rows();
    let z = program
        .minimise(&q, FINE)
        .map_err(|status| SolverFailure { rows, status })?;
    let [from, to] = terms.map(|terms| {
        terms
            .iter()
            .zip(length)
            .map(|(&term, &l)| match term {
                Term::Fixed(value) => value,
                Term::Column(col) => z[col].clamp(0.0, l),
            })
            .collect::<Vec<f64>>()
    });
    let seconds = crate::plan::move_duration(&from, &to, speeds);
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
    // The rows are already in units of one scale (the longest path, or seconds), so
    // equilibration only costs time.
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
    use crate::fixtures::line;
    use crate::world::World;

    /// `s_0 - s_1 + t <= c`: robot 0 at least `t - c` behind robot 1.
    fn behind(c: f64) -> Row {
        Row {
            i: 0,
            a: 1.0,
            j: 1,
            b: -1.0,
            c,
            obstacle: 0,
            left: true,
        }
    }

    /// Two empty paths of `lengths` m, 1 m apart.
    fn frame(lengths: [f64; 2]) -> Restricted {
        let paths = vec![line(0.0, lengths[0]), line(1.0, lengths[1])];
        Restricted::new(&World::new(paths, vec![]).unwrap()).unwrap()
    }

    /// `s_0 <= s_1 - 1` and `s_1 <= s_0 + 1 + width`: a passage `width` m wide.
    fn passage(width: f64) -> [Row; 2] {
        [behind(-1.0), {
            let mut r = behind(1.0 + width);
            (r.a, r.b) = (-1.0, 1.0);
            r
        }]
    }

    #[test]
    fn the_slack_is_the_distance_to_the_nearest_row() {
        let r = frame([10.0, 10.0]);
        // s_0 <= s_1 - 1 and s_1 <= s_0 + 3 in [0, 10]^2: the widest gap is 1 either side.
        // The quick solve is accurate to COARSE of the 10 m paths, and the certified slack
        // never exceeds the true.
        let w = max_slack(&passage(2.0), &r).unwrap().unwrap();
        assert!(w.slack <= 1.0 && 1.0 - w.slack < 100.0 * COARSE, "{w:?}");
        assert!((w.point[1] - w.point[0] - 2.0).abs() < 100.0 * COARSE);
        assert_eq!(w.held, vec![None, None]);
        // Without room, no witness: the passage is a line.
        assert_eq!(max_slack(&passage(0.0), &r).unwrap(), None);
        // Passages down to 1e-9 m, a ten-billionth of the paths, are found by the fine solve,
        // with half their width as slack; any certified slack above the resolution counts.
        for width in [1e-6, 1e-8, 1e-9] {
            let w = max_slack(&passage(width), &r).unwrap().expect("open");
            assert!(
                w.slack > r.resolution && w.slack <= width / 2.0,
                "{width}: {w:?}"
            );
        }
        // The box counts: robot 0 eleven metres behind robot 1 cannot be on 10 m paths.
        assert_eq!(max_slack(&[behind(-11.0)], &r).unwrap(), None);
        // No rows: any configuration, at the cap (the longest path).
        let r = frame([4.0, 2.0]);
        assert_eq!(max_slack(&[], &r).unwrap().unwrap().slack, 4.0);
    }
}
