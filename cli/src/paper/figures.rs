//! The SVG figures of `kinegen paper`: the paper's Fig. 5 and Fig. 6 analogs per path, and the
//! stiffness figures (K against Ks along the circle, in total and their active parts).

use anyhow::Result;
use kinegen::nalgebra::Vector2;

use super::{PathDef, Solved, Stiffness, METHODS};
use crate::output::File;
use crate::plot::{self, Panel, Series, PALETTE};
use crate::robots::{centroid, Reference};

/// Figures (a), (b), (c) of the paper's Fig. 5 or 6 for one path.
pub(super) fn path_figures(path: &PathDef, solved: &Solved) -> Result<Vec<File>> {
    let along: Vec<f64> = path.samples.iter().map(|s| s.along).collect();
    let points: Vec<Vector2<f64>> = path.samples.iter().map(|s| s.x).collect();
    let mut drawn = points.clone();
    if path.key == "circle" {
        drawn.push(points[0]);
    }
    let poses: Vec<(Vector2<f64>, String)> = match path.key {
        "circle" => (0..4)
            .map(|q| {
                let s = &path.samples[q * points.len() / 4];
                (s.x, format!("chains at {:.0}°", s.along))
            })
            .collect(),
        _ => [150.0, 200.0, 250.0]
            .iter()
            .map(|&x| (Vector2::new(x, centroid().y), format!("chains at x = {x:.0} mm")))
            .collect(),
    };
    let n = path.figure;
    let robot = plot::robot_over_path(
        &format!("Fig. {n}(a) analog: {} path over R0", path.key),
        &Reference,
        &drawn,
        &poses,
    )?;
    let series = |f: &dyn Fn(usize, usize) -> f64| -> Vec<Series> {
        per_method(&|m| (0..along.len()).map(|s| (along[s], f(s, m))).collect())
    };
    let torque_panels: Vec<Panel> = (0..3)
        .map(|i| Panel {
            title: format!("actuator {}", i + 1),
            x_desc: path.along_desc.to_string(),
            y_desc: format!("τ{} (N·mm)", i + 1),
            series: series(&|s, m| solved.tau[s][m][i]),
            markers: path.markers.clone(),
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
        series: series(&|s, m| solved.metric(s, m)),
        markers: path.markers.clone(),
    };
    let metric = plot::line_chart(
        &format!("Fig. {n}(c) analog: max torque on the {} path", path.key),
        &[metric_panel],
        900,
        380,
    )?;
    let key = path.key;
    Ok(vec![
        File::text(format!("fig{n}a_{key}_path.svg"), robot),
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
        });
    }
    panels.push(Panel {
        title: "relative gap log10(‖Ks − K‖ / ‖K‖)".to_string(),
        x_desc: path.along_desc.to_string(),
        y_desc: "log10 gap".to_string(),
        series: stiff
            .iter()
            .enumerate()
            .map(|(i, st)| Series {
                label: format!("gap at k = {:.0e}", st.k),
                color: PALETTE[2 + i],
                dashed: false,
                points: along.iter().zip(&st.gap).map(|(&a, g)| (a, g.log10())).collect(),
            })
            .collect(),
        markers: Vec::new(),
    });
    plot::line_chart("Stiffness along the circle: exact K vs the paper's Ks", &panels, 900, 300)
}

/// The active (torque-dependent) parts of K and Ks along the circle, `K − Jᵀ diag(k) J` and
/// `Ks − Jᵀ diag(k) J` (both independent of `k`), by their eigenvalues: with the min-norm
/// torques for F = [1, 1] N, and with a pure null-space preload. The totals of the other figure
/// overlap because the passive part they share dominates; here the paper's model is seen to
/// differ (docs/model.md §3).
pub(super) fn active_stiffness(path: &PathDef, solved: &Solved) -> Result<String> {
    use kinegen::distribution::null_vector;
    use kinegen::nalgebra::Vector3;
    use kinegen::ParallelRobot;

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
        });
    }
    plot::line_chart(
        "Active stiffness along the circle: K − Jᵀ diag(k) J vs Ks − Jᵀ diag(k) J",
        &panels,
        900,
        300,
    )
}

/// One series per distribution method, in table order and colours, with the points `f(m)`.
pub(super) fn per_method(f: &dyn Fn(usize) -> Vec<(f64, f64)>) -> Vec<Series> {
    METHODS
        .iter()
        .enumerate()
        .map(|(m, (_, label))| Series {
            label: (*label).to_string(),
            color: PALETTE[m],
            dashed: false,
            points: f(m),
        })
        .collect()
}
