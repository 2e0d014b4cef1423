//! The generated dynamics (docs/model.md §12) against an independent formulation written here:
//! the mass matrix from the velocity Jacobians of every body (central differences of body
//! positions and angles, which the test computes from the robot's geometry), the Coriolis loads
//! from the Christoffel formula on a differenced `M`, the weights from a differenced potential,
//! energy conservation along a simulated free motion, and the power balance. Random point and
//! pose robots with random masses, off-centre centres of mass, rotor inertias and gravity.

use kinegen::nalgebra::{SMatrix, SVector, Vector2, Vector3};
use kinegen::reference::{LoadedR0, R0};
use kinegen::{ParallelRobot, Robot};
use kinegen_tests::sample::{place, place_pose, ChainSeed, PoseChainSeed};
use proptest::prelude::*;

/// A point robot whose geometry, bodies and gravity are all read at run time.
#[derive(Robot, Debug, Clone, Copy)]
#[robot(task = "point", payload_mass = self.payload, gravity = self.g)]
#[chain(base = self.base[0], proximal = self.a[0], distal = self.b[0], elbow = "left", proximal_mass = self.mp[0], proximal_com = self.lp[0], proximal_inertia = self.ip[0], rotor_inertia = self.ir[0], distal_mass = self.md[0], distal_com = self.ld[0], distal_inertia = self.id[0])]
#[chain(base = self.base[1], proximal = self.a[1], distal = self.b[1], elbow = "right", proximal_mass = self.mp[1], proximal_com = self.lp[1], proximal_inertia = self.ip[1], rotor_inertia = self.ir[1], distal_mass = self.md[1], distal_com = self.ld[1], distal_inertia = self.id[1])]
#[chain(base = self.base[2], proximal = self.a[2], distal = self.b[2], elbow = "left", proximal_mass = self.mp[2], proximal_com = self.lp[2], proximal_inertia = self.ip[2], rotor_inertia = self.ir[2], distal_mass = self.md[2], distal_com = self.ld[2], distal_inertia = self.id[2])]
struct Point3 {
    base: [[f64; 2]; 3],
    a: [f64; 3],
    b: [f64; 3],
    bodies: [Link; 3],
    mp: [f64; 3],
    lp: [f64; 3],
    ip: [f64; 3],
    ir: [f64; 3],
    md: [f64; 3],
    ld: [f64; 3],
    id: [f64; 3],
    payload: f64,
    g: [f64; 2],
}

/// A pose robot whose geometry, bodies, platform and gravity are all read at run time.
#[derive(Robot, Debug, Clone, Copy)]
#[robot(task = "pose", platform_mass = self.pm, platform_com = self.pc, platform_inertia = self.pi, gravity = self.g)]
#[chain(base = self.base[0], proximal = self.a[0], distal = self.b[0], elbow = "left", platform = self.c[0], proximal_mass = self.mp[0], proximal_com = self.lp[0], proximal_inertia = self.ip[0], rotor_inertia = self.ir[0], distal_mass = self.md[0], distal_com = self.ld[0], distal_inertia = self.id[0])]
#[chain(base = self.base[1], proximal = self.a[1], distal = self.b[1], elbow = "right", platform = self.c[1], proximal_mass = self.mp[1], proximal_com = self.lp[1], proximal_inertia = self.ip[1], rotor_inertia = self.ir[1], distal_mass = self.md[1], distal_com = self.ld[1], distal_inertia = self.id[1])]
#[chain(base = self.base[2], proximal = self.a[2], distal = self.b[2], elbow = "left", platform = self.c[2], proximal_mass = self.mp[2], proximal_com = self.lp[2], proximal_inertia = self.ip[2], rotor_inertia = self.ir[2], distal_mass = self.md[2], distal_com = self.ld[2], distal_inertia = self.id[2])]
struct Pose3 {
    base: [[f64; 2]; 3],
    a: [f64; 3],
    b: [f64; 3],
    c: [[f64; 2]; 3],
    bodies: [Link; 3],
    mp: [f64; 3],
    lp: [f64; 3],
    ip: [f64; 3],
    ir: [f64; 3],
    md: [f64; 3],
    ld: [f64; 3],
    id: [f64; 3],
    pm: f64,
    pc: [f64; 2],
    pi: f64,
    g: [f64; 2],
}

