//! Wrong implementations, each one realistic mistake. The tests show that every theorem
//! rejects at least the mutants aimed at it: a property that no wrong implementation can
//! fail would be a defect.

use super::Oracle;
use crate::contract::{Answer, ClearanceAnswer, Dynamics, Redundancy, Unavailable};
use faer::{Col, Mat, MatRef};
use oracle::chain::{Chain, Joint};
use oracle::clearance::{clearance, closest_on_segment, Obstacle};
use oracle::dynamics::{RigidBody, Robot};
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
    /// Jacobian column `j` built on axis `z_{j+1}` instead of `z_j` (a DH off-by-one).
    JacobianAxisOffByOne,
    /// The skeleton as straight segments `O_{i−1} O_i`, without the knees
    /// `K_i = O_{i−1} + d_i z_{i−1}` (right for a planar arm only); `H`, `P_m` and `∇H` from
    /// those segments.
    SkeletonWithoutKnees,
    /// The clearance gradient's `J_m` built as if every joint were revolute
    /// (`z_{j−1} × (P_m − O_{j−1})` for a prismatic joint too).
    ClearanceJacobianAllRevolute,
}

impl RedundancyMutant {
    /// Every redundancy mutant, in corpus order.
    pub const ALL: [RedundancyMutant; 11] = [
        RedundancyMutant::JacobianAxisOffByOne,
        RedundancyMutant::PinvByTranspose,
        RedundancyMutant::NoRankTolerance,
        RedundancyMutant::NoProjector,
        RedundancyMutant::SwappedTaskOrder,
        RedundancyMutant::UnrestrictedSecondTask,
        RedundancyMutant::EndEffectorGradient,
        RedundancyMutant::UnnormalisedGradient,
        RedundancyMutant::VerticesOnly,
        RedundancyMutant::SkeletonWithoutKnees,
        RedundancyMutant::ClearanceJacobianAllRevolute,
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
    fn end_effector_position(&self, chain: &Chain, q: &[f64]) -> Answer<[f64; 3]> {
        Oracle.end_effector_position(chain, q)
    }
    fn end_effector_jacobian(&self, chain: &Chain, q: &[f64]) -> Answer<Mat<f64>> {
        let mut j = Oracle.end_effector_jacobian(chain, q)?;
        if *self == RedundancyMutant::JacobianAxisOffByOne {
            let f = forward_kinematics(chain, q)?;
            let n = chain.dof();
            for k in 0..n {
                if chain.links()[k].joint == oracle::chain::Joint::Revolute {
                    let z = f[(k + 1).min(n)].z();
                    let lin = z.cross(f[n].pos - f[k].pos);
                    for r in 0..3 {
                        j[(r, k)] = lin[r];
                        j[(r + 3, k)] = z[r];
                    }
                }
            }
        }
        Ok(j)
    }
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
            RedundancyMutant::SkeletonWithoutKnees => {
                let frames = forward_kinematics(chain, q)?;
                let (link, p) = (1..frames.len())
                    .map(|i| (i, closest_on_segment(frames[i - 1].pos, frames[i].pos, obstacle.center).1))
                    .min_by(|a, b| (a.1 - obstacle.center).norm().total_cmp(&(b.1 - obstacle.center).norm()))
                    .ok_or_else(|| Unavailable::Failed("a chain without links".into()))?;
                let d = p - obstacle.center;
                let local = frames[link].rot.tr_mul(p - frames[link].pos);
                let jm = oracle::kinematics::point_jacobian(chain, q, LinkPoint { link, local })?;
                answer = ClearanceAnswer { clearance: d.norm() - obstacle.radius, closest_point: p.0, gradient: grad_with(&jm, d.scale(1.0 / d.norm())) };
            }
            RedundancyMutant::ClearanceJacobianAllRevolute => {
                let frames = forward_kinematics(chain, q)?;
                let (p, link) = (c.closest.position, c.closest.point.link);
                answer.gradient = Col::from_fn(chain.dof(), |j| if j < link { frames[j].z().cross(p - frames[j].pos).dot(u) } else { 0.0 });
            }
            _ => {}
        }
        Ok(answer)
    }
}

