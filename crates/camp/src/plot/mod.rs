//! Figures: SVG (and PNG) charts drawn with plotters, in the embedded DejaVu Sans so that they
//! render the same on every machine.

use std::path::Path;
use std::sync::Once;

use anyhow::{Context, Result, anyhow};
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

const FONT: &str = "sans-serif";
static REGISTER: Once = Once::new();

/// Makes the embedded font available to plotters (once per process).
fn register_font() {
    REGISTER.call_once(|| {
        // The bytes are a valid TrueType font, vendored with the binary.
        let font = include_bytes!("../../assets/DejaVuSans.ttf");
        let _ = plotters::style::register_font(FONT, FontStyle::Normal, font);
    });
}

/// A line in a panel.
pub struct Series {
    /// The legend label.
    pub label: String,
    /// The points, in plot units.
    pub points: Vec<(f64, f64)>,
    /// Its colour.
    pub color: RGBColor,
    /// How it is drawn.
    pub style: Style,
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// A solid line (analysis, traces).
    Line,
    /// A dashed line (bounds, references).
    Dashed,
    /// Markers only (simulation results).
    Markers,
    /// Black crosses: a value the thesis reports.
    Thesis,
}

/// One chart of a figure, with its own y axis; panels of a figure share the x axis.
pub struct Panel {
    /// The y-axis label, with its unit.
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series>,
}

/// The colour of the thesis' values.
pub const INK: RGBColor = RGBColor(0, 0, 0);

/// Colours for a figure's lines, in order.
pub const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];

/// The kinds of file the figures are written as, by extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// `.svg`.
    Svg,
    /// `.png`.
    Png,
}

impl Kind {
    /// The kind `path`'s extension names (either case), if camp writes it.
    pub fn of(path: &Path) -> Option<Kind> {
        match path.extension().and_then(|e| e.to_str()) {
            Some(e) if e.eq_ignore_ascii_case("svg") => Some(Kind::Svg),
            Some(e) if e.eq_ignore_ascii_case("png") => Some(Kind::Png),
            _ => None,
        }
    }
}

/// A clap parser of figure files: `.svg` or `.png`, so that `--plot x.jpg` is refused by
/// name instead of written as SVG.
pub fn figure_file(text: &str) -> Result<std::path::PathBuf, String> {
    let path = std::path::PathBuf::from(text);
    match Kind::of(&path) {
        Some(_) => Ok(path),
        None => Err(format!("figures are written as .svg or .png, got '{text}'")),
    }
}

/// Draws with `$draw(area, args..)` into the file `$path`, PNG or SVG by its extension (any
/// other is refused).
macro_rules! render {
    ($path:expr, $size:expr, $draw:ident($($arg:expr),* $(,)?)) => {{
        register_font();
        let path: &Path = $path;
        let kind = Kind::of(path).ok_or_else(|| {
            $crate::BadInput(format!("{}: figures are written as .svg or .png", path.display()))
        })?;
        // An unwritable path is the user's to fix: say so before plotters fails obscurely.
        std::fs::File::create(path).map_err(|e| {
            $crate::BadInput(format!("{}: cannot write: {e}", path.display()))
        })?;
        match kind {
            Kind::Png => $draw(BitMapBackend::new(path, $size).into_drawing_area(), $($arg),*),
            Kind::Svg => $draw(SVGBackend::new(path, $size).into_drawing_area(), $($arg),*),
        }
        .with_context(|| format!("drawing {}", path.display()))
    }};
}

pub mod scene;

/// Writes panels stacked vertically over a shared x axis, as SVG or PNG by `path`'s extension.
pub fn stacked(path: &Path, title: &str, x_label: &str, panels: &[Panel]) -> Result<()> {
    let height = 40 + 300 * panels.len() as u32;
    render!(
        path,
        (900, height),
        draw_stacked(title, x_label, panels, Ticks::Plain)
    )
}

/// What an axis' tick labels say.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Ticks {
    /// The value.
    Plain,
    /// Ten to the value, for data plotted as its logarithm.
    Log,
}

impl Ticks {
    fn label(self, v: f64) -> String {
        match self {
            Ticks::Plain => tidy(v).to_string(),
            Ticks::Log => {
                let x = 10f64.powf(v);
                let digits = (2 - x.log10().floor() as i32 - 1).max(0) as usize;
                format!("{x:.digits$}")
            }
        }
    }
}

