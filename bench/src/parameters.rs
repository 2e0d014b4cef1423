//! The parameter derivatives of docs/model.md §13 on R0 with its twelve geometric values as
//! parameters ([`Arm`]): ns per pose of the generated `∂θ/∂p` and `∂J/∂p` over the circle's 360
//! poses, against central differences of the generated `θ` and `J` in each parameter (two
//! evaluations per parameter, what a user without them would write), and their operation counts.

use std::fmt;
use std::hint::black_box;

use kinegen::nalgebra::SMatrix;
use kinegen::{ParallelRobot, Parameterized, Robot};
use kinegen_codegen::internals::generate::parameter_functions;
use kinegen_codegen::OpCounts;
use serde::Serialize;

use crate::cases::{sweeps, Inputs};
use crate::timing::{measure_sweeps, Options, Sweep};

/// R0 with every base coordinate and link length read from the value.
#[derive(Robot, Debug, Clone, Copy, PartialEq)]
#[robot(task = "point", parameterized = "required")]
#[chain(base = self.base[0], proximal = self.a[0], distal = self.b[0], elbow = "left")]
#[chain(base = self.base[1], proximal = self.a[1], distal = self.b[1], elbow = "left")]
#[chain(base = self.base[2], proximal = self.a[2], distal = self.b[2], elbow = "left")]
pub struct Arm {
    /// Base joints `A_i` (mm).
    pub base: [[f64; 2]; 3],
    /// Proximal lengths (mm).
    pub a: [f64; 3],
    /// Distal lengths (mm).
    pub b: [f64; 3],
}

/// The derive input of [`Arm`], for the operation counts.
const ARM: &str = r#"
#[robot(task = "point", parameterized = "required")]
#[chain(base = self.base[0], proximal = self.a[0], distal = self.b[0], elbow = "left")]
#[chain(base = self.base[1], proximal = self.a[1], distal = self.b[1], elbow = "left")]
#[chain(base = self.base[2], proximal = self.a[2], distal = self.b[2], elbow = "left")]
struct Arm { base: [[f64; 2]; 3], a: [f64; 3], b: [f64; 3] }
"#;

/// R0's geometry.
pub const R0: Arm = Arm {
    base: [[0.0, 0.0], [400.0, 0.0], [200.0, 346.410_161_513_775_45]],
    a: [200.0; 3],
    b: [200.0; 3],
};

/// The central-difference step (mm).
const STEP: f64 = 1e-4;

/// R0 with parameter `j` moved by `+STEP` and by `−STEP`.
fn perturbed(j: usize) -> (Arm, Arm) {
    let (mut plus, mut minus) = (R0, R0);
    let mut q = R0.parameters();
    q[j] += STEP;
    plus.set_parameters(&q);
    q[j] -= 2.0 * STEP;
    minus.set_parameters(&q);
    (plus, minus)
}

/// `∂θ/∂p` by central differences of the generated `θ`.
fn dtheta_cd(x: &kinegen::nalgebra::Vector2<f64>) -> SMatrix<f64, 3, 12> {
    let mut d = SMatrix::<f64, 3, 12>::zeros();
    for j in 0..12 {
        let (plus, minus) = perturbed(j);
        d.set_column(
            j,
            &((plus.inverse_kinematics(x) - minus.inverse_kinematics(x)) / (2.0 * STEP)),
        );
    }
    d
}

/// `∂J/∂p` by central differences of the generated `J`.
fn djac_cd(x: &kinegen::nalgebra::Vector2<f64>) -> [SMatrix<f64, 3, 2>; 12] {
    core::array::from_fn(|j| {
        let (plus, minus) = perturbed(j);
        (plus.jacobian(x) - minus.jacobian(x)) / (2.0 * STEP)
    })
}

