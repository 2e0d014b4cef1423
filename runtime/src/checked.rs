//! Checked evaluation: typed errors for unreachable, singular and non-finite poses
//! (docs/model.md §4).

use core::fmt;

use nalgebra::{ComplexField, SMatrix, SVector};

use crate::ParallelRobot;

/// A chain is singular at a pose when `|r_i| ≤ SINGULAR_RATIO · a_i`, that is when
/// `|sin ψ_i| ≤ 1e-9`: the distal link points at the base joint (within 1e-9 rad) and the chain's
/// row of `J` exceeds `1e9 / a_i`, past where torques mean anything.
pub const SINGULAR_RATIO: f64 = 1e-9;

/// Why a checked evaluation failed.
#[derive(Copy, Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum KinematicsError {
    /// An input (coordinate, torque or stiffness) is NaN or infinite.
    NonFiniteInput,
    /// A runtime geometry value is not a finite positive length (or a base is not finite).
    InvalidGeometry {
        /// The chain's 0-based index (messages number chains from 1, as figures label `A1`, `A2`, …).
        chain: usize,
    },
    /// The chain cannot close at this pose: `|P_i − A_i|` is outside `[|a_i − b_i|, a_i + b_i]`
    /// (`P_i = C` for the point task).
    Unreachable {
        /// The chain's 0-based index (messages number chains from 1, as figures label `A1`, `A2`, …).
        chain: usize,
        /// How far outside its annulus the point is, in mm (> 0).
        by: f64,
    },
    /// The chain is at (or within [`SINGULAR_RATIO`] of) a singularity: its moment arm vanishes.
    Singular {
        /// The chain's 0-based index (messages number chains from 1, as figures label `A1`, `A2`, …).
        chain: usize,
        /// The signed moment arm `r_i` there, in mm.
        moment_arm: f64,
    },
    /// The pose passed the checks but a result still overflowed to a non-finite number.
    NonFiniteResult,
}

impl fmt::Display for KinematicsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            KinematicsError::NonFiniteInput => write!(f, "the pose has a non-finite coordinate"),
            KinematicsError::InvalidGeometry { chain } => {
                write!(f, "chain {} has a non-finite or non-positive length or base", chain + 1)
            }
            KinematicsError::Unreachable { chain, by } => {
                write!(
                    f,
                    "chain {} cannot reach the pose: it is {} mm outside its workspace",
                    chain + 1,
                    Significant(by)
                )
            }
            KinematicsError::Singular { chain, moment_arm } => {
                write!(
                    f,
                    "chain {} is singular at the pose (moment arm {moment_arm:e} mm)",
                    chain + 1
                )
            }
            KinematicsError::NonFiniteResult => write!(f, "a result is not finite"),
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for KinematicsError {}

/// A number shown to six significant digits without trailing zeros (`500`, `0.0123457`,
/// `1.5e-9`): a distance in a message carries no more precision than a reader can use, and
/// a fixed number of decimals would print `500.000000` or round a small one to zero.
pub(crate) struct Significant(pub(crate) f64);

impl fmt::Display for Significant {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let v = self.0;
        if v == 0.0 || !v.is_finite() {
            return write!(f, "{v}");
        }
        // The decimal exponent by repeated scaling: no `log10` without std, and a finite
        // non-zero double needs at most about 330 steps.
        let (mut a, mut exponent) = (v.abs(), 0i32);
        while a >= 10.0 {
            a /= 10.0;
            exponent += 1;
        }
        while a < 1.0 {
            a *= 10.0;
            exponent -= 1;
        }
        let mut buf = Buffer::default();
        if (-5..6).contains(&exponent) {
            let decimals = (5 - exponent).max(0) as usize;
            fmt::write(&mut buf, format_args!("{v:.decimals$}"))?;
            f.write_str(trim_zeros(buf.as_str()))
        } else {
            fmt::write(&mut buf, format_args!("{v:.5e}"))?;
            let text = buf.as_str();
            let (mantissa, exp) = text.split_once('e').unwrap_or((text, "0"));
            write!(f, "{}e{exp}", trim_zeros(mantissa))
        }
    }
}

