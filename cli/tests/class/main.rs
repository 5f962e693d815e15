//! `midterm grade-class` and the platform bundles end to end, on classes built from the
//! repository's own hand-ins (`common`). Tests that build Rust hand-ins are `#[ignore]`d in
//! the plain `cargo test` (they compile a runner in the release profile) and run by
//! `.ci/class` after the release build.

#[path = "../../../properties/tests/common/schema.rs"]
mod schema;
mod common;
mod answers;
mod mixed;
mod pages;
mod platforms;
