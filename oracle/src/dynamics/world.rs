//! The chain in the base frame, as the composite-inertia algorithms ([`super::inertia_matrix`],
//! [`super::coriolis`]) use it: spatial vectors in base-frame axes **about the base origin**
//! `O_0`, angular part first.
//!
//! - motion `m = (ω; u)`, with `u` the velocity of the point of the body at `O_0`
//!   (`u = v_P − ω × P` for any point `P` of the body);
//! - force `f = (n; f)`, with `n` the moment about `O_0`;
//! - the power of a force on a motion is `fᵀ m = nᵀω + fᵀu`.
//!
//! **Joint motion subspace.** Joint `i` (axis `z = z_{i−1}` through `p = O_{i−1}`, both in
//! the base frame) moves link `i` relative to link `i−1` with `s_i q̇_i`:
//!
//! ```text
//! revolute:  s_i = (z; p × z)        prismatic:  s_i = (0; z)
//! ```
//!
//! so `v_i = Σ_{k ≤ i} s_k q̇_k` is the spatial velocity of link `i`; `s_i` is fixed in link
//! `i−1` (and in link `i`), hence `ṡ_i = v_i × s_i`, with the motion cross product
//! `(ω; u) × (a; b) = (ω × a; ω × b + u × a)`.
//!
//! **Spatial inertia about `O_0`.** A body of mass `m`, first moment `h = m c` (`c` its
//! centre of mass in the base frame) and rotational inertia `Ī` about `O_0` (base axes) has
//! the momentum
//!
//! ```text
//! I (ω; u) = (Ī ω + h × u;  m u + ω × h)
//! Ī = ⁰R_i I_c ⁰R_iᵀ + m (cᵀc 𝟙 − c cᵀ)            (I_c about the centre of mass)
//! ```
//!
//! In this frame the inertia of a set of bodies is the plain sum of the ten numbers
//! `(m, h, Ī)`: the composite inertia `I^C_i = Σ_{k ≥ i} I_k` needs no change of frame.
//!
//! **Kinematics.** With `⁰R_{i−1} = [x y z]`, `⁰p_{i−1} = p` and the DH row of link `i`
//! (`A_i = Rot_z(θ) Trans_z(d) Trans_x(a) Rot_x(α)`):
//!
//! ```text
//! x' = cθ x + sθ y,   y' = cθ y − sθ x
//! ⁰R_i = [x',  cα y' + sα z,  cα z − sα y'],     ⁰p_i = p + a x' + d z
//! ```

use super::body::RigidBody;
use super::link_frame::DhConstants;
use crate::chain::Joint;
use crate::scalar::{sin_cos, Real};
use crate::vec3::Vec3;
use std::any::{Any, TypeId};
use std::cell::RefCell;

/// A spatial 6-vector, angular part first.
pub(crate) type Sv<T> = [T; 6];

/// How a kernel evaluates `a b + c`. The kernels below are written once, generic over it;
/// the two evaluations run the same expression trees (`a b + c` only where the formula
/// has a product added to something), so [`Rounded`] is the plain left-to-right `f64`
/// arithmetic and [`Fused`] the same with one rounding per product-sum.
pub(crate) trait MulAdd {
    /// `a b + c`.
    fn madd<T: Real>(a: T, b: T, c: T) -> T;
    /// `a b + c d` (fused: `madd(a, b, c d)`).
    fn dot2<T: Real>(a: T, b: T, c: T, d: T) -> T {
        Self::madd(a, b, c * d)
    }
    /// `a b − c d` (fused: `madd(a, b, −(c d))`).
    fn det2<T: Real>(a: T, b: T, c: T, d: T) -> T {
        Self::madd(a, b, -(c * d))
    }
    /// `x − a b` (fused: `madd(−a, b, x)`).
    fn sub_mul<T: Real>(x: T, a: T, b: T) -> T {
        Self::madd(-a, b, x)
    }
}

