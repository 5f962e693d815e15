//! Theorems of the clearance function `H(q) = min ‖p − C‖ − r` over the skeleton.

use super::answer;
use crate::compare::{ensure, Tol};
use crate::contract::Redundancy;
use crate::strategies::ClearanceCase;
use oracle::kinematics::forward_kinematics;
use proptest::test_runner::TestCaseError;

/// Samples per link for the brute-force minimum.
pub const SAMPLES_PER_LINK: usize = 2000;

/// **H equals the brute-force minimum over the skeleton, within the sampling bound.**
/// Link `i`'s skeleton is the polyline `O_{i−1} → K_i → O_i` with the knee
/// `K_i = O_i − a_i x_i` (a segment `O_{i−1} O_i` for a planar arm, where `K_i = O_{i−1}`).
/// Sampling each piece of length `L` at `N + 1` equally spaced points gives `H_N` with
/// `H ≤ H_N ≤ H + L_max/(2N)`, because the distance is 1-Lipschitz along the piece and
/// the true closest point is within `L/(2N)` of a sample.
/// Hypothesis: none beyond a valid chain and obstacle (the knee is computed here from the
/// frames, independently of the oracle's skeleton).
pub fn clearance_is_brute_force_minimum<S: Redundancy + ?Sized>(s: &S, c: &ClearanceCase) -> super::Outcome {
    let h = answer("clearance", s.clearance(&c.chain, &c.q, &c.obstacle))?.clearance;
    let frames = forward_kinematics(&c.chain, &c.q).map_err(|e| TestCaseError::reject(e.to_string()))?;
    let n = SAMPLES_PER_LINK;
    let (mut best, mut longest) = (f64::INFINITY, 0.0f64);
    for (link, w) in c.chain.links().iter().zip(frames.windows(2)) {
        let knee = w[1].pos - w[1].rot.col(0).scale(link.a);
        for (a, b) in [(w[0].pos, knee), (knee, w[1].pos)] {
            longest = longest.max((b - a).norm());
            for k in 0..=n {
                let p = a + (b - a).scale(k as f64 / n as f64);
                best = best.min((p - c.obstacle.center).norm());
            }
        }
    }
    let sampled = best - c.obstacle.radius;
    let bound = longest / (2.0 * n as f64);
    ensure(h.is_finite() && h <= sampled + 1e-12 && sampled <= h + bound + 1e-12, || {
        format!("H = {h:.9}, but the sampled minimum is {sampled:.9} (must lie in [H, H + {bound:.2e}])")
    })
}

/// **∇H matches central finite differences of H where the closest point is unique.**
/// `H` is differentiable there (envelope theorem) and its second derivatives are bounded
/// on the generated cases (`‖P_m − C‖ ≥ 0.05`, tie margin 1e-3), so with step `h = 1e-6`
/// the central difference agrees with `∇H` to about `1e-6` (tolerance `1e-5` relative +
/// absolute).
pub fn clearance_gradient_matches_finite_differences<S: Redundancy + ?Sized>(s: &S, c: &ClearanceCase) -> super::Outcome {
    let grad = answer("clearance", s.clearance(&c.chain, &c.q, &c.obstacle))?.gradient;
    ensure(grad.nrows() == c.q.len(), || format!("∇H has {} entries, expected {}", grad.nrows(), c.q.len()))?;
    let step = 1e-6;
    let tol = Tol::scaled(1e-5, 1.0);
    for j in 0..c.q.len() {
        let mut plus = c.q.clone();
        let mut minus = c.q.clone();
        plus[j] += step;
        minus[j] -= step;
        let hp = answer("clearance", s.clearance(&c.chain, &plus, &c.obstacle))?.clearance;
        let hm = answer("clearance", s.clearance(&c.chain, &minus, &c.obstacle))?.clearance;
        let fd = (hp - hm) / (2.0 * step);
        ensure(tol.matches(grad[j], fd), || format!("∂H/∂q_{} = {:.9}, but central differences give {fd:.9}", j + 1, grad[j]))?;
    }
    Ok(())
}

/// **H, P_m and ∇H equal the oracle's** where the closest point is unique.
pub fn clearance_matches_oracle<S: Redundancy + ?Sized>(s: &S, c: &ClearanceCase) -> super::Outcome {
    let got = answer("clearance", s.clearance(&c.chain, &c.q, &c.obstacle))?;
    let clr = oracle::clearance::clearance(&c.chain, &c.q, &c.obstacle).map_err(|e| TestCaseError::reject(e.to_string()))?;
    let grad = clr.gradient(&c.chain, &c.q).map_err(|e| TestCaseError::reject(e.to_string()))?;
    let tol = Tol::scaled(1e-8, 1.0);
    ensure(tol.matches(got.clearance, clr.clearance), || format!("H = {:.9}, expected {:.9}", got.clearance, clr.clearance))?;
    for k in 0..3 {
        ensure(tol.matches(got.closest_point[k], clr.closest.position[k]), || format!("P_m = {:?}, expected {:?}", got.closest_point, clr.closest.position.0))?;
    }
    crate::compare::col_close("∇H", &got.gradient, &grad, tol)
}
