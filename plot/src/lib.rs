//! `kinegen-plot`: the SVG figures of the `kinegen` command and of the paper's reproduction,
//! drawn with plotters into strings: stacked line charts, the robot drawn at a few poses over a
//! path, and workspace heatmaps ([`heatmap`]). Only plotters' pure-Rust SVG backend is used (no
//! system fonts: text is emitted as SVG `<text>` and laid out by the viewer), so a figure is the
//! same bytes on every machine.
//!
//! Lengths are in mm wherever a robot is drawn; charts take data in the units their axes name.
//!
//! ```
//! use kinegen_plot::{line_chart, Panel, Series, XAxis, PALETTE};
//!
//! let series = Series {
//!     label: "m(x)".into(),
//!     color: PALETTE[0],
//!     dashed: false,
//!     points: (0..=36).map(|k| (10.0 * k as f64, (k as f64 / 6.0).sin())).collect(),
//! };
//! let panel = Panel {
//!     title: "m(x) on the circle".into(),
//!     x_desc: "angle on the circle from +x (deg)".into(),
//!     y_desc: "N·mm".into(),
//!     series: vec![series],
//!     markers: vec![],
//!     x_axis: XAxis::Turn,
//!     y_log: false,
//! };
//! let svg = line_chart("a sine", &[panel], 640, 240)?;
//! assert!(svg.starts_with("<svg"));
//! # Ok::<(), anyhow::Error>(())
//! ```

#![warn(missing_docs)]

use anyhow::{anyhow, Result};
use kinegen::nalgebra::{SVector, Vector2};
use kinegen::{ChainGeometry, ParallelRobot};
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Plot colours (the Tableau 10 palette), one per method or per series.
pub const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

const FONT: &str = "sans-serif";

mod axis;
pub mod heatmap;

use axis::{log_ticks, power_label, Ticked};
pub use axis::{nice_ticks, number, number_with, XAxis};

/// One curve of a line chart.
pub struct Series {
    /// The legend entry.
    pub label: String,
    /// The colour.
    pub color: RGBColor,
    /// Drawn dashed (for a second model beside a solid first one).
    pub dashed: bool,
    /// The points, in data units.
    pub points: Vec<(f64, f64)>,
}

/// One chart of a figure: its curves, axis titles and optional vertical marker lines.
pub struct Panel {
    /// The chart's caption.
    pub title: String,
    /// The x axis description.
    pub x_desc: String,
    /// The y axis description.
    pub y_desc: String,
    /// The curves.
    pub series: Vec<Series>,
    /// x positions of thin grey vertical lines (e.g. where a path's pass changes); the curves
    /// break there.
    pub markers: Vec<f64>,
    /// What the x axis shows.
    pub x_axis: XAxis,
    /// A logarithmic y axis (the points keep their own values, which must be positive).
    pub y_log: bool,
}

/// Renders `panels` stacked vertically under a figure title and one legend strip shared by all
/// panels (entries deduplicated by label, in first-seen order) into an SVG document.
///
/// # Errors
/// A plotters drawing error (none is expected when drawing into a string).
pub fn line_chart(title: &str, panels: &[Panel], width: u32, panel_height: u32) -> Result<String> {
    let mut legend: Vec<&Series> = Vec::new();
    for s in panels.iter().flat_map(|p| &p.series) {
        if !legend.iter().any(|l| l.label == s.label) {
            legend.push(s);
        }
    }
    let rows = legend_rows(&legend, width);
    let legend_height = 8 + 22 * rows.len() as u32;
    let height = 40 + legend_height + panel_height * panels.len() as u32;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(draw_error)?;
        let body = root.titled(title, (FONT, 22)).map_err(draw_error)?;
        let (strip, charts) = body.split_vertically(legend_height);
        draw_legend(&strip, &rows)?;
        for (area, panel) in charts.split_evenly((panels.len(), 1)).iter().zip(panels) {
            draw_panel(area, panel)?;
        }
        root.present().map_err(draw_error)?;
    }
    Ok(svg)
}

