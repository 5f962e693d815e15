//! `multibody_dynamics` 0.4 adapter (to be written).
