//! From the encoders to the pose, in a control loop (docs/model.md §10).
//!
//! R1 (the 3-RRR of `kinegen::reference`) tracks a moving target at 1 kHz. Each tick the
//! controller reads the encoders (17-bit, quantised), estimates the platform pose with **one**
//! generated `forward_step` from the last estimate, and commands joint velocities `θ̇ = J ẋ`
//! towards the target. The plant is simulated with the checked `forward::solve`. At start-up the
//! controller has no last pose: `forward::assembly_modes` lists every pose that closes the loops
//! at the first reading, and it takes the declared mode nearest the home pose.
//!
//! `cargo run -p kinegen --example track_target`

use std::f64::consts::TAU;

use std::error::Error;

use kinegen::forward::{assembly_modes, solve};
use kinegen::nalgebra::{SVector, Vector3};
use kinegen::reference::R1;
use kinegen::ParallelRobot;

/// Encoder resolution: 2^17 counts per turn (rad per count).
const COUNT: f64 = TAU / 131_072.0;

/// What a 17-bit encoder reports for the angle `theta` (rad).
fn read_encoders(theta: &SVector<f64, 3>) -> SVector<f64, 3> {
    theta.map(|t| (t / COUNT).round() * COUNT)
}

/// The target pose at time `t` (s): a 30 mm circle about home while turning ±10°.
fn target(t: f64) -> Vector3<f64> {
    Vector3::new(30.0 * (t.cos() - 1.0), 30.0 * t.sin(), 10f64.to_radians() * (0.5 * t).sin())
}

fn main() -> Result<(), Box<dyn Error>> {
    let dt = 1e-3; // s
    let gain = 40.0; // 1/s: the platform closes 40 % of its error in 10 ms
                     // The actuators start where they put the platform at home.
    let mut theta = R1.inverse_kinematics(&Vector3::zeros());
    let mut truth = Vector3::zeros();

    // Start-up: every assembly mode at the first reading; R1 has two here (home and one turned
    // by −83°), both with the declared elbows. Take the declared one nearest home.
    let modes = assembly_modes(&R1, &read_encoders(&theta))?;
    println!("start-up: {} assembly modes", modes.len());
    for m in &modes {
        println!("  {:?} declared: {}", m.pose.as_slice(), m.declared);
    }
    let mut estimate = modes
        .iter()
        .filter(|m| m.declared)
        .min_by(|a, b| a.pose.norm().total_cmp(&b.pose.norm()))
        .map(|m| m.pose)
        .ok_or("no declared mode at the first reading")?;

    let (mut worst_estimate, mut worst_tracking) = (0.0f64, 0.0f64);
    for tick in 1..=5000 {
        let t = tick as f64 * dt;
        // Forward kinematics, once per tick: one Gauss–Newton step from the last estimate.
        estimate = R1.forward_step(&read_encoders(&theta), &estimate);
        // Control: joint velocities that move the platform towards the target.
        let velocity = gain * (target(t) - estimate);
        theta += R1.jacobian(&estimate) * velocity * dt;
        // The plant: the platform goes where the actuators put it.
        truth = solve(&R1, &theta, &truth)?.pose;
        worst_estimate = worst_estimate.max((estimate - truth).xy().norm());
        if tick > 500 {
            worst_tracking = worst_tracking.max((target(t) - truth).xy().norm());
        }
    }
    println!("after 5 s: pose {:?}", truth.as_slice());
    println!("estimate error (quantisation and one step per tick): max {worst_estimate:.2e} mm");
    println!("tracking error after the first 0.5 s: max {worst_tracking:.3} mm");
    // A checked solve gives the residual too; R1 is not redundant, so it is rounding-level and
    // cannot flag a bad encoder (docs/model.md §10).
    let checked = solve(&R1, &read_encoders(&theta), &estimate)?;
    println!("checked: {:?}, residual {:.1e} rad", checked.pose.as_slice(), checked.residual);
    Ok(())
}
