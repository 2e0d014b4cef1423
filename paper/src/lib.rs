//! `kinegen-paper`: the paper's Table I and Figs. 3, 5 and 6 reproduced on the reference robot
//! R0, as a library; `kinegen paper` parses its options and writes what [`reproduce`] returns.
//!
//! [`reproduce`] runs the paper's experiments on R0; [`reproduce_on`] runs its two paths, scaled
//! to the workspace, on any robot that implements [`kinegen::ParallelRobot`] (a derived robot, a
//! reference robot or one read from a TOML file at run time). Nothing is written here: a
//! [`Report`] holds the table and every file in memory.
//!
//! ```
//! let report = kinegen_paper::reproduce_on(
//!     &kinegen::reference::R0,
//!     "R0",
//!     &kinegen_paper::Options { samples: 36, line_samples: 10, ..Default::default() },
//! )?;
//! assert!(report.table.contains("min-max"));
//! assert!(report.files.iter().any(|f| f.name == "fig5b_circle_torques.svg"));
//! # Ok::<(), anyhow::Error>(())
//! ```
//!
//! Both paths of docs/model.md §6, the four distribution methods of docs/model.md §5, the
//! per-pose metric `m(x) = max_i |τ_i|` (N·mm), its peak and mean per path, compared with the
//! paper's published numbers by ratio. Sampling convention (the one docs/model.md §6 states and
//! the tests' expected peaks assume):
//! the circle's sample `k` of `n` is at angle `2πk/n` from `+x` about `c`, counter-clockwise,
//! the end point (= the start) not repeated; each linear pass has its end points included,
//! `x = 150 + 100·k/(m − 1)` forward and `250 − 100·k/(m − 1)` back.

#![warn(missing_docs)]

use std::fmt::Write as _;

use anyhow::{Context, Result};
use kinegen::distribution::kernel::max_abs;
use kinegen::distribution::{distribute, Method};
use kinegen::nalgebra::{Matrix2, Vector2, Vector3};
use kinegen::reference::R0 as Reference;
use kinegen::ParallelRobot;
use kinegen_plot as plot;

pub mod active;
mod custom;
mod fig3;
mod figures;
mod paths;
pub mod rated;
pub mod ratings;
pub mod readings;
pub mod search;
pub mod speed;

pub use custom::{placement, reproduce_on};
pub use paths::{circle, circle_at, repeated_line, repeated_line_at, PathDef, Sample};

/// R0's base centroid `c` (mm), the centre of both of the paper's paths.
pub fn centroid() -> Vector2<f64> {
    Reference::CENTROID
}

/// The centroid of the chains' base joints for the end point `C` (mm): the mean of `A_i − q_i`,
/// `q_i` the attachment offset at orientation 0 (zero for a point robot). For R0 it is `c`.
pub fn base_centroid<R: ParallelRobot<N, M>, const N: usize, const M: usize>(
    robot: &R,
) -> Vector2<f64> {
    let chains = robot.chains();
    let sum = chains.iter().fold(Vector2::zeros(), |s, c| {
        let q = c.platform.map_or(Vector2::zeros(), Vector2::from);
        s + Vector2::from(c.base) - q
    });
    sum / N as f64
}

/// `e` as the command words it: a chain numbered from 1 with its base joint's name
/// (`chain 2 (A2)`), as the figures label the joints; other errors as the runtime words them.
pub fn distribution_message(e: &kinegen::distribution::DistributionError) -> String {
    use kinegen::distribution::DistributionError;
    use kinegen::KinematicsError;
    let chain = |i: usize| format!("chain {} (A{})", i + 1, i + 1);
    match e {
        DistributionError::Kinematics(KinematicsError::Unreachable { chain: i, by }) => {
            format!(
                "{} cannot reach the pose: it is {} mm outside its workspace",
                chain(*i),
                plot::number_with(*by, 3)
            )
        }
        DistributionError::Kinematics(KinematicsError::Singular { chain: i, moment_arm }) => {
            format!("{} is singular at the pose (moment arm {moment_arm:.3e} mm)", chain(*i))
        }
        DistributionError::Kinematics(KinematicsError::InvalidGeometry { chain: i }) => {
            format!("{} has a length or base that is not a finite positive number", chain(*i))
        }
        other => other.to_string(),
    }
}

