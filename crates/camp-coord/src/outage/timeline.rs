//! A link by radio followed along a move as one timeline, lazily: the instants where it opens
//! or closes, found one at a time as the sweep reaches them.
//!
//! The link's walls change only at its pairs' events and where a robot passes a path vertex
//! (the *cuts*). Over a stretch between two cuts the walls, and so the range, are fixed; the
//! link's state changes only where its distance crosses the range, so each *piece* of a
//! stretch between those roots has one state, the budget's in its middle. Each pair's state is
//! tested once per stretch between its own events, as by sight, and only once the sweep gets
//! there: a move that stops at an outage early costs no more than by sight.

use std::cmp::Reverse;

use super::{Pair, Scene, TIMELINE, Tracks};
use crate::radio::{RadioLinks, distance};

/// No pair: a piece's end among a timeline's cuts.
const NO_PAIR: u32 = u32::MAX;

/// Where a timeline's sweep stands.
#[derive(Debug, Clone, Copy)]
pub(super) struct Timeline {
    link: u32,
    /// Its cuts, `cuts[from..to]` of the move's, ascending, each with the pair whose event it
    /// is; and the next to pass.
    cuts: (u32, u32),
    next_cut: u32,
    /// Its pairs' states on the current stretch, `blocking[from..]` of the move's.
    blocking: u32,
    /// Where the next piece starts, and the ends of the current stretch's pieces left,
    /// `ends[next..count]` (range roots, then the stretch's end).
    lo: f64,
    ends: [f64; 3],
    next: u8,
    count: u8,
    /// The current stretch's walls, dB.
    walls_db: f64,
    /// Whether the link is closed now.
    pub closed: bool,
    /// Its next flip once looked for: `Some(None)` when it flips no more.
    flip: Option<Option<f64>>,
}

impl Tracks {
    /// Link `l`'s timeline from just after `from` to the end of the move, made once (a link
    /// followed by it stays so for the rest of the move): its pair, and whether the link is
    /// closed just after `from`.
    pub(super) fn timeline(
        &mut self,
        scene: &Scene,
        radio: &RadioLinks,
        l: usize,
        from: f64,
    ) -> (u32, bool) {
        debug_assert!(
            self.timeline[l].is_none(),
            "a link followed by radio stays so"
        );
        let (first, end) = self.link_pairs[l];
        let (cuts_from, blocking) = (self.cuts.len() as u32, self.blocking.len() as u32);
        for p in first..end {
            let closed = self.blocks_after(scene, p, from);
            self.blocking.push(closed);
            let (a, b) = self.pairs[p as usize].events.expect("known once tested");
            let after = self.event_g[a as usize..b as usize]
                .iter()
                .filter(|&&g| g > from);
            self.cuts.extend(after.map(|&g| (g, p)));
        }
        let (pf, pt) = self.link_pieces[l];
        let ends = self.pieces[pf as usize..pt as usize]
            .iter()
            .map(|piece| piece.g0);
        self.cuts
            .extend(ends.filter(|&g| g > from).map(|g| (g, NO_PAIR)));
        self.cuts[cuts_from as usize..].sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
        let index = self.timelines.len() as u32;
        self.timelines.push(Timeline {
            link: l as u32,
            cuts: (cuts_from, self.cuts.len() as u32),
            next_cut: cuts_from,
            blocking,
            lo: from,
            ends: [from; 3],
            next: 0,
            count: 0,
            walls_db: 0.0,
            closed: false,
            flip: None,
        });
        let closed = match self.piece(scene, radio, index) {
            Some((_, closed)) => closed,
            // Nothing left of the move: the state at its end.
            None => {
                let link = &scene.links[l];
                let at = |r| self.motion.position(scene.world, r, from);
                !scene.open_between(l, at(link.i), at(link.j))
            }
        };
        self.timelines[index as usize].closed = closed;
        let t = self.pairs.len() as u32;
        self.pairs.push(Pair {
            link: l as u32,
            obstacle: TIMELINE,
            events: None,
            cursor: index,
            blocking: false,
            stamp: 0,
        });
        self.timeline[l] = Some(t);
        (t, closed)
    }

