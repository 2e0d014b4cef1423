//! `kinegen paper`'s ceiling, active-stiffness and internal-torque lines against numbers computed
//! here from their definitions, and `--search` on a few robots (deterministic for a seed).

use std::process::Command;

use kinegen::distribution::kernel::{min_max, min_norm, null_vector, paper_weighted};
use kinegen::nalgebra::{Matrix2, Vector2, Vector3};
use kinegen::ParallelRobot;

// R0 of docs/model.md §6 from the runtime, not through the CLI's code.
use kinegen::reference::R0;

const C: Vector2<f64> = Vector2::new(200.0, 115.47005383792515);

fn circle() -> Vec<Vector2<f64>> {
    (0..360)
        .map(|k| {
            C + 50.0
                * Vector2::new(f64::from(k).to_radians().cos(), f64::from(k).to_radians().sin())
        })
        .collect()
}

/// The printed text with every run of whitespace made one space (the notes are word-wrapped).
fn run(args: &[&str]) -> String {
    let dir = tempfile::tempdir().expect("tempdir");
    let output = Command::new(env!("CARGO_BIN_EXE_kinegen"))
        .arg("paper")
        .args(args)
        .arg("--out")
        .arg(dir.path())
        .output()
        .expect("the binary runs");
    let stdout = String::from_utf8(output.stdout).expect("utf-8 stdout");
    assert!(output.status.success(), "{stdout}\n{}", String::from_utf8_lossy(&output.stderr));
    stdout.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// `K − Jᵀ diag(k) J = Σ_i τ_i ∂(J_iᵀ)/∂x` from the Hessians of `θ_i`.
fn active_exact(x: &Vector2<f64>, tau: &Vector3<f64>) -> Matrix2<f64> {
    let h = R0.hessian(x);
    Matrix2::from_fn(|p, k| (0..3).map(|i| tau[i] * h[k][(i, p)]).sum())
}

/// `Ks − Jᵀ diag(k) J = Σ_i τ_i/(r_i b_i) s_i⊥ s_i⊥ᵀ`, `b_i = 200` mm.
fn active_screw(x: &Vector2<f64>, tau: &Vector3<f64>) -> Matrix2<f64> {
    let (s, r) = (R0.distal_directions(x), R0.moment_arms(x));
    (0..3).fold(Matrix2::zeros(), |acc, i| {
        let perp = Vector2::new(-s[i].y, s[i].x);
        acc + perp * perp.transpose() * (tau[i] / (r[i] * 200.0))
    })
}

fn mean_max(v: &[f64]) -> (f64, f64) {
    (v.iter().sum::<f64>() / v.len() as f64, v.iter().copied().fold(0.0, f64::max))
}

#[test]
fn ceiling_active_stiffness_and_internal_torque_are_what_the_definitions_give() {
    let text = run(&[]);

    // Ceiling: the min-max peak against min-norm's and weighted's, per path.
    let mut circle_peaks = [0.0f64; 3];
    for x in circle() {
        let (j, f) = (R0.jacobian(&x), Vector2::new(1.0, 1.0));
        for (p, t) in
            circle_peaks.iter_mut().zip([min_norm(&j, &f), paper_weighted(&j, &f), min_max(&j, &f)])
        {
            *p = p.max(t.amax());
        }
    }
    let g = |a: f64, b: f64| 100.0 * (a - b) / a;
    let (mn, w) = (g(circle_peaks[0], circle_peaks[2]), g(circle_peaks[1], circle_peaks[2]));
    assert!((mn - 21.57).abs() < 0.005 && (w - 6.16).abs() < 0.005, "{mn} {w}");
    assert!(
        text.contains(
            "at most 21.57 % / 16.88 % below min-norm and 6.16 % / 2.54 % below weighted"
        ),
        "{text}"
    );

    // Active parts along the circle.
    let err = |tau: &dyn Fn(&Vector2<f64>) -> Vector3<f64>| -> Vec<f64> {
        circle()
            .iter()
            .map(|x| {
                let t = tau(x);
                let (k, ks) = (active_exact(x, &t), active_screw(x, &t));
                (ks - k).norm() / k.norm()
            })
            .collect()
    };
    let (lm, lx) = mean_max(&err(&|x| min_norm(&R0.jacobian(x), &Vector2::new(1.0, 1.0))));
    let (pm, px) = mean_max(&err(&|x| {
        let n = null_vector(&R0.jacobian(x));
        n / n.norm() * 100.0
    }));
    assert!((lm - 0.498).abs() < 0.002 && (lx - 0.738).abs() < 0.002, "{lm} {lx}");
    assert!((pm - 0.617).abs() < 0.002 && (px - 0.632).abs() < 0.002, "{pm} {px}");
    let line = format!(
        "mean {:.1} %, max {:.1} % with the min-norm torques; mean {:.1} %, max {:.1} % with the null-space preload",
        100.0 * lm,
        100.0 * lx,
        100.0 * pm,
        100.0 * px
    );
    assert!(text.contains(&line), "{line}\n{text}");

    // Internal torque τ_l,i = r_i: its part outside ker Jᵀ is J (JᵀJ)⁻¹ Jᵀ τ_l.
    let off: Vec<f64> = circle()
        .iter()
        .map(|x| {
            let (j, t) = (R0.jacobian(x), R0.moment_arms(x));
            let jt = j.transpose();
            (j * (jt * j).try_inverse().expect("regular") * (jt * t)).norm() / t.norm()
        })
        .collect();
    let (om, ox) = mean_max(&off);
    let line = format!(
        "on the circle {:.1} % of it lies outside (mean; max {:.1} %)",
        100.0 * om,
        100.0 * ox
    );
    assert!(text.contains(&line), "{line}\n{text}");
    let sum: Vector2<f64> = R0.distal_directions(&C).iter().sum();
    assert!(sum.norm() < 1e-12, "the lines are 120° apart at c");
}

#[test]
fn search_is_deterministic_and_reports_every_gain() {
    let a = run(&["--search", "6", "--seed", "7"]);
    let b = run(&["--search", "6", "--seed", "7"]);
    let block = |t: &str| {
        t[t.find("Search:").expect("search block")..t.find("wrote").expect("files")].to_string()
    };
    assert_eq!(block(&a), block(&b));
    let a = block(&a);
    assert!(a.starts_with("Search: 6 random robots (seed 7;"), "{a}");
    for label in
        ["circle vs min-norm", "line vs min-norm", "circle vs weighted", "line vs weighted"]
    {
        assert!(a.contains(label), "{label}: {a}");
    }
    assert!(a.contains("of 6 ("), "{a}");
    let c = block(&run(&["--search", "6", "--seed", "8"]));
    assert_ne!(a, c.replace("seed 8", "seed 7"), "another seed draws other robots");
}
