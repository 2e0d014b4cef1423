//! The keys a robot description accepts, in one table per section: the derive's `#[robot(..)]`
//! and `#[chain(..)]` and the TOML file's top level and `[[chain]]` tables read the same keys
//! through these tables. A new key is one line here (and its field in the model).

use proc_macro2::{Ident, TokenStream};

use super::Front;
use crate::model::{Chain, Elbow, Parameterized, Robot, Task, Value};

/// One key: its spelling, when it is needed, which syntax has it, and what its value is.
pub(crate) struct Key<T: 'static> {
    /// The spelling, for example `proximal`.
    pub name: &'static str,
    /// When the key must, may or must not appear.
    pub need: Need,
    /// The one front end that has the key, or `None` for both.
    pub front: Option<Front>,
    /// The value's kind, with where it goes in the model.
    pub kind: Kind<T>,
    /// The unit of a number, for messages (`"mm"`, `"kg"`); empty where there is none.
    pub unit: &'static str,
}

/// When a key must, may or must not appear.
#[derive(Copy, Clone)]
pub(crate) enum Need {
    /// Always.
    Required,
    /// Never required.
    Optional,
    /// Required for one task and refused for the other; `why` says why it does not fit there.
    Task { task: Task, why: &'static str },
    /// Optional for one task and refused for the other; `why` says why it does not fit there.
    OnlyFor { task: Task, why: &'static str },
}

/// What a key's value is, and the setter that stores it once it is checked.
pub(crate) enum Kind<T> {
    /// A length in mm: a finite number > 0, or a `self.` expression of type `f64`.
    Length(fn(&mut T, Value)),
    /// A positive quantity other than a length (an actuator rating in N·mm): a finite number
    /// > 0, or a `self.` expression.
    Positive(fn(&mut T, Value)),
    /// A mass (kg) or an inertia (kg·mm²): a finite number ≥ 0, or a `self.` expression.
    NonNegative(fn(&mut T, Value)),
    /// A signed distance in mm (a centre of mass may sit behind its joint): a finite number, or
    /// a `self.` expression.
    Offset(fn(&mut T, Value)),
    /// A point `[x, y]` in mm: two finite numbers or `self.` expressions, or one `self.`
    /// expression of type `[f64; 2]`.
    Point(fn(&mut T, [Value; 2])),
    /// One of a few spellings; the setter gets the index of the one written.
    Choice(&'static [&'static str], fn(&mut T, usize)),
    /// A Rust path, such as `::kinegen`.
    Path(fn(&mut T, TokenStream)),
    /// A Rust type name.
    TypeName(fn(&mut T, Ident)),
}

impl<T> Key<T> {
    /// Whether the front end `front` has this key.
    pub fn is_for(&self, front: Front) -> bool {
        self.front.is_none_or(|f| f == front)
    }
}

const fn key<T>(name: &'static str, unit: &'static str, need: Need, kind: Kind<T>) -> Key<T> {
    Key { name, need, front: None, kind, unit }
}

/// The robot-level keys: `#[robot(..)]`, or the top level of a TOML file.
pub(crate) const ROBOT: &[Key<Robot>] = &[
    // task = "point" | "pose"
    Key {
        name: "task",
        need: Need::Optional,
        front: None,
        kind: Kind::Choice(Task::NAMES, |r, i| r.task = Task::from_index(i)),
        unit: "",
    },
    // crate = path::to::kinegen (the derive; a build script uses `Builder::runtime_path`)
    Key {
        name: "crate",
        need: Need::Optional,
        front: Some(Front::Derive),
        kind: Kind::Path(|r, p| r.runtime_path = p),
        unit: "",
    },
    // name = "HapticShift" (TOML; the derive takes the struct's name)
    Key {
        name: "name",
        need: Need::Required,
        front: Some(Front::Toml),
        kind: Kind::TypeName(|r, n| r.name = n),
        unit: "",
    },
    // parameterized = "auto" | "required" | "no"  (implement `Parameterized`; default "auto")
    key("parameterized", "", Need::Optional,
        Kind::Choice(Parameterized::NAMES, |r, i| r.parameterized = Parameterized::from_index(i)),
    ),
    // gravity = [gx, gy]  (mm/s², e.g. [0, -9810] for a vertical robot; default [0, 0])
    key("gravity", "mm/s²", Need::Optional, Kind::Point(|r, v| r.bodies.gravity = v)),
    // payload_mass = 0.5  (kg, at the end-effector point)
    key("payload_mass", "kg",
        Need::OnlyFor { task: Task::Point, why: "a pose robot carries `platform_mass`" },
        Kind::NonNegative(|r, v| r.bodies.payload_mass = v),
    ),
    // platform_mass = 0.5  (kg)
    key("platform_mass", "kg",
        Need::OnlyFor { task: Task::Pose, why: "a point robot carries `payload_mass`" },
        Kind::NonNegative(|r, v| r.bodies.platform_mass = v),
    ),
    // platform_com = [x, y]  (mm, in the platform frame; default [0, 0])
    key("platform_com", "mm",
        Need::OnlyFor { task: Task::Pose, why: "a point robot has no platform" },
        Kind::Point(|r, v| r.bodies.platform_com = v),
    ),
    // platform_inertia = 800.0  (kg·mm², about the platform's centre of mass)
    key("platform_inertia", "kg·mm²",
        Need::OnlyFor { task: Task::Pose, why: "a point payload does not rotate" },
        Kind::NonNegative(|r, v| r.bodies.platform_inertia = v),
    ),
];

/// The keys of one chain: `#[chain(..)]`, or one `[[chain]]` table.
pub(crate) const CHAIN: &[Key<Chain>] = &[
    // base = [x, y]  or  base = self.bases[i]
    key("base", "mm", Need::Required, Kind::Point(|c, v| c.base = v)),
    // proximal = 200.0  or  proximal = self.a[0]
    key("proximal", "mm", Need::Required, Kind::Length(|c, v| c.proximal = v)),
    // distal = 200.0  or  distal = self.b[0]
    key("distal", "mm", Need::Required, Kind::Length(|c, v| c.distal = v)),
    // elbow = "left" | "right"
    key("elbow", "", Need::Required, Kind::Choice(Elbow::NAMES, |c, i| c.elbow = Elbow::from_index(i))),
    // platform = [cx, cy]  or  platform = self.attach[i]  (pose task)
    key("platform", "mm",
        Need::Task {
            task: Task::Pose,
            why: "a point robot's chains all end at the end-effector point",
        },
        Kind::Point(|c, v| c.platform = Some(v)),
    ),
    // proximal_mass = 0.15  (kg)
    key("proximal_mass", "kg", Need::Optional, Kind::NonNegative(|c, v| c.bodies.proximal_mass = v)),
    // proximal_com = 100.0  (mm from A_i along the link; default a_i/2)
    key("proximal_com", "mm", Need::Optional, Kind::Offset(|c, v| c.bodies.proximal_com = Some(v))),
    // proximal_inertia = 500.0  (kg·mm², about the link's centre of mass)
    key("proximal_inertia", "kg·mm²", Need::Optional, Kind::NonNegative(|c, v| c.bodies.proximal_inertia = v)),
    // rotor_inertia = 20.0  (kg·mm², motor and gear reflected to the joint, about A_i)
    key("rotor_inertia", "kg·mm²", Need::Optional, Kind::NonNegative(|c, v| c.bodies.rotor_inertia = v)),
    // distal_mass = 0.15  (kg)
    key("distal_mass", "kg", Need::Optional, Kind::NonNegative(|c, v| c.bodies.distal_mass = v)),
    // distal_com = 100.0  (mm from B_i along the link; default b_i/2)
    key("distal_com", "mm", Need::Optional, Kind::Offset(|c, v| c.bodies.distal_com = Some(v))),
    // distal_inertia = 500.0  (kg·mm², about the link's centre of mass)
    key("distal_inertia", "kg·mm²", Need::Optional, Kind::NonNegative(|c, v| c.bodies.distal_inertia = v)),
    // rating = 300.0  (N·mm, the actuator's torque rating τmax; on every chain or on none)
    key("rating", "N·mm", Need::Optional, Kind::Positive(|c, v| c.rating = Some(v))),
];
