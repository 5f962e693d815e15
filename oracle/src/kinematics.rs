//! Forward kinematics and geometric Jacobians of a DH [`Chain`].
//!
//! Conventions: all vectors in the base frame 0; the geometric Jacobian is `6×n` with the
//! **linear rows first** (`v = J[0..3] q̇`) and the angular rows after (`ω = J[3..6] q̇`).
//! Column `j` (joint `j+1`, axis `z_j`, origin `p_j` of frame `j`) of the Jacobian of a
//! point `p` on link `k` is
//!
//! ```text
//! revolute:  [ z_j × (p − p_j) ; z_j ]      prismatic: [ z_j ; 0 ]      (j < k)
//! ```
//!
//! and zero for `j ≥ k` (joints after link `k` do not move it).

use crate::chain::{Chain, DhLink};
use crate::error::{ensure_finite, ensure_len, OracleError, Result};
use crate::scalar::{sin_cos, Real};
use crate::vec3::{Mat3, Vec3};
use faer::{Mat, MatMut};

/// A rigid transform: frame orientation `rot` and origin `pos`, both in the base frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose<T> {
    /// Rotation: its columns are the frame's axes `x, y, z` (`⁰R_i` in [`frames`];
    /// `ⁱ⁻¹R_i` for a single [`dh_transform`]).
    pub rot: Mat3<T>,
    /// Origin of the frame (m; `p_i` in base coordinates in [`frames`]).
    pub pos: Vec3<T>,
}

impl<T: Real> Pose<T> {
    /// The base frame itself: `R = I`, `p = 0`.
    pub fn identity() -> Self {
        Pose { rot: Mat3::identity(), pos: Vec3::zero() }
    }
    /// `self · other`.
    pub fn compose(&self, other: &Pose<T>) -> Pose<T> {
        Pose { rot: self.rot * other.rot, pos: self.pos + self.rot * other.pos }
    }
    /// Maps a point given in this frame's coordinates to the base frame.
    pub fn apply(&self, point: Vec3<T>) -> Vec3<T> {
        self.pos + self.rot * point
    }
    /// Axis `z` of the frame.
    pub fn z(&self) -> Vec3<T> {
        self.rot.col(2)
    }
}

/// The DH transform `A_i(q_i) = Rot_z(θ) Trans_z(d) Trans_x(a) Rot_x(α)`.
pub fn dh_transform<T: Real>(link: &DhLink, q: T) -> Pose<T> {
    dh_transform_with(link, q, sin_cos(link.alpha))
}

/// [`dh_transform`] with `(sin α, cos α)` given (a chain caches them, `Chain::alpha_trig`).
#[inline]
fn dh_transform_with<T: Real>(link: &DhLink, q: T, (sin_alpha, cos_alpha): (f64, f64)) -> Pose<T> {
    let (theta, d) = crate::chain::theta_d(link, q);
    let (st, ct) = sin_cos(theta);
    let (sa, ca) = (T::from(sin_alpha), T::from(cos_alpha));
    let a = T::from(link.a);
    let z = T::from(0.0);
    Pose {
        rot: Mat3([[ct, -st * ca, st * sa], [st, ct * ca, -ct * sa], [z, sa, ca]]),
        pos: Vec3([ct * a, st * a, d]),
    }
}

/// Frames `0..=n` in the base frame: `out[0]` is the identity, `out[i] = A_1 ⋯ A_i`.
pub fn frames<T: Real>(chain: &Chain, q: &[T]) -> Vec<Pose<T>> {
    let mut out = Vec::with_capacity(chain.dof() + 1);
    let mut pose = Pose::identity();
    out.push(pose);
    for ((link, &trig), &qi) in chain.links().iter().zip(chain.alpha_trig()).zip(q) {
        pose = pose.compose(&dh_transform_with(link, qi, trig));
        out.push(pose);
    }
    out
}

/// Validated `f64` frames (length and finiteness of `q` checked).
pub fn forward_kinematics(chain: &Chain, q: &[f64]) -> Result<Vec<Pose<f64>>> {
    chain.check_joints("q", q)?;
    Ok(frames(chain, q))
}

