//! `kinegen paper --search N`: how often the exact optimum reaches the paper's stated gains on
//! random robots of R0's family.
//!
//! The family: an equilateral base of side `s ∈ [250, 600]` mm (`A_1 = (0, 0)`, `A_2 = (s, 0)`,
//! `A_3 = (s/2, s√3/2)`), per chain one length `a_i = b_i ∈ [100, 350]` mm (proximal = distal, as
//! in R0), each elbow left or right with probability ½, and the paths' centre `p` within ±40 mm
//! of the base centroid in `x` and in `y` (all uniform). Both of the paper's paths are run as on
//! R0, moved to `p`: the circle of diameter 100 mm about `p` with `F = [1, 1]` N, and the line
//! `x ∈ [p.x − 50, p.x + 50]` mm at `y = p.y`, forward, back, forward, back, with
//! `F = [1, 0], [0, −1], [−1, 0], [0, −1]` N. A draw is rejected and drawn again when any sample
//! of either path is unreachable, singular or has `cond J > 10`.
//!
//! Robot `k` of seed `S` is drawn from its own stream (`SplitMix64` seeded by `S` and `k`), so
//! the result does not depend on the number of threads or their order.

use std::fmt::Write as _;
use std::io::IsTerminal as _;

use anyhow::{bail, Result};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use kinegen::distribution::kernel::{max_abs, min_max, min_norm, paper_weighted};
use kinegen::nalgebra::{Matrix3x2, Vector2};
use kinegen::{ParallelRobot, Robot};
use rayon::prelude::*;

use super::active::PAPER_GAINS;
use super::{gain, PathDef};

/// The largest `cond J` accepted along either path.
pub const MAX_COND: f64 = 10.0;
/// Draws per robot before giving up.
const MAX_DRAWS: u32 = 100_000;

