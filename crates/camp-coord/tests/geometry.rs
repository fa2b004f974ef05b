//! The exact line-of-sight test against an independent implementation (geo's DE-9IM relate),
//! on integer grids where tangencies, collinear edges and segments through vertices are common.

use camp_coord::geometry::{Point, Polygon, convex_hull};
use geo::coordinate_position::CoordPos;
use geo::dimensions::Dimensions;
use geo::{Coord, Line, LineString, Relate};
use proptest::prelude::*;

/// A star-shaped polygon on the integer grid: vertices at distinct angles around (0, 0).
fn star() -> impl Strategy<Value = Vec<Point>> {
    proptest::collection::vec((0u32..360, 1i32..6), 3..9).prop_map(|spokes| {
        let mut spokes = spokes;
        spokes.sort_by_key(|s| s.0);
        spokes.dedup_by_key(|s| s.0 / 10);
        spokes
            .into_iter()
            .map(|(deg, r)| {
                let t = f64::from(deg).to_radians();
                [
                    (f64::from(r) * t.cos()).round(),
                    (f64::from(r) * t.sin()).round(),
                ]
            })
            .collect()
    })
}

fn grid_point() -> impl Strategy<Value = Point> {
    (-6i32..=6, -6i32..=6).prop_map(|(x, y)| [f64::from(x), f64::from(y)])
}

fn geo_blocks(vertices: &[Point], a: Point, b: Point) -> bool {
    let ring: Vec<Coord> = vertices
        .iter()
        .map(|p| Coord { x: p[0], y: p[1] })
        .collect();
    let polygon = geo::Polygon::new(LineString::from(ring), vec![]);
    let line = Line::new(Coord { x: a[0], y: a[1] }, Coord { x: b[0], y: b[1] });
    polygon
        .relate(&line)
        .get(CoordPos::Inside, CoordPos::Inside)
        != Dimensions::Empty
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(8000))]

    #[test]
    fn blocks_agrees_with_geo(vertices in star(), shape in 0u8..3, a in grid_point(), b in grid_point()) {
        // Stars (often not convex, which takes the general test), their convex hulls, and
        // the hulls with a straight vertex in the middle of every edge (the separating axes).
        let ring: Vec<Point> = match shape {
            0 => vertices,
            1 => convex_hull(&vertices),
            _ => {
                let hull = convex_hull(&vertices);
                (0..hull.len())
                    .flat_map(|i| {
                        let (p, q) = (hull[i], hull[(i + 1) % hull.len()]);
                        [p, [0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1])]]
                    })
                    .collect()
            }
        };
        // Only simple polygons: the rounding to the grid can fold a star onto itself.
        let Ok(polygon) = Polygon::new(ring) else {
            return Ok(());
        };
        prop_assume!(a != b);
        prop_assert_eq!(
            polygon.blocks(a, b),
            geo_blocks(polygon.vertices(), a, b),
            "polygon {:?}, segment {:?} -> {:?}", polygon.vertices(), a, b
        );
    }

    #[test]
    fn containment_agrees_with_geo(vertices in star(), p in grid_point()) {
        let Ok(polygon) = Polygon::new(vertices) else {
            return Ok(());
        };
        let ring: Vec<Coord> = polygon.vertices().iter().map(|q| Coord { x: q[0], y: q[1] }).collect();
        let reference = geo::Polygon::new(LineString::from(ring), vec![]);
        let point = geo::Point::new(p[0], p[1]);
        let m = reference.relate(&point);
        prop_assert_eq!(polygon.contains(p), m.get(CoordPos::Inside, CoordPos::Inside) != Dimensions::Empty);
        prop_assert_eq!(polygon.on_boundary(p), m.get(CoordPos::OnBoundary, CoordPos::Inside) != Dimensions::Empty);
    }
}
