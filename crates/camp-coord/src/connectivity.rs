//! The connectivity graph `G_C(x)` of Section 6.1 and the two notions of its connectedness.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// The most robots a graph holds: one 64-bit row per robot.
pub const MAX_ROBOTS: usize = 64;

/// The links of `G_C(x)`: `{i, j}` exists when the line of sight between robots `i` and `j`
/// misses the interior of every obstacle (L1538). Stored as one bit row per robot.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Links {
    rows: Vec<u64>,
}

/// Every pair `[i, j]` of `n` robots with `i < j`, in order: the links a group can have.
pub fn pairs(n: usize) -> impl Iterator<Item = [usize; 2]> {
    (0..n).flat_map(move |i| (i + 1..n).map(move |j| [i, j]))
}

impl Links {
    /// No links among `n <= MAX_ROBOTS` robots.
    pub fn empty(n: usize) -> Self {
        assert!(n <= MAX_ROBOTS, "at most {MAX_ROBOTS} robots, got {n}");
        Links { rows: vec![0; n] }
    }

    /// Removes every link.
    pub fn clear(&mut self) {
        self.rows.iter_mut().for_each(|r| *r = 0);
    }

    /// The number of robots.
    pub fn robots(&self) -> usize {
        self.rows.len()
    }

    /// Adds the link `{i, j}`.
    pub fn insert(&mut self, i: usize, j: usize) {
        self.rows[i] |= 1 << j;
        self.rows[j] |= 1 << i;
    }

    /// Removes the link `{i, j}`.
    pub fn remove(&mut self, i: usize, j: usize) {
        self.rows[i] &= !(1 << j);
        self.rows[j] &= !(1 << i);
    }

    /// Whether `{i, j}` exists (false for indices past the robots).
    pub fn has(&self, i: usize, j: usize) -> bool {
        i < self.rows.len() && j < self.rows.len() && self.rows[i] >> j & 1 == 1
    }

    /// Whether every robot reaches every other.
    pub fn connected(&self) -> bool {
        let n = self.rows.len();
        n <= 1 || self.reached_from(0).count_ones() as usize == n
    }

    /// The robots that robot `i < robots()` reaches, itself included, as bits (breadth first
    /// over bit rows).
    pub fn reached_from(&self, i: usize) -> u64 {
        let (mut reached, mut frontier) = (1u64 << i, 1u64 << i);
        while frontier != 0 {
            let k = frontier.trailing_zeros() as usize;
            frontier &= frontier - 1;
            let new = self.rows[k] & !reached;
            reached |= new;
            frontier |= new;
        }
        reached
    }

    /// Local connectivity (Definition 6.4.1, robots ordered along parallel paths): every
    /// neighbour link `{i, i+1}` exists except perhaps one, `{j, j+1}`, and then one of the
    /// two-hop links `{j-1, j+1}`, `{j, j+2}` does.
    pub fn locally_connected(&self) -> bool {
        let n = self.rows.len();
        let missing: Vec<usize> = (0..n.saturating_sub(1))
            .filter(|&i| !self.has(i, i + 1))
            .collect();
        match missing.as_slice() {
            [] => true,
            [j] => (*j > 0 && self.has(j - 1, j + 1)) || self.has(*j, j + 2),
            _ => false,
        }
    }
}

/// Scratch of [`Connectivity::decide`]: links to probe, keyed by (not likely, length's bits,
/// robots).
pub type Candidates = Vec<Reverse<(bool, u64, u8, u8)>>;

/// Which connectedness the group must keep.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Connectivity {
    /// Any connected graph (Definition 6.1.1).
    #[default]
    General,
    /// Local connectivity over parallel paths (Definition 6.4.1).
    Local,
}

impl Connectivity {
    /// Whether the link between robots `i` and `j` can count towards this notion: any under
    /// general connectivity, the neighbour and two-hop links under local connectivity.
    pub fn counts(self, i: usize, j: usize) -> bool {
        match self {
            Connectivity::General => i != j,
            Connectivity::Local => i != j && i.abs_diff(j) <= 2,
        }
    }

    /// Whether `links` satisfy this notion.
    pub fn holds(self, links: &Links) -> bool {
        match self {
            Connectivity::General => links.connected(),
            Connectivity::Local => links.locally_connected(),
        }
    }

