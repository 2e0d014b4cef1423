//! # kinegen-codegen
//!
//! The generator behind [kinegen](https://docs.rs/kinegen): a small symbolic engine and the
//! robot model that uses it. A declared planar parallel robot (RRR chains) becomes an expression
//! graph for its inverse kinematics, Jacobian and Jacobian derivative; the graph is simplified as
//! it is built, differentiated symbolically, lowered to straight-line SSA (common subexpressions
//! fall out there) and emitted as Rust tokens generic over the scalar.
//!
//! The pipeline, one module per stage: [`attr`] (syn to model) → [`model`] (plain data,
//! validation) → [`kinematics`] (symbolic quantities in an [`expr::ExprPool`]) → [`lower`]
//! ([`lower::Program`]) → [`emit`] (tokens) → [`generate`] (the `impl` block).
//!
//! ```
//! use kinegen_codegen::expr::ExprPool;
//!
//! let mut pool = ExprPool::new();
//! let x = pool.symbol("x");
//! let x2 = pool.mul(x, x);            // interned as x²
//! let d = pool.diff(x2, x);           // 2·x, in the same graph
//! assert_eq!(pool.eval(d, &[3.0]), 6.0);
//! ```
#![warn(missing_docs)]

pub mod attr;
#[cfg(feature = "build")]
pub mod build;
pub mod derive;
mod diff;
pub mod emit;
#[cfg(feature = "build")]
mod error;
pub mod expr;
pub mod generate;
pub mod kinematics;
pub mod lower;
pub mod model;
mod share;
mod simplify;

#[cfg(feature = "build")]
pub use error::Error;

pub use share::share_reciprocals;
