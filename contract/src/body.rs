//! Rigid-body inertial data of one link, its physical-consistency checks, and its
//! conversion to the ten standard inertial parameters.
//!
//! A [`RigidBody`] is given in the frame `i` of its link: `com` is the centre of mass
//! `ⁱr_ci` (m), `inertia` the inertia tensor `ⁱI_ci` about the centre of mass in frame-`i`
//! axes (kg·m²). A physically realisable body has
//!
//! - finite data and `mass ≥ 0`;
//! - a symmetric inertia tensor (`|I_jk − I_kj| ≤ 1e-9 · max|I|`);
//! - principal moments `I₁, I₂, I₃ ≥ 0` (positive semidefinite tensor);
//! - the triangle inequality `I_a + I_b ≥ I_c` for every permutation of the principal
//!   moments (a mass distribution `ρ ≥ 0` gives `I_a + I_b − I_c = 2∫ρ x_c² ≥ 0`);
//! - no inertia without mass (`mass = 0 ⇒ I = 0`).
//!
//! The comparisons with zero use the tolerance [`PHYSICAL_RTOL`]` · (I₁ + I₂ + I₃)`.
//! Published parameter sets are not always consistent (Corke's PUMA 560: link 1 is
//! massless with `I_yy = 0.35`, link 3 has `I_xx + I_zz < I_yy`), so the last three
//! conditions can be downgraded to [`Warning`]s with [`RigidBody::validate_lenient`]; the
//! first two are always errors, since the recursions would compute garbage.

use crate::error::{ensure_finite, OracleError, Result};
use serde::{Deserialize, Serialize};

/// Relative tolerance of the sign and triangle-inequality checks on principal moments.
pub const PHYSICAL_RTOL: f64 = 1e-9;
/// Relative tolerance of the symmetry check of the inertia tensor.
pub const SYMMETRY_RTOL: f64 = 1e-9;

/// Mass, centre of mass and barycentric inertia of one link, in the link's frame `i`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RigidBody {
    /// Mass `m_i` (kg).
    pub mass: f64,
    /// Centre of mass `ⁱr_ci` in frame `i` (m).
    pub com: [f64; 3],
    /// Inertia tensor `ⁱI_ci` about the centre of mass, frame-`i` axes (kg·m²).
    pub inertia: [[f64; 3]; 3],
}

/// A physical inconsistency that [`RigidBody::validate_lenient`] tolerates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Issue {
    /// `mass = 0` but the inertia tensor is not zero.
    MasslessWithInertia,
    /// A principal moment of inertia is negative (the tensor is indefinite).
    NegativePrincipalMoment,
    /// Two principal moments sum to less than the third.
    TriangleInequality,
}

/// A tolerated inconsistency of a body, with a message giving the numbers.
#[derive(Clone, Debug, PartialEq)]
pub struct Warning {
    /// The link (1-based) the body belongs to, when known.
    pub link: Option<usize>,
    /// Which condition is violated.
    pub issue: Issue,
    /// The violated condition with the numbers (principal moments in kg·m²).
    pub message: String,
}

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.link {
            Some(i) => write!(f, "link {i}: {}", self.message),
            None => f.write_str(&self.message),
        }
    }
}

/// The ten standard inertial parameters of a link, about the **origin** of frame `i`, in
/// frame-`i` axes: `π = (m, m c_x, m c_y, m c_z, I_xx, I_xy, I_xz, I_yy, I_yz, I_zz)`, where
/// `I_O = I_c + m (cᵀc 𝟙 − c cᵀ)` (parallel-axis theorem, `c = ⁱr_ci`). The dynamics is
/// linear in these parameters.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct InertialParameters {
    /// `m`.
    pub mass: f64,
    /// First moment of mass `h = m c` (kg·m).
    pub first_moment: [f64; 3],
    /// Inertia tensor `I_O` about the origin of frame `i` (kg·m²).
    pub inertia_origin: [[f64; 3]; 3],
}

impl InertialParameters {
    /// The parameter vector `(m, h_x, h_y, h_z, I_xx, I_xy, I_xz, I_yy, I_yz, I_zz)`.
    pub fn to_vector(&self) -> [f64; 10] {
        let [hx, hy, hz] = self.first_moment;
        let i = &self.inertia_origin;
        [
            self.mass, hx, hy, hz, i[0][0], i[0][1], i[0][2], i[1][1], i[1][2], i[2][2],
        ]
    }

