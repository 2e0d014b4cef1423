//! The `#[derive(Robot)]` macro of [kinegen](https://docs.rs/kinegen).
//!
//! This crate is a thin shell: parsing, validation and code generation live in
//! `kinegen_codegen::derive`, so tests and the CLI can call them without a compiler plugin.
//! Use it through the `kinegen` crate, which re-exports it (its front page has a runnable
//! example).

use proc_macro::TokenStream;

/// Implements `kinegen::ParallelRobot` for a struct declared with an optional `#[robot(..)]`
/// and one `#[chain(..)]` per chain, in actuator order.
///
/// ```ignore
/// #[derive(kinegen::Robot)]
/// #[robot(task = "point")]
/// #[chain(base = [0.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
/// #[chain(base = [400.0, 0.0], proximal = 200.0, distal = self.b, elbow = "right")]
/// pub struct Pair { b: f64 }
/// ```
///
/// Every number is a literal (folded into the generated code; integers and negative numbers
/// are fine) or an `f64` expression on `self` (a point may be one `[f64; 2]` expression), read
/// once per call. Units are mm, kg, kg·mm², N·mm and mm/s²; angles in the generated code are in
/// rad. The same keys, with the same units and checks, are the TOML description's keys for
/// `build.rs` (`kinegen_codegen::build`).
///
/// `#[robot(..)]`, every key optional:
///
/// | key | value | meaning |
/// |---|---|---|
/// | `task` | `"point"` (default) or `"pose"` | the chains end at one point `C` (task `(x, y)`), or on one rigid platform (task `(x, y, γ)`) |
/// | `crate` | a path, default `::kinegen` | the runtime's path, for crates that rename or re-export it |
/// | `gravity` | `[gx, gy]`, mm/s² | default none; `[0.0, -9810.0]` for a robot standing up |
/// | `payload_mass` | kg | point task: a mass at `C` |
/// | `platform_mass` | kg | pose task: the platform's mass |
/// | `platform_com` | `[x, y]`, mm | pose task: its centre of mass in the platform frame (default `[0, 0]`) |
/// | `platform_inertia` | kg·mm² | pose task: about that centre |
///
/// `#[chain(..)]`:
///
/// | key | value | meaning |
/// |---|---|---|
/// | `base` | `[x, y]`, mm | required: the actuated joint `A_i` |
/// | `proximal` | mm, > 0 | required: the proximal link length `a_i` (`A_i` to the elbow `B_i`) |
/// | `distal` | mm, > 0 | required: the distal link length `b_i` (`B_i` to `C` or `P_i`) |
/// | `elbow` | `"left"` or `"right"` (a literal) | required: which side of `A_i → C` the elbow is on |
/// | `platform` | `[cx, cy]`, mm | pose task, required there and refused for the point task: the attachment point `c_i` in the platform frame |
/// | `rating` | N·mm, > 0 | the actuator's torque rating `τmax_i`, on every chain or on none |
/// | `proximal_mass`, `distal_mass` | kg, ≥ 0 | the links' masses |
/// | `proximal_com` | mm | centre of mass from `A_i` along the link (default `a_i/2`; negative for a counterweight) |
/// | `distal_com` | mm | the same from `B_i` (default `b_i/2`) |
/// | `proximal_inertia`, `distal_inertia` | kg·mm², ≥ 0 | about each link's centre of mass (a rod's `m L²/12` is not added for you) |
/// | `rotor_inertia` | kg·mm², ≥ 0 | motor and gear reflected to the joint, about `A_i` |
///
/// A mistake is a compile error at the key or value at fault, with a "did you mean" for a
/// misspelt key or choice; every mistake is reported at once.
#[proc_macro_derive(Robot, attributes(robot, chain))]
pub fn derive_robot(input: TokenStream) -> TokenStream {
    kinegen_codegen::derive::expand(input.into()).into()
}