/// A mistake in the dynamic model. Each variant delegates everything it does not get wrong
/// to the [`Oracle`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DynamicsMutant {
    /// The velocity terms with the wrong sign, consistently: `c → −c` and `S → −S`
    /// (so `S q̇ = c` still holds).
    CoriolisSignFlipped,
    /// Centres of mass at the frame origins (`com = 0`), same inertia about the centre of
    /// mass: the offsets `ⁱr_ci` dropped everywhere (NE, M, c, g, S, energy).
    ComOffsetDropped,
    /// The end-effector wrench taken as expressed in frame `n` instead of the base frame
    /// (force and moment not rotated by `ⁿR₀`).
    WrenchInEndEffectorFrame,
    /// The wrench moment taken about the base origin instead of `O_n`.
    WrenchMomentAboutBaseOrigin,
    /// Gravity with the wrong sign in Newton–Euler (`a₀ = +g`), hence in `g(q)`; the
    /// potential energy is the correct one.
    GravitySignFlipped,
    /// The gravity switch ignored: `NE₀` still includes gravity.
    GravitySwitchIgnored,
    /// A factorization with `S q̇ = c` that is not Christoffel's: `S' = Ṁ − ½ Dᵀ` with
    /// `D = ∂(M q̇)/∂q`, i.e. `D_ik = Σ_j ∂M_ij/∂q_k q̇_j` (`S' q̇ = Ṁ q̇ − ½ ∂(q̇ᵀMq̇)/∂q = c`).
    NonChristoffelFactorization,
    /// `M` with its off-diagonal entries dropped (the energy is the correct one).
    DiagonalInertiaMatrix,
    /// Prismatic columns of the Jacobian computed like revolute ones, `(z × (p_n − p_j); z)`
    /// instead of `(z; 0)`.
    PrismaticJacobianAsRevolute,
    /// The potential energy measured from the configuration `q = 0`, `U(q) − U(0)`: a
    /// constant offset, so `g = ∂U/∂q` and the energy balance still hold.
    PotentialEnergyOffset,
}

impl DynamicsMutant {
    /// Every dynamics mutant, in corpus order.
    pub const ALL: [DynamicsMutant; 10] = [
        DynamicsMutant::CoriolisSignFlipped,
        DynamicsMutant::ComOffsetDropped,
        DynamicsMutant::WrenchInEndEffectorFrame,
        DynamicsMutant::WrenchMomentAboutBaseOrigin,
        DynamicsMutant::GravitySignFlipped,
        DynamicsMutant::GravitySwitchIgnored,
        DynamicsMutant::NonChristoffelFactorization,
        DynamicsMutant::DiagonalInertiaMatrix,
        DynamicsMutant::PrismaticJacobianAsRevolute,
        DynamicsMutant::PotentialEnergyOffset,
    ];

    /// The robot this mutant effectively models (for the mistakes in the robot's data).
    fn model(&self, robot: &Robot) -> Answer<Robot> {
        match self {
            DynamicsMutant::ComOffsetDropped => {
                let bodies = robot.bodies().iter().map(|b| RigidBody { com: [0.0; 3], ..*b }).collect();
                Ok(Robot::new(robot.chain().clone(), bodies, robot.gravity())?)
            }
            DynamicsMutant::GravitySignFlipped => Ok(Robot::new(robot.chain().clone(), robot.bodies().to_vec(), robot.gravity().map(|g| -g))?),
            _ => Ok(robot.clone()),
        }
    }

    /// The wrench the oracle must be given to reproduce this mutant's handling of `w`.
    fn effective_wrench(&self, robot: &Robot, q: &[f64], w: [f64; 6]) -> Answer<[f64; 6]> {
        let (f, mu) = (Vec3([w[0], w[1], w[2]]), Vec3([w[3], w[4], w[5]]));
        let tip = || -> Answer<oracle::kinematics::Pose<f64>> { Ok(forward_kinematics(robot.chain(), q)?[robot.dof()]) };
        let (f, mu) = match self {
            // (f, μ) read as frame-n components: in the base frame they are ⁰Rₙ f, ⁰Rₙ μ.
            DynamicsMutant::WrenchInEndEffectorFrame => {
                let pose = tip()?;
                (pose.rot * f, pose.rot * mu)
            }
            // μ read as a moment about O₀: about O_n it is μ + (O₀ − O_n) × f.
            DynamicsMutant::WrenchMomentAboutBaseOrigin => (f, mu - tip()?.pos.cross(f)),
            _ => (f, mu),
        };
        Ok([f[0], f[1], f[2], mu[0], mu[1], mu[2]])
    }
}