    /// The inverse of [`to_vector`](Self::to_vector) (any real vector, physical or not).
    pub fn from_vector(p: &[f64; 10]) -> Self {
        InertialParameters {
            mass: p[0],
            first_moment: [p[1], p[2], p[3]],
            inertia_origin: [[p[4], p[5], p[6]], [p[5], p[7], p[8]], [p[6], p[8], p[9]]],
        }
    }
}

impl RigidBody {
    /// A point mass `mass` at `com` (zero barycentric inertia).
    pub fn point_mass(mass: f64, com: [f64; 3]) -> Self {
        RigidBody {
            mass,
            com,
            inertia: [[0.0; 3]; 3],
        }
    }

    /// A body with a diagonal barycentric inertia `diag(ixx, iyy, izz)`.
    pub fn with_diagonal_inertia(mass: f64, com: [f64; 3], ixx: f64, iyy: f64, izz: f64) -> Self {
        RigidBody {
            mass,
            com,
            inertia: [[ixx, 0.0, 0.0], [0.0, iyy, 0.0], [0.0, 0.0, izz]],
        }
    }

    /// The standard parameters about the frame origin: `h = m c`,
    /// `I_O = I_c + m (cᵀc 𝟙 − c cᵀ)`.
    pub fn inertial_parameters(&self) -> InertialParameters {
        let (m, c) = (self.mass, self.com);
        let cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
        let mut io = self.inertia;
        for (j, row) in io.iter_mut().enumerate() {
            for (k, x) in row.iter_mut().enumerate() {
                *x += m * (if j == k { cc } else { 0.0 } - c[j] * c[k]);
            }
        }
        InertialParameters {
            mass: m,
            first_moment: c.map(|x| m * x),
            inertia_origin: io,
        }
    }

    /// The body with the given standard parameters: `c = h / m`,
    /// `I_c = I_O − m (cᵀc 𝟙 − c cᵀ)`. A zero mass needs `h = 0` (then `c = 0`, `I_c = I_O`).
    /// The result is not validated.
    pub fn from_inertial_parameters(p: &InertialParameters) -> Result<RigidBody> {
        ensure_finite("inertial parameters", &p.to_vector())?;
        let (m, h) = (p.mass, p.first_moment);
        if m == 0.0 {
            if h != [0.0; 3] {
                return Err(OracleError::Physical {
                    what: "inertial parameters".into(),
                    why: format!("zero mass with non-zero first moment {h:?} kg·m"),
                });
            }
            return Ok(RigidBody {
                mass: 0.0,
                com: [0.0; 3],
                inertia: p.inertia_origin,
            });
        }
        let c = h.map(|x| x / m);
        let cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
        let mut inertia = p.inertia_origin;
        for (j, row) in inertia.iter_mut().enumerate() {
            for (k, x) in row.iter_mut().enumerate() {
                *x -= m * (if j == k { cc } else { 0.0 } - c[j] * c[k]);
            }
        }
        Ok(RigidBody {
            mass: m,
            com: c,
            inertia,
        })
    }

    /// Principal moments of the (symmetrised) barycentric inertia, non-decreasing.
    pub fn principal_moments(&self) -> [f64; 3] {
        symmetric_eigenvalues(&self.inertia)
    }

    /// All checks of the module documentation; the first violated one is the error.
    pub fn validate_strict(&self) -> Result<()> {
        match self.validate_lenient()?.into_iter().next() {
            None => Ok(()),
            Some(w) => Err(OracleError::Physical {
                what: "rigid body".into(),
                why: w.message,
            }),
        }
    }

