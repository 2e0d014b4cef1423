//! The geometric method's construction drawn at one pose of each path (an analog of the paper's
//! Fig. 3), and the interior angles `ψ_i` along both paths with the two chains the method
//! selects, which is where the jumps of its torques in Fig. 5(c) come from (docs/model.md §5).

use anyhow::Result;
use kinegen::distribution::kernel::geometric_selection;
use kinegen::nalgebra::Vector2;
use kinegen::ParallelRobot;
use plotters::prelude::*;

use super::readings::inputs;
use super::PathDef;
use crate::output::File;
use crate::plot::{self, draw_error, Panel, Series, PALETTE};
use crate::robots::Reference;

/// `v` rotated by `angle` (rad) counter-clockwise.
fn rot(v: Vector2<f64>, angle: f64) -> Vector2<f64> {
    let (s, c) = angle.sin_cos();
    Vector2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

/// The sample of `path` the construction figure is drawn at: a quarter of the way along the
/// circle (90°), a fifth along the line's first pass (x = 170 mm for 100 samples per pass).
fn pose_index(path: &PathDef) -> usize {
    match path.key {
        "circle" => path.samples.len() / 4,
        _ => path.samples.len() / 20,
    }
}

/// The construction figures (one per path) and the ψ figure.
///
/// # Errors
/// A pose the method's inputs cannot be evaluated at, or a drawing error.
pub(super) fn figures(paths: &[PathDef]) -> Result<Vec<File>> {
    let mut files = Vec::new();
    for path in paths {
        let svg = construction(path, pose_index(path))?;
        files.push(File::text(format!("fig3_{}_construction.svg", path.key), svg));
    }
    files.push(File::text("psi_along_paths.svg", psi_figure(paths)?));
    Ok(files)
}

/// The paper's Fig. 3 analog at sample `s` of `path`: base, chains, every moment arm `r_i`
/// (the perpendicular from `A_i` to the distal line, mm), and for the two selected chains the
/// real distal line (solid) and the virtual one rotated about `B_i` to `ψ_v` (dashed), with the
/// virtual moment arm.
fn construction(path: &PathDef, s: usize) -> Result<String> {
    let sample = &path.samples[s];
    let x = sample.x;
    let p = inputs(&x)?;
    let chains = Reference.chains();
    let b = Reference.passive_joints(&x);
    let psi = p.phi.map(|f| std::f64::consts::PI - f.abs());
    let (high, low) = geometric_selection(&p.phi);
    let psi_v = 0.5 * (psi[high] + psi[low]);
    let base = |i: usize| Vector2::from(chains[i].base);
    // Foot of the perpendicular from A_i to the line through B_i along the unit `dir`.
    let foot = |i: usize, dir: Vector2<f64>| b[i] + (base(i) - b[i]).dot(&dir) * dir;
    let real_dir = |i: usize| (x - b[i]).normalize();
    let virtual_dir = |i: usize| {
        let phi_v = (std::f64::consts::PI - psi_v).copysign(p.phi[i]);
        rot(p.u[i], phi_v)
    };
    // A distal line (real or virtual) of chain `i` is drawn from a quarter of a distal length
    // behind B_i to a quarter beyond the end point's distance.
    let line = |i: usize, d: Vector2<f64>| {
        let (p0, p1) = (b[i] - 0.25 * chains[i].distal * d, b[i] + 1.25 * chains[i].distal * d);
        [(p0.x, p0.y), (p1.x, p1.y)]
    };
    let mut extent: Vec<(f64, f64)> = (0..3).map(|i| (base(i).x, base(i).y)).collect();
    for (i, elbow) in b.iter().enumerate() {
        let f = foot(i, real_dir(i));
        extent.extend([(f.x, f.y), (elbow.x, elbow.y)]);
    }
    for i in [high, low] {
        let f = foot(i, virtual_dir(i));
        extent.push((f.x, f.y));
        extent.extend(line(i, real_dir(i)));
        extent.extend(line(i, virtual_dir(i)));
    }
    // Room below the robot for the legend (lower left), so it covers no chain: as tall as
    // about a third of the drawing.
    let (lowest, highest) = extent
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| (lo.min(p.1), hi.max(p.1)));
    let left = extent.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
    extent.push((left, lowest - 0.35 * (highest - lowest)));
    let title = format!(
        "Fig. 3 analog: {} path at {}, ψ_v = {:.1}°",
        path.key,
        match path.key {
            "circle" => format!("{:.0}°", sample.along),
            _ => format!("x = {:.0} mm", x.x),
        },
        psi_v.to_degrees()
    );
    plot::robot_chart(&title, extent.into_iter(), |chart| {
        plot::draw_base(chart, &chains)?;
        plot::link_legend(chart)?;
        plot::draw_pose(chart, &chains, &[x; 3], &b, PALETTE[0])?;
        chart
            .draw_series([Circle::new((x.x, x.y), 5, PALETTE[0].filled())])
            .map_err(draw_error)?
            .label(format!(
                "chains; ψ = ({:.1}°, {:.1}°, {:.1}°)",
                psi[0].to_degrees(),
                psi[1].to_degrees(),
                psi[2].to_degrees()
            ))
            .legend(|(x, y)| PathElement::new([(x, y), (x + 18, y)], PALETTE[0].stroke_width(3)));
        let grey = RGBColor(120, 120, 120);
        for i in 0..3 {
            let (a, f) = (base(i), foot(i, real_dir(i)));
            let r = p.a[i] * p.phi[i].sin();
            let mut arm = chart
                .draw_series(LineSeries::new([(a.x, a.y), (f.x, f.y)], grey.stroke_width(1)))
                .map_err(draw_error)?;
            if i == 0 {
                arm = arm.label("moment arms r_i (A_i to the distal line)");
                arm.legend(move |(x, y)| PathElement::new([(x, y), (x + 18, y)], grey));
            }
            let mid = 0.5 * (a + f);
            chart
                .draw_series([Text::new(
                    format!("r{} = {:.1} mm", i + 1, r.abs()),
                    (mid.x, mid.y),
                    ("sans-serif", 12).into_font().color(&grey),
                )])
                .map_err(draw_error)?;
        }
        for (k, (i, which)) in [(high, "largest ψ"), (low, "smallest ψ")].into_iter().enumerate()
        {
            let color = PALETTE[3 + k];
            let (real, virt) = (real_dir(i), virtual_dir(i));
            chart
                .draw_series(LineSeries::new(line(i, real), color.stroke_width(2)))
                .map_err(draw_error)?
                .label(format!(
                    "chain {} ({which}, ψ = {:.1}°): distal line",
                    i + 1,
                    psi[i].to_degrees()
                ))
                .legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 18, y)], color.stroke_width(2))
                });
            chart
                .draw_series(DashedLineSeries::new(line(i, virt), 6, 4, color.stroke_width(2)))
                .map_err(draw_error)?
                .label(format!("chain {}: virtual distal line at ψ_v", i + 1))
                .legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 6, y)], color.stroke_width(2))
                });
            let (a, f) = (base(i), foot(i, virt));
            chart
                .draw_series(DashedLineSeries::new(
                    [(a.x, a.y), (f.x, f.y)],
                    3,
                    3,
                    color.stroke_width(1),
                ))
                .map_err(draw_error)?;
        }
        Ok(())
    })
}

