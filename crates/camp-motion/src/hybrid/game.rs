//! Small zero-sum matrix games, solved exactly by the simplex method.
//!
//! The pruning test's cutting-plane LP, `max_{lambda in simplex} min_c (a_c - s_c . lambda)`,
//! is the value of the game with payoff `G[c][j] = a_c - s_cj`: the maximizer mixes the
//! columns, the minimizer the rows (the cuts). Its LPs have a handful of columns and cuts and
//! are solved thousands of times per iteration of relaxed DP, so a dense tableau is far cheaper
//! than a general interior-point solver. Nothing the test concludes rests on this solution being
//! optimal: it only proposes trial points and prices, whose bounds are checked exactly.

/// The solution of a matrix game.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Game {
    /// The maximizer's mixed strategy over the columns.
    pub columns: Vec<f64>,
    /// The minimizer's mixed strategy over the rows.
    pub rows: Vec<f64>,
    /// The value `max_columns min_rows`.
    pub value: f64,
}

/// Pivots below this are treated as zero.
const PIVOT: f64 = 1e-12;

/// Solves `max_{x in simplex} min_r (G x)_r` for `g` given by rows (every row as long), or
/// `None` if rounding leaves no pivot (the LP is bounded in exact arithmetic).
///
/// With the payoffs shifted to be positive (by `k`), the game is the LP
/// `max 1'p s.t. (G + k)' p <= 1, p >= 0` over row weights `p`, feasible at 0, solved by the
/// primal simplex with Bland's rule (which cannot cycle); the column strategy is its dual,
/// read off the slack columns of the final tableau.
pub(super) fn solve(g: &[Vec<f64>]) -> Option<Game> {
    let rows = g.len();
    let cols = g[0].len();
    let least = g.iter().flatten().copied().fold(f64::INFINITY, f64::min);
    let shift = (1.0 - least).max(0.0);
    // Tableau: one constraint per column j: sum_r (G[r][j] + k) p_r + slack_j = 1.
    let width = rows + cols + 1;
    let mut t: Vec<Vec<f64>> = (0..cols)
        .map(|j| {
            let mut line = vec![0.0; width];
            for r in 0..rows {
                line[r] = g[r][j] + shift;
            }
            line[rows + j] = 1.0;
            line[width - 1] = 1.0;
            line
        })
        .collect();
    let mut objective = vec![0.0; width];
    objective[..rows].iter_mut().for_each(|c| *c = -1.0);
    let mut basis: Vec<usize> = (rows..rows + cols).collect();
    while let Some(enter) = (0..width - 1).find(|&c| objective[c] < -PIVOT) {
        let leave = (0..cols)
            .filter(|&i| t[i][enter] > PIVOT)
            .min_by(|&a, &b| {
                let (ra, rb) = (t[a][width - 1] / t[a][enter], t[b][width - 1] / t[b][enter]);
                ra.total_cmp(&rb).then(basis[a].cmp(&basis[b]))
            })?;
        let pivot = t[leave][enter];
        t[leave].iter_mut().for_each(|v| *v /= pivot);
        let pivot_row = t[leave].clone();
        for (i, line) in t.iter_mut().enumerate() {
            if i != leave && line[enter] != 0.0 {
                let f = line[enter];
                line.iter_mut()
                    .zip(&pivot_row)
                    .for_each(|(v, p)| *v -= f * p);
            }
        }
        let f = objective[enter];
        objective
            .iter_mut()
            .zip(&pivot_row)
            .for_each(|(v, p)| *v -= f * p);
        basis[leave] = enter;
    }
    let mut p = vec![0.0; rows];
    for (i, &b) in basis.iter().enumerate() {
        if b < rows {
            p[b] = t[i][width - 1];
        }
    }
    let total = objective[width - 1];
    let normalize = |v: Vec<f64>| -> Vec<f64> {
        let clipped: Vec<f64> = v.into_iter().map(|x| x.max(0.0)).collect();
        let sum: f64 = clipped.iter().sum();
        clipped.into_iter().map(|x| x / sum).collect()
    };
    Some(Game {
        columns: normalize(objective[rows..rows + cols].to_vec()),
        rows: normalize(p),
        value: 1.0 / total - shift,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    /// `min_r (G x)_r` and `max_c (y' G)_c`: the bounds a pair of strategies guarantees.
    fn guarantees(g: &[Vec<f64>], game: &Game) -> (f64, f64) {
        let low = g
            .iter()
            .map(|row| {
                row.iter()
                    .zip(&game.columns)
                    .map(|(a, x)| a * x)
                    .sum::<f64>()
            })
            .fold(f64::INFINITY, f64::min);
        let high = (0..g[0].len())
            .map(|c| {
                g.iter()
                    .zip(&game.rows)
                    .map(|(row, y)| row[c] * y)
                    .sum::<f64>()
            })
            .fold(f64::NEG_INFINITY, f64::max);
        (low, high)
    }

    #[test]
    fn matching_pennies_and_a_saddle_point() {
        let pennies = vec![vec![1.0, -1.0], vec![-1.0, 1.0]];
        let game = solve(&pennies).unwrap();
        assert!(game.value.abs() < 1e-12);
        assert!((game.columns[0] - 0.5).abs() < 1e-12 && (game.rows[0] - 0.5).abs() < 1e-12);
        // Rows 1 and 2 bind: 2p + 3(1 - p) = 3p + (1 - p) at p = 2/3, value 7/3.
        let game = solve(&[vec![4.0, 5.0], vec![2.0, 3.0], vec![3.0, 1.0]]).unwrap();
        assert!((game.value - 7.0 / 3.0).abs() < 1e-12, "{game:?}");
        assert!((game.columns[0] - 2.0 / 3.0).abs() < 1e-12, "{game:?}");
        assert!(game.rows[0].abs() < 1e-12, "row 0 never binds: {game:?}");
    }

    #[test]
    fn random_games_are_solved_to_a_zero_duality_gap() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        for _ in 0..300 {
            let (r, c) = (rng.random_range(1..20), rng.random_range(1..12));
            let g: Vec<Vec<f64>> = (0..r)
                .map(|_| (0..c).map(|_| rng.random_range(-3.0..2.0)).collect())
                .collect();
            let game = solve(&g).unwrap();
            let (low, high) = guarantees(&g, &game);
            assert!(
                (low - game.value).abs() < 1e-9 && (high - game.value).abs() < 1e-9,
                "{low} {high} {}",
                game.value
            );
        }
    }
}