/// `a b + c` rounded twice: any CPU, any scalar.
pub(crate) enum Rounded {}

impl MulAdd for Rounded {
    #[inline(always)]
    fn madd<T: Real>(a: T, b: T, c: T) -> T {
        a * b + c
    }
    #[inline(always)]
    fn dot2<T: Real>(a: T, b: T, c: T, d: T) -> T {
        a * b + c * d
    }
    #[inline(always)]
    fn det2<T: Real>(a: T, b: T, c: T, d: T) -> T {
        a * b - c * d
    }
    #[inline(always)]
    fn sub_mul<T: Real>(x: T, a: T, b: T) -> T {
        x - a * b
    }
}

/// `a b + c` fused (`mul_add`, one rounding): only for code compiled with the FMA
/// instructions (`#[target_feature(enable = "fma")]`), where it is one instruction;
/// elsewhere `mul_add` is a library call.
pub(crate) enum Fused {}

impl MulAdd for Fused {
    #[inline(always)]
    fn madd<T: Real>(a: T, b: T, c: T) -> T {
        a.mul_add(b, c)
    }
}

/// `(f(0), f(1), f(2))`.
#[inline(always)]
fn vec3_from<T>(f: impl Fn(usize) -> T) -> Vec3<T> {
    Vec3([f(0), f(1), f(2)])
}

/// `a × b`.
#[inline(always)]
fn cross<M: MulAdd, T: Real>(a: Vec3<T>, b: Vec3<T>) -> Vec3<T> {
    let ([a0, a1, a2], [b0, b1, b2]) = (a.0, b.0);
    Vec3([M::det2(a1, b2, a2, b1), M::det2(a2, b0, a0, b2), M::det2(a0, b1, a1, b0)])
}

/// `aᵀ b` of two spatial vectors.
#[inline(always)]
pub(crate) fn dot6<T: Real>(a: &Sv<T>, b: &Sv<T>) -> T {
    dot6_with::<Rounded, T>(a, b)
}

/// `aᵀ b`, summed left to right.
#[inline(always)]
pub(crate) fn dot6_with<M: MulAdd, T: Real>(a: &Sv<T>, b: &Sv<T>) -> T {
    let mut sum = a[0] * b[0];
    for k in 1..6 {
        sum = M::madd(a[k], b[k], sum);
    }
    sum
}

/// The angular (`[0..3]`) and linear (`[3..6]`) halves.
#[inline(always)]
pub(crate) fn halves<T: Real>(v: &Sv<T>) -> (Vec3<T>, Vec3<T>) {
    (Vec3([v[0], v[1], v[2]]), Vec3([v[3], v[4], v[5]]))
}

/// `(a; b)` as one spatial vector.
#[inline(always)]
pub(crate) fn join<T: Real>(a: Vec3<T>, b: Vec3<T>) -> Sv<T> {
    [a[0], a[1], a[2], b[0], b[1], b[2]]
}

/// Motion cross product `v × m = (ω × a; ω × b + u × a)` for `v = (ω; u)`, `m = (a; b)`.
#[inline(always)]
pub(crate) fn motion_cross<T: Real>(v: &Sv<T>, m: &Sv<T>) -> Sv<T> {
    let ((w, u), (a, b)) = (halves(v), halves(m));
    join(w.cross(a), w.cross(b) + u.cross(a))
}

/// A symmetric 3×3 matrix by its upper triangle `[xx, xy, xz, yy, yz, zz]`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Sym3<T>(pub [T; 6]);