    /// Queues timeline pair `t`'s next flip, voiding any older entry.
    pub(super) fn schedule_flip(&mut self, scene: &Scene, radio: &RadioLinks, t: u32) {
        let pair = &mut self.pairs[t as usize];
        pair.stamp += 1;
        let (index, stamp) = (pair.cursor, pair.stamp);
        let timeline = self.timelines[index as usize];
        let flip = match timeline.flip {
            Some(flip) => flip,
            None => {
                let mut flip = None;
                while let Some((g, closed)) = self.piece(scene, radio, index) {
                    if closed != timeline.closed {
                        flip = Some(g);
                        break;
                    }
                }
                self.timelines[index as usize].flip = Some(flip);
                flip
            }
        };
        if let Some(g) = flip {
            self.queue.push(Reverse((g.to_bits(), t, stamp)));
        }
    }

    /// Passes timeline pair `t`'s flip: whether the link is closed after it.
    pub(super) fn flip(&mut self, t: u32) -> bool {
        let timeline = &mut self.timelines[self.pairs[t as usize].cursor as usize];
        timeline.closed = !timeline.closed;
        timeline.flip = None;
        timeline.closed
    }

    /// The timeline's next piece: where it starts and whether the link is closed over it;
    /// `None` past the end of the move.
    fn piece(&mut self, scene: &Scene, radio: &RadioLinks, index: u32) -> Option<(f64, bool)> {
        loop {
            let tl = self.timelines[index as usize];
            if tl.next < tl.count {
                let (a, b) = (tl.lo, tl.ends[tl.next as usize]);
                let tl = &mut self.timelines[index as usize];
                (tl.lo, tl.next) = (b, tl.next + 1);
                if b > a {
                    return Some((a, self.closed_over(scene, radio, index, a, b)));
                }
                continue;
            }
            // The stretch is over at `lo`: pass the cuts there and start the next one.
            if tl.count > 0 && tl.lo >= 1.0 {
                return None;
            }
            let mut k = tl.next_cut;
            let (first, _) = self.link_pairs[tl.link as usize];
            while let Some(&(g, p)) = self.cuts[k as usize..tl.cuts.1 as usize].first() {
                if g != tl.lo {
                    break;
                }
                if p != NO_PAIR {
                    let closed = self.blocks_after(scene, p, g);
                    self.blocking[(tl.blocking + p - first) as usize] = closed;
                }
                k += 1;
            }
            let hi = self.cuts[k as usize..tl.cuts.1 as usize]
                .first()
                .map_or(1.0, |c| c.0);
            self.stretch(radio, index, k, hi);
        }
    }

    /// Starts timeline `index`'s stretch from its `lo` to `hi`, whose first cut past `lo` is
    /// `next_cut`: its walls, and the range roots that cut it into pieces.
    fn stretch(&mut self, radio: &RadioLinks, index: u32, next_cut: u32, hi: f64) {
        let tl = self.timelines[index as usize];
        let l = tl.link as usize;
        let (first, end) = self.link_pairs[l];
        let walls = (first..end)
            .filter(|&p| self.blocking[(tl.blocking + p - first) as usize])
            .map(|p| self.pairs[p as usize].obstacle as usize);
        let walls_db = radio.walls_db(walls);
        let range = radio.range_m(walls_db);
        let (pf, pt) = self.link_pieces[l];
        let mid = 0.5 * (tl.lo + hi);
        let roots = match self.pieces[pf as usize..pt as usize]
            .iter()
            .find(|piece| piece.g0 <= mid && mid <= piece.g1)
        {
            Some(piece) if range > 0.0 && range.is_finite() => {
                piece.range_events((tl.lo, hi), range)
            }
            _ => [None; 2],
        };
        let mut ends = [hi; 3];
        let mut count = 0;
        for r in roots.into_iter().flatten().chain([hi]) {
            ends[count] = r;
            count += 1;
        }
        let tl = &mut self.timelines[index as usize];
        (tl.next_cut, tl.ends, tl.next, tl.count, tl.walls_db) =
            (next_cut, ends, 0, count as u8, walls_db);
    }

    /// Whether timeline `index`'s link is closed over its piece `(a, b)`: the budget, through
    /// the current stretch's walls, in its middle.
    fn closed_over(&self, scene: &Scene, radio: &RadioLinks, index: u32, a: f64, b: f64) -> bool {
        let tl = &self.timelines[index as usize];
        let link = &scene.links[tl.link as usize];
        let mid = 0.5 * (a + b);
        let (pi, pj) = (
            self.motion.position(scene.world, link.i, mid),
            self.motion.position(scene.world, link.j, mid),
        );
        !radio.open(distance(pi, pj), tl.walls_db)
    }
}
