//! Linear parametrization of the dynamics: the standard regressor `Y(q, q̇, q̈)` with
//! `Y π = τ = NE(q, q̇, q̈)`, and the base (minimal) parameters.
//!
//! **Standard parameters.** Link `i` contributes ten columns, for
//! `π_i = (m, m c_x, m c_y, m c_z, I_xx, I_xy, I_xz, I_yy, I_yz, I_zz)`: mass, first moment
//! of mass and inertia tensor **about the origin of frame `i`**, in frame-`i` axes
//! ([`InertialParameters`]); from a [`RigidBody`](crate::dynamics::RigidBody),
//! `I_O = I_c + m (cᵀc 𝟙 − c cᵀ)`. `π = (π_1, …, π_n)`, so `Y` is `n × 10n`, column
//! `10 (i−1) + k` belonging to parameter `k` of link `i`. Newton–Euler is linear in `π`
//! (see [`crate::dynamics::newton_euler`]): column `(i, k)` is the joint effort produced by
//! the wrench that link `i` alone needs with unit parameter `k` and all others zero,
//! carried down the chain; the kinematic forward recursion is shared by all columns.
//!
//! **Base parameters.** Some combinations of `π` never affect `τ`. Stacking `Y` over `N`
//! pseudo-random states (deterministic, [`BaseParameterOptions`]) into `W`, normalising its
//! columns and factoring `W P = Q R` by QR with column pivoting, the numerical rank `p` is
//! the number of `|R_kk| > zero_rtol · |R_00|`. The first `p` pivoted columns are
//! independent, the others satisfy `W_dep = W_ind K` with `K = R₁₁⁻¹ R₁₂` (unscaled), so
//! `Y π = Y_ind (π_ind + K π_dep) = Y_base β` with `β = π_ind + K π_dep`
//! ([`BaseParameters::combination`]). Parameters known to be zero by construction can be
//! left out ([`BaseParameterOptions::free`]); the count `p` depends on them (Exercise 2 of
//! the exam: `p = 6` with link 2's centre of mass on `x₂` and diagonal inertia).

use crate::chain::Chain;
use crate::dynamics::link_frame::dh_constants;
use crate::dynamics::newton_euler::{forward_recursion, joint_effort, link_wrench};
use crate::dynamics::body::lift;
use crate::dynamics::InertialParameters;
use crate::error::{ensure_finite, ensure_len, OracleError, Result};
use faer::Mat;

/// Number of standard parameters per link.
pub const PARAMETERS_PER_LINK: usize = 10;

/// Names of the ten per-link parameters, in column order.
pub const PARAMETER_NAMES: [&str; 10] = [
    "m", "mc_x", "mc_y", "mc_z", "I_xx", "I_xy", "I_xz", "I_yy", "I_yz", "I_zz",
];

/// The standard regressor `Y(q, q̇, q̈)` (`n × 10n`) of a chain under gravity `gravity`
/// (base frame): `Y π = NE(q, q̇, q̈)` for every parameter vector `π`.
pub fn regressor(
    chain: &Chain,
    gravity: [f64; 3],
    q: &[f64],
    dq: &[f64],
    ddq: &[f64],
) -> Result<Mat<f64>> {
    chain.check_joints("q", q)?;
    chain.check_joints("q̇", dq)?;
    chain.check_joints("q̈", ddq)?;
    ensure_finite("gravity", &gravity)?;
    let n = chain.dof();
    let mut y = Mat::zeros(n, PARAMETERS_PER_LINK * n);
    regressor_into(chain, gravity, q, dq, ddq, &mut y, 0);
    Ok(y)
}

/// Writes `Y(q, q̇, q̈)` into rows `row0..row0 + n` of `out`.
fn regressor_into(
    chain: &Chain,
    gravity: [f64; 3],
    q: &[f64],
    dq: &[f64],
    ddq: &[f64],
    out: &mut Mat<f64>,
    row0: usize,
) {
    let mut motion = Vec::with_capacity(chain.dof());
    let links = dh_constants(chain);
    forward_recursion(&links, q, Some(dq), Some(ddq), gravity, false, &mut motion);
    for (i, state) in motion.iter().enumerate() {
        for k in 0..PARAMETERS_PER_LINK {
            let mut unit = [0.0; PARAMETERS_PER_LINK];
            unit[k] = 1.0;
            let (mut f, moment) =
                link_wrench(&lift(&InertialParameters::from_vector(&unit)), state);
            let mut n = moment + state.frame.r.cross(f);
            let col = PARAMETERS_PER_LINK * i + k;
            out[(row0 + i, col)] = joint_effort(links[i].joint, state.frame.axis, f, n);
            for j in (0..i).rev() {
                f = motion[j + 1].frame.rot * f;
                n = motion[j + 1].frame.rot * n + motion[j].frame.r.cross(f);
                out[(row0 + j, col)] = joint_effort(links[j].joint, motion[j].frame.axis, f, n);
            }
        }
    }
}