/// What to compute: the options of `kinegen paper` once the command line is parsed.
///
/// [`Options::default`] is the paper's setting: 360 circle samples, 100 per line pass, no extras.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// Samples on the circular path (360 is the paper's setting; at least 3).
    pub samples: usize,
    /// Samples per pass of the repeated linear path, end points included (at least 2).
    pub line_samples: usize,
    /// Also run the circle in motion: R0 with moving masses at rest and at the lap periods of
    /// [`speed::PERIODS`] (s), the load of motion added to the paper's (`speed.csv`,
    /// `speed_*.svg`). R0 only.
    pub speed: bool,
    /// The rated table with every actuator rated `V = tau_max` (N·mm): per path and method the
    /// peak utilisation, the largest load scale and the largest torque step, with rated min-max
    /// and preloaded rows (`rated.csv`, `rated.txt`; docs/model.md §11). R0 only.
    pub tau_max: Option<f64>,
    /// The preload `P` (N·mm, every actuator) of the preloaded rows (default: 10 % of
    /// `tau_max`).
    pub preload: Option<f64>,
    /// The internal-force sign pattern of the preloaded rows, 0 or 1 (default: the one that
    /// raises the smallest eigenvalue of the exact stiffness at the centroid).
    pub preload_signs: Option<u8>,
    /// Sample this many random robots of R0's family and report how often the exact optimum
    /// reaches the paper's gains ([`search`]). R0 only.
    pub search: Option<u32>,
    /// The seed of the search (the same seed gives the same robots and numbers).
    pub seed: u64,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            samples: 360,
            line_samples: 100,
            speed: false,
            tau_max: None,
            preload: None,
            preload_signs: None,
            search: None,
            seed: 1,
        }
    }
}

/// What a run computed: the table as printed, and every file, in memory, in writing order.
pub struct Report {
    /// The table and its notes, as `kinegen paper` prints them (also `table.txt`).
    pub table: String,
    /// The CSV, text and SVG files, named as they are written into the output directory.
    pub files: Vec<File>,
}

/// One output file, rendered in memory; the caller decides where and how to write it.
pub struct File {
    /// The file name inside the output directory.
    pub name: String,
    /// Its whole contents.
    pub contents: Vec<u8>,
}

impl File {
    /// A text file.
    pub fn text(name: impl Into<String>, contents: String) -> Self {
        File { name: name.into(), contents: contents.into_bytes() }
    }
}

/// The methods in table order, with the labels the figures use.
const METHODS: [(Method, &str); 4] = [
    (Method::MinNorm, "min-norm"),
    (Method::WeightedPseudoInverse, "weighted (W = diag|τm|)"),
    (Method::Geometric, "geometric (paper's proposed)"),
    (Method::MinMax, "min-max (exact optimum)"),
];

/// Actuator stiffnesses of the stiffness figure (N·mm/rad).
const STIFFNESSES: [f64; 2] = [1e3, 1e5];

/// The torques of every method at every sample of a path, and `m(x)` per method.
pub struct Solved {
    /// `tau[s][m]`: sample `s`, method `METHODS[m]`, N·mm.
    pub tau: Vec<[Vector3<f64>; 4]>,
}

impl Solved {
    /// `m(x) = max_i |τ_i|` of method `m` at sample `s`.
    pub fn metric(&self, s: usize, m: usize) -> f64 {
        max_abs(&self.tau[s][m])
    }

    /// The peak and the mean of `m(x)` per method.
    pub fn summary(&self) -> ([f64; 4], [f64; 4]) {
        let n = self.tau.len() as f64;
        let mut peak = [0.0; 4];
        let mut mean = [0.0; 4];
        for s in 0..self.tau.len() {
            for m in 0..4 {
                let v = self.metric(s, m);
                peak[m] = f64::max(peak[m], v);
                mean[m] += v / n;
            }
        }
        (peak, mean)
    }
}

