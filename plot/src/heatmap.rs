//! SVG heatmaps of a scalar over a regular grid, with a colour bar (viridis). Unreachable cells
//! stay blank, singular ones are grey, and cells of a named category (a region where the scalar
//! is not defined, e.g. where a load cannot be held) get that category's colour and a legend
//! entry. Every cell is the same whole number of pixels, and equal-coloured neighbours in a row
//! are one stroke of a path per colour, so the SVG stays small.

use anyhow::Result;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::draw_error;

const FONT: &str = "sans-serif";
/// Colour levels of the map (and of the bar).
const LEVELS: usize = 64;
/// Log-scaled maps clip their colour range at this quantile: near the workspace boundary and
/// at singularities cond(J) and torques grow without bound and would wash out the rest.
const CLIP_QUANTILE: f64 = 0.95;

/// A grid cell's content.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum Value {
    /// Outside the workspace: not drawn.
    Blank,
    /// Reachable but singular: drawn grey.
    Singular,
    /// A value to colour.
    Number(f64),
    /// A cell of [`Heatmap::categories`]`[k]`, drawn in its colour.
    Category(usize),
}

/// How values map to colours.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Scale {
    /// Linear from the smallest to the largest value.
    Linear,
    /// Logarithmic from the smallest value to the 95 % quantile (larger values get the top
    /// colour).
    Log10,
}

/// A heatmap to render.
pub struct Heatmap<'a> {
    /// The figure title.
    pub title: String,
    /// The colour bar's description.
    pub bar_desc: String,
    /// The colour scale.
    pub scale: Scale,
    /// Columns.
    pub nx: usize,
    /// Rows.
    pub ny: usize,
    /// The x extent (cell edges), mm.
    pub x_range: (f64, f64),
    /// The y extent (cell edges), mm.
    pub y_range: (f64, f64),
    /// Row-major values, `values[iy * nx + ix]`.
    pub values: Vec<Value>,
    /// Points drawn as black squares on top (the base joints).
    pub bases: &'a [[f64; 2]],
    /// The labels and colours of [`Value::Category`] cells, those that occur listed under the
    /// map (none: no extra legend row, the layout of a plain heatmap).
    pub categories: Vec<(String, RGBColor)>,
}

/// Viridis sampled at nine points (matplotlib's colour map).
const VIRIDIS: [(u8, u8, u8); 9] = [
    (68, 1, 84),
    (71, 45, 123),
    (59, 82, 139),
    (44, 114, 142),
    (33, 145, 140),
    (40, 174, 128),
    (94, 201, 98),
    (173, 220, 48),
    (253, 231, 37),
];

