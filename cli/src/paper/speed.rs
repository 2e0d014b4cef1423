//! `kinegen paper --speed`: the paper's circle at increasing speed, on R0 with moving masses
//! (`kinegen::reference::LoadedR0`: 0.15 kg aluminium links of 200 mm with a rod's inertia, a
//! 0.5 kg payload). The actuators balance `W = W_dyn + F` (docs/model.md §12) with the static
//! load `F = [1, 1]` N of the paper; each method's peak `max_i |τ_i|` grows with the speed.

use std::fmt::Write as _;

use anyhow::{Context, Result};
use kinegen::distribution::kernel::max_abs;
use kinegen::motion::distribute_in_motion;
use kinegen::nalgebra::{Vector2, Vector3};
use kinegen::reference::LoadedR0;

use super::{PathDef, METHODS};
use crate::output::File;
use crate::plot::{self, Panel, XAxis};

/// Lap periods (s), from at rest (an infinite period: the static problem) to fast.
pub const PERIODS: [f64; 6] = [f64::INFINITY, 4.0, 2.0, 1.0, 0.5, 0.25];

/// One lap at one period: the torques of every method at every sample.
pub struct Lap {
    /// The lap period (s).
    pub period: f64,
    /// The end-effector speed (mm/s), constant along the circle.
    pub speed: f64,
    /// `tau[s][m]`: sample `s`, method `METHODS[m]` (N·mm).
    pub tau: Vec<[Vector3<f64>; 4]>,
}

impl Lap {
    /// The peak of `max_i |τ_i|` per method.
    pub fn peaks(&self) -> [f64; 4] {
        let mut peak = [0.0f64; 4];
        for row in &self.tau {
            for (p, t) in peak.iter_mut().zip(row) {
                *p = p.max(max_abs(t));
            }
        }
        peak
    }
}

/// Runs the circle `path` (its samples taken as a lap at constant angular rate) at `period`.
///
/// # Errors
/// The first sample a method fails on.
pub fn lap(path: &PathDef, period: f64) -> Result<Lap> {
    let omega = std::f64::consts::TAU / period;
    let centre = path.samples.iter().map(|s| s.x).sum::<Vector2<f64>>() / path.samples.len() as f64;
    let mut tau = Vec::with_capacity(path.samples.len());
    for (k, sample) in path.samples.iter().enumerate() {
        // x = c + r(cos ωt, sin ωt): ẋ = ω perp(x − c), ẍ = −ω² (x − c).
        let rel = sample.x - centre;
        let xd = omega * Vector2::new(-rel.y, rel.x);
        let xdd = -omega * omega * rel;
        let mut row = [Vector3::zeros(); 4];
        for (slot, (method, _)) in row.iter_mut().zip(METHODS) {
            *slot = distribute_in_motion(&LoadedR0, &sample.x, &xd, &xdd, &sample.f, method)
                .map(|d| d.tau)
                .with_context(|| format!("circle at period {period} s, sample {k}, {method}"))?;
        }
        tau.push(row);
    }
    let radius = (path.samples[0].x - centre).norm();
    Ok(Lap { period, speed: omega * radius, tau })
}

/// The table of peaks per period and method.
pub fn table(laps: &[Lap]) -> String {
    let mut t = String::new();
    let _ = writeln!(
        t,
        "The circle in motion on R0 with masses (links 0.15 kg, I = 500 kg·mm², payload 0.5 kg, \
         no gravity), F = [1, 1] N"
    );
    let _ = writeln!(
        t,
        "peak of max_i |τ_i| (N·mm) per lap period; in () the growth over the static peak"
    );
    let _ = write!(t, "{:>8} {:>10}", "period", "speed");
    for (method, _) in METHODS {
        let _ = write!(t, " {:>20}", method.name());
    }
    let _ = writeln!(t);
    let base = laps.first().map(Lap::peaks).unwrap_or_default();
    for lap in laps {
        if lap.period.is_finite() {
            let _ = write!(t, "{:>6.2} s {:>6.0} mm/s", lap.period, lap.speed);
        } else {
            let _ = write!(t, "{:>8} {:>6.0} mm/s", "at rest", lap.speed);
        }
        for (m, p) in lap.peaks().iter().enumerate() {
            let _ = write!(t, " {:>9.2} ({:>6.2}×)", p, p / base[m]);
        }
        let _ = writeln!(t);
    }
    t
}

/// The CSV of every lap: period, sample, each method's torques and max.
pub fn csv(path: &PathDef, laps: &[Lap]) -> String {
    let mut out = String::from("period_s,index,angle_deg");
    for (method, _) in METHODS {
        let m = method.name().replace('-', "_");
        let _ = write!(out, ",{m}_tau1,{m}_tau2,{m}_tau3,{m}_max");
    }
    out.push('\n');
    for lap in laps {
        for (i, (sample, row)) in path.samples.iter().zip(&lap.tau).enumerate() {
            let _ = write!(out, "{},{i},{}", lap.period, sample.along);
            for t in row {
                let _ = write!(out, ",{},{},{},{}", t[0], t[1], t[2], max_abs(t));
            }
            out.push('\n');
        }
    }
    out
}

/// The peaks against speed, and `max_i |τ_i|` along the fastest lap.
pub fn figures(path: &PathDef, laps: &[Lap]) -> Result<Vec<File>> {
    let series = super::figures::per_method;
    let peaks = Panel {
        title: "peak of max_i |τ_i| along the circle".to_string(),
        x_desc: "end-effector speed (mm/s)".to_string(),
        y_desc: "peak (N·mm)".to_string(),
        series: series(&[0, 1, 2, 3], &|m| laps.iter().map(|l| (l.speed, l.peaks()[m])).collect()),
        markers: Vec::new(),
        x_axis: XAxis::Plain,
        y_log: false,
    };
    let growth = plot::line_chart(
        "The circle in motion: peak torque against speed (R0 with masses, F = [1, 1] N)",
        &[peaks],
        900,
        380,
    )?;
    let Some(fast) = laps.last() else { return Ok(vec![File::text("speed_peaks.svg", growth)]) };
    let along: Vec<f64> = path.samples.iter().map(|s| s.along).collect();
    let lap = Panel {
        title: format!("max_i |τ_i| per method, lap of {} s ({:.0} mm/s)", fast.period, fast.speed),
        x_desc: path.along_desc.to_string(),
        y_desc: "max_i |τ_i| (N·mm)".to_string(),
        series: series(&[0, 1, 2, 3], &|m| {
            along.iter().zip(&fast.tau).map(|(&a, row)| (a, max_abs(&row[m]))).collect()
        }),
        markers: Vec::new(),
        x_axis: path.axis.clone(),
        y_log: false,
    };
    let torque_panels: Vec<Panel> = (0..3)
        .map(|i| Panel {
            title: format!("actuator {}", i + 1),
            x_desc: path.along_desc.to_string(),
            y_desc: format!("τ{} (N·mm)", i + 1),
            series: series(&[0, 1, 2, 3], &|m| {
                along.iter().zip(&fast.tau).map(|(&a, row)| (a, row[m][i])).collect()
            }),
            markers: Vec::new(),
            x_axis: path.axis.clone(),
            y_log: false,
        })
        .collect();
    let mut panels = vec![lap];
    panels.extend(torque_panels);
    let fast_lap =
        plot::line_chart("The fastest lap: torques along the circle", &panels, 900, 300)?;
    Ok(vec![File::text("speed_peaks.svg", growth), File::text("speed_fast_lap.svg", fast_lap)])
}