/// Distributes the load of every sample of `path` by every method (checked).
///
/// # Errors
/// The first pose a method fails on, with the path, the sample and the method.
pub fn solve(path: &PathDef) -> Result<Solved> {
    let mut tau = Vec::with_capacity(path.samples.len());
    for (s, sample) in path.samples.iter().enumerate() {
        let mut row = [Vector3::zeros(); 4];
        for (slot, (method, _)) in row.iter_mut().zip(METHODS) {
            *slot = distribute(&Reference, &sample.x, &sample.f, method)
                .map(|d| d.tau)
                .map_err(|e| anyhow::anyhow!(distribution_message(&e)))
                .with_context(|| {
                    format!(
                        "{} sample {} of {} at ({:.3}, {:.3}) mm, method {method}",
                        path.key,
                        s + 1,
                        path.samples.len(),
                        sample.x.x,
                        sample.x.y
                    )
                })?;
        }
        tau.push(row);
    }
    Ok(Solved { tau })
}

/// K and Ks along the circle for one actuator stiffness, with the min-norm torques.
pub struct Stiffness {
    /// The actuator stiffness (N·mm/rad, the same for every actuator).
    pub k: f64,
    /// Per sample: eigenvalues of K, ascending (N/mm).
    pub exact: Vec<[f64; 2]>,
    /// Per sample: eigenvalues of Ks, ascending (N/mm).
    pub screw: Vec<[f64; 2]>,
    /// Per sample: `‖Ks − K‖_F / ‖K‖_F`.
    pub gap: Vec<f64>,
}

/// K and Ks along `path` for each actuator stiffness of the figure (10³ and 10⁵ N·mm/rad), with
/// the min-norm torques of `solved`.
///
/// # Errors
/// A pose where either stiffness cannot be evaluated.
pub fn stiffness(path: &PathDef, solved: &Solved) -> Result<Vec<Stiffness>> {
    STIFFNESSES
        .iter()
        .map(|&k| {
            let kv = Vector3::repeat(k);
            let mut out = Stiffness { k, exact: vec![], screw: vec![], gap: vec![] };
            for (s, sample) in path.samples.iter().enumerate() {
                let tau = &solved.tau[s][0];
                let context = || format!("stiffness at {} sample {s}, k = {k:e}", path.key);
                let exact = Reference.try_stiffness(&sample.x, tau, &kv).with_context(context)?;
                let screw =
                    Reference.try_screw_stiffness(&sample.x, tau, &kv).with_context(context)?;
                out.exact.push(eigenvalues(&exact));
                out.screw.push(eigenvalues(&screw));
                out.gap.push((screw - exact).norm() / exact.norm());
            }
            Ok(out)
        })
        .collect()
}

/// The eigenvalues of a symmetric 2×2 matrix (its symmetric part), ascending.
fn eigenvalues(m: &Matrix2<f64>) -> [f64; 2] {
    let (a, d) = (m[(0, 0)], m[(1, 1)]);
    let b = 0.5 * (m[(0, 1)] + m[(1, 0)]);
    let mid = 0.5 * (a + d);
    let rad = (0.25 * (a - d) * (a - d) + b * b).sqrt();
    [mid - rad, mid + rad]
}

