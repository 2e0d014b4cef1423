//! The public pose-task reference robots of docs/model.md §9 at X = 0.

use kinegen::nalgebra::{Matrix3, Vector3};
use kinegen::ParallelRobot;
use kinegen_tests::robots::{R1, R2};

#[test]
fn r1_at_the_origin() {
    let x = Vector3::<f64>::zeros();
    let psi = R1.link_angles(&x);
    let r = R1.moment_arms(&x);
    for i in 0..3 {
        assert!((psi[i].to_degrees() - 73.7398).abs() < 1e-4, "ψ_{i} = {}", psi[i].to_degrees());
        assert!((r[i] + 192.0).abs() < 1e-9, "r_{i} = {}", r[i]);
    }
    let j = R1.jacobian(&x);
    let sv = j.singular_values();
    assert!((sv.max() / sv.min() - 67.8823).abs() < 1e-3, "cond J = {}", sv.max() / sv.min());
    // Scaled by L = rms |c_i| = 60 mm in the γ column.
    let js = j * Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 1.0 / 60.0));
    let svs = js.singular_values();
    assert!(
        (svs.max() / svs.min() - 1.1314).abs() < 1e-4,
        "scaled cond = {}",
        svs.max() / svs.min()
    );
}

#[test]
fn r2_at_the_origin() {
    let x = Vector3::<f64>::zeros();
    let psi = R2.link_angles(&x);
    let r = R2.moment_arms(&x);
    for i in 0..4 {
        let sigma = if i % 2 == 0 { 1.0 } else { -1.0 };
        assert!((psi[i].to_degrees() - 119.1574).abs() < 1e-4, "ψ_{i} = {}", psi[i].to_degrees());
        assert!((r[i] + sigma * 179.0234).abs() < 1e-4, "r_{i} = {}", r[i]);
    }
}
