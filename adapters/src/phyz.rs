//! `phyz-rigid` 0.4 adapter (to be written).
