//! Figures of the workspace: robots on their paths among the obstacles with their lines of
//! sight, as a grid of snapshots (Figs 6.4, 6.6, 6.7, 6.14, 6.15), and the configuration space
//! of two or three robots with a plan through the sampled C-obstacles (Fig 6.5).

use std::path::Path;

use anyhow::{Context, Result, anyhow};
use camp_coord::geometry::Point;
use camp_coord::world::World;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::{FONT, Kind, PALETTE, Ticks, axes, legend, register_font, titled};

/// How a line of sight is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Look {
    /// Open: solid green.
    Open,
    /// Down (blocked by an obstacle, or by radio short of its budget): dashed red.
    Blocked,
    /// Open, but given up at this switch of topology: dashed green (Fig 6.14).
    GivenUp,
    /// Established at this switch: wide green (Fig 6.14).
    Established,
}

/// The robots at one instant.
pub struct Snapshot {
    /// The panel's caption.
    pub caption: String,
    /// Where each robot is, m.
    pub robots: Vec<Point>,
    /// The lines of sight worth drawing, by pair.
    pub links: Vec<([usize; 2], Look)>,
}

const OPEN: RGBColor = RGBColor(42, 157, 58);
const BLOCKED: RGBColor = RGBColor(214, 39, 40);
const PATH: RGBColor = RGBColor(150, 170, 210);
const OBSTACLE: RGBColor = RGBColor(91, 98, 112);

/// The box around every path and obstacle, with a margin: `(x0, x1, y0, y1)`.
fn bounds(world: &World) -> (f64, f64, f64, f64) {
    let b = world.bounds();
    let pad = 0.05 * (b.max[0] - b.min[0]).max(b.max[1] - b.min[1]).max(1e-9);
    (
        b.min[0] - pad,
        b.max[0] + pad,
        b.min[1] - pad,
        b.max[1] + pad,
    )
}

/// The title's size on the snapshot figures, points.
const TITLE: u32 = 22;

/// Writes `shots` in a grid of `columns`, each panel near the world's aspect ratio (within
/// limits, so that long corridors stay readable).
pub fn snapshots(
    path: &Path,
    title: &str,
    world: &World,
    shots: &[Snapshot],
    columns: usize,
) -> Result<()> {
    let (size, grid) = layout(title, world, shots.len(), columns);
    render!(path, size, draw_snapshots(title, world, shots, grid))
}

/// The figure's size in pixels and its grid of panels `(rows, columns)`: panels 460 px wide,
/// or wider when the title would not fit across them (one snapshot under a long title).
fn layout(
    title: &str,
    world: &World,
    shots: usize,
    columns: usize,
) -> ((u32, u32), (usize, usize)) {
    register_font();
    let columns = columns.clamp(1, shots.max(1));
    let rows = shots.div_ceil(columns).max(1);
    let (x0, x1, y0, y1) = bounds(world);
    let title_width = (FONT, TITLE)
        .into_font()
        .box_size(title)
        .map_or(0, |(w, _)| w + 40);
    let width = 460u32.max(title_width.div_ceil(columns as u32));
    let height = ((f64::from(width) * (y1 - y0) / (x1 - x0)).clamp(140.0, 700.0)) as u32 + 30;
    (
        (width * columns as u32, height * rows as u32 + 40),
        (rows, columns),
    )
}

/// The polyline `points` as one element per segment: plotters fills a wide polyline as one
/// polygon, which loses a leg that doubles back on itself (a path into a room and out).
fn segments(
    points: impl Iterator<Item = (f64, f64)>,
    style: ShapeStyle,
) -> impl Iterator<Item = PathElement<(f64, f64)>> {
    let points: Vec<(f64, f64)> = points.collect();
    (1..points.len()).map(move |k| PathElement::new(vec![points[k - 1], points[k]], style))
}