/// One chain's bodies, as the oracle reads them.
#[derive(Debug, Clone, Copy, Default)]
struct Link {
    mp: f64,
    lp: f64,
    ip: f64,
    ir: f64,
    md: f64,
    ld: f64,
    id: f64,
}

impl Link {
    /// Masses 0–1 kg, centres −20 %…120 % along the link (a counterweight behind the joint is
    /// allowed), inertias 0–2000 kg·mm², rotors 0–300 kg·mm².
    fn from_seed(s: [f64; 7], a: f64, b: f64) -> Self {
        Link {
            mp: s[0],
            lp: (1.4 * s[1] - 0.2) * a,
            ip: 2000.0 * s[2],
            ir: 300.0 * s[3],
            md: s[4],
            ld: (1.4 * s[5] - 0.2) * b,
            id: 2000.0 * s[6],
        }
    }
}

macro_rules! spread_links {
    ($r:expr) => {
        for i in 0..3 {
            let l = $r.bodies[i];
            $r.mp[i] = l.mp;
            $r.lp[i] = l.lp;
            $r.ip[i] = l.ip;
            $r.ir[i] = l.ir;
            $r.md[i] = l.md;
            $r.ld[i] = l.ld;
            $r.id[i] = l.id;
        }
    };
}

fn point3(
    c: Vector2<f64>,
    seeds: [ChainSeed; 3],
    links: [[f64; 7]; 3],
    payload: f64,
    g: [f64; 2],
) -> Point3 {
    let mut r = Point3 {
        base: [[0.0; 2]; 3],
        a: [0.0; 3],
        b: [0.0; 3],
        bodies: [Link::default(); 3],
        mp: [0.0; 3],
        lp: [0.0; 3],
        ip: [0.0; 3],
        ir: [0.0; 3],
        md: [0.0; 3],
        ld: [0.0; 3],
        id: [0.0; 3],
        payload,
        g,
    };
    for i in 0..3 {
        (r.base[i], r.a[i], r.b[i]) = place(c, seeds[i]);
        r.bodies[i] = Link::from_seed(links[i], r.a[i], r.b[i]);
    }
    spread_links!(r);
    r
}

fn pose3(
    x: Vector3<f64>,
    seeds: [PoseChainSeed; 3],
    links: [[f64; 7]; 3],
    platform: [f64; 4],
    g: [f64; 2],
) -> Pose3 {
    let (base, a, b, c) = place_pose(x, seeds);
    let mut r = Pose3 {
        base,
        a,
        b,
        c,
        bodies: [Link::default(); 3],
        mp: [0.0; 3],
        lp: [0.0; 3],
        ip: [0.0; 3],
        ir: [0.0; 3],
        md: [0.0; 3],
        ld: [0.0; 3],
        id: [0.0; 3],
        pm: platform[0],
        pc: [160.0 * platform[1] - 80.0, 160.0 * platform[2] - 80.0],
        pi: 5000.0 * platform[3],
        g,
    };
    for i in 0..3 {
        r.bodies[i] = Link::from_seed(links[i], a[i], b[i]);
    }
    spread_links!(r);
    r
}

/// One rigid body as the oracle sees it: mass, inertia about its centre, and its centre
/// (mm) and angle (rad) as functions of the pose.
struct Body<'a, const M: usize> {
    mass: f64,
    inertia: f64,
    centre: Of<'a, M, Vector2<f64>>,
    angle: Of<'a, M, f64>,
}

/// A function of the pose.
type Of<'a, const M: usize, V> = Box<dyn Fn(&SVector<f64, M>) -> V + 'a>;

