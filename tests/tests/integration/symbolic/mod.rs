//! The symbolic engine behind the generator: hash-consing, simplification, derivatives, lowering.

mod directional;
mod expr_prop;