/// The paper's experiments on R0: Table I on both paths with the paper's numbers beside ours, the
/// ceiling, stiffness and reading notes, the Figs. 3, 5 and 6 analogs and the stiffness figures,
/// plus whatever `options` adds (`speed`, `tau_max`, `search`).
///
/// # Errors
/// A failed distribution or stiffness evaluation, with the path, sample and method, or invalid
/// rating options.
pub fn reproduce(options: &Options) -> Result<Report> {
    let paths = [circle(options.samples), repeated_line(options.line_samples)];
    let solved = paths.iter().map(solve).collect::<Result<Vec<_>>>()?;
    let stiff = stiffness(&paths[0], &solved[0])?;
    let mut table = table(&paths, &solved, &stiff);
    table += &active::ceiling(&paths, &solved);
    for note in active::notes(&paths[0], &solved[0])? {
        table += &wrap(&note, 100);
    }
    let reading_peaks = paths.iter().map(readings::peaks).collect::<Result<Vec<_>>>()?;
    table = format!("{table}\n{}", readings::table(&paths, &solved, &reading_peaks));

    let mut files =
        vec![File::text("paper.csv", csv(&paths, &solved)), File::text("table.txt", table.clone())];
    for (path, solved) in paths.iter().zip(&solved) {
        files.extend(figures::path_figures(path, solved)?);
    }
    files.push(File::text("stiffness_circle.svg", figures::stiffness(&paths[0], &stiff)?));
    files.push(File::text(
        "stiffness_active_circle.svg",
        figures::active_stiffness(&paths[0], &solved[0])?,
    ));
    files.extend(fig3::figures(&paths)?);
    if let Some(n) = options.search {
        table = format!("{table}\n{}", search::run(n, options.seed, &paths)?);
    }
    if options.speed {
        let laps = speed::PERIODS
            .iter()
            .map(|&period| speed::lap(&paths[0], period))
            .collect::<Result<Vec<_>>>()?;
        let speed_table = speed::table(&laps);
        files.push(File::text("speed.csv", speed::csv(&paths[0], &laps)));
        files.push(File::text("speed.txt", speed_table.clone()));
        files.extend(speed::figures(&paths[0], &laps)?);
        table = format!("{table}\n{speed_table}");
    }
    if let Some(tau_max) = options.tau_max {
        let settings = rated::Settings::new(tau_max, options.preload, options.preload_signs)?;
        let report = rated::report(&paths, &solved, settings)?;
        let rated_table = rated::table(&paths, &report)?;
        files.push(File::text("rated.csv", rated::csv(&paths, &report)));
        files.push(File::text("rated.txt", rated_table.clone()));
        table = format!("{table}\n{rated_table}");
    }
    Ok(Report { table, files })
}

/// `(reference − value) / reference` in percent: positive when `value` is the smaller peak.
fn gain(reference: f64, value: f64) -> f64 {
    100.0 * (reference - value) / reference
}

