//! The paper's two paths, sampled (docs/model.md §6): the circle and the repeated line, at R0's
//! centroid or moved and scaled for another robot, with the loads and the figures' abscissae.

use kinegen::nalgebra::Vector2;
use kinegen_plot::{self as plot, XAxis};

use crate::centroid;

/// The paper's Table I (N·mm, its own robot): min-norm, weighted, proposed (docs/model.md §6).
const PAPER_CIRCLE: [f64; 3] = [316.36, 291.93, 271.94];
/// The paper's Table I, repeated linear path.
const PAPER_LINE: [f64; 3] = [440.79, 357.59, 346.97];

/// One pose of a path and the load the actuators balance there.
#[derive(Copy, Clone, Debug)]
pub struct Sample {
    /// End-effector position (mm).
    pub x: Vector2<f64>,
    /// External load (N).
    pub f: Vector2<f64>,
    /// The position along the path the figures use as abscissa: the angle on the circle (deg),
    /// or on the line `p + t` in pass `p` (0-based) at the fraction `t` of the pass travelled.
    pub along: f64,
}

/// One of the paper's paths, sampled.
pub struct PathDef {
    /// Short name used in the table, the CSV and the file names.
    pub key: &'static str,
    /// A one-line description.
    pub title: String,
    /// The x axis description of the figures.
    pub along_desc: &'static str,
    /// Where passes change (figure markers).
    pub markers: Vec<f64>,
    /// The x axis of the figures.
    pub axis: XAxis,
    /// The samples in path order.
    pub samples: Vec<Sample>,
    /// The paper's Table I row for this path.
    pub paper: [f64; 3],
    /// The figure number of the paper this path reproduces.
    pub figure: u32,
}

/// The circular path: diameter 100 mm about `c`, `n` samples, `F = [1, 1]` N.
pub fn circle(n: usize) -> PathDef {
    circle_at(n, centroid(), 1.0)
}

/// The circle of [`circle`] scaled by `scale` about `centre` (mm): diameter `100·scale` mm.
pub fn circle_at(n: usize, centre: Vector2<f64>, scale: f64) -> PathDef {
    let radius = 50.0 * scale;
    let samples = (0..n)
        .map(|k| {
            let t = std::f64::consts::TAU * k as f64 / n as f64;
            Sample {
                x: centre + radius * Vector2::new(t.cos(), t.sin()),
                f: Vector2::new(1.0, 1.0),
                along: t.to_degrees(),
            }
        })
        .collect();
    PathDef {
        key: "circle",
        title: format!(
            "circle: diameter {} mm about c, {n} samples, F = [1, 1] N",
            plot::number(2.0 * radius)
        ),
        along_desc: "angle on the circle from +x (deg)",
        markers: Vec::new(),
        axis: XAxis::Turn,
        samples,
        paper: PAPER_CIRCLE,
        figure: 5,
    }
}

/// The repeated linear path: `x` from 150 to 250 mm at `y = c.y`, forward, back, forward, back,
/// `per_pass` samples each (end points included), `F = [1, 0], [0, −1], [−1, 0], [0, −1]` N.
pub fn repeated_line(per_pass: usize) -> PathDef {
    repeated_line_at(per_pass, centroid(), 1.0)
}

/// The line of [`repeated_line`] scaled by `scale` about `centre` (mm): `x` from
/// `centre.x − 50·scale` to `centre.x + 50·scale` at `y = centre.y`.
pub fn repeated_line_at(per_pass: usize, centre: Vector2<f64>, scale: f64) -> PathDef {
    let (x0, length) = (centre.x - 50.0 * scale, 100.0 * scale);
    let loads = [[1.0, 0.0], [0.0, -1.0], [-1.0, 0.0], [0.0, -1.0]];
    let mut samples = Vec::with_capacity(4 * per_pass);
    for (pass, f) in loads.iter().enumerate() {
        for k in 0..per_pass {
            let t = k as f64 / (per_pass - 1) as f64;
            let s = if pass % 2 == 0 { t } else { 1.0 - t };
            samples.push(Sample {
                x: Vector2::new(x0 + length * s, centre.y),
                f: Vector2::new(f[0], f[1]),
                along: pass as f64 + t,
            });
        }
    }
    PathDef {
        key: "line",
        title: format!(
            "repeated line: x {} → {} mm at y = c.y, 4 passes × {per_pass} samples, \
             F = [1, 0], [0, −1], [−1, 0], [0, −1] N",
            plot::number(x0),
            plot::number(x0 + length)
        ),
        along_desc: "x (mm), pass by pass",
        markers: vec![1.0, 2.0, 3.0],
        axis: XAxis::Passes {
            from: x0,
            to: x0 + length,
            // With the minus sign the titles use.
            labels: loads
                .iter()
                .map(|f| format!("F = [{}, {}] N", f[0], f[1]).replace('-', "−"))
                .collect(),
        },
        samples,
        paper: PAPER_LINE,
        figure: 6,
    }
}
