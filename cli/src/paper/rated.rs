//! `kinegen paper --tau-max V`: the paper's paths with actuator ratings (docs/model.md §11).
//!
//! Every actuator is rated `V` (N·mm). Per path and method: the peak utilisation
//! `u = max_i |τ_i| / V`, the largest load scale the method carries along the whole path (the
//! factor on every sample's load that keeps `u ≤ 1` everywhere: `1 / peak u` for torques that
//! are linear in the load) and the largest torque step `‖τ_{k+1} − τ_k‖_∞` between
//! consecutive samples with the same load, for the four methods of the table, the rated
//! min-max distribution and the preloaded one. Then a block of numbers at the centroid.

use std::fmt::Write as _;

use anyhow::{bail, Context, Result};
use kinegen::distribution::__at_jacobian::preload as preloaded;
use kinegen::distribution::kernel::{
    internal_force_signs, max_abs, min_max, null_vector, rated_min_max, wrench_inradius,
};
use kinegen::distribution::{
    DistributionError, Distributor, Infeasibility, Limits, StiffnessTarget,
};
use kinegen::nalgebra::{Matrix3x2, Vector2, Vector3};
use kinegen::ParallelRobot;

use super::{circle, eigenvalues, repeated_line, wrap, PathDef, Solved, METHODS};
use crate::ratings::{self, signs_label};
use crate::robots::{centroid, Reference};

/// The actuator stiffness of the centroid block and of the sign choice (N·mm/rad).
pub const K_CENTROID: f64 = 1e3;

/// The ratings and the preload of the rated rows.
#[derive(Copy, Clone, Debug)]
pub struct Settings {
    /// `V`, the rating of every actuator (N·mm).
    pub tau_max: f64,
    /// `P`, the preload of every actuator (N·mm).
    pub preload: f64,
    /// The internal-force sign pattern (0 or 1, of [`internal_force_signs`] at `c`).
    pub pattern: usize,
    /// Whether the pattern was chosen here (the one that stiffens `K` at `c`) rather than
    /// given.
    pub chosen: bool,
    /// The signs `s` of the pattern at `c`, kept along both paths.
    pub signs: Vector3<f64>,
}

impl Settings {
    /// The settings for rating `tau_max`, preload `preload` (default 10 % of it) and sign
    /// pattern `pattern` (default: the one whose internal force raises `λ_min(K)` at `c`).
    ///
    /// # Errors
    /// When `J` at `c` has no one-dimensional null space (it has: R0 is regular there).
    pub fn new(tau_max: f64, preload: Option<f64>, pattern: Option<u8>) -> Result<Self> {
        let c = centroid();
        let j = Reference.jacobian(&c);
        let Some(patterns) = internal_force_signs(&j) else {
            bail!("R0 has no internal-force sign pattern at its centroid");
        };
        let (pattern, chosen) = match pattern {
            Some(p) => (usize::from(p), false),
            None => (stiffening_pattern(&j), true),
        };
        Ok(Settings {
            tau_max,
            preload: preload.unwrap_or(0.1 * tau_max),
            pattern,
            chosen,
            signs: patterns[pattern],
        })
    }

    /// The ratings and preload as [`Limits`].
    pub fn limits(&self) -> Limits<3> {
        ratings::limits(self.tau_max, self.signs, self.preload)
    }

    fn ratings(&self) -> Vector3<f64> {
        Vector3::repeat(self.tau_max)
    }
}

/// The pattern (0 or 1) whose internal force raises `λ_min(K)` at `c` for the paper's load
/// `F = [1, 1]` N from the min-max torques, at `k =` [`K_CENTROID`]. `K` is affine in `τ`; at
/// `c` the internal force's term of `K` is isotropic by symmetry, so its sign decides for every
/// `k` and every preload.
fn stiffening_pattern(j: &Matrix3x2<f64>) -> usize {
    let c = centroid();
    let kv = Vector3::repeat(K_CENTROID);
    let tau = min_max(j, &Vector2::new(1.0, 1.0));
    let mut n = null_vector(j).normalize();
    if n[0] < 0.0 {
        n = -n;
    }
    let lmin = |t: &Vector3<f64>| eigenvalues(&Reference.stiffness(&c, t, &kv))[0];
    if lmin(&(tau + n)) >= lmin(&tau) {
        0
    } else {
        1
    }
}