sweeps! {
    /// Generated `∂θ/∂p`.
    dtheta_generated: poses => |x, inp| black_box(R0).ik_parameter_jacobian(x);
    /// `∂θ/∂p` by central differences.
    dtheta_differences: poses => |x, inp| dtheta_cd(x);
    /// Generated `∂J/∂p`.
    djac_generated: poses => |x, inp| black_box(R0).jacobian_parameter_derivative(x);
    /// `∂J/∂p` by central differences.
    djac_differences: poses => |x, inp| djac_cd(x);
}

/// One generated function's row.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ParameterRow {
    /// The function.
    pub function: &'static str,
    /// Generated, ns per pose (median).
    pub generated_ns: f64,
    /// Central differences, ns per pose (median).
    pub differences_ns: f64,
    /// Operations in the generated body, all kinds.
    pub ops: usize,
    /// Divisions among them (reciprocals included).
    pub div: usize,
    /// Square roots among them.
    pub sqrt: usize,
    /// The largest difference between the two over the poses, relative to the largest entry.
    pub agreement: f64,
}

/// The parameter section of the report.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ParameterSection {
    /// One row per generated function.
    pub rows: Vec<ParameterRow>,
}

/// Times and counts both functions.
pub fn measure(inputs: &Inputs, options: &Options) -> ParameterSection {
    let n = inputs.poses.len();
    let sweeps = [dtheta_generated, dtheta_differences, djac_generated, djac_differences]
        .map(|sweep| Sweep { sweep, evaluations: n });
    let m = measure_sweeps(&sweeps, inputs, options);
    let counts = counts();
    let (mut a_theta, mut a_jac): (f64, f64) = (0.0, 0.0);
    for x in &inputs.poses {
        let (g, d) = (R0.ik_parameter_jacobian(x), dtheta_cd(x));
        a_theta = a_theta.max((g - d).amax() / g.amax());
        let (g, d) = (R0.jacobian_parameter_derivative(x), djac_cd(x));
        let scale = g.iter().map(|s| s.amax()).fold(0.0, f64::max);
        for (g, d) in g.iter().zip(&d) {
            a_jac = a_jac.max((g - d).amax() / scale);
        }
    }
    // Function `k`'s sweeps are `m[2k]` (generated) and `m[2k + 1]` (differences).
    let row = |function, k: usize, agreement| ParameterRow {
        function,
        generated_ns: m[2 * k].median_ns,
        differences_ns: m[2 * k + 1].median_ns,
        ops: counts[k].total(),
        div: counts[k].div,
        sqrt: counts[k].sqrt,
        agreement,
    };
    ParameterSection {
        rows: vec![
            row("ik_parameter_jacobian", 0, a_theta),
            row("jacobian_parameter_derivative", 1, a_jac),
        ],
    }
}

/// The operation counts of [`Arm`]'s two parameter functions, from the generator.
pub fn counts() -> [OpCounts; 2] {
    use kinegen_codegen::internals::front::{self, derive as attr};
    let input: syn::DeriveInput = syn::parse_str(ARM).expect("the declaration parses");
    let robot = front::validate(attr::read(&input)).unwrap_or_else(|_| panic!("Arm is valid"));
    let programs = parameter_functions(&robot).expect("Arm is parameterized");
    [programs[0].counts(), programs[1].counts()]
}

impl fmt::Display for ParameterSection {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "R0 with its 12 geometric values as parameters, ns per pose; \
             differences: central, h = 1e-4 mm"
        )?;
        writeln!(
            f,
            "{:<30} {:>10} {:>12} {:>7} {:>6} {:>4} {:>5} {:>11}",
            "function", "generated", "differences", "ratio", "ops", "div", "sqrt", "max |Δ|/max"
        )?;
        for r in &self.rows {
            writeln!(
                f,
                "{:<30} {:>10.1} {:>12.1} {:>7.1} {:>6} {:>4} {:>5} {:>11.1e}",
                r.function,
                r.generated_ns,
                r.differences_ns,
                r.differences_ns / r.generated_ns,
                r.ops,
                r.div,
                r.sqrt,
                r.agreement
            )?;
        }
        Ok(())
    }
}
