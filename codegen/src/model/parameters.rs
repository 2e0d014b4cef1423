//! A robot's parameters as one concept: which values are parameters is a [`ParameterPolicy`],
//! and each [`Parameter`] has one name and an [`Origin`] (a literal written at a [`Location`],
//! or a runtime expression on `self`), whichever front end declared it (docs/model.md §13).

use std::ops::Range;

use proc_macro2::Span;

use super::RuntimeExpr;

/// Where a value is written: in the derive's attributes, or at a byte range of a description
/// file.
#[derive(Clone, Debug)]
pub enum Location {
    /// A token of `#[chain(..)]`.
    Span(Span),
    /// Bytes of a TOML description.
    Bytes(Range<usize>),
}

/// One geometric value of a chain, in parameter order: what the kinematics reads from the
/// geometry (docs/model.md §13).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Geometric {
    /// `base`'s first coordinate.
    BaseX,
    /// `base`'s second coordinate.
    BaseY,
    /// `proximal`.
    Proximal,
    /// `distal`.
    Distal,
    /// `platform`'s first coordinate (pose task).
    PlatformX,
    /// `platform`'s second coordinate (pose task).
    PlatformY,
}

impl Geometric {
    /// Every geometric value, in parameter order.
    pub const ALL: [Geometric; 6] = [
        Geometric::BaseX,
        Geometric::BaseY,
        Geometric::Proximal,
        Geometric::Distal,
        Geometric::PlatformX,
        Geometric::PlatformY,
    ];

    /// The key that writes it.
    pub fn key(self) -> &'static str {
        match self {
            Geometric::BaseX | Geometric::BaseY => "base",
            Geometric::Proximal => "proximal",
            Geometric::Distal => "distal",
            Geometric::PlatformX | Geometric::PlatformY => "platform",
        }
    }

    /// The coordinate of a point key (0 or 1), `None` for a length.
    pub fn coordinate(self) -> Option<usize> {
        match self {
            Geometric::BaseX | Geometric::PlatformX => Some(0),
            Geometric::BaseY | Geometric::PlatformY => Some(1),
            Geometric::Proximal | Geometric::Distal => None,
        }
    }

    /// Its name for chain `chain` (0-based), numbered from 1 as messages are: `chain 1 base x`,
    /// `chain 2 distal`.
    pub fn name(self, chain: usize) -> String {
        match self.coordinate() {
            Some(c) => format!("chain {} {} {}", chain + 1, self.key(), ["x", "y"][c]),
            None => format!("chain {} {}", chain + 1, self.key()),
        }
    }
}

/// Which values of a robot are its parameters: what `∂θ/∂p` differentiates by.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum ParameterPolicy {
    /// The geometric values read from `self` at run time, each distinct expression once, in the
    /// order the kinematics first reads them, named by the expression (`self.a[0]`): the
    /// parameters of the derive's `Parameterized` impl. Literals are constants.
    RuntimeValues,
    /// Every geometric value, literal or not: per chain base x, base y, proximal, distal and,
    /// for the pose task, platform x and y (so `P = 4N` or `6N`), named `chain 1 base x` and so
    /// on. For calibrating a description whose geometry is written as numbers.
    EveryGeometricValue,
}

/// Where a parameter's value comes from.
#[derive(Clone, Debug)]
pub enum Origin {
    /// A number written in the description, where it is written (`None` for a robot not made
    /// by the front end).
    Literal {
        /// The number (mm).
        value: f64,
        /// Where it is written.
        at: Option<Location>,
    },
    /// An expression on `self`, read at run time.
    Runtime(RuntimeExpr),
}

/// One parameter of a robot under a [`ParameterPolicy`].
#[derive(Clone, Debug)]
pub struct Parameter {
    /// Its name: `self.a[0]` under [`ParameterPolicy::RuntimeValues`], `chain 1 base x` under
    /// [`ParameterPolicy::EveryGeometricValue`].
    pub name: String,
    /// Where its value comes from.
    pub origin: Origin,
}

impl Parameter {
    /// The number written in the description, if it is a literal (mm).
    pub fn nominal(&self) -> Option<f64> {
        match self.origin {
            Origin::Literal { value, .. } => Some(value),
            Origin::Runtime(_) => None,
        }
    }

    /// Where the literal is written, if it is one and the front end recorded it.
    pub fn location(&self) -> Option<&Location> {
        match &self.origin {
            Origin::Literal { at, .. } => at.as_ref(),
            Origin::Runtime(_) => None,
        }
    }

    /// The runtime expression, if it is one.
    pub fn runtime(&self) -> Option<&RuntimeExpr> {
        match &self.origin {
            Origin::Runtime(e) => Some(e),
            Origin::Literal { .. } => None,
        }
    }
}