fn draw_snapshots<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    title: &str,
    world: &World,
    shots: &[Snapshot],
    grid: (usize, usize),
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("{e:?}");
    let root = titled(root, title, TITLE)?;
    let (x0, x1, y0, y1) = bounds(world);
    for (shot, area) in shots.iter().zip(root.split_evenly(grid)) {
        let mut chart = ChartBuilder::on(&area)
            .margin(8)
            .caption(&shot.caption, (FONT, 15))
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(err)?;
        for o in world.obstacles() {
            let v: Vec<(f64, f64)> = o.vertices().iter().map(|p| (p[0], p[1])).collect();
            chart
                .draw_series([Polygon::new(v, OBSTACLE.filled())])
                .map_err(err)?;
        }
        for p in world.paths() {
            let vertices = p.vertices().iter().map(|v| (v[0], v[1]));
            chart
                .draw_series(segments(vertices, PATH.stroke_width(2)))
                .map_err(err)?;
        }
        for &([i, j], look) in &shot.links {
            let (a, b) = (shot.robots[i], shot.robots[j]);
            let ends = [(a[0], a[1]), (b[0], b[1])];
            match look {
                Look::Open => chart.draw_series([PathElement::new(ends, OPEN.stroke_width(2))]),
                Look::Established => {
                    chart.draw_series([PathElement::new(ends, OPEN.stroke_width(5))])
                }
                Look::GivenUp => {
                    chart.draw_series(DashedLineSeries::new(ends, 8, 5, OPEN.stroke_width(2)))
                }
                Look::Blocked => {
                    chart.draw_series(DashedLineSeries::new(ends, 6, 4, BLOCKED.stroke_width(1)))
                }
            }
            .map_err(err)?;
        }
        for (r, p) in shot.robots.iter().enumerate() {
            let color = PALETTE[r % PALETTE.len()];
            let robot = EmptyElement::at((p[0], p[1]))
                + Circle::new((0, 0), 6, color.filled())
                + Circle::new((0, 0), 6, WHITE.stroke_width(1))
                + Text::new(r.to_string(), (6, -18), (FONT, 14).into_font());
            chart.draw_series([robot]).map_err(err)?;
        }
    }
    root.present().map_err(err)?;
    Ok(())
}

/// The configuration space of two or three robots: the sampled C-obstacles (cells whose
/// centre is not connected; for three robots only their surface) and the plan through them.
pub struct CSpaceFigure<'a> {
    /// Each robot's path length: the box.
    pub lengths: &'a [f64],
    /// Samples per axis.
    pub grid: usize,
    /// One flag per cell, cell `(i, j, k)` at `i + grid * (j + grid * k)`.
    pub blocked: &'a [bool],
    /// The plan.
    pub waypoints: &'a [Vec<f64>],
}

/// Writes the configuration-space figure.
pub fn cspace(path: &Path, title: &str, figure: &CSpaceFigure) -> Result<()> {
    match figure.lengths.len() {
        2 => render!(path, (720, 720), draw_cspace2(title, figure)),
        3 => render!(path, (900, 800), draw_cspace3(title, figure)),
        n => Err(anyhow!(
            "a configuration-space figure needs 2 or 3 robots, not {n}"
        )),
    }
}

const CELL: RGBColor = RGBColor(201, 204, 211);

fn draw_cspace2<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    title: &str,
    f: &CSpaceFigure,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("{e:?}");
    let root = titled(root, title, 20)?;
    let (l0, l1, g) = (f.lengths[0], f.lengths[1], f.grid);
    let mut chart = axes(
        &root,
        0.0..l0,
        0.0..l1,
        ("robot 0 along its path (m)", "robot 1 along its path (m)"),
        Ticks::Plain,
    )?;
    let (w0, w1) = (l0 / g as f64, l1 / g as f64);
    chart
        .draw_series((0..g * g).filter(|&c| f.blocked[c]).map(|c| {
            let (i, j) = ((c % g) as f64, (c / g) as f64);
            Rectangle::new(
                [(i * w0, j * w1), ((i + 1.0) * w0, (j + 1.0) * w1)],
                CELL.filled(),
            )
        }))
        .map_err(err)?
        .label("not connected (sampled)")
        .legend(|(x, y)| Rectangle::new([(x, y - 5), (x + 16, y + 5)], CELL.filled()));
    chart
        .draw_series(segments(
            f.waypoints.iter().map(|w| (w[0], w[1])),
            PALETTE[0].stroke_width(3),
        ))
        .map_err(err)?
        .label("plan")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 16, y)], PALETTE[0].stroke_width(3)));
    legend(&mut chart)?;
    root.present().map_err(err)?;
    Ok(())
}