/// One row of the rated table: a distribution's torques along a path.
pub struct Row {
    /// The label in the table.
    pub label: String,
    /// Per sample: the torques (N·mm), `None` where the distribution found no admissible ones.
    pub tau: Vec<Option<Vector3<f64>>>,
    /// The largest load scale along the whole path, and the sample that limits it.
    pub load_scale: (f64, usize),
    /// The infeasible samples and why.
    pub infeasible: Vec<(usize, Infeasibility)>,
}

impl Row {
    /// The peak utilisation over the samples with torques.
    pub fn peak(&self, tau_max: f64) -> f64 {
        self.tau.iter().flatten().map(|t| max_abs(t) / tau_max).fold(0.0, f64::max)
    }
}

/// The largest steps of a row along a path.
#[derive(Copy, Clone, Debug, Default)]
pub struct Steps {
    /// The largest `‖τ_{k+1} − τ_k‖_∞` (N·mm) between consecutive samples with the same load,
    /// and the sample `k` it leaves.
    pub same_load: Option<(f64, usize)>,
    /// The same where the load changes (the line's pass boundaries): forced by the load.
    pub load_change: Option<(f64, usize)>,
}

/// The largest torque steps of `tau` along `path` (the circle closes: its last sample is
/// followed by its first).
pub fn steps(path: &PathDef, tau: &[Option<Vector3<f64>>]) -> Steps {
    let n = tau.len();
    let pairs = (0..n.saturating_sub(1))
        .map(|k| (k, k + 1))
        .chain((path.key == "circle" && n > 2).then_some((n - 1, 0)));
    let mut s = Steps::default();
    for (a, b) in pairs {
        let (Some(ta), Some(tb)) = (tau[a], tau[b]) else { continue };
        let d = max_abs(&(tb - ta));
        let slot = if path.samples[a].f == path.samples[b].f {
            &mut s.same_load
        } else {
            &mut s.load_change
        };
        if slot.is_none_or(|(v, _)| d > v) {
            *slot = Some((d, a));
        }
    }
    s
}

/// The rated min-max and preloaded rows of `path`.
///
/// # Errors
/// A sample where the Jacobian has no one-dimensional null space (none on the paper's paths).
fn rated_rows(path: &PathDef, settings: &Settings) -> Result<[Row; 2]> {
    let limits = settings.limits();
    let ratings = settings.ratings();
    let mut rated = Row {
        label: "rated min-max".to_string(),
        tau: Vec::new(),
        load_scale: (f64::INFINITY, 0),
        infeasible: Vec::new(),
    };
    let mut pre = Row {
        label: format!("preloaded (P = {} N·mm)", settings.preload),
        tau: Vec::new(),
        load_scale: (f64::INFINITY, 0),
        infeasible: Vec::new(),
    };
    let keep_min = |slot: &mut (f64, usize), v: f64, s: usize| {
        if v < slot.0 {
            *slot = (v, s);
        }
    };
    for (s, sample) in path.samples.iter().enumerate() {
        let j = Reference.jacobian(&sample.x);
        let r = rated_min_max(&j, &sample.f, &ratings);
        rated.tau.push(Some(r.tau));
        keep_min(&mut rated.load_scale, r.margin(), s);
        match preloaded(&j, &sample.f, &limits) {
            Ok(r) => pre.tau.push(Some(r.tau)),
            Err(DistributionError::Infeasible { cause, .. }) => {
                pre.tau.push(None);
                pre.infeasible.push((s, cause));
            }
            Err(e) => {
                return Err(e).with_context(|| format!("preloaded at {} sample {s}", path.key))
            }
        }
        let scale = ratings::max_load_scale(&j, &sample.f, &limits).unwrap_or(0.0);
        keep_min(&mut pre.load_scale, scale, s);
    }
    Ok([rated, pre])
}