/// Approximate width of a legend entry in pixels (sample line, gap, text at 13 px).
fn entry_width(s: &Series) -> u32 {
    44 + 6 * s.label.chars().count() as u32
}

/// Legend entries packed into centred rows no wider than `width`.
fn legend_rows<'s>(entries: &[&'s Series], width: u32) -> Vec<Vec<&'s Series>> {
    let mut rows: Vec<Vec<&Series>> = Vec::new();
    let mut used = u32::MAX;
    for &e in entries {
        if used.saturating_add(entry_width(e)) > width - 40 {
            rows.push(Vec::new());
            used = 0;
        }
        used += entry_width(e);
        if let Some(row) = rows.last_mut() {
            row.push(e);
        }
    }
    rows
}

fn draw_legend(area: &DrawingArea<SVGBackend<'_>, Shift>, rows: &[Vec<&Series>]) -> Result<()> {
    let (width, _) = area.dim_in_pixel();
    for (r, row) in rows.iter().enumerate() {
        let total: u32 = row.iter().map(|s| entry_width(s)).sum();
        let mut x = (width.saturating_sub(total) / 2) as i32;
        let y = 12 + 22 * r as i32;
        for s in row {
            let style = s.color.stroke_width(2);
            if s.dashed {
                for k in 0..3 {
                    let x0 = x + 9 * k;
                    area.draw(&PathElement::new([(x0, y), (x0 + 6, y)], style))
                        .map_err(draw_error)?;
                }
            } else {
                area.draw(&PathElement::new([(x, y), (x + 24, y)], style)).map_err(draw_error)?;
            }
            let text = Text::new(s.label.clone(), (x + 30, y - 7), (FONT, 13).into_font());
            area.draw(&text).map_err(draw_error)?;
            x += entry_width(s) as i32;
        }
    }
    Ok(())
}

/// `points` split where the curve jumps: across a marker, and where one step exceeds a tenth of
/// the panel's height (a discontinuity, drawn as a break, not as a steep line; a continuous curve
/// sampled as finely as the paths are moves by far less per step).
fn pieces(points: &[(f64, f64)], markers: &[f64], height: f64) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
    for (k, &p) in points.iter().enumerate() {
        if k > 0 {
            let q = points[k - 1];
            let across = markers.iter().any(|&m| (q.0 <= m && m <= p.0) || (p.0 <= m && m <= q.0));
            let jump = (p.1 - q.1).abs() > 0.1 * height;
            if across || jump || !p.1.is_finite() {
                out.push(Vec::new());
            }
        }
        if p.1.is_finite() {
            if let Some(last) = out.last_mut() {
                last.push(p);
            }
        }
    }
    out.retain(|piece| !piece.is_empty());
    out
}