/// `ψ_i` (deg) along both paths and the chains the method selects (the chain numbers of the
/// largest and the smallest `ψ_i`): a change of selection is a jump of the virtual geometry.
fn psi_figure(paths: &[PathDef]) -> Result<String> {
    let mut panels = Vec::new();
    for path in paths {
        let mut psi_series: Vec<Series> = (0..3)
            .map(|i| Series {
                label: format!("ψ{}", i + 1),
                color: PALETTE[i],
                dashed: false,
                points: Vec::new(),
            })
            .collect();
        let mut picked = [("largest ψ: chain h", 3), ("smallest ψ: chain l", 4)].map(|(l, c)| {
            Series { label: l.to_string(), color: PALETTE[c], dashed: true, points: Vec::new() }
        });
        let mut psi_v = Series {
            label: "ψ_v".to_string(),
            color: PALETTE[5],
            dashed: true,
            points: Vec::new(),
        };
        for sample in &path.samples {
            let p = inputs(&sample.x)?;
            let psi = p.phi.map(|f| (std::f64::consts::PI - f.abs()).to_degrees());
            let (h, l) = geometric_selection(&p.phi);
            for (i, series) in psi_series.iter_mut().enumerate() {
                series.points.push((sample.along, psi[i]));
            }
            picked[0].points.push((sample.along, (h + 1) as f64));
            picked[1].points.push((sample.along, (l + 1) as f64));
            psi_v.points.push((sample.along, 0.5 * (psi[h] + psi[l])));
        }
        psi_series.push(psi_v);
        panels.push(Panel {
            title: format!("{} path: interior angles ψ_i = π − |φ_i|", path.key),
            x_desc: path.along_desc.to_string(),
            y_desc: "ψ (deg)".to_string(),
            series: psi_series,
            markers: path.markers.clone(),
            x_axis: path.axis.clone(),
            y_log: false,
        });
        panels.push(Panel {
            title: format!("{} path: the chains the geometric method selects", path.key),
            x_desc: path.along_desc.to_string(),
            y_desc: "chain".to_string(),
            series: picked.into(),
            markers: path.markers.clone(),
            x_axis: path.axis.clone(),
            y_log: false,
        });
    }
    plot::line_chart("ψ_i along the paths and the selected chains", &panels, 900, 260)
}
