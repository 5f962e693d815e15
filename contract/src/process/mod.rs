//! The process protocol: JSON-RPC 2.0, one JSON object per line on stdin/stdout, whose
//! methods mirror the contract's methods one to one (`redundancy.projected_gradient`,
//! `dynamics.inverse_dynamics`, `ex2.equilibria`, …). Matrices are arrays of rows; robots
//! use the `eval` schema ([`crate::spec`]); an unknown method is "not implemented" (error
//! `-32601`). [`server::serve`] answers with any submission; the harness's client
//! (`properties::process::client`) grades a child process that does. The schema of every
//! request and reply is `fixtures/protocol.schema.json` in the harness.

pub mod server;
pub mod wire;

/// Every method of the protocol, in the order of the contract's traits.
pub const METHODS: &[&str] = &[
    "redundancy.end_effector_position",
    "redundancy.end_effector_jacobian",
    "redundancy.pseudoinverse",
    "redundancy.projected_gradient",
    "redundancy.task_priority",
    "redundancy.clearance",
    "dynamics.inverse_dynamics",
    "dynamics.inertia_matrix",
    "dynamics.velocity_terms",
    "dynamics.gravity_terms",
    "dynamics.factorization",
    "dynamics.jacobian",
    "dynamics.energy",
    "ex2.coefficients",
    "ex2.regressor",
    "ex2.inertia_matrix",
    "ex2.velocity_terms",
    "ex2.factorization",
    "ex2.gravity_terms",
    "ex2.desired_torque",
    "ex2.equilibria",
    "ex2.balancing",
    "ex2.tip_acceleration",
    "energy.fastest_energy_decrease",
    "energy.energy_decrease_at_rest",
];

/// The method of the client's first request, which is not in the contract: a server
/// answers it "method not found" (`-32601`), which shows that it speaks the protocol.
pub const PROBE: &str = "harness.probe";
