//! The symbols of answer formulas, their SI units and what they mean.

use super::units::Unit;
use oracle::exam::ex2::closed_form::Ex2Parameters;

/// What kind of quantity a symbol is (which deliverables may use it).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Class {
    /// `q1 q2` (rad).
    Angle,
    /// `dq1 dq2` (rad/s).
    Velocity,
    /// `ddq1 ddq2` (rad/s²).
    Acceleration,
    /// `t` (s).
    Time,
    /// A physical parameter of `fixtures/ex2.toml`.
    Parameter,
    /// A dynamic coefficient `a_k`, defined by the answer file's own `ex2.a`.
    Coefficient,
    /// `Fy Fz` (N), the tip force of item vi).
    Force,
    /// `g1 g2` (N·m), the gravity torques of Exercise 4.
    Gravity,
    /// `T1 T2` (N·m), the torque bounds of Exercise 4.
    Bound,
}

/// A symbol of the grammar.
#[derive(Clone, Copy, Debug)]
pub struct Symbol {
    /// Its name in formulas.
    pub name: &'static str,
    /// Its class.
    pub class: Class,
    /// Its SI units (for a coefficient: none here, they come from its own formula).
    pub unit: Unit,
    /// What it is.
    pub meaning: &'static str,
}

/// How many coefficients `a1 … a12` a file may define.
pub const MAX_COEFFICIENTS: usize = 12;

const COEFFICIENT_NAMES: [&str; MAX_COEFFICIENTS] = ["a1", "a2", "a3", "a4", "a5", "a6", "a7", "a8", "a9", "a10", "a11", "a12"];

macro_rules! sym {
    ($n:literal, $c:ident, $u:expr, $m:literal) => {
        Symbol { name: $n, class: Class::$c, unit: $u, meaning: $m }
    };
}

const BASE: [Symbol; 30] = [
    sym!("q1", Angle, Unit::ONE, "joint 1 angle (rad)"),
    sym!("q2", Angle, Unit::ONE, "joint 2 angle (rad)"),
    sym!("dq1", Velocity, Unit::PER_S, "joint 1 velocity (rad/s)"),
    sym!("dq2", Velocity, Unit::PER_S, "joint 2 velocity (rad/s)"),
    sym!("ddq1", Acceleration, Unit::PER_S2, "joint 1 acceleration (rad/s²)"),
    sym!("ddq2", Acceleration, Unit::PER_S2, "joint 2 acceleration (rad/s²)"),
    sym!("t", Time, Unit::S, "time (s)"),
    sym!("l1", Parameter, Unit::M, "DH offset d1 of link 1 (m)"),
    sym!("l2", Parameter, Unit::M, "DH length a2 of link 2 (m)"),
    sym!("g0", Parameter, Unit::ACCEL, "gravity acceleration, g = (−g0, 0, 0) (m/s²)"),
    sym!("m1", Parameter, Unit::KG, "mass of link 1 (kg)"),
    sym!("m2", Parameter, Unit::KG, "mass of link 2 (kg)"),
    sym!("rc1x", Parameter, Unit::M, "centre of mass of link 1, x in frame 1 (m)"),
    sym!("rc1y", Parameter, Unit::M, "centre of mass of link 1, y in frame 1 (m)"),
    sym!("rc1z", Parameter, Unit::M, "centre of mass of link 1, z in frame 1 (m)"),
    sym!("rc2x", Parameter, Unit::M, "centre of mass of link 2, x in frame 2 (m)"),
    sym!("Ic1xx", Parameter, Unit::INERTIA, "barycentric inertia of link 1, xx (kg·m²)"),
    sym!("Ic1xy", Parameter, Unit::INERTIA, "barycentric inertia of link 1, xy (kg·m²)"),
    sym!("Ic1xz", Parameter, Unit::INERTIA, "barycentric inertia of link 1, xz (kg·m²)"),
    sym!("Ic1yy", Parameter, Unit::INERTIA, "barycentric inertia of link 1, yy (kg·m²)"),
    sym!("Ic1yz", Parameter, Unit::INERTIA, "barycentric inertia of link 1, yz (kg·m²)"),
    sym!("Ic1zz", Parameter, Unit::INERTIA, "barycentric inertia of link 1, zz (kg·m²)"),
    sym!("Ic2xx", Parameter, Unit::INERTIA, "barycentric inertia of link 2, xx (kg·m²)"),
    sym!("Ic2yy", Parameter, Unit::INERTIA, "barycentric inertia of link 2, yy (kg·m²)"),
    sym!("Ic2zz", Parameter, Unit::INERTIA, "barycentric inertia of link 2, zz (kg·m²)"),
    sym!("Fy", Force, Unit::NEWTON, "tip force, y0 component (N)"),
    sym!("Fz", Force, Unit::NEWTON, "tip force, z0 component (N)"),
    sym!("g1", Gravity, Unit::TORQUE, "Exercise 4: gravity torque g1(q0) (N·m)"),
    sym!("g2", Gravity, Unit::TORQUE, "Exercise 4: gravity torque g2(q0) (N·m)"),
    sym!("T1", Bound, Unit::TORQUE, "Exercise 4: torque bound T1 (N·m)"),
];

/// Index of the first coefficient `a1` in the symbol table.
pub const FIRST_COEFFICIENT: usize = 31;
/// Index of the first physical parameter (`l1`).
pub const FIRST_PARAMETER: usize = 7;
/// Number of physical parameters.
pub const PARAMETERS: usize = 18;

/// Every symbol, in table order (the index of a [`super::expr::Node::Var`]).
pub fn table() -> &'static [Symbol] {
    static TABLE: std::sync::OnceLock<Vec<Symbol>> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        let mut t = BASE.to_vec();
        t.push(sym!("T2", Bound, Unit::TORQUE, "Exercise 4: torque bound T2 (N·m)"));
        for name in COEFFICIENT_NAMES {
            t.push(Symbol { name, class: Class::Coefficient, unit: Unit::ONE, meaning: "dynamic coefficient, defined by ex2.a" });
        }
        t
    })
}

/// The index of a symbol by name.
pub fn index(name: &str) -> Option<usize> {
    table().iter().position(|s| s.name == name)
}

/// The index of `q1`, `dq1`, … by name (panics on a typo in this crate).
pub fn ix(name: &str) -> usize {
    index(name).unwrap_or_else(|| panic!("no symbol {name}"))
}

/// The 18 physical parameters in table order.
pub fn parameter_values(p: &Ex2Parameters) -> [f64; PARAMETERS] {
    let i = p.ic1;
    [p.l1, p.l2, p.g0, p.m1, p.m2, p.rc1[0], p.rc1[1], p.rc1[2], p.rc2x, i[0][0], i[0][1], i[0][2], i[1][1], i[1][2], i[2][2], p.ic2[0], p.ic2[1], p.ic2[2]]
}

/// The parameters from their values in table order.
pub fn parameters_from(v: &[f64]) -> Ex2Parameters {
    Ex2Parameters {
        l1: v[0],
        l2: v[1],
        g0: v[2],
        m1: v[3],
        m2: v[4],
        rc1: [v[5], v[6], v[7]],
        rc2x: v[8],
        ic1: [[v[9], v[10], v[11]], [v[10], v[12], v[13]], [v[11], v[13], v[14]]],
        ic2: [v[15], v[16], v[17]],
    }
}
