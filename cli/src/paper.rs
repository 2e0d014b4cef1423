//! `kinegen paper`: the paper's Table I and Figs. 5–6 reproduced on the reference robot R0.
//!
//! Both paths of docs/model.md §6, the four distribution methods of docs/model.md §5, the
//! per-pose metric `m(x) = max_i |τ_i|` (N·mm), its peak and mean per path, compared with the
//! paper's published numbers by ratio. Sampling convention (the one docs/model.md §6 states and
//! the tests' expected peaks assume):
//! the circle's sample `k` of `n` is at angle `2πk/n` from `+x` about `c`, counter-clockwise,
//! the end point (= the start) not repeated; each linear pass has its end points included,
//! `x = 150 + 100·k/(m − 1)` forward and `250 − 100·k/(m − 1)` back.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result};
use kinegen::distribution::kernel::max_abs;
use kinegen::distribution::{distribute, Method};
use kinegen::nalgebra::{Matrix2, Vector2, Vector3};
use kinegen::ParallelRobot;

use crate::output::{self, File};
use crate::plot::{self, XAxis};
use crate::ratings;
use crate::robots::{centroid, parse_robot, Reference, RobotChoice, RobotName, R1, R2};

pub mod active;
mod custom;
mod fig3;
mod figures;
pub mod rated;
pub mod readings;
pub mod search;
pub mod speed;

/// Arguments of `kinegen paper`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The robot: r0 (the paper's table and every figure), or r1, r2 or a TOML description (the
    /// paper's two paths scaled to its workspace: centred on the base centroid c, scaled by the
    /// radius of the largest disk about c every chain reaches relative to R0's, 169.06 mm; a pose
    /// robot at γ = 0 under a pure force).
    #[arg(long, value_name = "r0|r1|r2|FILE", default_value = "r0", value_parser = parse_robot)]
    pub robot: RobotChoice,
    /// Directory for the CSV, the table and the SVG figures (created if missing; a relative
    /// path is taken from the current directory).
    #[arg(long, value_name = "DIR", default_value = "kinegen-out/paper")]
    pub out: PathBuf,
    /// Samples on the circular path (360 is the paper's setting).
    #[arg(long, default_value_t = 360, value_parser = clap::value_parser!(u32).range(3..=1_000_000))]
    pub samples: u32,
    /// Samples per pass of the repeated linear path, end points included.
    #[arg(long, default_value_t = 100, value_parser = clap::value_parser!(u32).range(2..=1_000_000))]
    pub line_samples: u32,
    /// Also run the circle in motion: R0 with moving masses at rest and at lap periods of 4, 2,
    /// 1, 0.5 and 0.25 s, the load of motion added to the paper's (speed.csv, speed_*.svg).
    #[arg(long)]
    pub speed: bool,
    /// Add the rated table: every actuator rated V = τmax (N·mm), per path and method the peak
    /// utilisation max_i |τ_i|/V, the largest load scale carried along the whole path and the
    /// largest torque step between samples, with rated min-max and preloaded rows, and the
    /// numbers at the centroid (rated.csv; conventions: docs/model.md §11).
    #[arg(long, value_name = "V", value_parser = ratings::parse_tau_max,
          allow_negative_numbers = true)]
    pub tau_max: Option<f64>,
    /// The preload P (N·mm, every actuator) of the preloaded rows: s_i τ_i ≥ P with the
    /// internal-force signs s (default: 10 % of --tau-max).
    #[arg(long, value_name = "P", requires = "tau_max", value_parser = ratings::parse_preload,
          allow_negative_numbers = true)]
    pub preload: Option<f64>,
    /// The internal-force sign pattern of the preloaded rows (the signs of the torques with
    /// which the actuators push against each other without loading the end point), taken at the
    /// centroid and kept along the paths: 0 (first actuator's torque positive) or 1 (its
    /// opposite). Default: the one whose internal force raises the smallest eigenvalue of the
    /// exact stiffness K at the centroid.
    #[arg(long, value_name = "0|1", requires = "tau_max",
          value_parser = clap::value_parser!(u8).range(0..=1))]
    pub preload_signs: Option<u8>,
    /// Also sample N random robots of R0's family (equilateral base of side 250–600 mm, a_i = b_i
    /// of 100–350 mm per chain, random elbows, path centre within ±40 mm of the base centroid,
    /// cond J ≤ 10 on both paths) and report how often the exact optimum (min-max) reaches the
    /// paper's stated gains over min-norm and weighted on both of its paths.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=1_000_000))]
    pub search: Option<u32>,
    /// The seed of --search (the same seed gives the same robots and numbers).
    #[arg(long, value_name = "S", default_value_t = 1, requires = "search")]
    pub seed: u64,
}

