//! Checks of a [`Robot`] that hold whatever syntax it was written in: chain count, finite and
//! positive literal lengths, and literal bases close enough for every pair of chains to meet.

use super::{Robot, Task, Value};

/// Which value of a chain a [`Problem`] is about, so the front end can point at it.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Field {
    /// `base`.
    Base,
    /// `proximal`.
    Proximal,
    /// `distal`.
    Distal,
    /// `platform`.
    Platform,
}

/// One validation failure.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    /// The chains involved (empty for robot-level problems), 0-based.
    pub chains: Vec<usize>,
    /// The value at fault, when one is.
    pub field: Option<Field>,
    /// A lower-case message with keys in backticks.
    pub message: String,
}

/// Returns every problem of `robot` (empty when it is valid).
pub fn validate(robot: &Robot) -> Vec<Problem> {
    let mut problems = Vec::new();
    let min = robot.task.min_chains();
    if robot.chains.len() < min {
        problems.push(Problem {
            chains: vec![],
            field: None,
            message: format!(
                "a {} robot needs at least {} chains, found {}",
                robot.task.as_str(),
                if min == 2 { "two" } else { "three" },
                robot.chains.len()
            ),
        });
    }
    for (i, chain) in robot.chains.iter().enumerate() {
        match (robot.task, &chain.platform) {
            (Task::Point, Some(_)) => problems.push(Problem {
                chains: vec![i],
                field: Some(Field::Platform),
                message:
                    "`platform` is only for `task = \"pose\"`: a point robot's chains all end at \
                          the end-effector point"
                        .into(),
            }),
            (Task::Pose, None) => problems.push(Problem {
                chains: vec![i],
                field: None,
                message: format!("chain {i} is missing `platform`, required for `task = \"pose\"`"),
            }),
            (Task::Pose, Some(c)) => {
                if c.iter().any(|v| v.literal().is_some_and(|v| !v.is_finite())) {
                    problems.push(Problem {
                        chains: vec![i],
                        field: Some(Field::Platform),
                        message: "`platform` coordinates must be finite".into(),
                    });
                }
            }
            (Task::Point, None) => {}
        }
        for (field, key, value) in [
            (Field::Proximal, "proximal", &chain.proximal),
            (Field::Distal, "distal", &chain.distal),
        ] {
            if let Value::Literal(v) = value {
                if !v.is_finite() || *v <= 0.0 {
                    problems.push(Problem {
                        chains: vec![i],
                        field: Some(field),
                        message: format!("`{key}` must be a finite length > 0 mm, found {v}"),
                    });
                }
            }
        }
        for c in &chain.base {
            if let Value::Literal(v) = c {
                if !v.is_finite() {
                    problems.push(Problem {
                        chains: vec![i],
                        field: Some(Field::Base),
                        message: format!("`base` coordinates must be finite, found {v}"),
                    });
                }
            }
        }
    }
    // Two chains can share an end-effector point only if their bases are within the sum of their
    // reaches (plus, on a platform, the distance between their attachment points); checked where
    // everything involved is a literal.
    let reach = |i: usize| {
        let c = &robot.chains[i];
        let attach = match &c.platform {
            Some([x, y]) => (x.literal()?, y.literal()?),
            None => (0.0, 0.0),
        };
        Some((
            c.base[0].literal()?,
            c.base[1].literal()?,
            c.proximal.literal()? + c.distal.literal()?,
            attach,
        ))
    };
    for i in 0..robot.chains.len() {
        for j in i + 1..robot.chains.len() {
            if let (Some((xi, yi, ri, ci)), Some((xj, yj, rj, cj))) = (reach(i), reach(j)) {
                let d = ((xi - xj).powi(2) + (yi - yj).powi(2)).sqrt();
                let span = ((ci.0 - cj.0).powi(2) + (ci.1 - cj.1).powi(2)).sqrt();
                let (ri, rj) = (ri + span / 2.0, rj + span / 2.0);
                if d.is_finite() && ri.is_finite() && rj.is_finite() && d > ri + rj {
                    problems.push(Problem {
                        chains: vec![i, j],
                        field: Some(Field::Base),
                        message: format!(
                            "chains {i} and {j} can never meet: their bases are {d} mm apart but \
                             their combined reach is {} mm",
                            ri + rj
                        ),
                    });
                }
            }
        }
    }
    problems
}
