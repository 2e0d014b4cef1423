//! A downstream crate whose robot comes from `robot.toml`, compiled by `build.rs` into
//! `OUT_DIR` and included here: no derive, no proc macro at the user's compile time.

include!(concat!(env!("OUT_DIR"), "/haptic_shift.rs"));

use kinegen::distribution::{distribute, Method};
use kinegen::nalgebra::{SVector, Vector2};

/// The torques (N·mm) that hold the knob at `x` (mm) against the hand force `f` (N) with the
/// smallest peak actuator torque.
///
/// # Errors
/// When the knob is outside the workspace or at a singular pose.
pub fn holding_torques(
    x: Vector2<f64>,
    f: Vector2<f64>,
) -> Result<SVector<f64, 3>, kinegen::distribution::DistributionError> {
    Ok(distribute(&HapticShift, &x, &f, Method::MinMax)?.tau)
}

#[cfg(test)]
mod tests {
    use super::*;
    use kinegen::ParallelRobot;

    #[test]
    fn jacobian_and_min_max_at_the_neutral_position() {
        let x = Vector2::new(120.0, 90.0);
        let j = HapticShift.jacobian(&x);
        let report = kinegen::testing::check_derivatives(&HapticShift, &[x]);
        assert!(report.worst() < 1e-6, "{report:?}");
        let f = Vector2::new(2.0, -1.0);
        let tau = holding_torques(x, f).expect("reachable");
        // The torques balance the load, F = Jᵀτ.
        assert!((j.transpose() * tau - f).amax() < 1e-9);
        // And min-max beats min-norm on the peak torque (or ties).
        let tau_m = distribute(&HapticShift, &x, &f, Method::MinNorm).expect("reachable").tau;
        assert!(tau.amax() <= tau_m.amax() + 1e-9);
    }

    #[test]
    fn outside_the_workspace_is_an_error() {
        assert!(holding_torques(Vector2::new(1000.0, 0.0), Vector2::new(1.0, 0.0)).is_err());
    }
}