fn draw_stacked<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    title: &str,
    x_label: &str,
    panels: &[Panel],
    ticks: Ticks,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("{e:?}");
    let root = titled(root, title, 22)?;
    let x_range = range(
        panels
            .iter()
            .flat_map(|p| p.series.iter().flat_map(|s| s.points.iter().map(|p| p.0))),
    );
    for (panel, area) in panels.iter().zip(root.split_evenly((panels.len(), 1))) {
        let y_range = range(
            panel
                .series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.1)),
        );
        let labels = (x_label, panel.y_label.as_str());
        let mut chart = axes(&area, x_range.clone(), y_range, labels, ticks)?;
        for s in &panel.series {
            let style = ShapeStyle::from(&s.color).stroke_width(2);
            let points = s.points.iter().copied();
            let drawn = match s.style {
                Style::Line => chart.draw_series(LineSeries::new(points, style)),
                Style::Dashed => chart.draw_series(DashedLineSeries::new(points, 6, 4, style)),
                Style::Markers => chart.draw_series(points.map(|p| Circle::new(p, 4, style))),
                Style::Thesis => {
                    chart.draw_series(points.map(|p| Cross::new(p, 7, INK.stroke_width(3))))
                }
            }
            .map_err(err)?;
            if !s.label.is_empty() {
                let color = s.color;
                drawn.label(s.label.as_str()).legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 20, y)], color.stroke_width(2))
                });
            }
        }
        legend(&mut chart)?;
    }
    root.present().map_err(err)?;
    Ok(())
}

/// Writes panels stacked vertically over a shared x axis, both axes logarithmic, as SVG or PNG
/// by `path`'s extension; values that are not positive are left out.
pub fn loglog(path: &Path, title: &str, x_label: &str, panels: &[Panel]) -> Result<()> {
    let logs: Vec<Panel> = panels
        .iter()
        .map(|p| Panel {
            y_label: p.y_label.clone(),
            series: p
                .series
                .iter()
                .map(|s| Series {
                    label: s.label.clone(),
                    points: s
                        .points
                        .iter()
                        .filter(|(x, y)| *x > 0.0 && *y > 0.0)
                        .map(|(x, y)| (x.log10(), y.log10()))
                        .collect(),
                    color: s.color,
                    style: s.style,
                })
                .collect(),
        })
        .collect();
    let height = 40 + 300 * panels.len() as u32;
    render!(
        path,
        (900, height),
        draw_stacked(title, x_label, &logs, Ticks::Log)
    )
}

/// `root` filled white under a title of `size` points.
pub(super) fn titled<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    title: &str,
    size: u32,
) -> Result<DrawingArea<DB, Shift>>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("{e:?}");
    root.fill(&WHITE).map_err(err)?;
    root.titled(title, (FONT, size)).map_err(err)
}

/// The legend of `chart`'s labelled series, in the house style.
pub(super) fn legend<'a, DB: DrawingBackend + 'a, CT: plotters::coord::CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    chart
        .configure_series_labels()
        .label_font((FONT, 14))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(|e| anyhow!("{e:?}"))
}

/// A chart on `area` with the house style: labelled axes with tidy ticks.
pub(super) fn axes<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    xs: std::ops::Range<f64>,
    ys: std::ops::Range<f64>,
    (x_label, y_label): (&str, &str),
    ticks: Ticks,
) -> Result<ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("{e:?}");
    let mut chart = ChartBuilder::on(area)
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(xs, ys)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .label_style((FONT, 14))
        .x_label_formatter(&|v| ticks.label(*v))
        .y_label_formatter(&|v| ticks.label(*v))
        .axis_desc_style((FONT, 16))
        .draw()
        .map_err(err)?;
    Ok(chart)
}

/// A tick value rounded to 6 significant digits, with negative zero made positive (`+ 0.0`).
fn tidy(v: f64) -> f64 {
    let digits = 6 - v.abs().log10().ceil().max(-300.0) as i32;
    let scale = 10f64.powi(digits.clamp(0, 15));
    (v * scale).round() / scale + 0.0
}

/// The range of `values` with 5 % margins (a unit range around a constant).
fn range(values: impl Iterator<Item = f64>) -> std::ops::Range<f64> {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !lo.is_finite() {
        return 0.0..1.0;
    }
    let pad = if hi > lo { 0.05 * (hi - lo) } else { 0.5 };
    lo - pad..hi + pad
}

/// A grid of cells coloured by value, for a function of two variables (a control law).
pub struct Heatmap {
    /// The x-axis label.
    pub x_label: String,
    /// The y-axis label.
    pub y_label: String,
    /// What the colour means, with its unit.
    pub value_label: String,
    /// Cells `(x0, x1, y0, y1, value)`; `None` is drawn grey (no value: the robot stands).
    pub cells: Vec<(f64, f64, f64, f64, Option<f64>)>,
}

