//! Rigid-body dynamics of a serial chain: `M(q) q̈ + c(q, q̇) + g(q) = τ` (`+ Jᵀ F_e` with
//! a wrench at the end-effector).
//!
//! Conventions, used by every function here:
//! - frames, joints and DH as in [`crate::chain`]; vectors of the API in the base frame;
//! - each link's [`RigidBody`] is given in its own frame `i` (centre of mass and inertia
//!   about the centre of mass); internally the recursions use the ten standard parameters
//!   about the frame origin ([`InertialParameters`]);
//! - `τ_i` is a torque about `z_{i−1}` (revolute) or a force along `z_{i−1}` (prismatic);
//! - `g` is the gravity **acceleration** in the base frame (e.g. `[0, 0, −9.81]`);
//! - an end-effector [`Wrench`] `F_e = (f_e, μ_e)` is the wrench the end-effector exerts on
//!   the environment, base frame, moment about `O_n`: `NE_0(q, 0, 0; F_e) = Jᵀ F_e`.
//!
//! Every recursion is generic over [`crate::scalar::Real`], so that derivatives (`∂M/∂q_k`,
//! `Ṁ`, Christoffel symbols, `∂U/∂q`) are exact by forward-mode AD.
//!
//! | module | content |
//! | --- | --- |
//! | [`body`] | [`RigidBody`], physical-consistency checks, standard parameters |
//! | [`robot`] | [`Robot`] = chain + bodies + gravity |
//! | [`newton_euler`] | `NE_α(q, q̇, q̈; F_e)` |
//! | [`inertia_matrix`](mod@inertia_matrix) | `M(q)` by CRBA (base frame), `c(q, q̇)` |
//! | [`gravity`] | `g(q)` and `∂g/∂q` by composite first moments (base frame) |
//! | [`christoffel`] | `∂M/∂q_k`, `Ṁ`, `Γ_ijk` (exact, AD), `S(q, q̇)` |
//! | [`coriolis`] | `S(q, q̇)` in `O(n²)` (Echeandia–Wensing, Pinocchio's `computeCoriolisMatrix`) |
//! | [`energy`](mod@energy) | `T`, `U`, `E`, `∂U/∂q` |
//! | [`simulate`](mod@simulate) | forward dynamics, RK4 |

pub mod body;
pub mod christoffel;
pub mod coriolis;
pub mod energy;
pub mod gravity;
pub mod inertia_matrix;
pub(crate) mod link_frame;
pub mod newton_euler;
pub mod robot;
pub mod simulate;
pub(crate) mod world;

pub use body::{InertialParameters, Issue, RigidBody, Warning};
pub use christoffel::{
    christoffel_symbols, coriolis_matrix, inertia_matrix_partial, inertia_matrix_partials,
    inertia_matrix_rate, mdot, ChristoffelSymbols,
};
pub use energy::{energy, kinetic_energy, potential_energy, potential_energy_gradient, Energy};
pub use gravity::{gravity_jacobian, gravity_terms};
pub use inertia_matrix::{crba, inertia_matrix, inertia_matrix_into, velocity_terms};
pub use newton_euler::{inverse_dynamics, rnea, Gravity, Wrench};
pub use robot::Robot;
pub use simulate::{forward_dynamics, simulate, Trajectory};