    /// Whether the group is connected under this notion, learning the state of a link not
    /// yet `known` from `probe` only where it could decide: `open` holds the known links that
    /// are open, and both are updated with what was learnt. Under general connectivity the
    /// links between components are probed, those in `likely` first, each group shortest
    /// first by `length` (Kruskal's order); under local connectivity the neighbour links, then
    /// the two-hop links around the one broken neighbour link. Both notions are monotone (more links never disconnect), so the
    /// links left unknown cannot change the verdict. `queue` is scratch.
    pub fn decide(
        self,
        open: &mut Links,
        known: &mut Links,
        likely: &Links,
        length: impl Fn(usize, usize) -> f64,
        mut probe: impl FnMut(usize, usize) -> bool,
        queue: &mut Candidates,
    ) -> bool {
        match self {
            Connectivity::General => {
                if open.connected() {
                    return true;
                }
                let n = open.robots();
                let mut component = [0u64; MAX_ROBOTS];
                let mut seen = 0u64;
                for i in 0..n {
                    if seen >> i & 1 == 0 {
                        let c = open.reached_from(i);
                        seen |= c;
                        for_each_bit(c, |r| component[r] = c);
                    }
                }
                queue.clear();
                for (i, (&mine, &row)) in component[..n].iter().zip(&known.rows).enumerate() {
                    let later = u64::MAX.checked_shl(i as u32 + 1).unwrap_or(0);
                    let across = !mine & !row & later & seen;
                    // Lengths are not negative, so their bits order as they do.
                    for_each_bit(across, |j| {
                        let unlikely = !likely.has(i, j);
                        queue.push(Reverse((
                            unlikely,
                            length(i, j).to_bits(),
                            i as u8,
                            j as u8,
                        )));
                    });
                }
                let mut candidates = BinaryHeap::from(std::mem::take(queue));
                let mut connected = false;
                while let Some(Reverse((_, _, i, j))) = candidates.pop() {
                    let (i, j) = (usize::from(i), usize::from(j));
                    if component[i] >> j & 1 == 1 {
                        continue;
                    }
                    known.insert(i, j);
                    if probe(i, j) {
                        open.insert(i, j);
                        let merged = component[i] | component[j];
                        if merged == seen {
                            connected = true;
                            break;
                        }
                        for_each_bit(merged, |r| component[r] = merged);
                    }
                }
                *queue = candidates.into_vec();
                connected
            }
            Connectivity::Local => loop {
                if open.locally_connected() {
                    return true;
                }
                let Some((i, j)) = Self::local_wanted(open, known) else {
                    return false;
                };
                known.insert(i, j);
                if probe(i, j) {
                    open.insert(i, j);
                }
            },
        }
    }

    /// Under local connectivity, a link not yet known that could decide: a neighbour link,
    /// or else a two-hop link around the one broken neighbour link.
    fn local_wanted(open: &Links, known: &Links) -> Option<(usize, usize)> {
        let n = open.robots();
        let mut broken = None;
        for i in 0..n.saturating_sub(1) {
            if !open.has(i, i + 1) {
                if !known.has(i, i + 1) {
                    return Some((i, i + 1));
                }
                if broken.replace(i).is_some() {
                    return None;
                }
            }
        }
        let j = broken?;
        [(j.wrapping_sub(1), j + 1), (j, j + 2)]
            .into_iter()
            .find(|&(a, b)| a < n && b < n && !known.has(a, b))
    }
}

/// Calls `f` with the index of every set bit of `bits`, ascending.
fn for_each_bit(mut bits: u64, mut f: impl FnMut(usize)) {
    while bits != 0 {
        f(bits.trailing_zeros() as usize);
        bits &= bits - 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn chain(n: usize) -> Links {
        let mut l = Links::empty(n);
        (0..n - 1).for_each(|i| l.insert(i, i + 1));
        l
    }

    #[test]
    fn a_chain_is_connected_both_ways_until_a_link_breaks() {
        let mut l = chain(5);
        assert!(l.connected() && l.locally_connected());
        l.remove(2, 3);
        assert!(!l.connected() && !l.locally_connected());
        l.insert(1, 3); // the two-hop link {j-1, j+1} around the break
        assert!(l.connected() && l.locally_connected());
        l.remove(1, 3);
        l.insert(0, 4); // connected, but not locally
        assert!(l.connected() && !l.locally_connected());
    }

    /// Union-find over the same links: an independent connectedness.
    fn union_find_connected(n: usize, edges: &[(usize, usize)]) -> bool {
        let mut parent: Vec<usize> = (0..n).collect();
        fn root(p: &mut [usize], i: usize) -> usize {
            if p[i] == i {
                i
            } else {
                let r = root(p, p[i]);
                p[i] = r;
                r
            }
        }
        for &(a, b) in edges {
            let (ra, rb) = (root(&mut parent, a), root(&mut parent, b));
            parent[ra] = rb;
        }
        let r0 = root(&mut parent, 0);
        (0..n).all(|i| root(&mut parent, i) == r0)
    }

    proptest! {
        #[test]
        fn connectedness_matches_union_find_and_local_implies_general(
            n in 1usize..=MAX_ROBOTS,
            raw in proptest::collection::vec((0usize..MAX_ROBOTS, 0usize..MAX_ROBOTS), 0..200),
        ) {
            let edges: Vec<(usize, usize)> =
                raw.into_iter().map(|(a, b)| (a % n, b % n)).filter(|(a, b)| a != b).collect();
            let mut links = Links::empty(n);
            edges.iter().for_each(|&(a, b)| links.insert(a, b));
            prop_assert_eq!(links.connected(), union_find_connected(n, &edges));
            if links.locally_connected() {
                prop_assert!(links.connected());
            }
        }
    }
}
