//! Why an instance has no plan: the exact planner's proof, in the world's terms, and the
//! sentence `camp plan` prints of it. The proof is plain data, so it exists whether or not the
//! exact planner is built (the `exact` feature).

use std::fmt;

use serde::Serialize;

use crate::connectivity::Connectivity;

/// Why no plan exists, found when every cell reachable from the start has been explored.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum Infeasibility {
    /// The start or the goal breaks the connectivity asked for, and every plan starts and
    /// ends there.
    End(Unconnected),
    /// The start or goal is locally connected, but no cell holds it with room to move: every
    /// cell that holds it is thinner there than the rows' rounding and the model error, or
    /// (with a non-convex obstacle, which the cells see as its convex hull) none does.
    Grazing {
        /// `"start"` or `"goal"`.
        end: &'static str,
    },
    /// Neighbouring robots whose line of sight can never pass an obstacle: no reachable cell
    /// keeps the side of it the goal needs.
    Impassable {
        /// One clause per pair and obstacle.
        blocks: Vec<Block>,
    },
    /// Every obstacle can be passed on its own, but not all of them in any order.
    Order {
        /// The cells reachable from the start, none of which holds the goal.
        cells: usize,
    },
}

/// An end of every plan, the start or the goal, that breaks the connectivity asked for.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Unconnected {
    /// `"start"` or `"goal"`.
    pub which: &'static str,
    /// The notion it breaks.
    pub connectivity: Connectivity,
    /// What it lacks, in words: the robots cut off, and under local connectivity the
    /// neighbour links down and what blocks them.
    pub lacks: String,
}

impl fmt::Display for Unconnected {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let notion = match self.connectivity {
            Connectivity::General => "connected",
            Connectivity::Local => "locally connected (Definition 6.4.1)",
        };
        write!(
            f,
            "the {} configuration is not {notion}: {}",
            self.which, self.lacks
        )
    }
}

/// Two neighbouring robots that cannot get past an obstacle: their line of sight is cut while
/// they pass it, and no reachable configuration lets a relay hold them meanwhile.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Block {
    /// The pair, robots as in the world, the lower path's first.
    pub robots: [usize; 2],
    /// The obstacle, as in the world.
    pub obstacle: usize,
    /// The robots next to the pair that could relay for them (none: there is no third
    /// robot).
    pub relays: Vec<usize>,
}

impl fmt::Display for Infeasibility {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Infeasibility::End(end) => write!(
                f,
                "{end}; every plan starts and ends there, so none keeps the connection"
            ),
            Infeasibility::Grazing { end } => write!(
                f,
                "the {end} is locally connected, but no cell of the exact method holds it with \
                 room to move: they are thinner there than the rounding of their rows, or see a \
                 non-convex obstacle as its convex hull"
            ),
            Infeasibility::Order { cells } => write!(
                f,
                "every obstacle can be passed on its own, but not all of them in any order: none \
                 of the {cells} cells reachable from the start holds the goal"
            ),
            Infeasibility::Impassable { blocks } => {
                for (i, b) in blocks.iter().enumerate() {
                    if i > 0 {
                        f.write_str("; ")?;
                    }
                    write!(f, "{b}")?;
                }
                Ok(())
            }
        }
    }
}

impl fmt::Display for Block {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let [a, b] = self.robots;
        write!(
            f,
            "robots {a} and {b} can never get past obstacle {}: their line of sight is cut while \
             they pass it, and ",
            self.obstacle
        )?;
        if self.relays.is_empty() {
            return f.write_str("there is no third robot to relay for them");
        }
        let relays: Vec<String> = self.relays.iter().map(|r| format!("robot {r}")).collect();
        write!(
            f,
            "no reachable configuration lets {} relay for them meanwhile",
            relays.join(" or ")
        )
    }
}