fn draw_panel(area: &DrawingArea<SVGBackend<'_>, Shift>, panel: &Panel) -> Result<()> {
    let forward = |y: f64| if panel.y_log { y.log10() } else { y };
    let points = |s: &Series| -> Vec<(f64, f64)> {
        s.points.iter().map(|&(x, y)| (x, forward(y))).collect()
    };
    let all: Vec<(f64, f64)> = panel.series.iter().flat_map(points).collect();
    let (x_range, y_data) = bounds(all.iter().copied());
    let x_range = panel.x_axis.range(x_range);
    let passes = matches!(panel.x_axis, XAxis::Passes { .. });
    // Room above the curves for the pass captions.
    let y_range = if passes {
        (y_data.0 - 0.05 * (y_data.1 - y_data.0), y_data.1 + 0.16 * (y_data.1 - y_data.0))
    } else {
        pad(y_data, 0.05)
    };
    let y_ticks = if panel.y_log { log_ticks(y_range) } else { nice_ticks(y_range, 6) };
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, (FONT, 16))
        .margin(8)
        .margin_right(20)
        .x_label_area_size(36)
        .y_label_area_size(64)
        .build_cartesian_2d(
            Ticked { lo: x_range.0, hi: x_range.1, ticks: panel.x_axis.ticks(x_range) },
            Ticked { lo: y_range.0, hi: y_range.1, ticks: y_ticks },
        )
        .map_err(draw_error)?;
    let y_label = |v: &f64| if panel.y_log { power_label(*v) } else { number(*v) };
    chart
        .configure_mesh()
        .x_desc(panel.x_desc.as_str())
        .y_desc(panel.y_desc.as_str())
        .bold_line_style(RGBColor(232, 232, 232))
        .x_label_formatter(&|u| panel.x_axis.label(*u))
        .y_label_formatter(&y_label)
        .label_style((FONT, 12))
        .axis_desc_style((FONT, 13))
        .draw()
        .map_err(draw_error)?;
    for &m in &panel.markers {
        chart
            .draw_series(LineSeries::new(
                [(m, y_range.0), (m, y_range.1)],
                RGBColor(170, 170, 170).stroke_width(1),
            ))
            .map_err(draw_error)?;
    }
    if let XAxis::Passes { labels, .. } = &panel.x_axis {
        let style = TextStyle::from((FONT, 12).into_font())
            .color(&RGBColor(90, 90, 90))
            .pos(Pos::new(HPos::Center, VPos::Top));
        for (p, label) in labels.iter().enumerate() {
            let arrow = if p % 2 == 0 { "→" } else { "←" };
            let text = format!("pass {} {arrow}  {label}", p + 1);
            chart
                .draw_series([Text::new(text, (p as f64 + 0.5, y_range.1), style.clone())])
                .map_err(draw_error)?;
        }
    }
    let height = y_data.1 - y_data.0;
    for s in &panel.series {
        let style = s.color.stroke_width(2);
        for piece in pieces(&points(s), &panel.markers, height) {
            if s.dashed {
                chart.draw_series(DashedLineSeries::new(piece, 6, 4, style)).map_err(draw_error)?;
            } else {
                chart.draw_series(LineSeries::new(piece, style)).map_err(draw_error)?;
            }
        }
    }
    Ok(())
}

/// Renders the robot over a path: the base outline and joints, the path of the end point `C`
/// (mm), and the chains drawn at each of `poses` (task coordinates), in true proportions. For a
/// pose robot the platform is drawn through the attachment points.
///
/// # Errors
/// A plotters drawing error.
pub fn robot_over_path<R, const N: usize, const M: usize>(
    title: &str,
    robot: &R,
    path: &[Vector2<f64>],
    poses: &[(SVector<f64, M>, String)],
) -> Result<String>
where
    R: ParallelRobot<N, M>,
{
    let chains = robot.chains();
    let elbows: Vec<[Vector2<f64>; N]> =
        poses.iter().map(|(x, _)| robot.passive_joints(x)).collect();
    let ends: Vec<[Vector2<f64>; N]> =
        poses.iter().map(|(x, _)| robot.attachment_points(x)).collect();
    let all = chains
        .iter()
        .map(|c| (c.base[0], c.base[1]))
        .chain(path.iter().map(|p| (p.x, p.y)))
        .chain(ends.iter().chain(&elbows).flatten().map(|p| (p.x, p.y)));
    robot_chart(title, all, |chart| {
        draw_base(chart, &chains)?;
        link_legend(chart)?;
        for (k, (((x, label), b), p)) in poses.iter().zip(&elbows).zip(&ends).enumerate() {
            let color = PALETTE[k % PALETTE.len()];
            draw_pose(chart, &chains, p, b, color)?;
            if M == 3 {
                let mut outline: Vec<(f64, f64)> = p.iter().map(|p| (p.x, p.y)).collect();
                outline.push(outline[0]);
                chart
                    .draw_series(LineSeries::new(outline, color.stroke_width(1)))
                    .map_err(draw_error)?;
            }
            chart
                .draw_series([Circle::new((x[0], x[1]), 5, color.filled())])
                .map_err(draw_error)?
                .label(label.as_str())
                .legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 18, y)], color.stroke_width(3))
                });
        }
        chart
            .draw_series(LineSeries::new(path.iter().map(|p| (p.x, p.y)), BLACK.stroke_width(3)))
            .map_err(draw_error)?
            .label("path")
            .legend(|(x, y)| PathElement::new([(x, y), (x + 18, y)], BLACK.stroke_width(3)));
        Ok(())
    })
}