/// How [`base_parameters`] samples states and decides the rank.
#[derive(Clone, Debug, PartialEq)]
pub struct BaseParameterOptions {
    /// Number of random states `N` (rows of `W`: `N n`); `0` means `max(40, 10 n)`.
    pub samples: usize,
    /// Seed of the deterministic generator (SplitMix64).
    pub seed: u64,
    /// `|R_kk| ≤ zero_rtol · |R_00|` counts as zero.
    pub zero_rtol: f64,
    /// Retained `|R_kk|` must be at least `trusted_rtol · |R_00|`; values between the two
    /// thresholds make the rank ambiguous ([`OracleError::AmbiguousRank`]).
    pub trusted_rtol: f64,
    /// Which of the `10 n` standard parameters may be non-zero (`None`: all). Parameters
    /// marked `false` are structurally zero (e.g. a centre of mass known to lie on an
    /// axis, a diagonal inertia): their columns are left out.
    pub free: Option<Vec<bool>>,
}

impl Default for BaseParameterOptions {
    fn default() -> Self {
        BaseParameterOptions {
            samples: 0,
            seed: 0x5eed_2024_0424,
            zero_rtol: 1e-9,
            trusted_rtol: 1e-6,
            free: None,
        }
    }
}

/// The base parameters `β = combination · π` of a chain, with `Y_base β = τ`, where
/// `Y_base` holds the `independent` columns of `Y` (ascending).
#[derive(Clone, Debug, PartialEq)]
pub struct BaseParameters {
    /// Indices (into `π`) of the independent standard columns, ascending; `p` of them.
    pub independent: Vec<usize>,
    /// The other free indices, ascending: their effect is carried by `independent` ones.
    pub dependent: Vec<usize>,
    /// The structurally zero parameters (`free[k] = false`), ascending.
    pub fixed_zero: Vec<usize>,
    /// `p × 10n`: `β = combination π` (identity on `independent`, `K` on `dependent`,
    /// zero on `fixed_zero`, so `π` must have zeros there for `Y π = Y_base β`).
    pub combination: Mat<f64>,
    /// `|R_kk| / |R_00|` of the scaled pivoted QR, non-increasing.
    pub diagonal_ratios: Vec<f64>,
    /// `max |W_dep − W_ind K| / max |W|` over the sampled states.
    pub residual: f64,
}

impl BaseParameters {
    /// The number `p` of base parameters.
    pub fn count(&self) -> usize {
        self.independent.len()
    }

    /// `β = combination · π`.
    pub fn base_vector(&self, standard: &[f64]) -> Result<Vec<f64>> {
        ensure_len(
            "standard parameter vector π",
            self.combination.ncols(),
            standard.len(),
        )?;
        let c = &self.combination;
        Ok((0..c.nrows())
            .map(|r| (0..c.ncols()).map(|k| c[(r, k)] * standard[k]).sum())
            .collect())
    }

    /// `Y_base`: the independent columns of a standard regressor.
    pub fn base_regressor(&self, standard_regressor: &Mat<f64>) -> Result<Mat<f64>> {
        let y = standard_regressor;
        ensure_len(
            "columns of the standard regressor",
            self.combination.ncols(),
            y.ncols(),
        )?;
        Ok(Mat::from_fn(y.nrows(), self.count(), |r, c| {
            y[(r, self.independent[c])]
        }))
    }
}

/// SplitMix64: a tiny deterministic generator for the sampled states.
struct SplitMix64(u64);

