//! Wrong Exercise-2 models, each one realistic mistake (several are the official text's
//! typos, see `docs/discrepancies.md`).

use super::Oracle;
use crate::contract::{Answer, Ex2Model, Ex2Parameters};
use faer::Mat;
use oracle::exam::ex2::{closed_form as cf, official};
use std::f64::consts::PI;

/// A mistake in the Exercise-2 model; what it does not concern is the oracle's.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ex2Mutant {
    /// The text's `g₁` (`a₄g₀ cos q₁ sin q₂`).
    GravityTextTypo,
    /// The text's `Y₂₂ = sin q₂ cos q₂ q̇₁ q̇₂`.
    RegressorTextTypo,
    /// The text's `τ_d1` (the `a₅` term without `sin 2t`).
    DesiredTorqueTextTypo,
    /// The `q₂ = π` equilibria forgotten.
    MissingFoldedFamily,
    /// The text's formula for the `q₂ = π` equilibria.
    FoldedFamilyTextFormula,
    /// `p̈ = J M Jᵀ F` (the MATLAB's `M` where `M⁻¹` belongs).
    TipAccelerationWithM,
    /// `S = c q̇ᵀ/‖q̇‖²`: `S q̇ = c` but not from Christoffel symbols.
    NonChristoffelFactorization,
    /// `a₄ = +m₂(l₂ + r_c2x)` with the exam's regressor.
    CoefficientSign,
    /// Balancing with `r_c2x = +l₂`.
    BalancingWrongSide,
    /// Centrifugal/Coriolis sign flipped (`c → −c`, `S → −S`).
    CoriolisSign,
    /// The regressor without its velocity terms: `Y(q, 0, q̈)` (right at rest only).
    RegressorWithoutVelocityTerms,
}

impl Ex2Mutant {
    /// Every Exercise-2 mutant, in corpus order.
    pub const ALL: [Ex2Mutant; 11] = [
        Ex2Mutant::GravityTextTypo,
        Ex2Mutant::RegressorTextTypo,
        Ex2Mutant::DesiredTorqueTextTypo,
        Ex2Mutant::MissingFoldedFamily,
        Ex2Mutant::FoldedFamilyTextFormula,
        Ex2Mutant::TipAccelerationWithM,
        Ex2Mutant::NonChristoffelFactorization,
        Ex2Mutant::CoefficientSign,
        Ex2Mutant::BalancingWrongSide,
        Ex2Mutant::CoriolisSign,
        Ex2Mutant::RegressorWithoutVelocityTerms,
    ];
}

fn neg(m: Mat<f64>) -> Mat<f64> {
    m * faer::Scale(-1.0)
}

impl Ex2Model for Ex2Mutant {
    fn coefficients(&self, p: &Ex2Parameters) -> Answer<Vec<f64>> {
        let mut a = Oracle.coefficients(p)?;
        if *self == Ex2Mutant::CoefficientSign {
            a[3] = -a[3];
        }
        Ok(a)
    }
    fn regressor(&self, p: &Ex2Parameters, q: [f64; 2], dq: [f64; 2], ddq: [f64; 2]) -> Answer<Mat<f64>> {
        let dq = if *self == Ex2Mutant::RegressorWithoutVelocityTerms { [0.0; 2] } else { dq };
        let mut y = Oracle.regressor(p, q, dq, ddq)?;
        if *self == Ex2Mutant::RegressorTextTypo {
            y[(1, 1)] = official::regressor_y22_text(q, dq);
        }
        Ok(y)
    }
    fn inertia_matrix(&self, p: &Ex2Parameters, q: [f64; 2]) -> Answer<Mat<f64>> {
        Oracle.inertia_matrix(p, q)
    }
    fn velocity_terms(&self, p: &Ex2Parameters, q: [f64; 2], dq: [f64; 2]) -> Answer<Vec<f64>> {
        let c = Oracle.velocity_terms(p, q, dq)?;
        Ok(if *self == Ex2Mutant::CoriolisSign { c.iter().map(|x| -x).collect() } else { c })
    }
    fn factorization(&self, p: &Ex2Parameters, q: [f64; 2], dq: [f64; 2]) -> Answer<Mat<f64>> {
        match self {
            Ex2Mutant::CoriolisSign => Ok(neg(Oracle.factorization(p, q, dq)?)),
            Ex2Mutant::NonChristoffelFactorization => {
                let c = Oracle.velocity_terms(p, q, dq)?;
                let n2 = dq[0] * dq[0] + dq[1] * dq[1];
                Ok(Mat::from_fn(2, 2, |i, j| if n2 > 0.0 { c[i] * dq[j] / n2 } else { 0.0 }))
            }
            _ => Oracle.factorization(p, q, dq),
        }
    }
    fn gravity_terms(&self, p: &Ex2Parameters, q: [f64; 2]) -> Answer<Vec<f64>> {
        if *self == Ex2Mutant::GravityTextTypo {
            return Ok(official::gravity_text(&cf::coefficients(p), p.g0, q).to_vec());
        }
        Oracle.gravity_terms(p, q)
    }
    fn desired_torque(&self, p: &Ex2Parameters, t: f64) -> Answer<Vec<f64>> {
        let mut tau = Oracle.desired_torque(p, t)?;
        if *self == Ex2Mutant::DesiredTorqueTextTypo {
            tau[0] = official::desired_torque_1_text(&cf::coefficients(p), p.g0, t);
        }
        Ok(tau)
    }
    fn equilibria(&self, p: &Ex2Parameters) -> Answer<Vec<[f64; 2]>> {
        let all = Oracle.equilibria(p)?;
        let folded = |q: &[f64; 2]| (q[1].abs() - PI).abs() < 1e-9;
        Ok(match self {
            Ex2Mutant::MissingFoldedFamily => all.into_iter().filter(|q| !folded(q)).collect(),
            Ex2Mutant::FoldedFamilyTextFormula => {
                let mut rest: Vec<[f64; 2]> = all.into_iter().filter(|q| !folded(q)).collect();
                rest.extend(official::folded_equilibria_text(&cf::coefficients(p)).into_iter().map(|q1| [cf::wrap(q1), PI]));
                rest
            }
            _ => all,
        })
    }
    fn balancing(&self, p: &Ex2Parameters) -> Answer<Ex2Parameters> {
        let mut b = Oracle.balancing(p)?;
        if *self == Ex2Mutant::BalancingWrongSide {
            b.rc2x = p.l2;
        }
        Ok(b)
    }
    fn tip_acceleration(&self, p: &Ex2Parameters, q: [f64; 2], force: [f64; 2]) -> Answer<Vec<f64>> {
        if *self == Ex2Mutant::TipAccelerationWithM {
            return Ok(official::tip_acceleration_matlab(&cf::coefficients(p), p.l2, q, force).to_vec());
        }
        Oracle.tip_acceleration(p, q, force)
    }
}