/// The Table I analog with the paper's numbers beside it, and the notes that explain them.
pub fn table(paths: &[PathDef], solved: &[Solved], stiff: &[Stiffness]) -> String {
    let mut t = String::new();
    let c = centroid();
    let _ = writeln!(
        t,
        "Table I analog on R0 (equilateral base of side 400 mm, links 200 mm, elbows left, base centroid c = ({:.2}, {:.2}) mm)",
        c.x, c.y
    );
    let _ =
        writeln!(t, "m(x) = max_i |τ_i| in N·mm; gain = (peak_ref − peak)/peak_ref, > 0 is better");
    for p in paths {
        let _ = writeln!(t, "  {}", p.title);
    }
    let _ = writeln!(t);
    let _ = writeln!(
        t,
        "{:<7} {:<10} {:>8} {:>8} {:>12} {:>12}  | {:>11} {:>12} {:>12}",
        "path",
        "method",
        "peak",
        "mean",
        "vs min-norm",
        "vs weighted",
        "paper peak",
        "vs min-norm",
        "vs weighted"
    );
    let _ = writeln!(t, "{}", "-".repeat(104));
    let dash = |w: usize| format!("{:>w$}", "—");
    for (p, s) in paths.iter().zip(solved) {
        let (peak, mean) = s.summary();
        for (m, (method, _)) in METHODS.iter().enumerate() {
            let ours_mn =
                if m == 0 { dash(10) } else { format!("{:+9.2} %", gain(peak[0], peak[m])) };
            let ours_w =
                if m <= 1 { dash(10) } else { format!("{:+9.2} %", gain(peak[1], peak[m])) };
            let (paper, paper_mn, paper_w) = match p.paper.get(m) {
                Some(&v) => (
                    format!("{v:>11.2}"),
                    if m == 0 { dash(10) } else { format!("{:+9.2} %", gain(p.paper[0], v)) },
                    if m <= 1 { dash(10) } else { format!("{:+9.2} %", gain(p.paper[1], v)) },
                ),
                None => (dash(11), dash(10), dash(10)),
            };
            let _ = writeln!(
                t,
                "{:<7} {:<10} {:>8.2} {:>8.2} {:>12} {:>12}  | {} {:>12} {:>12}",
                p.key,
                method.name(),
                peak[m],
                mean[m],
                ours_mn,
                ours_w,
                paper,
                paper_mn,
                paper_w
            );
        }
    }
    let mut notes = vec![
        "the paper's numbers are for its own robot (Fig. 4, dimensions unpublished): compare gains, \
         not peaks."
            .to_string(),
        "the paper states 14.05 % and 27.04 % against min-norm (its table gives 14.04 %); 27.04 % is \
         (440.79 − 346.97)/346.97, against min-norm it is 21.28 % (shown above). Its 6.85 % and \
         2.97 % against weighted agree with its table."
            .to_string(),
        "geometric is the paper's proposed method (Sec. 3.2) as this project reads it: the chains \
         with the largest and the smallest ψ_i get a virtual ψ_v = (ψ_max + ψ_min)/2 and \
         τ = τ_m + N τ_v. min-max is the exact L∞ optimum, a lower bound for every method, which \
         the paper does not have."
            .to_string(),
    ];
    for (p, s) in paths.iter().zip(solved) {
        let (peak, _) = s.summary();
        let verdict = if peak[2] > peak[0] { "loses to" } else { "beats" };
        notes.push(format!(
            "{}: geometric {verdict} min-norm ({:+.2} %); min-max is {:.2} % below the best heuristic.",
            p.key,
            gain(peak[0], peak[2]),
            gain(peak[0].min(peak[1]).min(peak[2]), peak[3])
        ));
    }
    for st in stiff {
        let mean = st.gap.iter().sum::<f64>() / st.gap.len() as f64;
        let max = st.gap.iter().copied().fold(0.0, f64::max);
        notes.push(format!(
            "stiffness on the circle, τ = min-norm, k = {:.0e} N·mm/rad: ‖Ks − K‖/‖K‖ mean {mean:.2e}, \
             max {max:.2e}",
            st.k
        ));
    }
    let _ = writeln!(t, "\nNotes");
    for note in &notes {
        t += &wrap(note, 100);
    }
    t
}

/// `text` as a bullet (`- `) word-wrapped at `width` columns, continuation lines indented.
fn wrap(text: &str, width: usize) -> String {
    let mut out = String::from("-");
    let mut column = 1;
    for word in text.split_whitespace() {
        let n = word.chars().count();
        if column + 1 + n > width && column > 2 {
            out += "\n ";
            column = 1;
        }
        out.push(' ');
        out += word;
        column += 1 + n;
    }
    out.push('\n');
    out
}

/// The per-sample CSV of every path: pose, load, and each method's torques and `m`.
pub fn csv(paths: &[PathDef], solved: &[Solved]) -> String {
    let mut out = String::from("path,index,x_mm,y_mm,fx_n,fy_n");
    for (method, _) in METHODS {
        let m = method.name().replace('-', "_");
        let _ = write!(out, ",{m}_tau1,{m}_tau2,{m}_tau3,{m}_max");
    }
    out.push('\n');
    for (p, s) in paths.iter().zip(solved) {
        for (i, (sample, tau)) in p.samples.iter().zip(&s.tau).enumerate() {
            let _ = write!(
                out,
                "{},{i},{},{},{},{}",
                p.key, sample.x.x, sample.x.y, sample.f.x, sample.f.y
            );
            for t in tau {
                let _ = write!(out, ",{},{},{},{}", t[0], t[1], t[2], max_abs(t));
            }
            out.push('\n');
        }
    }
    out
}