/// A figure in true proportions (mm on both axes) over the bounding box of `extent` (mm),
/// padded: the title, the axes and mesh, whatever `draw` puts on the chart, and the legend of
/// the labelled series (lower left).
///
/// # Errors
/// A plotters drawing error, or the first error of `draw`.
pub fn robot_chart(
    title: &str,
    extent: impl Iterator<Item = (f64, f64)>,
    draw: impl FnOnce(&mut RobotChart<'_, '_>) -> Result<()>,
) -> Result<String> {
    robot_chart_at(title, extent, SeriesLabelPosition::LowerLeft, draw)
}

/// [`robot_chart`] with the legend at `legend`.
///
/// # Errors
/// A plotters drawing error, or the first error of `draw`.
pub fn robot_chart_at(
    title: &str,
    extent: impl Iterator<Item = (f64, f64)>,
    legend: SeriesLabelPosition,
    draw: impl FnOnce(&mut RobotChart<'_, '_>) -> Result<()>,
) -> Result<String> {
    let (x_range, y_range) = bounds(extent);
    let (x_range, y_range) = (pad(x_range, 0.06), pad(y_range, 0.06));
    let (left, bottom, top, right) = (56u32, 40u32, 60u32, 20u32);
    let plot_w = 560u32;
    let plot_h = (plot_w as f64 * (y_range.1 - y_range.0) / (x_range.1 - x_range.0)).round() as u32;
    // A floor, so that a flat extent (every point on one horizontal line) still has a plot area.
    let size = (plot_w + left + right, plot_h.max(120) + bottom + top);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(draw_error)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, (FONT, 20))
            .margin_top(10)
            .margin_right(right)
            .x_label_area_size(bottom)
            .y_label_area_size(left)
            .build_cartesian_2d(x_range.0..x_range.1, y_range.0..y_range.1)
            .map_err(draw_error)?;
        chart
            .configure_mesh()
            .x_desc("x (mm)")
            .y_desc("y (mm)")
            .x_label_formatter(&|v| number(*v))
            .y_label_formatter(&|v| number(*v))
            .light_line_style(RGBColor(240, 240, 240))
            .max_light_lines(4)
            .label_style((FONT, 12))
            .axis_desc_style((FONT, 13))
            .draw()
            .map_err(draw_error)?;
        draw(&mut chart)?;
        chart
            .configure_series_labels()
            .position(legend)
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(160, 160, 160))
            .label_font((FONT, 12))
            .draw()
            .map_err(draw_error)?;
        root.present().map_err(draw_error)?;
    }
    Ok(svg)
}

/// A chart in mm over an SVG string, as the robot figures draw on.
pub type RobotChart<'a, 'b> = ChartContext<
    'a,
    SVGBackend<'b>,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// The base: the outline through the base joints and each joint `A_i` labelled.
///
/// # Errors
/// A plotters drawing error.
pub fn draw_base(chart: &mut RobotChart<'_, '_>, chains: &[ChainGeometry]) -> Result<()> {
    let grey = RGBColor(150, 150, 150);
    let mut outline: Vec<(f64, f64)> = chains.iter().map(|c| (c.base[0], c.base[1])).collect();
    outline.push(outline[0]);
    chart.draw_series(LineSeries::new(outline, grey.stroke_width(1))).map_err(draw_error)?;
    for (i, c) in chains.iter().enumerate() {
        let p = (c.base[0], c.base[1]);
        chart
            .draw_series([EmptyElement::at(p)
                + Rectangle::new([(-6, -6), (6, 6)], BLACK.filled())
                + Text::new(format!("A{}", i + 1), (-26, -22), (FONT, 14).into_font())])
            .map_err(draw_error)?;
    }
    Ok(())
}