    /// Finiteness, `mass ≥ 0` and symmetry are errors; the other inconsistencies (see the
    /// module documentation) are returned as warnings, in the order massless-with-inertia,
    /// negative principal moment, triangle inequality.
    pub fn validate_lenient(&self) -> Result<Vec<Warning>> {
        ensure_finite("body mass", &[self.mass])?;
        ensure_finite("body centre of mass", &self.com)?;
        ensure_finite("body inertia", self.inertia.as_flattened())?;
        let physical = |why: String| OracleError::Physical {
            what: "rigid body".into(),
            why,
        };
        if self.mass < 0.0 {
            return Err(physical(format!("negative mass {} kg", self.mass)));
        }
        let i = &self.inertia;
        let scale = i.as_flattened().iter().fold(0.0f64, |a, x| a.max(x.abs()));
        for (j, k) in [(0, 1), (0, 2), (1, 2)] {
            if (i[j][k] - i[k][j]).abs() > SYMMETRY_RTOL * scale {
                return Err(physical(format!(
                    "inertia tensor is not symmetric: I[{j}][{k}] = {} but I[{k}][{j}] = {} \
                     (relative tolerance {SYMMETRY_RTOL:e})",
                    i[j][k], i[k][j]
                )));
            }
        }
        let mut warnings = Vec::new();
        let warn = |issue, message| Warning {
            link: None,
            issue,
            message,
        };
        if self.mass == 0.0 && scale > 0.0 {
            warnings.push(warn(
                Issue::MasslessWithInertia,
                format!("massless body with non-zero inertia (largest entry {scale:e} kg·m²)"),
            ));
        }
        let p = self.principal_moments();
        let tol = PHYSICAL_RTOL * (p[0].abs() + p[1].abs() + p[2].abs());
        if p[0] < -tol {
            warnings.push(warn(
                Issue::NegativePrincipalMoment,
                format!(
                    "inertia tensor is not positive semidefinite: principal moments \
                     ({:.6e}, {:.6e}, {:.6e}) kg·m²",
                    p[0], p[1], p[2]
                ),
            ));
        }
        // With p sorted, the only triangle inequality that can fail is p0 + p1 ≥ p2.
        if p[0] + p[1] < p[2] - tol {
            warnings.push(warn(
                Issue::TriangleInequality,
                format!(
                    "principal moments violate the triangle inequality: I1 + I2 = {:.6e} < I3 = {:.6e} \
                     (principal moments ({:.6e}, {:.6e}, {:.6e}) kg·m²)",
                    p[0] + p[1],
                    p[2],
                    p[0],
                    p[1],
                    p[2]
                ),
            ));
        }
        Ok(warnings)
    }
}

/// Eigenvalues of a symmetric 3×3 matrix (upper triangle used), non-decreasing, by the
/// closed-form trigonometric solution of the characteristic cubic.
pub fn symmetric_eigenvalues(a: &[[f64; 3]; 3]) -> [f64; 3] {
    let (a00, a11, a22, a01, a02, a12) = (a[0][0], a[1][1], a[2][2], a[0][1], a[0][2], a[1][2]);
    let off = a01 * a01 + a02 * a02 + a12 * a12;
    let mut e = if off == 0.0 {
        [a00, a11, a22]
    } else {
        let q = (a00 + a11 + a22) / 3.0;
        let (b00, b11, b22) = (a00 - q, a11 - q, a22 - q);
        let p = ((b00 * b00 + b11 * b11 + b22 * b22 + 2.0 * off) / 6.0).sqrt();
        // det(B)/2 with B = (A − q𝟙)/p.
        let det = b00 * (b11 * b22 - a12 * a12) - a01 * (a01 * b22 - a12 * a02)
            + a02 * (a01 * a12 - b11 * a02);
        let r = (det / (2.0 * p * p * p)).clamp(-1.0, 1.0);
        let phi = r.acos() / 3.0;
        let largest = q + 2.0 * p * phi.cos();
        let smallest = q + 2.0 * p * (phi + 2.0 * std::f64::consts::FRAC_PI_3).cos();
        [smallest, 3.0 * q - largest - smallest, largest]
    };
    e.sort_by(f64::total_cmp);
    e
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eigenvalues_of_a_rotated_diagonal_tensor_are_its_diagonal() {
        // R diag(1, 2, 4) Rᵀ for a rotation about (1, 1, 1)/√3 by 0.7 rad.
        let (s, c) = 0.7f64.sin_cos();
        let u = [1.0 / 3f64.sqrt(); 3];
        let mut r = [[0.0; 3]; 3];
        for j in 0..3 {
            for k in 0..3 {
                let cross = [[0.0, -u[2], u[1]], [u[2], 0.0, -u[0]], [-u[1], u[0], 0.0]][j][k];
                r[j][k] = c * (j == k) as i32 as f64 + s * cross + (1.0 - c) * u[j] * u[k];
            }
        }
        let d = [1.0, 2.0, 4.0];
        let mut a = [[0.0; 3]; 3];
        for j in 0..3 {
            for k in 0..3 {
                a[j][k] = (0..3).map(|l| r[j][l] * d[l] * r[k][l]).sum();
            }
        }
        let e = symmetric_eigenvalues(&a);
        for (x, y) in e.iter().zip(d) {
            assert!((x - y).abs() < 1e-12, "{e:?}");
        }
    }
}