impl Dynamics for DynamicsMutant {
    fn inverse_dynamics(&self, robot: &Robot, q: &[f64], dq: &[f64], ddq: &[f64], gravity: bool, wrench: Option<[f64; 6]>) -> Answer<Vec<f64>> {
        let model = self.model(robot)?;
        let gravity = gravity || *self == DynamicsMutant::GravitySwitchIgnored;
        let wrench = wrench.map(|w| self.effective_wrench(robot, q, w)).transpose()?;
        let tau = Oracle.inverse_dynamics(&model, q, dq, ddq, gravity, wrench)?;
        if *self == DynamicsMutant::CoriolisSignFlipped {
            // NE with the velocity terms subtracted instead of added: NE − 2c.
            let c = Oracle.velocity_terms(robot, q, dq)?;
            return Ok(tau.iter().zip(c).map(|(t, c)| t - 2.0 * c).collect());
        }
        Ok(tau)
    }

    fn inertia_matrix(&self, robot: &Robot, q: &[f64]) -> Answer<Mat<f64>> {
        let m = Oracle.inertia_matrix(&self.model(robot)?, q)?;
        match self {
            DynamicsMutant::DiagonalInertiaMatrix => Ok(Mat::from_fn(m.nrows(), m.ncols(), |i, j| if i == j { m[(i, j)] } else { 0.0 })),
            _ => Ok(m),
        }
    }

    fn velocity_terms(&self, robot: &Robot, q: &[f64], dq: &[f64]) -> Answer<Vec<f64>> {
        let c = Oracle.velocity_terms(&self.model(robot)?, q, dq)?;
        match self {
            DynamicsMutant::CoriolisSignFlipped => Ok(c.iter().map(|x| -x).collect()),
            _ => Ok(c),
        }
    }

    fn gravity_terms(&self, robot: &Robot, q: &[f64]) -> Answer<Vec<f64>> {
        Oracle.gravity_terms(&self.model(robot)?, q)
    }

    fn factorization(&self, robot: &Robot, q: &[f64], dq: &[f64]) -> Answer<Mat<f64>> {
        let model = self.model(robot)?;
        match self {
            DynamicsMutant::CoriolisSignFlipped => Ok(Oracle.factorization(&model, q, dq)? * faer::Scale(-1.0)),
            DynamicsMutant::NonChristoffelFactorization => {
                let n = model.dof();
                let mdot = oracle::dynamics::inertia_matrix_rate(&model, q, dq)?;
                let partials = oracle::dynamics::inertia_matrix_partials(&model, q)?;
                // D_ik = Σ_j ∂M_ij/∂q_k q̇_j; S' = Ṁ − ½ Dᵀ.
                let d = Mat::from_fn(n, n, |i, k| (0..n).map(|j| partials[k][(i, j)] * dq[j]).sum::<f64>());
                Ok(Mat::from_fn(n, n, |i, j| mdot[(i, j)] - 0.5 * d[(j, i)]))
            }
            _ => Oracle.factorization(&model, q, dq),
        }
    }

    fn jacobian(&self, robot: &Robot, q: &[f64]) -> Answer<Mat<f64>> {
        let mut j = Oracle.jacobian(robot, q)?;
        if *self == DynamicsMutant::PrismaticJacobianAsRevolute {
            let frames = forward_kinematics(robot.chain(), q)?;
            let tip = frames[robot.dof()].pos;
            for (k, link) in robot.chain().links().iter().enumerate() {
                if link.joint == Joint::Prismatic {
                    let z = frames[k].z();
                    let lin = z.cross(tip - frames[k].pos);
                    for r in 0..3 {
                        j[(r, k)] = lin[r];
                        j[(r + 3, k)] = z[r];
                    }
                }
            }
        }
        Ok(j)
    }

    fn energy(&self, robot: &Robot, q: &[f64], dq: &[f64]) -> Answer<(f64, f64)> {
        match self {
            DynamicsMutant::ComOffsetDropped => Oracle.energy(&self.model(robot)?, q, dq),
            DynamicsMutant::PotentialEnergyOffset => {
                let (t, u) = Oracle.energy(robot, q, dq)?;
                let zero = vec![0.0; robot.dof()];
                Ok((t, u - Oracle.energy(robot, &zero, &zero)?.1))
            }
            _ => Oracle.energy(robot, q, dq),
        }
    }
}