/// Declares one elbow combination of the family; geometry read from the value.
macro_rules! family {
    ($(#[$doc:meta])* $name:ident, $e0:literal, $e1:literal, $e2:literal) => {
        $(#[$doc])*
        #[derive(Robot, Clone, Copy, Debug)]
        #[robot(task = "point")]
        #[chain(base = self.base[0], proximal = self.l[0], distal = self.l[0], elbow = $e0)]
        #[chain(base = self.base[1], proximal = self.l[1], distal = self.l[1], elbow = $e1)]
        #[chain(base = self.base[2], proximal = self.l[2], distal = self.l[2], elbow = $e2)]
        struct $name {
            /// `A_i` (mm).
            base: [[f64; 2]; 3],
            /// `a_i = b_i` (mm).
            l: [f64; 3],
        }
    };
}

family!(Lll, "left", "left", "left");
family!(Llr, "left", "left", "right");
family!(Lrl, "left", "right", "left");
family!(Lrr, "left", "right", "right");
family!(Rll, "right", "left", "left");
family!(Rlr, "right", "left", "right");
family!(Rrl, "right", "right", "left");
family!(Rrr, "right", "right", "right");

/// One drawn robot of the family.
#[derive(Copy, Clone, Debug)]
pub struct Draw {
    /// Base side (mm).
    pub side: f64,
    /// `a_i = b_i` per chain (mm).
    pub l: [f64; 3],
    /// Elbows as bits: bit `2 − i` set for a right elbow on chain `i`.
    pub elbows: u8,
    /// The paths' centre (mm).
    pub centre: Vector2<f64>,
}

impl Draw {
    fn bases(&self) -> [[f64; 2]; 3] {
        let s = self.side;
        [[0.0, 0.0], [s, 0.0], [0.5 * s, 0.5 * s * 3f64.sqrt()]]
    }

    /// `J` at `x`, or `None` when a chain cannot reach it or is singular there.
    fn jacobian(&self, x: &Vector2<f64>) -> Option<Matrix3x2<f64>> {
        let (base, l) = (self.bases(), self.l);
        let j = match self.elbows {
            0 => Lll { base, l }.try_jacobian(x),
            1 => Llr { base, l }.try_jacobian(x),
            2 => Lrl { base, l }.try_jacobian(x),
            3 => Lrr { base, l }.try_jacobian(x),
            4 => Rll { base, l }.try_jacobian(x),
            5 => Rlr { base, l }.try_jacobian(x),
            6 => Rrl { base, l }.try_jacobian(x),
            _ => Rrr { base, l }.try_jacobian(x),
        };
        j.ok()
    }

    fn elbow_names(&self) -> String {
        (0..3).map(|i| if self.elbows >> (2 - i) & 1 == 1 { 'R' } else { 'L' }).collect()
    }
}

/// SplitMix64: a small, fast, well-mixed generator; enough for drawing geometry (and the
/// run-time robot's test poses).
pub(crate) struct SplitMix(pub(crate) u64);

impl SplitMix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in `[lo, hi)`.
    pub(crate) fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// `cond J = σ_max / σ_min` of a 3×2 matrix (from the eigenvalues of `JᵀJ`).
fn cond(j: &Matrix3x2<f64>) -> f64 {
    let g = j.transpose() * j;
    let (a, d, b) = (g[(0, 0)], g[(1, 1)], g[(0, 1)]);
    let mid = 0.5 * (a + d);
    let rad = (0.25 * (a - d) * (a - d) + b * b).sqrt();
    ((mid + rad) / (mid - rad)).sqrt()
}

/// Per path of one robot: the peaks of min-norm, weighted and min-max (N·mm).
pub type Peaks = [[f64; 3]; 2];

/// The peaks on both paths (moved to `draw.centre`), or `None` when a sample is unreachable,
/// singular or has `cond J >` [`MAX_COND`].
fn evaluate(draw: &Draw, paths: &[PathDef]) -> Option<Peaks> {
    let shift = draw.centre - crate::robots::centroid();
    let mut out = [[0.0f64; 3]; 2];
    for (peaks, path) in out.iter_mut().zip(paths) {
        for sample in &path.samples {
            let j = draw.jacobian(&(sample.x + shift))?;
            let k = cond(&j);
            if k.is_nan() || k > MAX_COND {
                return None;
            }
            let taus =
                [min_norm(&j, &sample.f), paper_weighted(&j, &sample.f), min_max(&j, &sample.f)];
            for (p, t) in peaks.iter_mut().zip(&taus) {
                let m = max_abs(t);
                if !m.is_finite() {
                    return None;
                }
                *p = p.max(m);
            }
        }
    }
    Some(out)
}

/// Robot `index` of `seed`: drawn until it passes [`evaluate`], with its peaks and the draws
/// taken.
fn robot(seed: u64, index: u64, paths: &[PathDef]) -> Option<(Draw, Peaks, u32)> {
    let mut rng = SplitMix(seed ^ index.wrapping_mul(0xD1B5_4A32_D192_ED03));
    rng.next();
    for draws in 1..=MAX_DRAWS {
        let side = rng.uniform(250.0, 600.0);
        let l = [rng.uniform(100.0, 350.0), rng.uniform(100.0, 350.0), rng.uniform(100.0, 350.0)];
        let elbows = (rng.next() >> 61) as u8;
        let c = Vector2::new(0.5 * side, side / (2.0 * 3f64.sqrt()));
        let centre = c + Vector2::new(rng.uniform(-40.0, 40.0), rng.uniform(-40.0, 40.0));
        let draw = Draw { side, l, elbows, centre };
        if let Some(peaks) = evaluate(&draw, paths) {
            return Some((draw, peaks, draws));
        }
    }
    None
}

/// Runs the search and returns its report; `paths` are R0's (circle first, then the line).
///
/// # Errors
/// A robot for which no accepted draw was found in 100 000.
pub fn run(n: u32, seed: u64, paths: &[PathDef]) -> Result<String> {
    let bar = ProgressBar::with_draw_target(Some(u64::from(n)), ProgressDrawTarget::hidden());
    if std::io::stderr().is_terminal() {
        bar.set_draw_target(ProgressDrawTarget::stderr());
    }
    bar.set_style(
        ProgressStyle::with_template(
            "{elapsed_precise} [{bar:40}] {pos}/{len} robots ({eta} left)",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> "),
    );
    let robots: Vec<_> = (0..u64::from(n))
        .into_par_iter()
        .map(|k| {
            let r = robot(seed, k, paths);
            bar.inc(1);
            r
        })
        .collect();
    bar.finish_and_clear();
    let mut found = Vec::with_capacity(robots.len());
    for (k, r) in robots.into_iter().enumerate() {
        match r {
            Some(r) => found.push(r),
            None => bail!("robot {k} of seed {seed}: no draw accepted in {MAX_DRAWS}"),
        }
    }
    Ok(report(n, seed, &found))
}

/// The report: the share of robots whose optimum reaches each of the paper's gains, and the
/// spread of the optimum's gains.
fn report(n: u32, seed: u64, found: &[(Draw, Peaks, u32)]) -> String {
    // gains[r] = [circle vs min-norm, line vs min-norm, circle vs weighted, line vs weighted]
    let gains: Vec<[f64; 4]> = found
        .iter()
        .map(|(_, p, _)| {
            [
                gain(p[0][0], p[0][2]),
                gain(p[1][0], p[1][2]),
                gain(p[0][1], p[0][2]),
                gain(p[1][1], p[1][2]),
            ]
        })
        .collect();
    let draws: u32 = found.iter().map(|f| f.2).sum();
    let share = |pred: &dyn Fn(&[f64; 4]) -> bool| {
        let k = gains.iter().filter(|g| pred(g)).count();
        format!("{k} of {n} ({:.1} %)", 100.0 * k as f64 / f64::from(n))
    };
    let mut t = String::new();
    let _ = writeln!(
        t,
        "Search: {n} random robots (seed {seed}; {draws} draws, {} rejected for reach, \
         singularity or cond J > {MAX_COND})",
        draws - n
    );
    let _ = writeln!(
        t,
        "  family: equilateral base of side 250–600 mm, a_i = b_i of 100–350 mm per chain, random \
         elbows, path centre within ±40 mm of the base centroid; R0's two paths and loads"
    );
    let _ = writeln!(
        t,
        "  optimum (min-max) gain = (peak_ref − peak_min-max)/peak_ref over the path, %"
    );
    let _ = writeln!(
        t,
        "  {:<26} {:>8} {:>8} {:>8} {:>8} {:>8}  {:>22}",
        "gain of the optimum", "min", "median", "mean", "max", "paper", "robots reaching paper"
    );
    let labels =
        ["circle vs min-norm", "line vs min-norm", "circle vs weighted", "line vs weighted"];
    for (c, label) in labels.iter().enumerate() {
        let mut v: Vec<f64> = gains.iter().map(|g| g[c]).collect();
        v.sort_by(f64::total_cmp);
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        let median = 0.5 * (v[(v.len() - 1) / 2] + v[v.len() / 2]);
        let _ = writeln!(
            t,
            "  {label:<26} {:>8.2} {median:>8.2} {mean:>8.2} {:>8.2} {:>8.2}  {:>22}",
            v[0],
            v[v.len() - 1],
            PAPER_GAINS[c],
            share(&|g| g[c] >= PAPER_GAINS[c])
        );
    }
    let _ = writeln!(
        t,
        "  both paths vs min-norm: {}; both paths vs weighted: {}; all four: {}",
        share(&|g| g[0] >= PAPER_GAINS[0] && g[1] >= PAPER_GAINS[1]),
        share(&|g| g[2] >= PAPER_GAINS[2] && g[3] >= PAPER_GAINS[3]),
        share(&|g| (0..4).all(|c| g[c] >= PAPER_GAINS[c]))
    );
    let _ = writeln!(
        t,
        "  line vs min-norm at the paper's corrected 21.28 %: {}",
        share(&|g| g[1] >= 21.28)
    );
    if let Some((k, _)) =
        gains.iter().enumerate().max_by(|a, b| (a.1[0] + a.1[1]).total_cmp(&(b.1[0] + b.1[1])))
    {
        let d = &found[k].0;
        let _ = writeln!(
            t,
            "  largest summed gain vs min-norm, robot {k}: side {:.1} mm, links {:.1}/{:.1}/{:.1} mm, elbows {}, centre ({:.1}, \
             {:.1}) mm: gains {:+.2} / {:+.2} % vs min-norm, {:+.2} / {:+.2} % vs weighted",
            d.side,
            d.l[0],
            d.l[1],
            d.l[2],
            d.elbow_names(),
            d.centre.x,
            d.centre.y,
            gains[k][0],
            gains[k][1],
            gains[k][2],
            gains[k][3]
        );
    }
    t
}
