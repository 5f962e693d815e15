//! Random admissible points: the harness's own Exercise-2 parameter strategy
//! ([`crate::strategies::exam::ex2_parameters`]: lengths 0.1–1 m, masses 0.5–5 kg, centres
//! of mass off the axes, physical inertias, `g₀ = 9.81`) and states within the physical
//! ranges (`q ∈ [−π, π]`, `q̇, q̈ ∈ [−3, 3]`, `t ∈ [0, π]`, `F ∈ [−2, 2]` N), from a fixed
//! seed (same seed, same points, same feedback).

use crate::strategies::exam::ex2_parameters;
use oracle::exam::ex2::closed_form::Ex2Parameters;
use proptest::strategy::{Strategy, ValueTree};
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

/// A seeded source of parameters and states.
pub struct Sampler {
    runner: TestRunner,
}

impl Sampler {
    /// From a seed.
    pub fn new(seed: u64) -> Sampler {
        let mut bytes = [0u8; 32];
        bytes[..8].copy_from_slice(&seed.to_le_bytes());
        bytes[8..13].copy_from_slice(b"answr");
        let config = Config { max_local_rejects: 100_000, ..Config::default() };
        Sampler { runner: TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &bytes)) }
    }

    fn draw<S: Strategy>(&mut self, s: S) -> S::Value {
        s.new_tree(&mut self.runner).expect("the strategies here never reject for good").current()
    }

    /// Random admissible Exercise-2 parameters.
    pub fn parameters(&mut self) -> Ex2Parameters {
        self.draw(ex2_parameters())
    }

    /// An Exercise-4 case of the harness ([`crate::strategies::exam::ex4_case`]): random
    /// parameters, a configuration that is not an equilibrium, joints at rest with
    /// probability 1/3, bounds `T_i = 5 max_q |g_i|`.
    pub fn ex4_case(&mut self) -> crate::strategies::exam::Ex4Case {
        self.draw(crate::strategies::exam::ex4_case())
    }

    /// Uniform in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.draw(lo..hi)
    }

    /// An angle in `[−π, π)`.
    pub fn angle(&mut self) -> f64 {
        self.uniform(-std::f64::consts::PI, std::f64::consts::PI)
    }

    /// A rate in `[−3, 3)`.
    pub fn rate(&mut self) -> f64 {
        self.uniform(-3.0, 3.0)
    }

    /// A joint velocity that is exactly 0 with probability 1/3 (a joint at rest).
    pub fn rate_or_rest(&mut self) -> f64 {
        if self.uniform(0.0, 3.0) < 1.0 {
            0.0
        } else {
            self.rate()
        }
    }
}