impl<T: Real> Sym3<T> {
    pub fn zero() -> Self {
        Sym3([T::from(0.0); 6])
    }
    /// `S v`.
    #[inline(always)]
    pub fn mul_vec(&self, v: Vec3<T>) -> Vec3<T> {
        self.mul_vec_with::<Rounded>(v)
    }
    /// `S v`, each row summed left to right.
    #[inline(always)]
    pub fn mul_vec_with<M: MulAdd>(&self, v: Vec3<T>) -> Vec3<T> {
        let [xx, xy, xz, yy, yz, zz] = self.0;
        let [x, y, z] = v.0;
        let row = |a: T, b: T, c: T| M::madd(c, z, M::madd(b, y, a * x));
        Vec3([row(xx, xy, xz), row(xy, yy, yz), row(xz, yz, zz)])
    }
    #[inline(always)]
    pub fn add_assign(&mut self, o: &Self) {
        for (a, b) in self.0.iter_mut().zip(o.0) {
            *a += b;
        }
    }
}

/// The spatial inertia `(m, h, Ī)` of a body (or of a set of bodies) about `O_0`, base axes
/// (module documentation).
#[derive(Clone, Copy, Debug)]
pub(crate) struct SpatialInertia<T> {
    pub mass: T,
    pub h: Vec3<T>,
    pub inertia: Sym3<T>,
}

impl<T: Real> SpatialInertia<T> {
    pub fn zero() -> Self {
        SpatialInertia {
            mass: T::from(0.0),
            h: Vec3::zero(),
            inertia: Sym3::zero(),
        }
    }
    /// The momentum `I v = (Ī ω + h × u; m u + ω × h)` of the motion `v = (ω; u)`.
    #[inline(always)]
    pub fn apply(&self, v: &Sv<T>) -> Sv<T> {
        self.apply_with::<Rounded>(v)
    }
    /// [`Self::apply`] with `a b + c` evaluated by `M`.
    #[inline(always)]
    pub fn apply_with<M: MulAdd>(&self, v: &Sv<T>) -> Sv<T> {
        let (w, u) = halves(v);
        let (moment, cross_wh) = (self.inertia.mul_vec_with::<M>(w), cross::<M, T>(w, self.h));
        let linear = vec3_from(|k| M::madd(u[k], self.mass, cross_wh[k]));
        join(moment + cross::<M, T>(self.h, u), linear)
    }
    #[inline(always)]
    pub fn add_assign(&mut self, o: &Self) {
        self.mass += o.mass;
        self.h += o.h;
        self.inertia.add_assign(&o.inertia);
    }
}

/// A link's body as the recursions need it, in frame `i`: mass, centre of mass, and the
/// barycentric inertia (its symmetric part) split about its **middle** principal moment
/// `λ₂` (`λ₁ ≤ λ₂ ≤ λ₃`, axes `e_k`):
///
/// ```text
/// I_c = λ₂ 𝟙 + g₊ g₊ᵀ − g₋ g₋ᵀ,   g₊ = √(λ₃ − λ₂) e₃,   g₋ = √(λ₂ − λ₁) e₁
/// ```
///
/// (cached by [`super::Robot`]). Rotated to the base frame, `R I_c Rᵀ = λ₂ 𝟙 + G₊ G₊ᵀ −
/// G₋ G₋ᵀ` with `G = R g`: at most two products by `R` instead of a full similarity, one
/// for an axisymmetric body (two equal moments, e.g. a cylinder), none for a sphere or a
/// point mass; a term that is exactly zero is left out.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct BodyConstants {
    pub mass: f64,
    pub com: [f64; 3],
    pub lambda: f64,
    pub plus: Option<[f64; 3]>,
    pub minus: Option<[f64; 3]>,
}