/// Writes a heat map: blue for the lowest value through white at zero to red for the highest,
/// grey where there is no value.
pub fn heatmap(path: &Path, title: &str, map: &Heatmap) -> Result<()> {
    render!(path, (900, 700), draw_heatmap(title, map))
}

fn draw_heatmap<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    title: &str,
    map: &Heatmap,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("{e:?}");
    let title = format!("{title} (colour: {})", map.value_label);
    let root = titled(root, &title, 20)?;
    let xs = range(map.cells.iter().flat_map(|c| [c.0, c.1]));
    let ys = range(map.cells.iter().flat_map(|c| [c.2, c.3]));
    let extreme = map
        .cells
        .iter()
        .filter_map(|c| c.4.map(f64::abs))
        .fold(0.0, f64::max)
        .max(1e-12);
    let labels = (map.x_label.as_str(), map.y_label.as_str());
    let mut chart = axes(&root, xs, ys, labels, Ticks::Plain)?;
    let shade = |v: Option<f64>| {
        let Some(v) = v else {
            return RGBColor(200, 200, 200);
        };
        let f = (v / extreme).clamp(-1.0, 1.0);
        let fade = |c: u8| (255.0 - f.abs() * (255.0 - f64::from(c))) as u8;
        if f >= 0.0 {
            RGBColor(fade(214), fade(39), fade(40))
        } else {
            RGBColor(fade(31), fade(119), fade(180))
        }
    };
    chart
        .draw_series(
            map.cells
                .iter()
                .map(|c| Rectangle::new([(c.0, c.2), (c.1, c.3)], shade(c.4).filled())),
        )
        .map_err(err)?;
    root.present().map_err(err)?;
    Ok(())
}

/// Writes a map of the plane: lines (a path) and markers with a vertical stem
/// of the given height above each (the robot with its buffer, Fig 5.4).
pub fn plane(
    path: &Path,
    title: &str,
    lines: &[Series],
    stems: &[((f64, f64), f64)],
) -> Result<()> {
    render!(path, (1000, 500), draw_plane(title, lines, stems))
}

fn draw_plane<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    title: &str,
    lines: &[Series],
    stems: &[((f64, f64), f64)],
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("{e:?}");
    let root = titled(root, title, 20)?;
    let xs = range(lines.iter().flat_map(|s| s.points.iter().map(|p| p.0)));
    let ys = range(
        lines
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.1))
            .chain(stems.iter().flat_map(|((_, y), h)| [*y, y + h])),
    );
    let labels = ("x (m)", "y (m); stems: buffer z");
    let mut chart = axes(&root, xs, ys, labels, Ticks::Plain)?;
    for s in lines {
        chart
            .draw_series(LineSeries::new(
                s.points.iter().copied(),
                ShapeStyle::from(&s.color).stroke_width(3),
            ))
            .map_err(err)?;
    }
    let robot = PALETTE[0];
    for &((x, y), h) in stems {
        chart
            .draw_series([PathElement::new(
                [(x, y), (x, y + h)],
                robot.stroke_width(2),
            )])
            .map_err(err)?;
        chart
            .draw_series([
                Circle::new((x, y), 4, robot.filled()),
                Circle::new((x, y + h), 5, robot.stroke_width(2)),
            ])
            .map_err(err)?;
    }
    root.present().map_err(err)?;
    Ok(())
}

/// Writes a histogram of `values` in `bins` equal bins from 0 to the largest value (solution
/// times, Figs 6.8-6.11).
pub fn histogram(
    path: &Path,
    title: &str,
    x_label: &str,
    values: &[f64],
    bins: usize,
) -> Result<()> {
    render!(
        path,
        (900, 500),
        draw_histogram(title, x_label, values, bins)
    )
}

fn draw_histogram<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    title: &str,
    x_label: &str,
    values: &[f64],
    bins: usize,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("{e:?}");
    let root = titled(root, title, 20)?;
    let top = values.iter().copied().fold(0.0, f64::max).max(1e-9);
    let width = top / bins as f64;
    let mut counts = vec![0usize; bins];
    for &v in values {
        counts[((v / width) as usize).min(bins - 1)] += 1;
    }
    let highest = counts.iter().copied().max().unwrap_or(0) as f64;
    let mut chart = axes(
        &root,
        0.0..top * 1.02,
        0.0..highest * 1.1 + 1.0,
        (x_label, "trials"),
        Ticks::Plain,
    )?;
    chart
        .draw_series(counts.iter().enumerate().map(|(k, &c)| {
            let x0 = k as f64 * width;
            Rectangle::new([(x0, 0.0), (x0 + width, c as f64)], PALETTE[0].filled())
        }))
        .map_err(err)?;
    root.present().map_err(err)?;
    Ok(())
}