/// Legend entries for the line styles of [`draw_pose`]: solid proximal links, dashed distal ones.
///
/// # Errors
/// A plotters drawing error.
pub fn link_legend(chart: &mut RobotChart<'_, '_>) -> Result<()> {
    let grey = RGBColor(90, 90, 90);
    chart
        .draw_series(LineSeries::new(std::iter::empty::<(f64, f64)>(), grey))
        .map_err(draw_error)?
        .label("solid: proximal links A_i B_i")
        .legend(move |(x, y)| PathElement::new([(x, y), (x + 18, y)], grey.stroke_width(3)));
    chart
        .draw_series(LineSeries::new(std::iter::empty::<(f64, f64)>(), grey))
        .map_err(draw_error)?
        .label("dashed: distal links B_i P_i")
        .legend(move |(x, y)| {
            DashedPathElement::new([(x, y), (x + 18, y)], 5, 3, grey.stroke_width(2))
        });
    Ok(())
}

/// One pose of the robot in `color`: proximal links solid from `A_i` to the elbows `b` (mm),
/// distal links dashed from the elbows to their ends `p` (mm: the end point `C` for a point
/// robot, the attachment points for a pose robot), the elbows as dots.
///
/// # Errors
/// A plotters drawing error.
pub fn draw_pose(
    chart: &mut RobotChart<'_, '_>,
    chains: &[ChainGeometry],
    p: &[Vector2<f64>],
    b: &[Vector2<f64>],
    color: RGBColor,
) -> Result<()> {
    for ((chain, b), p) in chains.iter().zip(b).zip(p) {
        let a = (chain.base[0], chain.base[1]);
        let (b, c) = ((b.x, b.y), (p.x, p.y));
        chart.draw_series(LineSeries::new([a, b], color.stroke_width(3))).map_err(draw_error)?;
        chart
            .draw_series(DashedLineSeries::new([b, c], 5, 3, color.stroke_width(2)))
            .map_err(draw_error)?;
        chart
            .draw_series([
                Circle::new(b, 4, color.filled()),
                Circle::new(b, 4, BLACK.stroke_width(1)),
            ])
            .map_err(draw_error)?;
    }
    Ok(())
}

/// The bounding box `((x_min, x_max), (y_min, y_max))` of finite points (a unit box if none).
pub fn bounds(points: impl Iterator<Item = (f64, f64)>) -> ((f64, f64), (f64, f64)) {
    let mut b = ((f64::INFINITY, f64::NEG_INFINITY), (f64::INFINITY, f64::NEG_INFINITY));
    for (x, y) in points.filter(|(x, y)| x.is_finite() && y.is_finite()) {
        b = ((b.0 .0.min(x), b.0 .1.max(x)), (b.1 .0.min(y), b.1 .1.max(y)));
    }
    (widen(b.0), widen(b.1))
}

/// A range that is finite and non-empty (its inputs are never NaN): `[0, 1]` for none, `v ± 1` (or `± |v|/100`) for one value.
fn widen((lo, hi): (f64, f64)) -> (f64, f64) {
    if lo > hi {
        (0.0, 1.0)
    } else if hi - lo <= 1e-12 * hi.abs().max(1.0) {
        let d = (hi.abs() / 100.0).max(1e-9);
        (lo - d, hi + d)
    } else {
        (lo, hi)
    }
}

/// `range` grown by `fraction` of its width on each side.
pub fn pad((lo, hi): (f64, f64), fraction: f64) -> (f64, f64) {
    let d = (hi - lo) * fraction;
    (lo - d, hi + d)
}

/// plotters' drawing errors are generic over the backend; this keeps the message only.
pub fn draw_error<E: std::fmt::Display>(e: E) -> anyhow::Error {
    anyhow!("drawing a figure failed: {e}")
}