/// Every body of a robot from its geometry: the proximal link (with the rotor's inertia, which
/// turns with it about `A_i`), the distal link, and the payload or platform.
fn bodies<'a, R: ParallelRobot<3, M>, const M: usize>(
    robot: &'a R,
    links: [Link; 3],
    end: (f64, [f64; 2], f64),
) -> Vec<Body<'a, M>> {
    let mut out: Vec<Body<'a, M>> = Vec::new();
    let geometry = robot.chains();
    for i in 0..3 {
        let l = links[i];
        let g = geometry[i];
        let a = Vector2::from(g.base);
        // The proximal link turns with θ_i about A_i; the rotor too, as a body of inertia I_r
        // centred on A_i (its mass never moves, so it is not modelled).
        out.push(Body {
            mass: l.mp,
            inertia: l.ip,
            centre: Box::new(move |x| {
                let b = robot.passive_joints(x)[i];
                a + (b - a) * (l.lp / g.proximal)
            }),
            angle: Box::new(move |x| robot.inverse_kinematics(x)[i]),
        });
        out.push(Body {
            mass: 0.0,
            inertia: l.ir,
            centre: Box::new(move |_| a),
            angle: Box::new(move |x| robot.inverse_kinematics(x)[i]),
        });
        out.push(Body {
            mass: l.md,
            inertia: l.id,
            centre: Box::new(move |x| {
                let b = robot.passive_joints(x)[i];
                let s = robot.distal_directions(x)[i];
                b + s * l.ld
            }),
            angle: Box::new(move |x| {
                let s = robot.distal_directions(x)[i];
                s.y.atan2(s.x)
            }),
        });
    }
    let (mass, com, inertia) = end;
    out.push(Body {
        mass,
        inertia,
        centre: Box::new(move |x| {
            let gamma = if M == 3 { x[2] } else { 0.0 };
            let (s, c) = gamma.sin_cos();
            Vector2::new(x[0] + c * com[0] - s * com[1], x[1] + s * com[0] + c * com[1])
        }),
        angle: Box::new(move |x| if M == 3 { x[2] } else { 0.0 }),
    });
    out
}

/// Fourth-order central difference of `f` along `e_k` with step `h`.
fn d4<
    const M: usize,
    V: std::ops::Sub<Output = V> + std::ops::Mul<f64, Output = V> + std::ops::Add<Output = V> + Copy,
>(
    f: &dyn Fn(&SVector<f64, M>) -> V,
    x: &SVector<f64, M>,
    k: usize,
    h: f64,
) -> V {
    let at = |t: f64| {
        let mut y = *x;
        y[k] += t;
        f(&y)
    };
    (at(-2.0 * h) - at(2.0 * h)) * (1.0 / (12.0 * h)) + (at(h) - at(-h)) * (8.0 / (12.0 * h))
}

/// Angles differenced across the ±π cut would jump: unwrap them relative to the centre value.
fn unwrapped<'a, const M: usize>(
    f: &'a dyn Fn(&SVector<f64, M>) -> f64,
    x: &SVector<f64, M>,
) -> impl Fn(&SVector<f64, M>) -> f64 + 'a {
    let centre = f(x);
    move |y| {
        let d = f(y) - centre;
        centre + d.sin().atan2(d.cos())
    }
}

/// The step for a coordinate: 1e-3 mm for positions, 1e-5 rad for the orientation (a few ppm of
/// the scale of each, where the fourth-order stencil's truncation ~h⁴ and rounding ~ε/h are both
/// below 1e-10 relative).
fn step(k: usize) -> f64 {
    if k == 2 {
        1e-5
    } else {
        1e-3
    }
}