impl BodyConstants {
    pub fn new(b: &RigidBody) -> Self {
        let i = &b.inertia;
        let sym = |r: usize, c: usize| 0.5 * (i[r][c] + i[c][r]);
        let a = [
            [i[0][0], sym(0, 1), sym(0, 2)],
            [sym(0, 1), i[1][1], sym(1, 2)],
            [sym(0, 2), sym(1, 2), i[2][2]],
        ];
        let (values, vectors) = jacobi_eigen(a);
        let mut order = [0, 1, 2];
        order.sort_by(|&x, &y| values[x].total_cmp(&values[y]));
        let lambda = values[order[1]];
        let term = |k: usize, gap: f64| {
            let w = gap.max(0.0).sqrt();
            (w > 0.0).then(|| [vectors[0][k] * w, vectors[1][k] * w, vectors[2][k] * w])
        };
        BodyConstants {
            mass: b.mass,
            com: b.com,
            lambda,
            plus: term(order[2], values[order[2]] - lambda),
            minus: term(order[0], lambda - values[order[0]]),
        }
    }
}

/// Eigenvalues and eigenvectors (the columns of the second result) of a symmetric 3×3
/// matrix by cyclic Jacobi rotations: `A = V diag(λ) Vᵀ` to round-off.
fn jacobi_eigen(mut a: [[f64; 3]; 3]) -> ([f64; 3], [[f64; 3]; 3]) {
    let mut v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for _sweep in 0..50 {
        let off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
        let diag = a[0][0] * a[0][0] + a[1][1] * a[1][1] + a[2][2] * a[2][2];
        if off <= f64::EPSILON * f64::EPSILON * 1e-4 * diag || off == 0.0 {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][q] == 0.0 {
                continue;
            }
            // the rotation in the (p, q) plane that zeroes a[p][q]
            let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            // A ← A J (columns p, q), then A ← Jᵀ A (rows p, q)
            for row in a.iter_mut() {
                let (akp, akq) = (row[p], row[q]);
                row[p] = c * akp - s * akq;
                row[q] = s * akp + c * akq;
            }
            let (rp, rq) = (a[p], a[q]);
            for k in 0..3 {
                a[p][k] = c * rp[k] - s * rq[k];
                a[q][k] = s * rp[k] + c * rq[k];
            }
            for row in v.iter_mut() {
                let (vp, vq) = (row[p], row[q]);
                row[p] = c * vp - s * vq;
                row[q] = s * vp + c * vq;
            }
        }
    }
    ([a[0][0], a[1][1], a[2][2]], v)
}

/// `(sin θ_i, cos θ_i, d_i)` of link `i` at `q_i`. The kinematic passes evaluate these for
/// all links first: the `sin_cos` calls are independent of each other and overlap, instead
/// of lying on the chain of frame products.
#[inline(always)]
pub(crate) fn joint_trig<T: Real>(c: &DhConstants, q: T) -> (T, T, T) {
    let (theta, d) = match c.joint {
        Joint::Revolute => (q + c.theta, T::from(c.d)),
        Joint::Prismatic => (T::from(c.theta), q + c.d),
    };
    let (st, ct) = sin_cos(theta);
    (st, ct, d)
}

/// Frame `i` in the base frame: the columns of `⁰R_i` and the origin `⁰p_i`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct WorldFrame<T> {
    pub x: Vec3<T>,
    pub y: Vec3<T>,
    pub z: Vec3<T>,
    pub p: Vec3<T>,
}

impl<T: Real> WorldFrame<T> {
    /// The base frame.
    pub fn base() -> Self {
        let (o, z) = (T::from(1.0), T::from(0.0));
        WorldFrame {
            x: Vec3([o, z, z]),
            y: Vec3([z, o, z]),
            z: Vec3([z, z, o]),
            p: Vec3::zero(),
        }
    }