/// Every row of `path`: the four methods of `solved`, rated min-max and preloaded.
///
/// # Errors
/// From [`rated_rows`].
fn rows(path: &PathDef, solved: &Solved, settings: &Settings) -> Result<Vec<Row>> {
    let mut rows: Vec<Row> = METHODS
        .iter()
        .enumerate()
        .map(|(m, (method, _))| {
            let tau: Vec<Option<Vector3<f64>>> = solved.tau.iter().map(|t| Some(t[m])).collect();
            let (peak, at) = tau
                .iter()
                .enumerate()
                .filter_map(|(s, t)| t.map(|t| (max_abs(&t), s)))
                .fold((0.0, 0), |b, v| if v.0 > b.0 { v } else { b });
            Row {
                label: method.name().to_string(),
                tau,
                load_scale: (settings.tau_max / peak, at),
                infeasible: Vec::new(),
            }
        })
        .collect();
    rows.extend(rated_rows(path, settings)?);
    Ok(rows)
}

/// The rated rows of every path and their continuity check.
pub struct Report {
    /// The settings.
    pub settings: Settings,
    /// Per path: the four methods, rated min-max, preloaded.
    pub rows: Vec<Vec<Row>>,
    /// Per path: the steps of every row.
    pub steps: Vec<Vec<Steps>>,
    /// Per path: the steps of every row on the path sampled four times as densely (the
    /// original samples among them).
    pub refined: Vec<Vec<Steps>>,
    /// Per path: the load scale of the preloaded row with the signs alone (`P = 0`).
    pub signs_only: Vec<(f64, usize)>,
    /// Per path: samples where the internal-force pattern differs from the one at `c`.
    pub pattern_changes: Vec<usize>,
}

/// Computes the rated rows of `paths` (the circle and the line, in that order) with the
/// torques of `solved`.
///
/// # Errors
/// From [`rated_rows`].
pub fn report(paths: &[PathDef], solved: &[Solved], settings: Settings) -> Result<Report> {
    let mut all_rows = Vec::new();
    let mut steps_all = Vec::new();
    let mut refined = Vec::new();
    let mut signs_only = Vec::new();
    let mut pattern_changes = Vec::new();
    let unloaded = Settings { preload: 0.0, ..settings };
    for (path, solved) in paths.iter().zip(solved) {
        let path_rows = rows(path, solved, &settings)?;
        steps_all.push(path_rows.iter().map(|r| steps(path, &r.tau)).collect());
        all_rows.push(path_rows);

        let n = path.samples.len();
        let dense =
            if path.key == "circle" { circle(4 * n) } else { repeated_line(4 * (n / 4 - 1) + 1) };
        let dense_rows = rows(&dense, &super::solve(&dense)?, &settings)?;
        refined.push(dense_rows.iter().map(|r| steps(&dense, &r.tau)).collect());
        signs_only.push(rated_rows(path, &unloaded)?[1].load_scale);
        pattern_changes.push(
            path.samples
                .iter()
                .filter(|s| {
                    internal_force_signs(&Reference.jacobian(&s.x))
                        .is_none_or(|p| p[settings.pattern] != settings.signs)
                })
                .count(),
        );
    }
    Ok(Report { settings, rows: all_rows, steps: steps_all, refined, signs_only, pattern_changes })
}

fn dash(w: usize) -> String {
    format!("{:>w$}", "—")
}

