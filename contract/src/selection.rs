//! A submission restricted to the contracts it is graded on, so that a crate implements
//! only the traits it covers: [`Selection`] answers every trait, forwarding the selected
//! ones to the submission and "not implemented" for the others. The harness's
//! `properties::grade!` builds it from its `only: [...]` list, a runner of the process
//! protocol ([`crate::process::server::serve`]) from the hand-in's.

use crate::chain::Chain;
use crate::obstacle::Obstacle;
use crate::robot::Robot;
use crate::{Answer, ClearanceAnswer, Dynamics, EnergyDecrease, Ex2Model, Ex2Parameters, Redundancy};
use faer::{Col, Mat, MatRef};
use std::marker::PhantomData;

/// Marks a contract as graded: its methods are the submission's.
pub struct Selected;
/// Marks a contract as not graded: its methods answer "not implemented".
pub struct Unselected;

/// `T` graded on `Redundancy` (`R`), `Dynamics` (`D`), `Ex2Model` (`X`) and
/// `EnergyDecrease` (`E`), each [`Selected`] or [`Unselected`]. `T` implements the
/// selected traits only.
pub struct Selection<T, R, D, X, E> {
    submission: T,
    selected: PhantomData<Markers<R, D, X, E>>,
}

/// The four markers, held without owning a value of them (so `Selection` is `Send + Sync`
/// whatever they are).
type Markers<R, D, X, E> = fn() -> (R, D, X, E);

impl<T, R, D, X, E> Selection<T, R, D, X, E> {
    /// Wraps `submission`; the type parameters `R, D, X, E` say which traits forward to it.
    pub fn new(submission: T) -> Self {
        Selection { submission, selected: PhantomData }
    }
}

/// The methods of a trait, each forwarded to the submission.
macro_rules! forward {
    ($trait:ident: $(fn $method:ident(&self $(, $arg:ident: $ty:ty)*) -> $ret:ty;)*) => {
        $(fn $method(&self $(, $arg: $ty)*) -> $ret {
            $trait::$method(&self.submission $(, $arg)*)
        })*
    };
}

impl<T: Redundancy, D, X, E> Redundancy for Selection<T, Selected, D, X, E> {
    forward! { Redundancy:
        fn end_effector_position(&self, chain: &Chain, q: &[f64]) -> Answer<[f64; 3]>;
        fn end_effector_jacobian(&self, chain: &Chain, q: &[f64]) -> Answer<Mat<f64>>;
        fn pseudoinverse(&self, j: MatRef<'_, f64>) -> Answer<Mat<f64>>;
        fn projected_gradient(&self, j: MatRef<'_, f64>, v: &Col<f64>, alpha: f64, grad: &Col<f64>) -> Answer<Col<f64>>;
        fn task_priority(&self, j1: MatRef<'_, f64>, v1: &Col<f64>, j2: MatRef<'_, f64>, v2: &Col<f64>) -> Answer<Col<f64>>;
        fn clearance(&self, chain: &Chain, q: &[f64], obstacle: &Obstacle) -> Answer<ClearanceAnswer>;
    }
}
impl<T, D, X, E> Redundancy for Selection<T, Unselected, D, X, E> {}

impl<T: Dynamics, R, X, E> Dynamics for Selection<T, R, Selected, X, E> {
    forward! { Dynamics:
        fn inverse_dynamics(&self, robot: &Robot, q: &[f64], dq: &[f64], ddq: &[f64], gravity: bool, wrench: Option<[f64; 6]>) -> Answer<Vec<f64>>;
        fn inertia_matrix(&self, robot: &Robot, q: &[f64]) -> Answer<Mat<f64>>;
        fn velocity_terms(&self, robot: &Robot, q: &[f64], dq: &[f64]) -> Answer<Vec<f64>>;
        fn gravity_terms(&self, robot: &Robot, q: &[f64]) -> Answer<Vec<f64>>;
        fn factorization(&self, robot: &Robot, q: &[f64], dq: &[f64]) -> Answer<Mat<f64>>;
        fn jacobian(&self, robot: &Robot, q: &[f64]) -> Answer<Mat<f64>>;
        fn energy(&self, robot: &Robot, q: &[f64], dq: &[f64]) -> Answer<(f64, f64)>;
    }
}
impl<T, R, X, E> Dynamics for Selection<T, R, Unselected, X, E> {}

impl<T: Ex2Model, R, D, E> Ex2Model for Selection<T, R, D, Selected, E> {
    forward! { Ex2Model:
        fn coefficients(&self, p: &Ex2Parameters) -> Answer<Vec<f64>>;
        fn regressor(&self, p: &Ex2Parameters, q: [f64; 2], dq: [f64; 2], ddq: [f64; 2]) -> Answer<Mat<f64>>;
        fn inertia_matrix(&self, p: &Ex2Parameters, q: [f64; 2]) -> Answer<Mat<f64>>;
        fn velocity_terms(&self, p: &Ex2Parameters, q: [f64; 2], dq: [f64; 2]) -> Answer<Vec<f64>>;
        fn factorization(&self, p: &Ex2Parameters, q: [f64; 2], dq: [f64; 2]) -> Answer<Mat<f64>>;
        fn gravity_terms(&self, p: &Ex2Parameters, q: [f64; 2]) -> Answer<Vec<f64>>;
        fn desired_torque(&self, p: &Ex2Parameters, t: f64) -> Answer<Vec<f64>>;
        fn equilibria(&self, p: &Ex2Parameters) -> Answer<Vec<[f64; 2]>>;
        fn balancing(&self, p: &Ex2Parameters) -> Answer<Ex2Parameters>;
        fn tip_acceleration(&self, p: &Ex2Parameters, q: [f64; 2], force: [f64; 2]) -> Answer<Vec<f64>>;
    }
}
impl<T, R, D, E> Ex2Model for Selection<T, R, D, Unselected, E> {}

impl<T: EnergyDecrease, R, D, X> EnergyDecrease for Selection<T, R, D, X, Selected> {
    forward! { EnergyDecrease:
        fn fastest_energy_decrease(&self, robot: &Robot, q: &[f64], dq: &[f64], bounds: &[f64]) -> Answer<Vec<f64>>;
        fn energy_decrease_at_rest(&self, robot: &Robot, q: &[f64], bounds: &[f64]) -> Answer<Vec<f64>>;
    }
}
impl<T, R, D, X> EnergyDecrease for Selection<T, R, D, X, Unselected> {}
