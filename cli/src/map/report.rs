//! What `kinegen map` prints and writes besides its figures: the summary and the CSV.

use kinegen::distribution::Infeasibility;
use kinegen::nalgebra::Const;
use kinegen::task::TaskDim;
use kinegen::ParallelRobot;

use super::{evaluate, layers, pose, Args, Grid, Metrics, Point, PreloadCell};
use crate::robots::base_centroid;

/// `(exact − sampled) / exact` of the worst-case torque: `≥ 0`, since sampled directions can
/// only miss the worst one.
pub fn gap(m: &Metrics) -> f64 {
    (m.worst_exact - m.worst) / m.worst_exact
}

/// `part` of `whole` in percent (0 for none).
fn share(part: usize, whole: usize) -> f64 {
    if whole == 0 {
        0.0
    } else {
        100.0 * part as f64 / whole as f64
    }
}

/// The counts and ranges of the map, and its values at the base centroid (the mean of
/// `A_i − c_i`: `C = 0` for R1 and R2, whose bases sit about the origin).
pub(super) fn summary<R, const N: usize, const M: usize>(
    robot: &R,
    grid: &Grid,
    args: &Args,
    tau_max: f64,
    name: &str,
) -> String
where
    R: ParallelRobot<N, M>,
    Const<M>: TaskDim,
{
    let total = grid.points.len();
    let unreachable = grid.points.iter().filter(|p| **p == Point::Unreachable).count();
    let singular = grid.points.iter().filter(|p| **p == Point::Singular).count();
    let reachable = total - unreachable;
    let regular = reachable - singular;
    let mut s = format!(
        "{name} workspace map: {} × {} grid over x {:.2}..{:.2} mm, y {:.2}..{:.2} mm\n\
         {regular} regular, {singular} singular, {unreachable} unreachable of {total} points\n",
        grid.nx, grid.ny, grid.x_range.0, grid.x_range.1, grid.y_range.0, grid.y_range.1
    );
    let regular: Vec<(usize, &Metrics)> = grid
        .points
        .iter()
        .enumerate()
        .filter_map(|(i, p)| match p {
            Point::Regular(m) => Some((i, m)),
            _ => None,
        })
        .collect();
    let range = |f: &dyn Fn(&Metrics) -> f64| {
        regular
            .iter()
            .map(|(_, m)| f(m))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)))
    };
    let at = |i: usize| grid.centre(i % grid.nx, i / grid.nx);
    if !regular.is_empty() {
        let (c0, c1) = range(&|m| m.cond);
        let (r0, r1) = range(&|m| m.min_arm);
        let (w0, w1) = range(&|m| m.worst);
        s += &format!(
            "over the regular points: cond(J) {c0:.3} .. {c1:.3e}, min |r_i| {r0:.3} .. {r1:.2} mm, \
             worst-case min-max torque {w0:.2} .. {w1:.3e} N·mm (|F| = {} N)\n",
            args.force
        );
        let (p0, p1) = range(&|m| m.rho);
        let (e0, e1) = range(&|m| m.worst_exact);
        let (g0, _) = range(&gap);
        let (widest, worst_gap) = regular
            .iter()
            .map(|&(i, m)| (i, gap(m)))
            .fold((0, f64::NEG_INFINITY), |b, (i, g)| if g > b.1 { (i, g) } else { b });
        let p = at(widest);
        s += &format!(
            "with τmax = {} N·mm on every actuator: wrench inradius ρ {p0:.4} .. {p1:.4} N, \
             exact worst-case torque |F|·τmax/ρ {e0:.2} .. {e1:.3e} N·mm\n\
             sampled ({} directions) vs exact worst case: largest relative difference \
             (exact − sampled)/exact = {:.4} % at ({:.2}, {:.2}) mm, smallest {:.2e} %\n",
            tau_max,
            args.directions,
            100.0 * worst_gap,
            p.x,
            p.y,
            100.0 * g0,
        );
        let over = regular.iter().filter(|(_, m)| m.worst > m.worst_exact * (1.0 + 1e-9)).count();
        if over > 0 {
            s += &format!(
                "warning: the sampled worst case exceeds the exact one at {over} points\n"
            );
        }
    }
    if let Some(load) = args.load {
        let feasible = regular.iter().filter(|(_, m)| m.rated.is_some_and(|u| u <= 1.0)).count();
        s += &format!(
            "rated-feasible for {load} (rated min-max max_i |τ_i|/τmax ≤ 1): {feasible} of \
             {reachable} reachable points ({:.2} %)\n",
            share(feasible, reachable)
        );
    }
    if let (Some(load), Some(p)) = (args.load, args.preload) {
        let count = |f: &dyn Fn(&PreloadCell) -> bool| {
            regular.iter().filter(|(_, m)| m.preload.as_ref().is_some_and(f)).count()
        };
        let feasible = count(&|c| matches!(c, PreloadCell::Feasible(_)));
        let cause = |k: Infeasibility| count(&|c| *c == PreloadCell::Infeasible(k));
        s += &format!(
            "preload {p} N·mm with sign pattern {} for {load}: feasible at {feasible} of \
             {reachable} reachable points ({:.2} %); infeasible: {} the preload, {} the \
             ratings, {} not both together\n",
            args.preload_signs,
            share(feasible, reachable),
            cause(Infeasibility::Preload),
            cause(Infeasibility::Ratings),
            cause(Infeasibility::PreloadAndRatings),
        );
    }
    let (c, place) = (base_centroid(robot), "the base centroid");
    let gamma = args.gamma.to_radians();
    let x = pose::<M>(c, gamma);
    if let Point::Regular(m) = evaluate(robot, &x, &layers(robot, gamma, args, tau_max)) {
        s += &format!(
            "at {place} C = ({:.2}, {:.2}) mm: cond(J) {:.4}, min |r_i| {:.2} mm, \
             worst-case min-max torque {:.2} N·mm (exact {:.2}), ρ {:.4} N\n",
            c.x, c.y, m.cond, m.min_arm, m.worst, m.worst_exact, m.rho
        );
    }
    s
}