/// The rated table, its notes and the centroid block.
///
/// # Errors
/// From [`centroid_block`].
pub fn table(paths: &[PathDef], report: &Report) -> Result<String> {
    let st = &report.settings;
    let v = st.tau_max;
    let mut t = String::new();
    let _ =
        writeln!(t, "Ratings: τmax = {v} N·mm on every actuator (conventions: docs/model.md §11)");
    let _ = writeln!(
        t,
        "u = max_i |τ_i| / τmax (peak over the samples a method holds); load scale = the largest \
         factor on the path's loads that every sample carries within the ratings"
    );
    let _ = writeln!(
        t,
        "step = the largest ‖τ_{{k+1}} − τ_k‖_∞ (N·mm) between consecutive samples with the same \
         load, after sample k; ÷ = how much smaller it is with 4× the samples"
    );
    let how = if st.chosen { "the one whose internal force stiffens K at c" } else { "as asked" };
    let _ = writeln!(
        t,
        "preloaded: s_i τ_i ≥ P = {} N·mm and |τ_i| ≤ τmax, least u; s = {} (internal-force \
         pattern {}, {how}), kept along both paths",
        st.preload,
        signs_label(&st.signs),
        st.pattern
    );
    let _ = writeln!(t);
    let _ = writeln!(
        t,
        "{:<7} {:<27} {:>7} {:>10} {:>8} {:>5} {:>6} {:>11}",
        "path", "method", "peak u", "load scale", "step", "at", "÷", "infeasible"
    );
    let _ = writeln!(t, "{}", "-".repeat(88));
    for (((p, rows), steps), refined) in
        paths.iter().zip(&report.rows).zip(&report.steps).zip(&report.refined)
    {
        for ((row, st), fine) in rows.iter().zip(steps).zip(refined) {
            let (step, at) = match st.same_load {
                Some((d, k)) => (format!("{d:>8.3}"), format!("{k:>5}")),
                None => (dash(8), dash(5)),
            };
            let ratio = match (st.same_load, fine.same_load) {
                (Some((d, _)), Some((e, _))) if e > 0.0 => format!("{:>6.2}", d / e),
                _ => dash(6),
            };
            let infeasible = if row.infeasible.is_empty() {
                dash(11)
            } else {
                format!("{:>11}", format!("{} of {}", row.infeasible.len(), row.tau.len()))
            };
            let peak = if row.tau.iter().any(Option::is_some) {
                format!("{:>7.4}", row.peak(v))
            } else {
                dash(7)
            };
            let _ = writeln!(
                t,
                "{:<7} {:<27} {peak} {:>10.4} {step} {at} {ratio} {infeasible}",
                p.key, row.label, row.load_scale.0
            );
        }
    }

    let mut notes = vec![
        "with equal ratings the rated min-max torques are the min-max torques (same u, same \
         steps); no distribution carries a larger load scale."
            .to_string(),
        "a step that shrinks about 4× with 4× the samples belongs to torques continuous along \
         the path; one that does not is a jump."
            .to_string(),
    ];
    for (((p, rows), steps), refined) in
        paths.iter().zip(&report.rows).zip(&report.steps).zip(&report.refined)
    {
        for ((row, st), fine) in rows.iter().zip(steps).zip(refined) {
            if let (Some((d, k)), Some((e, _))) = (st.same_load, fine.same_load) {
                if e > 0.5 * d {
                    notes.push(format!(
                        "{}: {} jumps by {d:.2} N·mm after sample {k} (still {e:.2} N·mm with 4× \
                         the samples).",
                        p.key, row.label
                    ));
                }
            }
        }
        let changes: Vec<String> = rows
            .iter()
            .zip(steps)
            .filter_map(|(r, s)| s.load_change.map(|(d, _)| format!("{} {d:.2}", r.label)))
            .collect();
        if !changes.is_empty() {
            notes.push(format!(
                "{}: where the load changes between passes every distribution's torques jump, as \
                 the load does (largest jumps, N·mm): {}.",
                p.key,
                changes.join(", ")
            ));
        }
    }
    for (((p, rows), &signs_only), &changes) in
        paths.iter().zip(&report.rows).zip(&report.signs_only).zip(&report.pattern_changes)
    {
        let pre = &rows[5];
        if !pre.infeasible.is_empty() {
            let count = |k: Infeasibility| pre.infeasible.iter().filter(|(_, c)| *c == k).count();
            notes.push(format!(
                "{}: the preload is infeasible at {} of {} samples (by the preload {}, by the \
                 ratings {}, by the two together {}); the path's load must shrink to {:.4} of \
                 itself (limited at sample {}); keeping the signs alone (P = 0) allows {:.4}.",
                p.key,
                pre.infeasible.len(),
                pre.tau.len(),
                count(Infeasibility::Preload),
                count(Infeasibility::Ratings),
                count(Infeasibility::PreloadAndRatings),
                pre.load_scale.0,
                pre.load_scale.1,
                signs_only.0,
            ));
        }
        if changes > 0 {
            notes.push(format!(
                "{}: at {changes} samples the internal-force pattern {} is not the one at c.",
                p.key, st.pattern
            ));
        }
    }
    let both =
        |r: &Vec<Row>| r[5].infeasible.iter().any(|(_, c)| *c == Infeasibility::PreloadAndRatings);
    if report.rows.iter().any(both) {
        let spreads: Vec<String> = paths
            .iter()
            .zip(&report.rows)
            .map(|(p, rows)| {
                let spread =
                    rows[3].tau.iter().flatten().map(|t| t.max() - t.min()).fold(0.0, f64::max);
                format!("{spread:.1} N·mm on the {}", p.key)
            })
            .collect();
        notes.push(format!(
            "why: the internal force n has components of one sign (at c, n ∝ (1, 1, 1)), so it \
             shifts every torque the same way and changes their spread max_i τ_i − min_i τ_i \
             little (at c not at all); torques of one sign within the ratings need a spread of \
             at most τmax − P, and the paper's loads spread the min-max torques by up to {}.",
            spreads.join(" and ")
        ));
    }
    let _ = writeln!(t, "\nNotes (ratings)");
    for note in &notes {
        t += &wrap(note, 100);
    }
    t += "\n";
    t += &centroid_block(st)?;
    Ok(t)
}