impl SplitMix64 {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    /// Uniform in `[lo, hi)`.
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The base parameters of `chain` under `gravity`, by rank-revealing QR of the regressor
/// stacked over random states `q ∈ [−π, π]ⁿ`, `q̇, q̈ ∈ [−2, 2]ⁿ` (module documentation).
pub fn base_parameters(
    chain: &Chain,
    gravity: [f64; 3],
    options: &BaseParameterOptions,
) -> Result<BaseParameters> {
    ensure_finite("gravity", &gravity)?;
    let n = chain.dof();
    let all = PARAMETERS_PER_LINK * n;
    let free: Vec<usize> = match &options.free {
        None => (0..all).collect(),
        Some(mask) => {
            ensure_len("mask of free parameters", all, mask.len())?;
            (0..all).filter(|&k| mask[k]).collect()
        }
    };
    let fixed_zero: Vec<usize> = (0..all).filter(|k| !free.contains(k)).collect();
    let cols = free.len();
    if cols == 0 {
        return Err(OracleError::Shape {
            what: "free parameters".into(),
            expected: "at least one".into(),
            got: "0".into(),
        });
    }
    let samples = if options.samples == 0 {
        (10 * n).max(40)
    } else {
        options.samples
    };
    let mut rng = SplitMix64(options.seed);
    let mut w_all = Mat::zeros(samples * n, all);
    let pi = std::f64::consts::PI;
    for s in 0..samples {
        let q: Vec<f64> = (0..n).map(|_| rng.uniform(-pi, pi)).collect();
        let dq: Vec<f64> = (0..n).map(|_| rng.uniform(-2.0, 2.0)).collect();
        let ddq: Vec<f64> = (0..n).map(|_| rng.uniform(-2.0, 2.0)).collect();
        regressor_into(chain, gravity, &q, &dq, &ddq, &mut w_all, s * n);
    }
    let w = Mat::from_fn(w_all.nrows(), cols, |r, c| w_all[(r, free[c])]);
    let norms: Vec<f64> = (0..cols).map(|c| w.col(c).norm_l2()).collect();
    let largest = norms.iter().fold(0.0f64, |a, &b| a.max(b));
    // Column scale: exactly-zero columns (parameters that never act) keep scale 1.
    let scale: Vec<f64> = norms
        .iter()
        .map(|&v| if v > 1e-14 * largest { v } else { 1.0 })
        .collect();
    let scaled = Mat::from_fn(w.nrows(), cols, |r, c| w[(r, c)] / scale[c]);
    let qr = scaled.col_piv_qr();
    let r = qr.thin_R();
    let perm: Vec<usize> = qr.P().arrays().0.to_vec(); // pivoted column j is column perm[j]
    let k_max = r.nrows().min(cols);
    let r00 = r[(0, 0)].abs();
    if r00 == 0.0 {
        return Err(OracleError::Numerical {
            what: "base parameters".into(),
            why: "the regressor of the free parameters is identically zero".into(),
        });
    }
    let diagonal_ratios: Vec<f64> = (0..k_max).map(|k| r[(k, k)].abs() / r00).collect();
    let p = diagonal_ratios
        .iter()
        .take_while(|&&x| x > options.zero_rtol)
        .count();
    if let Some(&ambiguous) = diagonal_ratios
        .iter()
        .find(|&&x| x > options.zero_rtol && x < options.trusted_rtol)
    {
        return Err(OracleError::AmbiguousRank {
            what: "stacked regressor (scaled columns)".into(),
            sigma: ambiguous,
            zero_tol: options.zero_rtol,
            trusted: options.trusted_rtol,
        });
    }
    // K_s = R11⁻¹ R12 by back substitution, then unscaled: K = diag(1/s_ind) K_s diag(s_dep).
    let dep = cols - p;
    let mut k_scaled = Mat::from_fn(p, dep, |a, b| r[(a, p + b)]);
    for b in 0..dep {
        for a in (0..p).rev() {
            let mut x = k_scaled[(a, b)];
            for c in a + 1..p {
                x -= r[(a, c)] * k_scaled[(c, b)];
            }
            k_scaled[(a, b)] = x / r[(a, a)];
        }
    }
    let (ind_cols, dep_cols) = (&perm[..p], &perm[p..]);
    let k = Mat::from_fn(p, dep, |a, b| {
        k_scaled[(a, b)] * scale[dep_cols[b]] / scale[ind_cols[a]]
    });
    // Residual of W_dep ≈ W_ind K on the unscaled data.
    let w_max = w.as_ref().norm_max();
    let mut residual = 0.0f64;
    for b in 0..dep {
        for row in 0..w.nrows() {
            let fit: f64 = (0..p).map(|a| w[(row, ind_cols[a])] * k[(a, b)]).sum();
            residual = residual.max((w[(row, dep_cols[b])] - fit).abs() / w_max);
        }
    }
    if residual > 1e-8 {
        return Err(OracleError::Numerical {
            what: "base parameters".into(),
            why: format!("dependent columns are not reproduced: relative residual {residual:.3e}"),
        });
    }
    // Back to indices into π; independent columns ascending, rows of K kept aligned.
    let mut order: Vec<usize> = (0..p).collect();
    order.sort_by_key(|&a| ind_cols[a]);
    let independent: Vec<usize> = order.iter().map(|&a| free[ind_cols[a]]).collect();
    let mut dependent: Vec<usize> = dep_cols.iter().map(|&c| free[c]).collect();
    dependent.sort_unstable();
    let mut combination = Mat::zeros(p, all);
    for (row, &a) in order.iter().enumerate() {
        combination[(row, free[ind_cols[a]])] = 1.0;
        for b in 0..dep {
            combination[(row, free[dep_cols[b]])] = k[(a, b)];
        }
    }
    Ok(BaseParameters {
        independent,
        dependent,
        fixed_zero,
        combination,
        diagonal_ratios,
        residual,
    })
}

/// `Y_base(q, q̇, q̈)` (`n × p`) with `Y_base β = τ`.
pub fn base_regressor(
    chain: &Chain,
    gravity: [f64; 3],
    base: &BaseParameters,
    q: &[f64],
    dq: &[f64],
    ddq: &[f64],
) -> Result<Mat<f64>> {
    base.base_regressor(&regressor(chain, gravity, q, dq, ddq)?)
}
