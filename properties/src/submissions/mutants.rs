//! Wrong implementations, each one realistic mistake. The tests show that every theorem
//! rejects at least the mutants aimed at it: a property that no wrong implementation can
//! fail would be a defect.

use super::Oracle;
use crate::contract::{Answer, ClearanceAnswer, Redundancy, Unavailable};
use faer::{Col, Mat, MatRef};
use oracle::chain::Chain;
use oracle::clearance::{clearance, Obstacle};
use oracle::kinematics::{forward_kinematics, jacobian, LinkPoint};
use oracle::vec3::Vec3;

/// A mistake in redundancy resolution or in the clearance pipeline.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RedundancyMutant {
    /// `J#` replaced by `Jᵀ` everywhere.
    PinvByTranspose,
    /// Pseudoinverse that inverts every non-zero singular value (no rank tolerance).
    NoRankTolerance,
    /// PG without the null-space projector: `q̇ = J# v + α ∇H`.
    NoProjector,
    /// TP with the task order swapped (task 2 gets priority).
    SwappedTaskOrder,
    /// TP with `J₂#` instead of `(J₂ P₁)#`.
    UnrestrictedSecondTask,
    /// Clearance gradient with the end-effector Jacobian instead of `J_m`.
    EndEffectorGradient,
    /// Clearance gradient `J_mᵀ (P_m − C)` without normalisation.
    UnnormalisedGradient,
    /// Closest point searched among the joint positions (frame origins) only.
    VerticesOnly,
}

impl RedundancyMutant {
    pub const ALL: [RedundancyMutant; 8] = [
        RedundancyMutant::PinvByTranspose,
        RedundancyMutant::NoRankTolerance,
        RedundancyMutant::NoProjector,
        RedundancyMutant::SwappedTaskOrder,
        RedundancyMutant::UnrestrictedSecondTask,
        RedundancyMutant::EndEffectorGradient,
        RedundancyMutant::UnnormalisedGradient,
        RedundancyMutant::VerticesOnly,
    ];
}

fn naive_pinv(j: MatRef<'_, f64>) -> Answer<Mat<f64>> {
    let svd = j.thin_svd().map_err(|e| Unavailable::Failed(format!("{e:?}")))?;
    let s = svd.S().column_vector();
    let (u, v) = (svd.U(), svd.V());
    let mut out = Mat::zeros(j.ncols(), j.nrows());
    for k in 0..s.nrows() {
        if s[k] > 0.0 {
            out += (v.col(k) * u.col(k).transpose()) * faer::Scale(1.0 / s[k]);
        }
    }
    Ok(out)
}

impl RedundancyMutant {
    fn pinv(&self, j: MatRef<'_, f64>) -> Answer<Mat<f64>> {
        match self {
            RedundancyMutant::PinvByTranspose => Ok(j.transpose().to_owned()),
            RedundancyMutant::NoRankTolerance => naive_pinv(j),
            _ => Oracle.pseudoinverse(j),
        }
    }
}

impl Redundancy for RedundancyMutant {
    fn pseudoinverse(&self, j: MatRef<'_, f64>) -> Answer<Mat<f64>> {
        self.pinv(j)
    }

    fn projected_gradient(&self, j: MatRef<'_, f64>, v: &Col<f64>, alpha: f64, grad: &Col<f64>) -> Answer<Col<f64>> {
        if !matches!(self, RedundancyMutant::PinvByTranspose | RedundancyMutant::NoRankTolerance | RedundancyMutant::NoProjector) {
            return Oracle.projected_gradient(j, v, alpha, grad);
        }
        let jp = self.pinv(j)?;
        let n = j.ncols();
        let step = grad * faer::Scale(alpha);
        let null_term = match self {
            RedundancyMutant::NoProjector => step,
            _ => (Mat::<f64>::identity(n, n) - &jp * j) * &step,
        };
        Ok(&jp * v + null_term)
    }

    fn task_priority(&self, j1: MatRef<'_, f64>, v1: &Col<f64>, j2: MatRef<'_, f64>, v2: &Col<f64>) -> Answer<Col<f64>> {
        match self {
            RedundancyMutant::SwappedTaskOrder => return Oracle.task_priority(j2, v2, j1, v1),
            RedundancyMutant::PinvByTranspose | RedundancyMutant::NoRankTolerance | RedundancyMutant::UnrestrictedSecondTask => {}
            _ => return Oracle.task_priority(j1, v1, j2, v2),
        }
        let j1p = self.pinv(j1)?;
        let n = j1.ncols();
        let p1 = Mat::<f64>::identity(n, n) - &j1p * j1;
        let restricted = match self {
            RedundancyMutant::UnrestrictedSecondTask => j2.to_owned(),
            _ => j2 * &p1,
        };
        let base = &j1p * v1;
        Ok(&base + self.pinv(restricted.as_ref())? * (v2 - j2 * &base))
    }

    fn clearance(&self, chain: &Chain, q: &[f64], obstacle: &Obstacle) -> Answer<ClearanceAnswer> {
        let mut answer = Oracle.clearance(chain, q, obstacle)?;
        let c = clearance(chain, q, obstacle)?;
        let diff = Vec3(answer.closest_point) - obstacle.center;
        let u = diff.scale(1.0 / diff.norm());
        let grad_with = |jm: &Mat<f64>, w: Vec3<f64>| Col::from_fn(chain.dof(), |j| (0..3).map(|r| jm[(r, j)] * w[r]).sum());
        match self {
            RedundancyMutant::EndEffectorGradient => {
                answer.gradient = grad_with(&jacobian(chain, q)?, u);
            }
            RedundancyMutant::UnnormalisedGradient => {
                answer.gradient = grad_with(&c.closest_point_jacobian(chain, q)?, diff);
            }
            RedundancyMutant::VerticesOnly => {
                let frames = forward_kinematics(chain, q)?;
                let (k, p) = frames
                    .iter()
                    .enumerate()
                    .map(|(k, f)| (k, f.pos))
                    .min_by(|a, b| (a.1 - obstacle.center).norm().total_cmp(&(b.1 - obstacle.center).norm()))
                    .expect("frames are never empty");
                let d = p - obstacle.center;
                let jm = oracle::kinematics::point_jacobian(chain, q, LinkPoint { link: k, local: Vec3::zero() })?;
                answer = ClearanceAnswer {
                    clearance: d.norm() - obstacle.radius,
                    closest_point: p.0,
                    gradient: grad_with(&jm, d.scale(1.0 / d.norm())),
                };
            }
            _ => {}
        }
        Ok(answer)
    }
}