/// The numbers at the centroid: `ρ`, the feasible preload range of each pattern for the paper's
/// load, and how far the internal force raises `λ_min(K)`.
///
/// # Errors
/// A failed stiffness evaluation (none at `c`).
pub fn centroid_block(st: &Settings) -> Result<String> {
    let c = centroid();
    let j = Reference.jacobian(&c);
    let f = Vector2::new(1.0, 1.0);
    let v = st.tau_max;
    let ratings = st.ratings();
    let kv = Vector3::repeat(K_CENTROID);
    let mut t = String::new();
    let _ = writeln!(
        t,
        "At the centroid c = ({:.2}, {:.2}) mm: τmax = {v} N·mm each, k = {K_CENTROID:.0e} N·mm/rad, \
         F = [1, 1] N",
        c.x, c.y
    );
    let rho = wrench_inradius(&j, &ratings);
    let _ = writeln!(
        t,
        "  wrench inradius ρ = {rho:.4} N (held in every direction; worst-case min-max torque \
         τmax/ρ = {:.2} N·mm per N)",
        v / rho
    );
    let Some(patterns) = internal_force_signs(&j) else {
        bail!("R0 has no internal-force sign pattern at its centroid");
    };
    let lmin = |tau: &Vector3<f64>| eigenvalues(&Reference.stiffness(&c, tau, &kv))[0];
    let base = lmin(&min_max(&j, &f));
    let _ = writeln!(t, "  λ_min(K) at the min-max torques: {base:.6} N/mm");
    let rated = rated_min_max(&j, &f, &ratings);
    let _ = writeln!(
        t,
        "  rated min-max utilisation u = {:.4} (load margin {:.4})",
        rated.utilisation,
        rated.margin()
    );
    if rated.utilisation > 1.0 {
        let _ = writeln!(t, "  the load exceeds the ratings here: no preload, no stiffest torques");
        return Ok(t);
    }
    let free = Distributor::new(&Reference)
        .with_ratings(ratings)
        .stiffen(&c, &f, &kv, StiffnessTarget::MinEigenvalue)
        .context("stiffest at c within the ratings")?;
    let free_value = free.stiffness.expect("stiffen reports K").value;
    let _ = writeln!(
        t,
        "  stiffest within the ratings (no preload): λ_min(K) = {:.6} N/mm ({:+.2} %) at \
         τ = ({:.2}, {:.2}, {:.2}) N·mm",
        free_value,
        gain_pct(base, free_value),
        free.tau[0],
        free.tau[1],
        free.tau[2]
    );
    let pmax = patterns.map(|s| ratings::max_preload(&j, &f, v, s));
    let ranges: Vec<String> = patterns
        .iter()
        .zip(&pmax)
        .enumerate()
        .map(|(k, (s, p))| match p {
            Some(p) => format!("pattern {k} {}: 0 .. {p:.4} N·mm", signs_label(s)),
            None => format!("pattern {k} {}: none, not even the signs alone", signs_label(s)),
        })
        .collect();
    let _ = writeln!(t, "  feasible preload P (every actuator): {}", ranges.join("; "));
    for (k, (s, pmax)) in patterns.iter().zip(&pmax).enumerate() {
        let Some(pmax) = *pmax else { continue };
        let mut ps = vec![0.0, st.preload.min(pmax), pmax];
        ps.dedup();
        let mut parts = Vec::new();
        for p in ps {
            let limits = ratings::limits(v, *s, p);
            parts.push(
                match Distributor::new(&Reference)
                    .with_limits(limits)
                    .stiffen(&c, &f, &kv, StiffnessTarget::MinEigenvalue)
                    .map(|r| r.stiffness.expect("stiffen reports K").value)
                {
                    Ok(value) => {
                        format!("P = {p:.4}: {:.6} N/mm ({:+.2} %)", value, gain_pct(base, value))
                    }
                    Err(e) => format!("P = {p:.4}: {e}"),
                },
            );
        }
        let _ =
            writeln!(t, "  stiffest keeping pattern {k} {}: {}", signs_label(s), parts.join("; "));
    }
    if pmax.iter().all(|p| p.is_none_or(|p| st.preload > p)) {
        let _ = writeln!(
            t,
            "  (the rows' preload P = {} N·mm is outside the feasible range here)",
            st.preload
        );
    }
    Ok(t)
}