/// `M = Σ m J_cᵀ J_c + I J_φᵀ J_φ` over the bodies, with `J_c`, `J_φ` by differences.
fn oracle_mass<const M: usize>(bodies: &[Body<'_, M>], x: &SVector<f64, M>) -> SMatrix<f64, M, M> {
    let mut m = SMatrix::<f64, M, M>::zeros();
    for body in bodies {
        let mut jc = SMatrix::<f64, 2, M>::zeros();
        let mut ja = SMatrix::<f64, 1, M>::zeros();
        let angle = unwrapped(&*body.angle, x);
        for k in 0..M {
            jc.set_column(k, &d4(&*body.centre, x, k, step(k)));
            ja[k] = d4(&angle, x, k, step(k));
        }
        m += jc.transpose() * jc * body.mass + ja.transpose() * ja * body.inertia;
    }
    m
}

/// `V = −Σ m g·centre` (kg·mm²/s²).
fn oracle_potential<const M: usize>(
    bodies: &[Body<'_, M>],
    g: [f64; 2],
    x: &SVector<f64, M>,
) -> f64 {
    bodies.iter().map(|b| -b.mass * Vector2::from(g).dot(&(b.centre)(x))).sum()
}

/// `W_dyn = 1e-3 (M ẍ + c + ∂V/∂x)`, `c_k = Σ_ij (∂M_kj/∂x_i − ½ ∂M_ij/∂x_k) ẋ_i ẋ_j` with `∂M`
/// by differences of the generated `M` (itself checked against the bodies).
fn oracle_wrench<R: ParallelRobot<N, M>, const N: usize, const M: usize>(
    robot: &R,
    bodies: &[Body<'_, M>],
    g: [f64; 2],
    x: &SVector<f64, M>,
    xd: &SVector<f64, M>,
    xdd: &SVector<f64, M>,
) -> SVector<f64, M> {
    let mass = |y: &SVector<f64, M>| robot.mass_matrix(y);
    let dm: Vec<SMatrix<f64, M, M>> = (0..M).map(|i| d4(&mass, x, i, step(i))).collect();
    let potential = |y: &SVector<f64, M>| oracle_potential(bodies, g, y);
    let mut w = robot.mass_matrix(x) * xdd;
    for k in 0..M {
        let mut c = 0.0;
        for i in 0..M {
            for j in 0..M {
                c += (dm[i][(k, j)] - 0.5 * dm[k][(i, j)]) * xd[i] * xd[j];
            }
        }
        w[k] += c + d4(&potential, x, k, step(k));
    }
    w * 1e-3
}

fn rel<const R: usize, const C: usize>(a: &SMatrix<f64, R, C>, b: &SMatrix<f64, R, C>) -> f64 {
    (a - b).norm() / b.norm().max(1e-300)
}

/// Relative agreement of the generated and the oracle's quantities. The oracle's fourth-order
/// differences are good to ~1e-10 (see [`step`]); its Coriolis term differences `M` once more,
/// and the poses keep every `|sin ψ| ≥ 0.5`, so 1e-7 is a margin of about 1000.
const TOL: f64 = 1e-7;

fn link_seed() -> impl Strategy<Value = [f64; 7]> {
    [0.0..1.0f64, 0.0..1.0, 0.0..1.0, 0.0..1.0, 0.0..1.0, 0.0..1.0, 0.0..1.0]
}

fn seed() -> impl Strategy<Value = ChainSeed> {
    [0.0..1.0f64, 0.0..1.0, 0.0..1.0, 0.0..1.0]
}

fn gravity() -> impl Strategy<Value = [f64; 2]> {
    (0.0..std::f64::consts::TAU).prop_map(|a| [9810.0 * a.cos(), 9810.0 * a.sin()])
}

proptest! {
    #![proptest_config(kinegen_tests::proptest_config("dynamics"))]

    #[test]
    fn point_robot_dynamics_match_the_bodies(
        c in [-50.0..50.0f64, -50.0..50.0],
        seeds in [seed(), seed(), seed()],
        links in [link_seed(), link_seed(), link_seed()],
        payload in 0.0..1.0f64,
        g in gravity(),
        xd in [-500.0..500.0f64, -500.0..500.0],
        xdd in [-5000.0..5000.0f64, -5000.0..5000.0],
    ) {
        let x = Vector2::from(c);
        let robot = point3(x, seeds, links, payload, g);
        let b = bodies(&robot, robot.bodies, (payload, [0.0, 0.0], 0.0));
        // M's lower triangle is its upper one by construction, so symmetry is not a test: every
        // entry is compared with the bodies' instead.
        let m = robot.mass_matrix(&x);
        let want = oracle_mass(&b, &x);
        prop_assert!(rel(&m, &want) <= TOL, "M {m} vs {want}");
        prop_assert!(m.symmetric_eigenvalues().min() > 0.0, "M not positive definite: {m}");
        let (xd, xdd) = (Vector2::from(xd), Vector2::from(xdd));
        let w = robot.inverse_dynamics(&x, &xd, &xdd);
        let want = oracle_wrench(&robot, &b, g, &x, &xd, &xdd);
        prop_assert!(rel(&w, &want) <= TOL, "W {w} vs {want}");
        let t = robot.kinetic_energy(&x, &xd);
        prop_assert!((t - 0.5e-3 * xd.dot(&(m * xd))).abs() <= 1e-12 * t.abs().max(1e-12));
        let v = robot.potential_energy(&x);
        let want_v = 1e-3 * oracle_potential(&b, g, &x);
        prop_assert!((v - want_v).abs() <= 1e-12 * (1.0 + want_v.abs()), "V {v} vs {want_v}");
    }

    #[test]
    fn pose_robot_dynamics_match_the_bodies(
        x in (-40.0..40.0f64, -40.0..40.0f64, -0.4..0.4f64),
        seeds in [(seed(), [0.0..1.0f64, 0.0..1.0]), (seed(), [0.0..1.0f64, 0.0..1.0]), (seed(), [0.0..1.0f64, 0.0..1.0])],
        links in [link_seed(), link_seed(), link_seed()],
        platform in [0.0..1.0f64, 0.0..1.0, 0.0..1.0, 0.0..1.0],
        g in gravity(),
        xd in [-500.0..500.0f64, -500.0..500.0, -3.0..3.0],
        xdd in [-5000.0..5000.0f64, -5000.0..5000.0, -30.0..30.0],
    ) {
        let x = Vector3::new(x.0, x.1, x.2);
        let robot = pose3(x, seeds, links, platform, g);
        let b = bodies(&robot, robot.bodies, (robot.pm, robot.pc, robot.pi));
        let m = robot.mass_matrix(&x);
        let want = oracle_mass(&b, &x);
        prop_assert!(rel(&m, &want) <= TOL, "M {m} vs {want}");
        prop_assert!(m.symmetric_eigenvalues().min() > 0.0, "M not positive definite: {m}");
        let (xd, xdd) = (Vector3::from(xd), Vector3::from(xdd));
        let w = robot.inverse_dynamics(&x, &xd, &xdd);
        let want = oracle_wrench(&robot, &b, g, &x, &xd, &xdd);
        prop_assert!(rel(&w, &want) <= TOL, "W {w} vs {want}");
    }
}

/// Free motion (no actuator torque: `W_dyn = 0`, so `ẍ = −M⁻¹(c + ∂V/∂x)`) conserves
/// `T + V`, integrated by RK4 at 0.1 ms: R0 with masses and rotors coasting sideways without
/// gravity for 0.3 s, and falling from rest under gravity for 0.05 s (about 12 mm, well inside
/// the workspace). The drift stays below 1e-9 of the energy exchanged per second of motion.
#[test]
fn free_motion_conserves_energy() {
    #[derive(Robot, Clone, Copy)]
    #[robot(task = "point", payload_mass = 0.5, gravity = self.g)]
    #[chain(base = [0.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left", proximal_mass = 0.15, proximal_inertia = 500.0, distal_mass = 0.15, distal_inertia = 500.0, rotor_inertia = 50.0)]
    #[chain(base = [400.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left", proximal_mass = 0.15, proximal_inertia = 500.0, distal_mass = 0.15, distal_inertia = 500.0, rotor_inertia = 50.0)]
    #[chain(base = [200.0, 346.41016151377545], proximal = 200.0, distal = 200.0, elbow = "left", proximal_mass = 0.15, proximal_inertia = 500.0, distal_mass = 0.15, distal_inertia = 500.0, rotor_inertia = 50.0)]
    struct Loaded {
        g: [f64; 2],
    }
    let runs: [([f64; 2], Vector2<f64>, f64); 2] =
        [([0.0, 0.0], Vector2::new(120.0, -60.0), 0.3), ([0.0, -9810.0], Vector2::zeros(), 0.05)];
    for (g, xd0, seconds) in runs {
        let robot = Loaded { g };
        let accel = |x: &Vector2<f64>, xd: &Vector2<f64>| {
            // W_dyn is in N; M ẍ + c + ∂V/∂x = 1e3 W_dyn at ẍ = 0 gives the bias in kg·mm/s².
            let bias = robot.inverse_dynamics(x, xd, &Vector2::zeros()) * 1e3;
            -(robot.mass_matrix(x).try_inverse().expect("regular") * bias)
        };
        let energy = |x: &Vector2<f64>, xd: &Vector2<f64>| {
            robot.kinetic_energy(x, xd) + robot.potential_energy(x)
        };
        let (mut x, mut xd) = (R0::CENTROID + Vector2::new(15.0, 10.0), xd0);
        let e0 = energy(&x, &xd);
        let t0 = robot.kinetic_energy(&x, &xd);
        let dt: f64 = 1e-4;
        let (mut drift, mut exchanged): (f64, f64) = (0.0, t0);
        for _ in 0..(seconds / dt).round() as usize {
            let f = |x: &Vector2<f64>, xd: &Vector2<f64>| (*xd, accel(x, xd));
            let k1 = f(&x, &xd);
            let k2 = f(&(x + k1.0 * (dt / 2.0)), &(xd + k1.1 * (dt / 2.0)));
            let k3 = f(&(x + k2.0 * (dt / 2.0)), &(xd + k2.1 * (dt / 2.0)));
            let k4 = f(&(x + k3.0 * dt), &(xd + k3.1 * dt));
            x += (k1.0 + k2.0 * 2.0 + k3.0 * 2.0 + k4.0) * (dt / 6.0);
            xd += (k1.1 + k2.1 * 2.0 + k3.1 * 2.0 + k4.1) * (dt / 6.0);
            drift = drift.max((energy(&x, &xd) - e0).abs());
            exchanged = exchanged.max(robot.kinetic_energy(&x, &xd));
        }
        assert!(exchanged > 0.1, "the robot moved: kinetic energy {exchanged} N·mm");
        assert!(
            drift <= 1e-9 * exchanged * seconds,
            "g {g:?}: drift {drift:e} N·mm over {seconds} s, energy exchanged {exchanged} N·mm"
        );
    }
}

/// With actuator torques the power balance holds: `ẋᵀ W_dyn = d(T + V)/dt` along a smooth
/// trajectory (the time derivative by central differences in time).
#[test]
fn power_balance() {
    let robot = LoadedR0;
    let centre = R0::CENTROID;
    let traj = |t: f64| {
        let w = 2.0 * std::f64::consts::PI;
        let x = centre + Vector2::new(50.0 * (w * t).cos(), 30.0 * (2.0 * w * t).sin());
        let xd = Vector2::new(-50.0 * w * (w * t).sin(), 60.0 * w * (2.0 * w * t).cos());
        let xdd = Vector2::new(-50.0 * w * w * (w * t).cos(), -120.0 * w * w * (2.0 * w * t).sin());
        (x, xd, xdd)
    };
    let energy = |t: f64| {
        let (x, xd, _) = traj(t);
        robot.kinetic_energy(&x, &xd) + robot.potential_energy(&x)
    };
    for k in 0..20 {
        let t = k as f64 * 0.05;
        let (x, xd, xdd) = traj(t);
        let power = xd.dot(&robot.inverse_dynamics(&x, &xd, &xdd));
        let h = 1e-5;
        let de = (energy(t + h) - energy(t - h)) / (2.0 * h);
        assert!((power - de).abs() <= 1e-6 * power.abs().max(1.0), "t {t}: {power} vs {de}");
    }
}

/// A robot without masses gets zeros, exactly.
#[test]
fn a_massless_robot_has_no_dynamics() {
    let x = R0::CENTROID;
    let xd = Vector2::new(100.0, -50.0);
    assert_eq!(R0.mass_matrix(&x), SMatrix::<f64, 2, 2>::zeros());
    assert_eq!(R0.inverse_dynamics(&x, &xd, &xd), Vector2::zeros());
    assert_eq!(R0.kinetic_energy(&x, &xd), 0.0);
    assert_eq!(R0.potential_energy(&x), 0.0);
}
