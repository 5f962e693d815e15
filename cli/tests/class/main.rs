//! `midterm grade-class` and the platform bundles end to end, on classes built from the
//! repository's own hand-ins (`common`). The tests that build Rust hand-ins (a runner in the
//! release profile) or render pages in Chromium are compiled with the feature `slow-tests`
//! only: `.ci/class` runs them after the release build, with Chromium installed.

#[path = "../../../properties/tests/common/schema.rs"]
mod schema;
mod common;
mod answers;
mod hostile;
mod mixed;
mod pages;
mod platforms;