/// `(value − reference) / reference` in percent.
fn gain_pct(reference: f64, value: f64) -> f64 {
    100.0 * (value - reference) / reference.abs()
}

/// The per-sample CSV of the rated rows: each distribution's torques (empty where infeasible)
/// and utilisation.
pub fn csv(paths: &[PathDef], report: &Report) -> String {
    let mut out = String::from("path,index");
    let Some(first) = report.rows.first() else { return out + "\n" };
    for row in first {
        let m: String =
            row.label.split(' ').next().map(|w| w.replace('-', "_")).unwrap_or_default();
        let m = if row.label.starts_with("rated") { "rated_min_max".to_string() } else { m };
        let _ = write!(out, ",{m}_tau1,{m}_tau2,{m}_tau3,{m}_u");
    }
    out.push('\n');
    for (p, rows) in paths.iter().zip(&report.rows) {
        for i in 0..p.samples.len() {
            let _ = write!(out, "{},{i}", p.key);
            for row in rows {
                match row.tau[i] {
                    Some(t) => {
                        let u = max_abs(&t) / report.settings.tau_max;
                        let _ = write!(out, ",{},{},{},{u}", t[0], t[1], t[2]);
                    }
                    None => out += ",,,,",
                }
            }
            out.push('\n');
        }
    }
    out
}
