//! The SVG figures of `kinegen paper`: the paper's Fig. 5 and Fig. 6 analogs per path, and the
//! stiffness figures (K against Ks along the circle, in total and their active parts).

use anyhow::Result;
use kinegen::nalgebra::{SVector, Vector2};
use kinegen::ParallelRobot;

use super::{PathDef, Sample, Solved, Stiffness, METHODS};
use crate::output::File;
use crate::plot::{self, Panel, Series, PALETTE};
use crate::robots::Reference;

/// Figures (a), (b), (c) of the paper's Fig. 5 or 6 for one path of R0.
pub(super) fn path_figures(path: &PathDef, solved: &Solved) -> Result<Vec<File>> {
    robot_path_figures(&Reference, "R0", path, &[0, 1, 2, 3], &|s, m| {
        solved.tau[s][m].as_slice().to_vec()
    })
}

/// Figures (a), (b), (c) of the paper's Fig. 5 or 6 for one path of `robot` (named `label`),
/// with the torques `tau(sample, method)` (N·mm) of the `methods` (indices into [`METHODS`]).
///
/// # Errors
/// A plotters drawing error.
pub(super) fn robot_path_figures<R, const N: usize, const M: usize>(
    robot: &R,
    label: &str,
    path: &PathDef,
    methods: &[usize],
    tau: &dyn Fn(usize, usize) -> Vec<f64>,
) -> Result<Vec<File>>
where
    R: ParallelRobot<N, M>,
{
    let along: Vec<f64> = path.samples.iter().map(|s| s.along).collect();
    let points: Vec<Vector2<f64>> = path.samples.iter().map(|s| s.x).collect();
    let mut drawn = points.clone();
    if path.key == "circle" {
        drawn.push(points[0]);
    }
    let at = |s: &Sample| SVector::<f64, M>::from_fn(|i, _| [s.x.x, s.x.y, 0.0][i]);
    let poses: Vec<(SVector<f64, M>, String)> = match path.key {
        "circle" => (0..4)
            .map(|q| {
                let s = &path.samples[q * points.len() / 4];
                (at(s), format!("chains at {:.0}°", s.along))
            })
            .collect(),
        _ => {
            let (first, last) = (path.samples[0].x, path.samples[path.samples.len() / 4 - 1].x);
            [first, 0.5 * (first + last), last]
                .iter()
                .map(|p| {
                    let x = SVector::<f64, M>::from_fn(|i, _| [p.x, p.y, 0.0][i]);
                    (x, format!("chains at x = {} mm", plot::number_with(p.x, 1)))
                })
                .collect()
        }
    };
    let n = path.figure;
    let figure_a = plot::robot_over_path(
        &format!("Fig. {n}(a) analog: {} path over {label}", path.key),
        robot,
        &drawn,
        &poses,
    )?;
    let series = |f: &dyn Fn(usize, usize) -> f64| -> Vec<Series> {
        per_method(methods, &|m| (0..along.len()).map(|s| (along[s], f(s, m))).collect())
    };
    let torque_panels: Vec<Panel> = (0..N)
        .map(|i| Panel {
            title: format!("actuator {}", i + 1),
            x_desc: path.along_desc.to_string(),
            y_desc: format!("τ{} (N·mm)", i + 1),
            series: series(&|s, m| tau(s, m)[i]),
            markers: path.markers.clone(),
            x_axis: path.axis.clone(),
            y_log: false,
        })
        .collect();
    let torques = plot::line_chart(
        &format!("Fig. {n}(b) analog: actuator torques on the {} path", path.key),
        &torque_panels,
        900,
        300,
    )?;
    let metric_panel = Panel {
        title: "m(x) = max_i |τ_i| per method".to_string(),
        x_desc: path.along_desc.to_string(),
        y_desc: "m(x) (N·mm)".to_string(),
        series: series(&|s, m| tau(s, m).iter().fold(0.0, |a, t| f64::max(a, t.abs()))),
        markers: path.markers.clone(),
        x_axis: path.axis.clone(),
        y_log: false,
    };
    let metric = plot::line_chart(
        &format!("Fig. {n}(c) analog: max torque on the {} path", path.key),
        &[metric_panel],
        900,
        380,
    )?;
    let key = path.key;
    Ok(vec![
        File::text(format!("fig{n}a_{key}_path.svg"), figure_a),
        File::text(format!("fig{n}b_{key}_torques.svg"), torques),
        File::text(format!("fig{n}c_{key}_max_torque.svg"), metric),
    ])
}

