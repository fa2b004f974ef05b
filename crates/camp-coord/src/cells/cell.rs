//! Cells `(T, L)` of Definition 6.4.2 and the neighbours a cell can have. A cell is the
//! convex polyhedron (6.2) of configurations whose topology `T` is available with every line
//! of sight on the sides `L` says; the masks record `L`, one bit per obstacle a link can meet.

/// A minimal locally connected topology.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Topology {
    /// `T_0`: every neighbour link `{k, k+1}` (an n-cell).
    Nearest,
    /// A t-cell: neighbour link `{dropped, dropped+1}` replaced by the hop `{hop, hop+2}`, where
    /// `hop == dropped` is the thesis' `T_i+` and `hop == dropped - 1` its `T_i-`.
    Bypass {
        /// The corridor whose neighbour link is given up.
        dropped: usize,
        /// The lower robot of the two-hop link.
        hop: usize,
    },
}

impl Topology {
    /// `T0`, `T2+`, `T3-`: the thesis' names, corridors and robots counted from 0 below.
    pub fn label(&self) -> String {
        match *self {
            Topology::Nearest => "T0".into(),
            Topology::Bypass { dropped, hop } if hop == dropped => format!("T{dropped}+"),
            Topology::Bypass { dropped, .. } => format!("T{dropped}-"),
        }
    }

    /// The links, robots counted from below.
    pub fn links(&self, robots: usize) -> Vec<[usize; 2]> {
        let mut links: Vec<[usize; 2]> = (0..robots.saturating_sub(1))
            .filter(|&k| self.dropped() != Some(k))
            .map(|k| [k, k + 1])
            .collect();
        if let Topology::Bypass { hop, .. } = *self {
            links.push([hop, hop + 2]);
        }
        links
    }

    /// The corridor whose neighbour link is given up, if any.
    pub fn dropped(&self) -> Option<usize> {
        match *self {
            Topology::Nearest => None,
            Topology::Bypass { dropped, .. } => Some(dropped),
        }
    }

    /// The topologies available among `robots`: `T_0`, then every `T_i+` and `T_i-`.
    pub fn all(robots: usize) -> Vec<Topology> {
        let corridors = robots.saturating_sub(1);
        let mut all = vec![Topology::Nearest];
        for dropped in 0..corridors {
            all.extend(bypasses(dropped, corridors));
        }
        all
    }
}

/// The t-cell topologies dropping corridor `dropped`: `T+` when a robot above the corridor's
/// upper one exists, `T-` when one below its lower one does.
fn bypasses(dropped: usize, corridors: usize) -> impl Iterator<Item = Topology> {
    let plus = (dropped + 1 < corridors).then_some(dropped);
    let minus = dropped.checked_sub(1);
    [plus, minus]
        .into_iter()
        .flatten()
        .map(move |hop| Topology::Bypass { dropped, hop })
}

/// A cell: its topology and, for each of its links, the sides of the obstacles it can meet.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Cell {
    /// The topology.
    pub topology: Topology,
    /// The mask of each neighbour link `{k, k+1}` (bit `r`: left of the link's obstacle `r`);
    /// 0 for the dropped one.
    pub near: Vec<u64>,
    /// The hop's mask; 0 in an n-cell.
    pub hop: u64,
}

/// Which link of a [`Restricted`] world, by its index there: `k` for `{k, k+1}`, then the hops.
pub type LinkId = usize;

impl Cell {
    /// The links of the cell with their masks.
    pub fn links(&self, corridors: usize) -> impl Iterator<Item = (LinkId, u64)> + '_ {
        let hop = match self.topology {
            Topology::Nearest => None,
            Topology::Bypass { hop, .. } => Some((corridors + hop, self.hop)),
        };
        (0..corridors)
            .filter(|&k| self.topology.dropped() != Some(k))
            .map(|k| (k, self.near[k]))
            .chain(hop)
    }

    /// The mask of `link` (0 for a link the cell does not have).
    pub fn mask(&self, link: LinkId, corridors: usize) -> u64 {
        if link < corridors {
            self.near[link]
        } else {
            self.hop
        }
    }

    /// The same cell with `link`'s mask set to `mask`.
    pub fn with(&self, link: LinkId, mask: u64, corridors: usize) -> Cell {
        let mut cell = self.clone();
        if link < corridors {
            cell.near[link] = mask;
        } else {
            cell.hop = mask;
        }
        cell
    }

    /// The cells that may meet this one, by Properties 6.4.3 and 6.4.4: every link the two
    /// share keeps its sides, so an n-cell meets only the t-cells that replace one of its links,
    /// and a t-cell only the n-cells and the other t-cells that drop the same link. Each family
    /// is one topology with a single new link, whose mask is free.
    pub fn families(&self, corridors: usize) -> Vec<Family> {
        let mut out = Vec::new();
        match self.topology {
            Topology::Nearest => {
                for dropped in 0..corridors {
                    for topology in bypasses(dropped, corridors) {
                        let Topology::Bypass { hop, .. } = topology else {
                            unreachable!("bypasses are t-cells")
                        };
                        let mut near = self.near.clone();
                        near[dropped] = 0;
                        out.push(Family {
                            cell: Cell {
                                topology,
                                near,
                                hop: 0,
                            },
                            free: corridors + hop,
                        });
                    }
                }
            }
            Topology::Bypass { dropped, hop } => {
                out.push(Family {
                    cell: Cell {
                        topology: Topology::Nearest,
                        near: self.near.clone(),
                        hop: 0,
                    },
                    free: dropped,
                });
                for topology in bypasses(dropped, corridors) {
                    let Topology::Bypass { hop: other, .. } = topology else {
                        unreachable!("bypasses are t-cells")
                    };
                    if other != hop {
                        out.push(Family {
                            cell: Cell {
                                topology,
                                near: self.near.clone(),
                                hop: 0,
                            },
                            free: corridors + other,
                        });
                    }
                }
            }
        }
        out
    }
}

/// Cells that differ only in the mask of one link, the one they add to a cell they may meet.
#[derive(Debug, Clone, PartialEq)]
pub struct Family {
    /// A member, with the free link's mask 0.
    pub cell: Cell,
    /// The free link.
    pub free: LinkId,
}

/// A constraint of a set of cells: a link, the mask of its sides, and which of its obstacles
/// the mask speaks for (bit `r` of `known`); the others are unconstrained.
pub type Constraint = (LinkId, u64, u64);

/// Every obstacle of a link known.
pub const ALL: u64 = u64::MAX;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn topologies_are_the_minimal_locally_connected_trees() {
        // Four robots: T0, and for each corridor the hops that replace it.
        let labels: Vec<String> = Topology::all(4).iter().map(Topology::label).collect();
        assert_eq!(labels, ["T0", "T0+", "T1+", "T1-", "T2-"]);
        for t in Topology::all(4) {
            let links = t.links(4);
            assert_eq!(links.len(), 3, "{t:?} is a tree on four robots");
            let mut l = crate::connectivity::Links::empty(4);
            links.iter().for_each(|&[i, j]| l.insert(i, j));
            assert!(l.locally_connected());
            for &[i, j] in &links {
                l.remove(i, j);
                assert!(!l.locally_connected(), "{t:?} without {i}-{j}");
                l.insert(i, j);
            }
        }
        assert_eq!(Topology::all(2).len(), 1);
    }
}