/// One row per grid point; the numeric columns are empty where the point is not regular, the
/// load and preload columns also when the layer was not asked for.
pub(super) fn csv(grid: &Grid) -> String {
    let mut out = String::from(
        "ix,iy,x_mm,y_mm,status,cond_j,min_abs_r_mm,worst_min_max_nmm,inradius_n,\
         worst_exact_nmm,rated_utilisation,preload_status,preload_utilisation\n",
    );
    for (i, p) in grid.points.iter().enumerate() {
        let (ix, iy) = (i % grid.nx, i / grid.nx);
        let x = grid.centre(ix, iy);
        let tail = match p {
            Point::Unreachable => "unreachable,,,,,,,,".to_string(),
            Point::Singular => "singular,,,,,,,,".to_string(),
            Point::Regular(m) => {
                let rated = m.rated.map(|u| u.to_string()).unwrap_or_default();
                let (status, u) = match m.preload {
                    None => (String::new(), String::new()),
                    Some(PreloadCell::Feasible(u)) => ("feasible".to_string(), u.to_string()),
                    Some(PreloadCell::Infeasible(k)) => (
                        match k {
                            Infeasibility::Preload => "preload",
                            Infeasibility::Ratings => "ratings",
                            Infeasibility::PreloadAndRatings => "preload_and_ratings",
                        }
                        .to_string(),
                        String::new(),
                    ),
                    Some(PreloadCell::NoPattern) => ("no_pattern".to_string(), String::new()),
                };
                format!(
                    "regular,{},{},{},{},{},{rated},{status},{u}",
                    m.cond, m.min_arm, m.worst, m.rho, m.worst_exact
                )
            }
        };
        out += &format!("{ix},{iy},{},{},{tail}\n", x.x, x.y);
    }
    out
}