/// Eigenvalues of K and Ks along the circle per stiffness, and their relative gap.
pub(super) fn stiffness(path: &PathDef, stiff: &[Stiffness]) -> Result<String> {
    let along: Vec<f64> = path.samples.iter().map(|s| s.along).collect();
    let mut panels = Vec::new();
    for st in stiff {
        let mut series = Vec::new();
        for (e, name) in [(0, "λmin"), (1, "λmax")] {
            series.push(Series {
                label: format!("{name} of K (exact)"),
                color: PALETTE[e],
                dashed: false,
                points: along.iter().zip(&st.exact).map(|(&a, v)| (a, v[e])).collect(),
            });
            series.push(Series {
                label: format!("{name} of Ks (paper Eq. 7)"),
                color: PALETTE[e],
                dashed: true,
                points: along.iter().zip(&st.screw).map(|(&a, v)| (a, v[e])).collect(),
            });
        }
        let max_gap = st.gap.iter().copied().fold(0.0, f64::max);
        let overlap = if max_gap < 1e-2 { " (K and Ks overlap)" } else { "" };
        panels.push(Panel {
            title: format!("k = {:.0e} N·mm/rad, τ = min-norm for F = [1, 1] N{overlap}", st.k),
            x_desc: path.along_desc.to_string(),
            y_desc: "eigenvalue (N/mm)".to_string(),
            series,
            markers: Vec::new(),
            x_axis: path.axis.clone(),
            y_log: false,
        });
    }
    panels.push(Panel {
        title: "relative gap ‖Ks − K‖ / ‖K‖ (log scale)".to_string(),
        x_desc: path.along_desc.to_string(),
        y_desc: "‖Ks − K‖ / ‖K‖".to_string(),
        series: stiff
            .iter()
            .enumerate()
            .map(|(i, st)| Series {
                label: format!("gap at k = {:.0e}", st.k),
                color: PALETTE[2 + i],
                dashed: false,
                points: along.iter().zip(&st.gap).map(|(&a, g)| (a, *g)).collect(),
            })
            .collect(),
        markers: Vec::new(),
        x_axis: path.axis.clone(),
        y_log: true,
    });
    plot::line_chart("Stiffness along the circle: exact K vs the paper's Ks", &panels, 900, 300)
}

/// The active (torque-dependent) parts of K and Ks along the circle, `K − Jᵀ diag(k) J` and
/// `Ks − Jᵀ diag(k) J` (both independent of `k`), by their eigenvalues: with the min-norm
/// torques for F = [1, 1] N, and with a pure null-space preload. The totals of the other figure
/// overlap because the passive part they share dominates; here the paper's model is seen to
/// differ (docs/model.md §3).
pub(super) fn active_stiffness(path: &PathDef, solved: &Solved) -> Result<String> {
    use kinegen::distribution::kernel::null_vector;
    use kinegen::nalgebra::Vector3;

    let along: Vec<f64> = path.samples.iter().map(|s| s.along).collect();
    let zero = Vector3::zeros();
    let preload = |s: usize| -> Result<Vector3<f64>> {
        let n = null_vector(&Reference.try_jacobian(&path.samples[s].x)?);
        Ok(n / n.norm() * super::active::PRELOAD)
    };
    // A panel's title and the torques at each sample.
    type Torques<'a> = Box<dyn Fn(usize) -> Result<Vector3<f64>> + 'a>;
    let cases: [(String, Torques<'_>); 2] = [
        ("τ = min-norm for F = [1, 1] N".to_string(), Box::new(|s| Ok(solved.tau[s][0]))),
        (
            format!("τ = n/‖n‖ · {:.0} N·mm, a pure null-space preload", super::active::PRELOAD),
            Box::new(preload),
        ),
    ];
    let mut panels = Vec::new();
    for (title, tau) in &cases {
        let (mut exact, mut screw) = (Vec::new(), Vec::new());
        for (s, sample) in path.samples.iter().enumerate() {
            let t = tau(s)?;
            exact.push(super::eigenvalues(&Reference.try_stiffness(&sample.x, &t, &zero)?));
            screw.push(super::eigenvalues(&Reference.try_screw_stiffness(&sample.x, &t, &zero)?));
        }
        let mut series = Vec::new();
        for (e, name) in [(0, "λmin"), (1, "λmax")] {
            series.push(Series {
                label: format!("{name} of K's active part (exact)"),
                color: PALETTE[e],
                dashed: false,
                points: along.iter().zip(&exact).map(|(&a, v)| (a, v[e])).collect(),
            });
            series.push(Series {
                label: format!("{name} of Ks's active part (paper Eq. 7)"),
                color: PALETTE[e],
                dashed: true,
                points: along.iter().zip(&screw).map(|(&a, v)| (a, v[e])).collect(),
            });
        }
        panels.push(Panel {
            title: title.clone(),
            x_desc: path.along_desc.to_string(),
            y_desc: "eigenvalue (N/mm)".to_string(),
            series,
            markers: Vec::new(),
            x_axis: path.axis.clone(),
            y_log: false,
        });
    }
    plot::line_chart(
        "Active stiffness along the circle: K − Jᵀ diag(k) J vs Ks − Jᵀ diag(k) J",
        &panels,
        900,
        300,
    )
}

/// One series per distribution method of `methods` (indices into [`METHODS`]), in table order
/// and colours, with the points `f(m)`.
pub(super) fn per_method(methods: &[usize], f: &dyn Fn(usize) -> Vec<(f64, f64)>) -> Vec<Series> {
    methods
        .iter()
        .map(|&m| Series {
            label: METHODS[m].1.to_string(),
            color: PALETTE[m],
            dashed: false,
            points: f(m),
        })
        .collect()
}