/// `"500.000"` → `"500"`, `"0.012300"` → `"0.0123"`; a number without a point is kept.
fn trim_zeros(text: &str) -> &str {
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.')
    } else {
        text
    }
}

/// A fixed buffer for one formatted number (no allocation without std); 64 bytes hold any
/// `f64` at the precisions [`Significant`] asks for.
struct Buffer {
    bytes: [u8; 64],
    len: usize,
}

impl Default for Buffer {
    fn default() -> Self {
        Buffer { bytes: [0; 64], len: 0 }
    }
}

impl Buffer {
    fn as_str(&self) -> &str {
        // Only `write_str` fills the buffer, with whole `str`s.
        core::str::from_utf8(&self.bytes[..self.len]).unwrap_or("")
    }
}

impl fmt::Write for Buffer {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        let end = self.len + s.len();
        let room = self.bytes.get_mut(self.len..end).ok_or(fmt::Error)?;
        room.copy_from_slice(s.as_bytes());
        self.len = end;
        Ok(())
    }
}

pub(crate) fn check_pose<R, const N: usize, const M: usize>(
    robot: &R,
    x: &SVector<f64, M>,
) -> Result<(), KinematicsError>
where
    R: ParallelRobot<N, M> + ?Sized,
{
    if x.iter().any(|v| !v.is_finite()) {
        return Err(KinematicsError::NonFiniteInput);
    }
    let chains = robot.chains();
    let ends = robot.attachment_points(x);
    for (i, c) in chains.iter().enumerate() {
        let ok = c.proximal.is_finite()
            && c.proximal > 0.0
            && c.distal.is_finite()
            && c.distal > 0.0
            && c.base.iter().all(|v| v.is_finite());
        if !ok {
            return Err(KinematicsError::InvalidGeometry { chain: i });
        }
        let d = ComplexField::hypot(ends[i].x - c.base[0], ends[i].y - c.base[1]);
        let outer = c.proximal + c.distal;
        let inner = ComplexField::abs(c.proximal - c.distal);
        if d > outer {
            return Err(KinematicsError::Unreachable { chain: i, by: d - outer });
        }
        if d < inner {
            return Err(KinematicsError::Unreachable { chain: i, by: inner - d });
        }
    }
    let r = robot.moment_arms(x);
    for (i, c) in chains.iter().enumerate() {
        // A NaN moment arm must count as singular too, hence not `abs(r) <= limit`.
        let regular = ComplexField::abs(r[i]) > SINGULAR_RATIO * c.proximal;
        if !regular {
            return Err(KinematicsError::Singular { chain: i, moment_arm: r[i] });
        }
    }
    Ok(())
}

pub(crate) fn finite<const R: usize, const C: usize>(
    m: SMatrix<f64, R, C>,
) -> Result<SMatrix<f64, R, C>, KinematicsError> {
    if m.iter().all(|v| v.is_finite()) {
        Ok(m)
    } else {
        Err(KinematicsError::NonFiniteResult)
    }
}

/// A statics quantity after checking the torques, the stiffnesses and the pose.
pub(crate) fn statics<R, const N: usize, const M: usize>(
    robot: &R,
    x: &SVector<f64, M>,
    tau: &SVector<f64, N>,
    k: &SVector<f64, N>,
    evaluate: impl FnOnce() -> SMatrix<f64, M, M>,
) -> Result<SMatrix<f64, M, M>, KinematicsError>
where
    R: ParallelRobot<N, M> + ?Sized,
{
    finite_input(tau)?;
    finite_input(k)?;
    robot.check_pose(x)?;
    finite(evaluate())
}

fn finite_input<const R: usize>(v: &SVector<f64, R>) -> Result<(), KinematicsError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(KinematicsError::NonFiniteInput)
    }
}
