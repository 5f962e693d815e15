//! Strategies for the exam's own robots with random parameters.

pub use super::scaled;
use oracle::exam::ex2::closed_form::Ex2Parameters;
use proptest::prelude::*;


/// Physically valid random parameters: lengths in `[0.1, 1]` m, masses in `[0.5, 5]` kg,
/// `r_c1 ∈ [−0.5, 0.5]³` m and `r_c2x ∈ [−1.1, −0.1]` m (steps of 0.1) with
/// `r_c1x, r_c1z, a₄, a₆ ≠ 0` (the exam's "generically non-zero"; `|l₂ + r_c2x| ≥ 0.05`),
/// link 1 inertia `R diag(I) Rᵀ` of a box with sides in `[0.05, 0.5]` m and whole-degree
/// angles (triangle inequality strict), link 2 diagonal of such a box; `g₀ = 9.81`.
pub fn ex2_parameters() -> impl Strategy<Value = Ex2Parameters> {
    let nonzero = || prop_oneof![scaled(1..=5, 0.1), scaled(-5..=-1, 0.1)];
    let side = || scaled(1..=10, 0.05);
    (
        (scaled(1..=10, 0.1), scaled(1..=10, 0.1), scaled(5..=50, 0.1), scaled(5..=50, 0.1)),
        (nonzero(), scaled(-5..=5, 0.1), nonzero(), scaled(-10..=-1, 0.1)),
        ((side(), side(), side()), (scaled(-180..=180, 1.0), scaled(-90..=90, 1.0), scaled(-180..=180, 1.0))),
        (side(), side(), side()),
    )
        .prop_map(|((l1, l2, m1, m2), (rx, ry, rz, rc2x), ((a, b, c), (y, p, r)), (u, v, w))| {
            let box_inertia = |m: f64, a: f64, b: f64, c: f64| [m * (b * b + c * c) / 12.0, m * (a * a + c * c) / 12.0, m * (a * a + b * b) / 12.0];
            let d = box_inertia(m1, a, b, c);
            let (cy, sy, cp, sp, cr, sr) = (y.to_radians().cos(), y.to_radians().sin(), p.to_radians().cos(), p.to_radians().sin(), r.to_radians().cos(), r.to_radians().sin());
            let rot = [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr], [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr], [-sp, cp * sr, cp * cr]];
            let mut ic1 = [[0.0; 3]; 3];
            for i in 0..3 {
                for j in 0..3 {
                    ic1[i][j] = (0..3).map(|k| rot[i][k] * d[k] * rot[j][k]).sum();
                }
            }
            for i in 0..3 {
                for j in 0..i {
                    ic1[i][j] = ic1[j][i];
                }
            }
            // a₄ = −m₂(l₂ + r_c2x) ≠ 0: keep the COM off the joint-2 axis.
            let rc2x = if (l2 + rc2x).abs() < 0.05 { rc2x - 0.1 } else { rc2x };
            Ex2Parameters { l1, l2, g0: 9.81, m1, m2, rc1: [rx, ry, rz], rc2x, ic1, ic2: box_inertia(m2, u, v, w) }
        })
}


/// An Exercise-4 case: the Exercise-2 robot with random parameters, a configuration with
/// `‖g(q)‖ ≥ 0.1` (not an equilibrium), a velocity with each joint at rest with probability
/// 1/3, bounds `T_i = 5 · max_q |g_i|` (closed-form maximum of the Exercise-2 robot:
/// `max|g₁| = g₀√((|a₄|+|a₅|)² + a₆²)`, `max|g₂| = g₀|a₄|`), and a random torque in the box.
#[derive(Clone, Debug)]
pub struct Ex4Case {
    /// The Exercise-2 parameters ([`ex2_parameters`]).
    pub parameters: Ex2Parameters,
    /// The Exercise-2 robot they define (`oracle::exam::ex2::robot`).
    pub robot: oracle::dynamics::Robot,
    /// `q` (2 entries in `[−3.14, 3.14]` rad, steps of 0.01), with `‖g(q)‖ ≥ 0.1`.
    pub q: Vec<f64>,
    /// `q̇` (2 entries): each 0 with probability 1/3, else in `[−3, 3]` rad/s (steps of 0.1).
    pub dq: Vec<f64>,
    /// `T_i = 5 · max_q |g_i|` (N·m).
    pub bounds: Vec<f64>,
    /// A torque with `|τ_i| ≤ T_i` (fractions of the bounds in steps of 0.05).
    pub other_torque: Vec<f64>,
}

/// Closed-form `max_q |g_i(q)|` of the Exercise-2 robot.
pub fn ex2_max_abs_gravity(p: &Ex2Parameters) -> [f64; 2] {
    let a = oracle::exam::ex2::closed_form::coefficients(p);
    [p.g0 * ((a[3].abs() + a[4].abs()).powi(2) + a[5] * a[5]).sqrt(), p.g0 * a[3].abs()]
}

/// An [`Ex4Case`]: [`ex2_parameters`], a configuration that is not an equilibrium
/// (`‖g(q)‖ ≥ 0.1`), a velocity, the bounds and a random torque in the box (bounds at
/// [`Ex4Case`]).
pub fn ex4_case() -> impl Strategy<Value = Ex4Case> {
    let angle = || scaled(-314..=314, 0.01);
    let speed = || prop_oneof![1 => Just(0.0), 2 => scaled(-30..=30, 0.1)];
    let fraction = || scaled(-20..=20, 0.05);
    (ex2_parameters(), (angle(), angle()), (speed(), speed()), (fraction(), fraction()))
        .prop_map(|(parameters, (q1, q2), (d1, d2), (f1, f2))| {
            let robot = oracle::exam::ex2::robot(&parameters).expect("valid parameters");
            let max = ex2_max_abs_gravity(&parameters);
            let bounds = vec![5.0 * max[0], 5.0 * max[1]];
            let other_torque = vec![f1 * bounds[0], f2 * bounds[1]];
            Ex4Case { parameters, robot, q: vec![q1, q2], dq: vec![d1, d2], bounds, other_torque }
        })
        .prop_filter("not an equilibrium: ‖g(q)‖ ≥ 0.1", |c| {
            let g = oracle::dynamics::gravity_terms(&c.robot, &c.q).expect("valid");
            g[0].hypot(g[1]) >= 0.1
        })
}

/// Random Exercise-2 parameters with 6 random states `(q, q̇, q̈)` (angles in whole
/// hundredths of a radian in `[−π, π]`, rates in `[−3, 3]`).
pub fn ex2_case() -> impl Strategy<Value = crate::theorems::ex2::Ex2Case> {
    let a = || scaled(-314..=314, 0.01);
    let v = || scaled(-30..=30, 0.1);
    let state = move || ((a(), a()), (v(), v()), (v(), v())).prop_map(|((q1, q2), (d1, d2), (e1, e2))| [[q1, q2], [d1, d2], [e1, e2]]);
    (ex2_parameters(), prop::collection::vec(state(), 6)).prop_map(|(parameters, states)| crate::theorems::ex2::Ex2Case { parameters, states })
}