    /// Frame `i` from frame `i−1` (`self`), the DH row of link `i` and its [`joint_trig`].
    #[inline(always)]
    pub fn next(&self, c: &DhConstants, trig: (T, T, T)) -> Self {
        self.next_with::<Rounded>(c, trig)
    }
    /// [`Self::next`] with `a b + c` evaluated by `M`.
    #[inline(always)]
    pub fn next_with<M: MulAdd>(&self, c: &DhConstants, (st, ct, d): (T, T, T)) -> Self {
        let (sa, ca, a) = (T::from(c.sin_alpha), T::from(c.cos_alpha), T::from(c.a));
        // u s ± v t, componentwise
        let sum = |u: Vec3<T>, s: T, v: Vec3<T>, t: T| vec3_from(|k| M::dot2(u[k], s, v[k], t));
        let diff = |u: Vec3<T>, s: T, v: Vec3<T>, t: T| vec3_from(|k| M::det2(u[k], s, v[k], t));
        let x = sum(self.x, ct, self.y, st);
        let y = diff(self.y, ct, self.x, st);
        WorldFrame {
            x,
            y: sum(y, ca, self.z, sa),
            z: diff(self.z, ca, y, sa),
            p: vec3_from(|k| M::madd(self.z[k], d, M::madd(x[k], a, self.p[k]))),
        }
    }

    /// The motion subspace `s` of the joint whose axis is this frame's `z` through its
    /// origin: `(z; p × z)` (revolute) or `(0; z)` (prismatic).
    #[inline(always)]
    pub fn joint_motion(&self, joint: Joint) -> Sv<T> {
        self.joint_motion_with::<Rounded>(joint)
    }
    /// [`Self::joint_motion`] with `a b + c` evaluated by `M`.
    #[inline(always)]
    pub fn joint_motion_with<M: MulAdd>(&self, joint: Joint) -> Sv<T> {
        match joint {
            Joint::Revolute => join(self.z, cross::<M, T>(self.p, self.z)),
            Joint::Prismatic => join(Vec3::zero(), self.z),
        }
    }

    /// The spatial inertia about `O_0` of a body given in this frame: `h = m c` with
    /// `c = p + R c_i`, and `Ī = R I_c Rᵀ + m (cᵀc 𝟙 − c cᵀ) = (λ₂ + hᵀc) 𝟙 + G₊ G₊ᵀ −
    /// G₋ G₋ᵀ − h cᵀ` ([`BodyConstants`]).
    #[inline(always)]
    pub fn inertia(&self, b: &BodyConstants) -> SpatialInertia<T> {
        self.inertia_with::<Rounded>(b)
    }
    /// [`Self::inertia`] with `a b + c` evaluated by `M`.
    #[inline(always)]
    pub fn inertia_with<M: MulAdd>(&self, b: &BodyConstants) -> SpatialInertia<T> {
        // R v = (x v₀ + y v₁) + z v₂
        let local = |v: &[f64; 3]| {
            let (v0, v1, v2) = (T::from(v[0]), T::from(v[1]), T::from(v[2]));
            vec3_from(|k| M::madd(self.z[k], v2, M::madd(self.y[k], v1, self.x[k] * v0)))
        };
        let m = T::from(b.mass);
        let c = self.p + local(&b.com);
        let h = c.scale(m);
        let sigma = T::from(b.lambda) + M::madd(h[2], c[2], M::madd(h[1], c[1], h[0] * c[0]));
        // the upper triangle of −h cᵀ (= −m c cᵀ), then + G₊ G₊ᵀ and − G₋ G₋ᵀ
        const UPPER: [(usize, usize); 6] = [(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)];
        let hn = -h;
        let mut e = [hn[0] * c[0], hn[0] * c[1], hn[0] * c[2], hn[1] * c[1], hn[1] * c[2], hn[2] * c[2]];
        if let Some(g) = &b.plus {
            let g = local(g);
            for (x, (p, q)) in e.iter_mut().zip(UPPER) {
                *x = M::madd(g[p], g[q], *x);
            }
        }
        if let Some(g) = &b.minus {
            let g = local(g);
            for (x, (p, q)) in e.iter_mut().zip(UPPER) {
                *x = M::sub_mul(*x, g[p], g[q]);
            }
        }
        let [xx, xy, xz, yy, yz, zz] = e;
        SpatialInertia {
            mass: m,
            h,
            inertia: Sym3([xx + sigma, xy, xz, yy + sigma, yz, zz + sigma]),
        }
    }
}

