//! The grid `kinegen map` evaluates: the bounding box of the chains' common reach, and every
//! cell centre evaluated in parallel.

use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use anyhow::{bail, Result};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use kinegen::batch::kernel::{Jacobian, MomentArms};
use kinegen::batch::Batch;
use kinegen::nalgebra::{Const, SMatrix, SVector, Vector2};
use kinegen::task::TaskDim;
use kinegen::ParallelRobot;
use rayon::prelude::*;

use super::{disks, evaluate_with, pose, Layers, Point};

/// The evaluated grid: `points[iy * nx + ix]` at the cell centre `(x(ix), y(iy))`.
pub struct Grid {
    /// Columns.
    pub nx: usize,
    /// Rows.
    pub ny: usize,
    /// The x extent of the grid (cell edges), mm.
    pub x_range: (f64, f64),
    /// The y extent of the grid (cell edges), mm.
    pub y_range: (f64, f64),
    /// Row-major points.
    pub points: Vec<Point>,
}

impl Grid {
    /// The centre of cell `(ix, iy)`, mm.
    pub fn centre(&self, ix: usize, iy: usize) -> Vector2<f64> {
        let (x0, x1) = self.x_range;
        let (y0, y1) = self.y_range;
        Vector2::new(
            x0 + (ix as f64 + 0.5) * (x1 - x0) / self.nx as f64,
            y0 + (iy as f64 + 0.5) * (y1 - y0) / self.ny as f64,
        )
    }
}

/// The bounding box `((x_min, x_max), (y_min, y_max))` of the intersection of the disks
/// (centre, radius), or `None` if they do not all overlap. For a chain of a point robot the disk
/// is `|C − A_i| ≤ a_i + b_i`; on a platform at orientation γ it is centred at `A_i − R(γ)c_i`.
///
/// The box of a convex intersection of disks is attained at a disk's extreme point (±x, ±y)
/// that lies in every other disk, or at an intersection point of two circles.
pub fn reach_box(disks: &[(Vector2<f64>, f64)]) -> Option<((f64, f64), (f64, f64))> {
    let disks = disks.to_vec();
    let mut candidates = Vec::new();
    for &(c, r) in &disks {
        for d in [Vector2::x(), -Vector2::x(), Vector2::y(), -Vector2::y()] {
            candidates.push(c + r * d);
        }
    }
    for (i, &(c0, r0)) in disks.iter().enumerate() {
        for &(c1, r1) in &disks[i + 1..] {
            let d = c1 - c0;
            let dist = d.norm();
            if dist == 0.0 || dist > r0 + r1 || dist < (r0 - r1).abs() {
                continue;
            }
            let along = (r0 * r0 - r1 * r1 + dist * dist) / (2.0 * dist);
            let h = (r0 * r0 - along * along).max(0.0).sqrt();
            let mid = c0 + d * (along / dist);
            let perp = Vector2::new(-d.y, d.x) * (h / dist);
            candidates.extend([mid + perp, mid - perp]);
        }
    }
    let inside = |p: &Vector2<f64>| disks.iter().all(|&(c, r)| (p - c).norm() <= r * (1.0 + 1e-12));
    let mut b: Option<((f64, f64), (f64, f64))> = None;
    for p in candidates.iter().filter(|p| inside(p)) {
        b = Some(match b {
            None => ((p.x, p.x), (p.y, p.y)),
            Some(((x0, x1), (y0, y1))) => ((x0.min(p.x), x1.max(p.x)), (y0.min(p.y), y1.max(p.y))),
        });
    }
    b.filter(|((x0, x1), (y0, y1))| x1 > x0 && y1 > y0)
}

/// Evaluates the whole grid in parallel, with a progress bar on a terminal once the run has
/// taken longer than a moment. `layers.directions` must not be empty.
///
/// # Errors
/// When the chains' reach disks have no common point.
pub fn evaluate_grid<R, const N: usize, const M: usize>(
    robot: &R,
    gamma: f64,
    resolution: usize,
    layers: &Layers<M>,
) -> Result<Grid>
where
    R: ParallelRobot<N, M> + Sync,
    Const<M>: TaskDim,
{
    let (disks, _) = disks(robot, gamma);
    let Some((x_range, y_range)) = reach_box(&disks) else {
        bail!("the chains' reach disks do not overlap: the robot has no workspace");
    };
    let (w, h) = (x_range.1 - x_range.0, y_range.1 - y_range.0);
    let (nx, ny) = if w >= h {
        (resolution, ((resolution as f64 * h / w).round() as usize).max(2))
    } else {
        (((resolution as f64 * w / h).round() as usize).max(2), resolution)
    };
    let mut grid = Grid { nx, ny, x_range, y_range, points: Vec::new() };

    let bar = ProgressBar::with_draw_target(Some(ny as u64), ProgressDrawTarget::hidden());
    bar.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {pos}/{len} rows ({eta} left)")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    let shown = AtomicBool::new(false);
    let start = Instant::now();
    let on_terminal = std::io::stdout().is_terminal();
    let rows: Vec<Vec<Point>> = (0..ny)
        .into_par_iter()
        .map(|iy| {
            // J and the moment arms of the whole row on SIMD lanes, the rest per point.
            let poses: Vec<SVector<f64, M>> =
                (0..nx).map(|ix| pose(grid.centre(ix, iy), gamma)).collect();
            let mut j = vec![SMatrix::<f64, N, M>::zeros(); nx];
            let mut arms = vec![SVector::<f64, N>::zeros(); nx];
            let batch = Batch::new();
            // The only error is a length mismatch, which these slices cannot have.
            let filled = batch
                .run(robot, Jacobian, &poses, &mut j)
                .and(batch.run(robot, MomentArms, &poses, &mut arms));
            filled.expect("one output per pose");
            let row = (0..nx)
                .map(|ix| evaluate_with(robot, &poses[ix], &j[ix], &arms[ix], layers))
                .collect();
            bar.inc(1);
            if on_terminal
                && start.elapsed() > Duration::from_millis(300)
                && !shown.swap(true, Ordering::Relaxed)
            {
                bar.set_draw_target(ProgressDrawTarget::stdout());
            }
            row
        })
        .collect();
    bar.finish_and_clear();
    grid.points = rows.into_iter().flatten().collect();
    Ok(grid)
}
