//! What the exact planner found, for people: the explored cell graph as JSON or Graphviz DOT,
//! with the reason in words for an infeasible instance.

use std::fmt::Write;

use serde::Serialize;

use super::cell::Cell;
use super::restricted::Restricted;
use super::{Outcome, Status};

/// The explored cell adjacency graph, robots and obstacles numbered as in the world.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Explanation {
    /// "solved", "infeasible" or "gave_up".
    pub status: &'static str,
    /// Why an instance is infeasible.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    /// The robots from the lowest path to the highest (Definition 6.4.1's numbering).
    pub robots_from_below: Vec<usize>,
    /// The cells found.
    pub cells: Vec<CellView>,
    /// The pairs of cells found to meet.
    pub meetings: Vec<Meeting>,
}

/// A cell of the graph.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CellView {
    /// Its index.
    pub id: usize,
    /// `T0`, `Tk+` or `Tk-` (corridors counted from 0 below).
    pub topology: String,
    /// Its links.
    pub links: Vec<[usize; 2]>,
    /// The side of each obstacle each link keeps.
    pub sides: Vec<Side>,
    /// Whether its neighbours were explored.
    pub expanded: bool,
    /// Whether it holds the start.
    pub start: bool,
    /// Whether it holds the goal.
    pub goal: bool,
    /// Whether the plan passes through it.
    pub on_path: bool,
}

/// Which side of an obstacle a link's line of sight keeps.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Side {
    /// The link.
    pub link: [usize; 2],
    /// The obstacle.
    pub obstacle: usize,
    /// "left" or "right": the side of the obstacle the line of sight passes, with the paths
    /// drawn left to right as in the thesis' figures ("left" while the obstacle is still ahead).
    pub side: &'static str,
}

/// Two cells that meet.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Meeting {
    /// One cell.
    pub from: usize,
    /// The other.
    pub to: usize,
    /// A configuration in both, robots in the world's order, m.
    pub configuration: Vec<f64>,
    /// Its clearance over the robots not held, m.
    pub slack_m: f64,
    /// For each robot, `"start"` or `"goal"` where the meeting keeps it exactly at that end of
    /// its path (a line of sight there grazes an obstacle, or clears it by a hair), else null.
    pub held: Vec<Option<&'static str>>,
}

fn world_link(r: &Restricted, [a, b]: [usize; 2]) -> [usize; 2] {
    let (a, b) = (r.order[a], r.order[b]);
    [a.min(b), a.max(b)]
}

fn sides(r: &Restricted, cell: &Cell) -> Vec<Side> {
    let corridors = r.corridors();
    cell.links(corridors)
        .flat_map(|(id, mask)| {
            let link = r.link(id);
            link.obstacles.iter().enumerate().map(move |(k, &o)| Side {
                link: world_link(r, [link.lo, link.hi]),
                obstacle: r.obstacles[o].index,
                side: if mask >> k & 1 == 1 { "left" } else { "right" },
            })
        })
        .collect()
}

impl Explanation {
    /// The explanation of an outcome.
    pub fn of(outcome: &Outcome) -> Self {
        let r = &outcome.restricted;
        let n = r.robots();
        let mut order = vec![0; n];
        r.order.iter().enumerate().for_each(|(k, &w)| order[w] = k);
        let cells = outcome
            .graph
            .nodes
            .iter()
            .enumerate()
            .map(|(id, node)| CellView {
                id,
                topology: node.cell.topology.label(),
                links: node
                    .cell
                    .topology
                    .links(n)
                    .into_iter()
                    .map(|l| world_link(r, l))
                    .collect(),
                sides: sides(r, &node.cell),
                expanded: node.expanded,
                start: node.start,
                goal: node.goal,
                on_path: outcome.path.contains(&id),
            })
            .collect();
        let meetings = outcome
            .graph
            .edges
            .iter()
            .map(|e| Meeting {
                from: e.from,
                to: e.to,
                configuration: order.iter().map(|&k| e.witness.point[k]).collect(),
                slack_m: e.witness.slack,
                held: order
                    .iter()
                    .map(|&k| e.witness.held[k].map(|end| ["start", "goal"][end]))
                    .collect(),
            })
            .collect();
        Explanation {
            status: match outcome.status {
                Status::Solved => "solved",
                Status::Infeasible => "infeasible",
                Status::GaveUp(_) => "gave_up",
            },
            reason: outcome.proof.as_ref().map(ToString::to_string),
            robots_from_below: r.order.clone(),
            cells,
            meetings,
        }
    }

    /// The graph in Graphviz DOT: start cells green, goal cells gold, the plan's cells bold,
    /// cells never expanded dashed.
    pub fn dot(&self) -> String {
        let mut out = String::from("graph cells {\n  node [shape=box, fontname=\"Helvetica\"];\n");
        if let Some(reason) = &self.reason {
            let _ = writeln!(out, "  label=\"infeasible: {}\";", reason.replace('"', "'"));
        }
        for c in &self.cells {
            let mut label = format!("#{} {}", c.id, c.topology);
            for s in &c.sides {
                let _ = write!(
                    label,
                    "\\n{}-{} {} of obstacle {}",
                    s.link[0], s.link[1], s.side, s.obstacle
                );
            }
            let mut style = vec![];
            if c.start || c.goal {
                style.push("filled");
            }
            if c.on_path {
                style.push("bold");
            }
            if !c.expanded {
                style.push("dashed");
            }
            let fill = if c.start {
                "palegreen"
            } else if c.goal {
                "gold"
            } else {
                "white"
            };
            let _ = writeln!(
                out,
                "  c{} [label=\"{label}\", style=\"{}\", fillcolor={fill}];",
                c.id,
                style.join(",")
            );
        }
        for m in &self.meetings {
            let on = |id: usize| self.cells[id].on_path;
            let bold = if on(m.from) && on(m.to) {
                " [style=bold]"
            } else {
                ""
            };
            let _ = writeln!(out, "  c{} -- c{}{bold};", m.from, m.to);
        }
        out + "}\n"
    }
}