thread_local! {
    /// One buffer set per type of [`with_scratch`], kept by each thread with its type's id.
    static SCRATCH: RefCell<Vec<(TypeId, Box<dyn Any>)>> = const { RefCell::new(Vec::new()) };
}

/// Runs `f` on this thread's buffers of type `W` (made with `W::default()` on first use,
/// then reused: the recursions allocate no workspace per call once warm). A nested call
/// while the buffers are in use gets fresh ones.
pub(crate) fn with_scratch<W: Default + 'static, R>(f: impl FnOnce(&mut W) -> R) -> R {
    let mut f = Some(f);
    let id = TypeId::of::<W>();
    let reused = SCRATCH
        .try_with(|cell| {
            let mut all = cell.try_borrow_mut().ok()?;
            let k = match all.iter().position(|(t, _)| *t == id) {
                Some(k) => k,
                None => {
                    all.push((id, Box::new(W::default())));
                    all.len() - 1
                }
            };
            let w = all[k].1.downcast_mut::<W>()?;
            Some((f.take()?)(w))
        })
        .ok()
        .flatten();
    match reused {
        Some(r) => r,
        None => (f.take().expect("f runs once"))(&mut W::default()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_principal_split_reproduces_the_inertia() {
        let tensors = [
            [[0.3, 0.01, -0.02], [0.01, 0.5, 0.03], [-0.02, 0.03, 0.4]],
            [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            [[0.0, 0.0, 0.0], [0.0, 0.35, 0.0], [0.0, 0.0, 0.0]],
            [[2.0, 1e-9, 0.0], [1e-9, 2.0, 0.0], [0.0, 0.0, -0.5]],
            [[0.13, 0.0, 0.0], [0.0, 0.524, 0.0], [0.0, 0.0, 0.539]],
        ];
        for inertia in tensors {
            let b = BodyConstants::new(&RigidBody { mass: 1.0, com: [0.0; 3], inertia });
            let scale = inertia.as_flattened().iter().fold(0.0f64, |a, x| a.max(x.abs()));
            let [plus, minus] = [b.plus, b.minus].map(|g| g.unwrap_or([0.0; 3]));
            for p in 0..3 {
                for q in 0..3 {
                    let rebuilt = if p == q { b.lambda } else { 0.0 } + plus[p] * plus[q]
                        - minus[p] * minus[q];
                    assert!(
                        (rebuilt - inertia[p][q]).abs() <= 4.0 * f64::EPSILON * scale,
                        "{inertia:?}: [{p}][{q}] {rebuilt} vs {}",
                        inertia[p][q]
                    );
                }
            }
        }
    }

    #[test]
    fn repeated_principal_moments_need_fewer_terms() {
        let terms = |inertia: [[f64; 3]; 3]| {
            let b = BodyConstants::new(&RigidBody { mass: 1.0, com: [0.0; 3], inertia });
            usize::from(b.plus.is_some()) + usize::from(b.minus.is_some())
        };
        let diag = |a: f64, b: f64, c: f64| [[a, 0.0, 0.0], [0.0, b, 0.0], [0.0, 0.0, c]];
        assert_eq!(terms(diag(0.13, 0.524, 0.539)), 2, "three distinct moments");
        assert_eq!(terms(diag(1.8e-3, 1.3e-3, 1.8e-3)), 1, "a cylinder about y");
        assert_eq!(terms(diag(1.5e-4, 1.5e-4, 4e-5)), 1, "a cylinder about z");
        assert_eq!(terms(diag(0.0, 0.35, 0.0)), 1, "a rod");
        assert_eq!(terms(diag(0.2, 0.2, 0.2)), 0, "a sphere");
        assert_eq!(terms(diag(0.0, 0.0, 0.0)), 0, "a point mass");
    }
}
