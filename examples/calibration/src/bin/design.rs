//! A design gradient (docs/model.md §13): move R0's link lengths downhill on the peak exact
//! min-max torque over the paper's circle (diameter 100 mm about the centroid, 360 samples,
//! F = [1, 1] N), keeping each chain's reach `a_i + b_i = 400` mm and each length within 10 % of
//! the drawing's 200 mm. Without the bounds the descent simply shortens proximal links (a shorter
//! arm needs less torque for the same force, and pays for it in speed: `θ̇ = J ẋ` grows).
//!
//! The gradient comes from `jacobian_parameter_derivative` by the envelope theorem: at a
//! min-max solution `τ` with peak `t`, `∂t/∂p_j = −τᵀ (∂J/∂p_j) μ`, where `μ` is the multiplier of
//! the balance `Jᵀτ = F` (for three chains and two active actuators, `μ ∝ perp(J_l)` of the
//! inactive row `l`, scaled so the active multipliers sum to 1). The peak over the circle is the
//! largest sample's, so its gradient is that sample's. The example checks the gradient against
//! central differences of the objective before descending.
//!
//! Run with `cargo run --release -p calibration --bin design`.

use calibration::{Arm, CENTROID};
use kinegen::distribution::kernel::min_max;
use kinegen::nalgebra::{SVector, Vector2};
use kinegen::{ParallelRobot, Parameterized};

/// The design variables: the six link lengths among `Arm`'s twelve parameters.
const LENGTHS: [usize; 6] = [2, 3, 6, 7, 10, 11];
const SAMPLES: usize = 360;

/// The peak `max_k max_i |τ_i|` over the circle (N·mm), the sample where it is reached, and the
/// min-max torques there.
fn peak(robot: &Arm) -> (f64, usize, SVector<f64, 3>) {
    let f = Vector2::new(1.0, 1.0);
    let mut best = (f64::NEG_INFINITY, 0, SVector::zeros());
    for k in 0..SAMPLES {
        let x = circle(k);
        let tau = min_max(&robot.jacobian(&x), &f);
        let t = tau.amax();
        // An unreachable sample (NaN) makes the whole design infeasible: it sticks as the peak.
        if t.is_nan() || t > best.0 {
            best = (t, k, tau);
        }
    }
    best
}

fn circle(k: usize) -> Vector2<f64> {
    let t = std::f64::consts::TAU * k as f64 / SAMPLES as f64;
    Vector2::new(CENTROID[0] + 50.0 * t.cos(), CENTROID[1] + 50.0 * t.sin())
}

/// `∂(peak)/∂p` over all twelve parameters, by the envelope theorem at the peak sample.
fn gradient(robot: &Arm) -> SVector<f64, 12> {
    let (t, k, tau) = peak(robot);
    let x = circle(k);
    let j = robot.jacobian(&x);
    // The inactive row: the actuator furthest below the peak.
    let l = (0..3).min_by(|&a, &b| tau[a].abs().total_cmp(&tau[b].abs())).unwrap_or(0);
    let perp = Vector2::new(-j[(l, 1)], j[(l, 0)]);
    let scale: f64 =
        (0..3).filter(|&i| i != l).map(|i| tau[i].signum() * j.row(i).transpose().dot(&perp)).sum();
    let mu = perp / scale;
    debug_assert!(tau[l].abs() < t * (1.0 - 1e-9), "two active actuators");
    let dj = robot.jacobian_parameter_derivative(&x);
    SVector::from_fn(|p, _| -(tau.transpose() * dj[p] * mu)[0])
}

/// The gradient with each chain's `(a_i, b_i)` pair moved along `(1, −1)` only, so `a_i + b_i`
/// stays fixed.
fn along_reach(g: &SVector<f64, 12>) -> SVector<f64, 12> {
    let mut d = SVector::zeros();
    for c in 0..3 {
        let (ia, ib) = (LENGTHS[2 * c], LENGTHS[2 * c + 1]);
        let half = 0.5 * (g[ia] - g[ib]);
        d[ia] = half;
        d[ib] = -half;
    }
    d
}

fn shifted(robot: &Arm, d: &SVector<f64, 12>, step: f64) -> Arm {
    let mut r = *robot;
    r.set_parameters(&(robot.parameters() + d * step));
    r
}

/// `robot` moved by `step` along `d`, then each proximal length clamped to [180, 220] mm with its
/// distal length following (a projection onto the feasible designs).
fn projected(robot: &Arm, d: &SVector<f64, 12>, step: f64) -> Arm {
    let mut r = shifted(robot, d, step);
    for c in 0..3 {
        r.a[c] = r.a[c].clamp(180.0, 220.0);
        r.b[c] = 400.0 - r.a[c];
    }
    r
}

fn main() {
    let mut robot = Arm::nominal();
    let start = peak(&robot).0;
    println!("R0, exact min-max along the circle, F = [1, 1] N: peak {start:.4} N·mm");

    // The gradient against central differences of the objective (h = 1e-4 mm; the peak sample
    // does not change over so small a step).
    let g = gradient(&robot);
    println!("{:<10} {:>14} {:>14}", "length", "∂peak/∂p", "differences");
    let mut worst: f64 = 0.0;
    for &p in &LENGTHS {
        let mut e = SVector::<f64, 12>::zeros();
        e[p] = 1.0;
        let h = 1e-4;
        let numeric =
            (peak(&shifted(&robot, &e, h)).0 - peak(&shifted(&robot, &e, -h)).0) / (2.0 * h);
        worst = worst.max((g[p] - numeric).abs() / numeric.abs().max(1e-3));
        println!("{:<10} {:>14.6} {:>14.6}", Arm::parameter_names()[p], g[p], numeric);
    }
    println!("largest relative difference: {worst:.1e}");
    if worst > 1e-6 {
        eprintln!("the gradient disagrees with the differences of the objective");
        std::process::exit(1);
    }

    // Steepest descent with backtracking: halve the step until the peak drops.
    let mut step = 5.0;
    let mut value = start;
    for _ in 0..60 {
        let d = along_reach(&gradient(&robot));
        let norm = d.norm();
        if norm < 1e-9 {
            break;
        }
        let direction = -d / norm;
        loop {
            let trial = projected(&robot, &direction, step);
            let v = peak(&trial).0;
            if v < value {
                robot = trial;
                value = v;
                step *= 1.5;
                break;
            }
            step *= 0.5;
            if step < 1e-6 {
                break;
            }
        }
        if step < 1e-6 {
            break;
        }
    }
    println!("after descent: peak {value:.4} N·mm ({:+.2} %)", 100.0 * (value - start) / start);
    println!("{:<8} {:>10} {:>10}", "chain", "a (mm)", "b (mm)");
    for c in 0..3 {
        println!("A{:<7} {:>10.3} {:>10.3}", c + 1, robot.a[c], robot.b[c]);
    }
}