/// The methods in table order, with the labels the figures use.
const METHODS: [(Method, &str); 4] = [
    (Method::MinNorm, "min-norm"),
    (Method::WeightedPseudoInverse, "weighted (W = diag|τm|)"),
    (Method::Geometric, "geometric (paper's proposed)"),
    (Method::MinMax, "min-max (exact optimum)"),
];

/// The paper's Table I (N·mm, its own robot): min-norm, weighted, proposed (docs/model.md §6).
const PAPER_CIRCLE: [f64; 3] = [316.36, 291.93, 271.94];
/// The paper's Table I, repeated linear path.
const PAPER_LINE: [f64; 3] = [440.79, 357.59, 346.97];

/// Actuator stiffnesses of the stiffness figure (N·mm/rad).
const STIFFNESSES: [f64; 2] = [1e3, 1e5];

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
                .map_err(|e| anyhow::anyhow!(output::distribution_message(&e)))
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

/// K and Ks along `path` for each of [`STIFFNESSES`], with the min-norm torques of `solved`.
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

/// Runs `kinegen paper`.
///
/// # Errors
/// A failed distribution or stiffness evaluation (nothing is written then), or the first file
/// that cannot be written.
pub fn run(args: &Args) -> Result<()> {
    match &args.robot {
        RobotChoice::Named(RobotName::R0) => run_r0(args),
        RobotChoice::Named(RobotName::R1) => custom::run(&R1, "R1", args),
        RobotChoice::Named(RobotName::R2) => custom::run(&R2, "R2", args),
        RobotChoice::File(path) => {
            let robot = kinegen_interp::Description::load(path)?;
            kinegen_interp::with_robot!(&robot, |r| custom::run(r, robot.name(), args))
        }
    }
}

fn run_r0(args: &Args) -> Result<()> {
    let start = Instant::now();
    let paths = [circle(args.samples as usize), repeated_line(args.line_samples as usize)];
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
    if let Some(n) = args.search {
        table = format!("{table}\n{}", search::run(n, args.seed, &paths)?);
    }
    if args.speed {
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
    if let Some(tau_max) = args.tau_max {
        let settings = rated::Settings::new(tau_max, args.preload, args.preload_signs)?;
        let report = rated::report(&paths, &solved, settings)?;
        let rated_table = rated::table(&paths, &report)?;
        files.push(File::text("rated.csv", rated::csv(&paths, &report)));
        files.push(File::text("rated.txt", rated_table.clone()));
        table = format!("{table}\n{rated_table}");
    }
    let computed = start.elapsed();

    report_and_write(&table, &args.out, &files, start, computed)
}

/// Prints the table, writes the files into `out` and says what was written and how long the
/// computing (`computed`) and the whole run (since `start`) took.
fn report_and_write(
    table: &str,
    out: &std::path::Path,
    files: &[File],
    start: std::time::Instant,
    computed: std::time::Duration,
) -> Result<()> {
    crate::say!("{table}");
    let written = output::write_all(out, files)?;
    crate::say!("\nwrote {} files to {}:\n", written.len(), out.display());
    for p in &written {
        crate::say!("  {}\n", p.display());
    }
    crate::say!(
        "computed in {:.0} ms, done in {:.0} ms\n",
        computed.as_secs_f64() * 1e3,
        start.elapsed().as_secs_f64() * 1e3
    );
    Ok(())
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