fn draw_cspace3<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    title: &str,
    f: &CSpaceFigure,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("{e:?}");
    let root = titled(root, title, 20)?;
    let (l, g) = (f.lengths, f.grid);
    let mut chart = ChartBuilder::on(&root)
        .margin(20)
        .build_cartesian_3d(0.0..l[0], 0.0..l[2], 0.0..l[1])
        .map_err(err)?;
    chart.with_projection(|mut p| {
        p.yaw = 0.6;
        p.pitch = 0.35;
        p.scale = 0.85;
        p.into_matrix()
    });
    chart
        .configure_axes()
        .label_style((FONT, 13))
        .draw()
        .map_err(err)?;
    let at = |i: usize, j: usize, k: usize| f.blocked[i + g * (j + g * k)];
    let mut surface = Vec::new();
    for k in 0..g {
        for j in 0..g {
            for i in 0..g {
                let edge = [i, j, k].iter().any(|&a| a == 0 || a == g - 1);
                let inside = !edge
                    && at(i - 1, j, k)
                    && at(i + 1, j, k)
                    && at(i, j - 1, k)
                    && at(i, j + 1, k)
                    && at(i, j, k - 1)
                    && at(i, j, k + 1);
                if at(i, j, k) && !inside {
                    let c = |a: usize, len: f64| (a as f64 + 0.5) / g as f64 * len;
                    // plotters' second axis is the vertical one: robot 2 goes up.
                    surface.push((c(i, l[0]), c(k, l[2]), c(j, l[1])));
                }
            }
        }
    }
    chart
        .draw_series(
            surface
                .iter()
                .map(|&p| Circle::new(p, 2, BLOCKED.mix(0.35).filled())),
        )
        .map_err(err)?
        .label("not connected (sampled surface)")
        .legend(|(x, y)| Circle::new((x + 8, y), 4, BLOCKED.mix(0.6).filled()));
    chart
        .draw_series(LineSeries::new(
            f.waypoints.iter().map(|w| (w[0], w[2], w[1])),
            PALETTE[0].stroke_width(3),
        ))
        .map_err(err)?
        .label("plan")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 16, y)], PALETTE[0].stroke_width(3)));
    legend(&mut chart)?;
    root.present().map_err(err)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use camp_coord::geometry::Polyline;

    /// The pixels of the path colour in a PNG of one robot on `path`.
    fn path_pixels(path: Vec<Point>) -> usize {
        let world =
            World::new(vec![Polyline::new(path).expect("a path")], vec![]).expect("a world");
        let shot = Snapshot {
            caption: String::new(),
            robots: vec![[-100.0, -100.0]],
            links: Vec::new(),
        };
        let ((w, h), grid) = layout("", &world, 1, 1);
        let mut buffer = vec![0u8; (w * h * 3) as usize];
        let area = BitMapBackend::with_buffer(&mut buffer, (w, h)).into_drawing_area();
        draw_snapshots(area, "", &world, &[shot], grid).expect("drawn");
        buffer
            .chunks(3)
            .filter(|p| p == &[PATH.0, PATH.1, PATH.2])
            .count()
    }

    #[test]
    fn a_leg_that_doubles_back_is_drawn_in_png_too() {
        let there = path_pixels(vec![[0.0, 0.0], [0.0, 5.0], [6.0, 5.0]]);
        let and_back = path_pixels(vec![[0.0, 0.0], [0.0, 5.0], [6.0, 5.0], [0.0, 5.0]]);
        assert!(there > 1000, "{there} pixels");
        assert!(
            and_back as f64 >= 0.95 * there as f64,
            "{and_back} of {there} pixels"
        );
    }

    #[test]
    fn one_snapshot_is_as_wide_as_its_title() {
        let world = World::new(
            vec![Polyline::new(vec![[0.0, 0.0], [1.0, 0.0]]).expect("a path")],
            vec![],
        )
        .expect("a world");
        let title = "fig6_4.toml: the RRT's plan (red dashes: blocked lines of sight)";
        let ((width, _), _) = layout(title, &world, 1, 1);
        let (text, _) = (FONT, TITLE)
            .into_font()
            .box_size(title)
            .expect("the embedded font");
        assert!(width > text, "{width} px for a title of {text} px");
    }
}
