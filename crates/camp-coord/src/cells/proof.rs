//! How the exact planner proves that no plan exists, from the cells it explored.

use super::cell::Cell;
use super::restricted::Restricted;
use super::search::Graph;
use crate::proof::{Block, Infeasibility};

impl Infeasibility {
    /// The proof for a search that explored `graph` from the start without reaching `goals`,
    /// the ends being locally connected. A corridor's neighbour link changes sides of an
    /// obstacle only by being cut while it passes, so an obstacle whose goal side no reachable
    /// cell reaches is one no topology can pass.
    pub(super) fn of(r: &Restricted, graph: &Graph, goals: &[Cell]) -> Self {
        if !graph.nodes.iter().any(|n| n.start) {
            return Infeasibility::Grazing { end: "start" };
        }
        if goals.is_empty() {
            return Infeasibility::Grazing { end: "goal" };
        }
        let n = r.robots();
        let mut blocks = Vec::new();
        for k in 0..r.corridors() {
            let Some(goal) = goals
                .iter()
                .find(|g| g.topology.dropped() != Some(k))
                .map(|g| g.near[k])
            else {
                continue;
            };
            for (slot, &o) in r.near(k).obstacles.iter().enumerate() {
                let want = goal >> slot & 1;
                let reached = graph
                    .nodes
                    .iter()
                    .filter(|n| n.cell.topology.dropped() != Some(k))
                    .any(|n| n.cell.near[k] >> slot & 1 == want);
                if !reached {
                    blocks.push(Block {
                        robots: [r.order[k], r.order[k + 1]],
                        obstacle: r.obstacles[o].index,
                        relays: [k.checked_sub(1), (k + 2 < n).then_some(k + 2)]
                            .into_iter()
                            .flatten()
                            .map(|j| r.order[j])
                            .collect(),
                    });
                }
            }
        }
        if blocks.is_empty() {
            Infeasibility::Order {
                cells: graph.nodes.len(),
            }
        } else {
            Infeasibility::Impassable { blocks }
        }
    }
}