/// A point rigidly attached to link `link` (frame `link`, 0 = base), with coordinates
/// `local` in that frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkPoint {
    /// Index `k` of the link (and of its frame `k`) the point moves with; 0 is the base.
    pub link: usize,
    /// Coordinates of the point in frame `k` (m).
    pub local: Vec3<f64>,
}

/// Writes into `out` (6×n) the geometric Jacobian of point `p` (base frame) moving with
/// link `link`, given the frames of the chain. Allocation-free.
pub fn jacobian_into(chain: &Chain, frames: &[Pose<f64>], link: usize, p: Vec3<f64>, mut out: MatMut<'_, f64>) {
    out.fill(0.0);
    for j in 0..link.min(chain.dof()) {
        let z = frames[j].z();
        let (lin, ang) = match chain.links()[j].joint {
            crate::chain::Joint::Revolute => (z.cross(p - frames[j].pos), z),
            crate::chain::Joint::Prismatic => (z, Vec3::zero()),
        };
        for r in 0..3 {
            out[(r, j)] = lin[r];
            out[(r + 3, j)] = ang[r];
        }
    }
}

/// Geometric Jacobian (6×n, linear rows first, base frame) of the origin of frame `n`:
/// column `j` is `[z_j × (p_n − p_j) ; z_j]` (revolute) or `[z_j ; 0]` (prismatic).
///
/// Same values as [`jacobian_into`] on [`forward_kinematics`], without the list of frames:
/// the forward pass parks `(p_j ; z_j)` in column `j` of the result, the second pass
/// overwrites it once `p_n` is known.
pub fn jacobian(chain: &Chain, q: &[f64]) -> Result<Mat<f64>> {
    chain.check_joints("q", q)?;
    let n = chain.dof();
    let mut j = Mat::<f64>::zeros(6, n);
    let mut pose = Pose::identity();
    for (c, ((link, &trig), &qi)) in chain.links().iter().zip(chain.alpha_trig()).zip(q).enumerate() {
        let col = j.col_as_slice_mut(c);
        col[..3].copy_from_slice(&pose.pos.0);
        col[3..].copy_from_slice(&pose.z().0);
        pose = pose.compose(&dh_transform_with(link, qi, trig));
    }
    let p = pose.pos;
    for (c, link) in chain.links().iter().enumerate() {
        let col = j.col_as_slice_mut(c);
        let (pj, z) = (Vec3([col[0], col[1], col[2]]), Vec3([col[3], col[4], col[5]]));
        let (lin, ang) = match link.joint {
            crate::chain::Joint::Revolute => (z.cross(p - pj), z),
            crate::chain::Joint::Prismatic => (z, Vec3::zero()),
        };
        col[..3].copy_from_slice(&lin.0);
        col[3..].copy_from_slice(&ang.0);
    }
    Ok(j)
}

/// Geometric Jacobian (6×n) of a point fixed on a link; the angular rows are the angular
/// velocity of that link.
pub fn point_jacobian(chain: &Chain, q: &[f64], point: LinkPoint) -> Result<Mat<f64>> {
    if point.link > chain.dof() {
        return Err(OracleError::Shape {
            what: "link index of the point".into(),
            expected: format!("0..={}", chain.dof()),
            got: point.link.to_string(),
        });
    }
    ensure_finite("point coordinates", &point.local.0)?;
    let f = forward_kinematics(chain, q)?;
    let p = f[point.link].apply(point.local);
    let mut j = Mat::zeros(6, chain.dof());
    jacobian_into(chain, &f, point.link, p, j.as_mut());
    Ok(j)
}

/// Rows `rows` of a Jacobian (e.g. `0..2` for the planar linear velocity `(ẋ, ẏ)`).
pub fn rows(j: &Mat<f64>, rows: std::ops::Range<usize>) -> Mat<f64> {
    j.subrows(rows.start, rows.len()).to_owned()
}

/// `v` as a [`Vec3`]: [`OracleError::Shape`] unless it has 3 entries,
/// [`OracleError::NonFinite`] unless they are finite.
pub fn vec3_from(what: &str, v: &[f64]) -> Result<Vec3<f64>> {
    ensure_len(what, 3, v.len())?;
    ensure_finite(what, v)?;
    Ok(Vec3([v[0], v[1], v[2]]))
}