/// The viridis colour at `t` in `[0, 1]` (clamped).
fn viridis(t: f64) -> RGBColor {
    let t = t.clamp(0.0, 1.0) * (VIRIDIS.len() - 1) as f64;
    let i = (t.floor() as usize).min(VIRIDIS.len() - 2);
    let f = t - i as f64;
    let (a, b) = (VIRIDIS[i], VIRIDIS[i + 1]);
    let mix = |p: u8, q: u8| (p as f64 + f * (q as f64 - p as f64)).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

fn level_color(level: usize) -> RGBColor {
    viridis(level as f64 / (LEVELS - 1) as f64)
}

/// The colour range `(lo, hi)` in scaled units, and whether values above `hi` were clipped.
fn colour_range(scaled: &[f64], scale: Scale) -> (f64, f64, bool) {
    let mut sorted: Vec<f64> = scaled.iter().copied().filter(|v| v.is_finite()).collect();
    if sorted.is_empty() {
        return (0.0, 1.0, false);
    }
    sorted.sort_by(f64::total_cmp);
    let lo = sorted[0];
    let max = sorted[sorted.len() - 1];
    let hi = match scale {
        Scale::Linear => max,
        Scale::Log10 => sorted[((sorted.len() - 1) as f64 * CLIP_QUANTILE).round() as usize],
    };
    if hi - lo <= 1e-12 * lo.abs().max(1.0) {
        (lo - 0.5, lo + 0.5, false)
    } else {
        (lo, hi, hi < max)
    }
}

/// A compact label for a tick value: three significant digits, trailing zeros dropped.
fn label(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && !(1e-2..1e5).contains(&a) {
        return format!("{v:.1e}");
    }
    let decimals = if a == 0.0 { 0 } else { (2 - a.log10().floor() as i32).max(0) as usize };
    let s = format!("{v:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// Round tick values (data units) inside `[lo, hi]` (scaled units): 1-2-5 steps, per decade on
/// a log scale.
fn ticks(lo: f64, hi: f64, scale: Scale) -> Vec<f64> {
    match scale {
        Scale::Linear => {
            let raw = (hi - lo) / 6.0;
            let mag = 10f64.powf(raw.log10().floor());
            let step =
                [1.0, 2.0, 5.0, 10.0].iter().map(|m| m * mag).find(|s| *s >= raw).unwrap_or(raw);
            let first = (lo / step).ceil() as i64;
            let last = (hi / step).floor() as i64;
            (first..=last).map(|k| k as f64 * step).collect()
        }
        Scale::Log10 => {
            let decades = (lo.floor() as i32)..=(hi.ceil() as i32);
            let pick = |mantissas: &[f64]| -> Vec<f64> {
                decades
                    .clone()
                    .flat_map(|e| mantissas.iter().map(move |m| m * 10f64.powi(e)))
                    .filter(|v| (lo..=hi).contains(&v.log10()))
                    .collect()
            };
            let mut t = pick(&[1.0]);
            if t.len() < 4 {
                t = pick(&[1.0, 2.0, 5.0]);
            }
            if t.len() < 4 {
                t = pick(&[1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]);
            }
            t
        }
    }
}

/// The side of a grid cell in pixels for `nx × ny` cells: an integer, so every cell is drawn the
/// same size (a fractional size rounds to cells of alternating width, seen as bands), and the map
/// about 600 px on its longer side.
fn cell_pixels(nx: usize, ny: usize) -> u32 {
    (600 / nx.max(ny).max(1) as u32).max(1)
}

/// The cells as SVG, one `<path>` per colour: each run of equal cells in a row is one stroke of
/// width `cell` along the row's middle (butt caps, so its ends are the cells' edges), at integer
/// pixels from `(x0, y0)`, the top-left corner of the map. Grouping by colour and writing each run
/// in a dozen bytes keeps a 200 × 200 map in a few hundred kB where one `<rect>` per run took a
/// megabyte.
fn cells_svg(
    colours: &[Option<RGBColor>],
    nx: usize,
    ny: usize,
    (x0, y0): (i32, i32),
    cell: u32,
) -> String {
    use std::collections::BTreeMap;
    use std::fmt::Write as _;
    let mut paths: BTreeMap<(u8, u8, u8), String> = BTreeMap::new();
    let cell = cell as i32;
    for iy in 0..ny {
        let row = &colours[iy * nx..(iy + 1) * nx];
        // Row 0 is the bottom of the map.
        let y = y0 + (ny - 1 - iy) as i32 * cell;
        let mut ix = 0;
        while ix < nx {
            let c = row[ix];
            let mut end = ix + 1;
            while end < nx && row[end] == c {
                end += 1;
            }
            if let Some(RGBColor(r, g, b)) = c {
                let d = paths.entry((r, g, b)).or_default();
                let x = x0 + ix as i32 * cell;
                let _ = write!(
                    d,
                    "M{x} {}h{}",
                    f64::from(y) + 0.5 * f64::from(cell),
                    (end - ix) as i32 * cell
                );
            }
            ix = end;
        }
    }
    let mut svg = String::new();
    for ((r, g, b), d) in paths {
        let _ = writeln!(
            svg,
            "<path fill=\"none\" stroke=\"#{r:02X}{g:02X}{b:02X}\" stroke-width=\"{cell}\" \
             shape-rendering=\"crispEdges\" d=\"{d}\"/>"
        );
    }
    svg
}

/// Renders `h` into an SVG document.
///
/// # Errors
/// A plotters drawing error.
pub fn render(h: &Heatmap<'_>) -> Result<String> {
    let forward = |v: f64| match h.scale {
        Scale::Linear => v,
        Scale::Log10 => v.log10(),
    };
    let inverse = |v: f64| match h.scale {
        Scale::Linear => v,
        Scale::Log10 => 10f64.powf(v),
    };
    let scaled: Vec<f64> = h
        .values
        .iter()
        .filter_map(|v| match v {
            Value::Number(x) => Some(forward(*x)),
            _ => None,
        })
        .collect();
    let (lo, hi, clipped) = colour_range(&scaled, h.scale);
    let level = |v: f64| {
        (((forward(v) - lo) / (hi - lo)) * (LEVELS - 1) as f64)
            .round()
            .clamp(0.0, (LEVELS - 1) as f64) as usize
    };

    let (left, bottom, top, bar_w) = (60u32, 45u32, 40u32, 140u32);
    // Only the categories some cell has get a legend entry.
    let present: Vec<&(String, RGBColor)> = h
        .categories
        .iter()
        .enumerate()
        .filter(|(k, _)| h.values.contains(&Value::Category(*k)))
        .map(|(_, c)| c)
        .collect();
    let legend_h = if present.is_empty() { 0 } else { 22u32 };
    let cell = cell_pixels(h.nx, h.ny);
    let (plot_w, plot_h) = (cell * h.nx as u32, cell * h.ny as u32);
    // Room on the right for the colour bar, and at least the title's width.
    let size = (left + plot_w.max(420) + 20 + bar_w, top + plot_h + bottom + legend_h);
    let mut svg = String::new();
    let origin;
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(draw_error)?;
        let (upper, legend) = root.split_vertically(top + plot_h + bottom);
        let (main, bar) = upper.split_horizontally(left + plot_w.max(420) + 20);
        let title_style =
            TextStyle::from((FONT, 16).into_font()).pos(Pos::new(HPos::Center, VPos::Top));
        main.draw(&Text::new(
            h.title.clone(),
            (((left + plot_w.max(420) + 20) / 2) as i32, 10),
            title_style,
        ))
        .map_err(draw_error)?;
        // The plotting area is exactly `plot_w × plot_h` pixels: the label areas and margins
        // take the rest of `main`.
        let mut chart = ChartBuilder::on(&main)
            .margin_top(top)
            .margin_right(20 + plot_w.max(420) - plot_w)
            .x_label_area_size(bottom)
            .y_label_area_size(left)
            .build_cartesian_2d(h.x_range.0..h.x_range.1, h.y_range.0..h.y_range.1)
            .map_err(draw_error)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("x (mm)")
            .y_desc("y (mm)")
            .x_label_formatter(&|v| crate::number(*v))
            .y_label_formatter(&|v| crate::number(*v))
            .label_style((FONT, 12))
            .axis_desc_style((FONT, 13))
            .draw()
            .map_err(draw_error)?;
        let (xs, ys) = chart.plotting_area().get_pixel_range();
        origin = (xs.start, ys.start);
        // The base joints on top of the map, drawn unclipped so a joint on the map's edge shows
        // whole.
        for b in h.bases {
            let (x, y) = chart.backend_coord(&(b[0], b[1]));
            root.draw(&Rectangle::new([(x - 5, y - 5), (x + 5, y + 5)], BLACK.filled()))
                .map_err(draw_error)?;
        }

        let desc = if clipped {
            format!("{} (clipped at the {:.0}th percentile)", h.bar_desc, CLIP_QUANTILE * 100.0)
        } else {
            h.bar_desc.clone()
        };
        let mut bar_chart = ChartBuilder::on(&bar)
            .margin_top(top)
            .margin_bottom(bottom)
            .margin_left(10)
            .margin_right(bar_w - 50)
            .build_cartesian_2d(0.0..1.0, lo..hi)
            .map_err(draw_error)?;
        let step = (hi - lo) / LEVELS as f64;
        bar_chart
            .draw_series((0..LEVELS).map(|k| {
                let y0 = lo + k as f64 * step;
                Rectangle::new([(0.0, y0), (1.0, y0 + step)], level_color(k).filled())
            }))
            .map_err(draw_error)?;
        // Ticks drawn by hand at round values of the data (not of its logarithm), and the two
        // end values of the colour range, so the bar says where its colours stop.
        let (x1, y_top) = bar_chart.backend_coord(&(1.0, hi));
        let (_, y_bottom) = bar_chart.backend_coord(&(1.0, lo));
        let (x0, _) = bar_chart.backend_coord(&(0.0, hi));
        root.draw(&Rectangle::new([(x0, y_top), (x1, y_bottom)], BLACK.stroke_width(1)))
            .map_err(draw_error)?;
        let mut marks: Vec<(i32, String, bool)> = Vec::new();
        for (v, bold) in [(lo, true), (hi, true)] {
            let (_, y) = bar_chart.backend_coord(&(1.0, v));
            marks.push((y, label(inverse(v)), bold));
        }
        for v in ticks(lo, hi, h.scale) {
            let (_, y) = bar_chart.backend_coord(&(1.0, forward(v)));
            if marks.iter().all(|(m, _, _)| (m - y).abs() >= 14) {
                marks.push((y, label(v), false));
            }
        }
        for (y, text, end) in marks {
            let font = if end {
                (FONT, 12).into_font().style(FontStyle::Bold)
            } else {
                (FONT, 12).into_font()
            };
            root.draw(&PathElement::new([(x1, y), (x1 + 5, y)], BLACK.stroke_width(1)))
                .map_err(draw_error)?;
            root.draw(&Text::new(text, (x1 + 8, y - 6), font)).map_err(draw_error)?;
        }
        let style = (FONT, 13).into_font().transform(FontTransform::Rotate90);
        root.draw(&Text::new(desc, (x1 + 70, y_top), style)).map_err(draw_error)?;
        root.draw(&Text::new(
            "blank: unreachable, grey: singular",
            (left as i32, (top + plot_h + bottom) as i32 - 12),
            (FONT, 12).into_font(),
        ))
        .map_err(draw_error)?;
        let mut x = left as i32;
        for (name, colour) in present {
            legend
                .draw(&Rectangle::new([(x, 2), (x + 12, 14)], colour.filled()))
                .map_err(draw_error)?;
            legend
                .draw(&Rectangle::new([(x, 2), (x + 12, 14)], BLACK.stroke_width(1)))
                .map_err(draw_error)?;
            legend
                .draw(&Text::new(name.clone(), (x + 18, 2), (FONT, 12).into_font()))
                .map_err(draw_error)?;
            x += 40 + 6 * name.chars().count() as i32;
        }
        root.present().map_err(draw_error)?;
    }
    let colours: Vec<Option<RGBColor>> = h
        .values
        .iter()
        .map(|v| match *v {
            Value::Blank => None,
            Value::Singular => Some(RGBColor(128, 128, 128)),
            Value::Number(x) => Some(level_color(level(x))),
            Value::Category(k) => h.categories.get(k).map(|c| c.1),
        })
        .collect();
    // Under everything else: right after the background, the document's first element.
    let cells = cells_svg(&colours, h.nx, h.ny, origin, cell);
    let at = svg.find("/>\n").map_or(svg.len(), |i| i + 3);
    svg.insert_str(at, &cells);
    Ok(svg)
}
