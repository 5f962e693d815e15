//! The user-facing description of a robot (fixtures and the `eval` JSON):
//!
//! ```text
//! {"gravity": [gx, gy, gz],
//!  "links": [{"type": "R" | "P", "alpha": .., "a": .., "d": .., "theta": ..,
//!             "mass": .., "com": [x, y, z], "inertia": [[..], [..], [..]]}, ...]}
//! ```
//!
//! `theta` is the offset of a revolute joint (its value for a prismatic one), `d` the
//! offset of a prismatic joint; angles may be numbers (rad) or strings such as `"pi/2"`.
//! `com` is the centre of mass in the link's DH frame, `inertia` the inertia about the
//! centre of mass in that frame's axes. `lenient = true` accepts published but physically
//! inconsistent sets, reporting the inconsistencies as warnings.
//!
//! The schema's types are the contract's (`midterm_contract::spec`, which reads a JSON
//! value); [`RobotFile`] adds the oracle's reading of robot files, TOML or JSON.

use crate::error::{OracleError, Result};
pub use midterm_contract::spec::{LinkSpec, RobotSpec};

/// Reading a [`RobotSpec`] from a file: `use oracle::spec::RobotFile` to call
/// `RobotSpec::read(path)` and `RobotSpec::parse(what, text)`.
pub trait RobotFile: Sized {
    /// Reads a robot file: JSON (the `robot` of the `eval` schema, read by
    /// [`crate::eval::parse_json`] and [`crate::eval::robot_spec`], so a repeated key is an
    /// error) when its name ends in `.json`, TOML otherwise.
    fn read(path: &std::path::Path) -> Result<Self>;

    /// Parses a robot file's text, JSON if `what` (its name) ends in `.json`, TOML
    /// otherwise.
    fn parse(what: &str, text: &str) -> Result<Self>;
}

impl RobotFile for RobotSpec {
    fn read(path: &std::path::Path) -> Result<Self> {
        let what = path.display().to_string();
        let text = crate::exam::fixture::read_file(path, crate::exam::fixture::MAX_FIXTURE).map_err(|why| OracleError::Parse { what: what.clone(), why })?;
        Self::parse(&what, &text)
    }

    fn parse(what: &str, text: &str) -> Result<Self> {
        if std::path::Path::new(what).extension().is_some_and(|e| e.eq_ignore_ascii_case("json")) {
            let value = crate::eval::parse_json(what, text)?;
            crate::eval::robot_spec(&value).map_err(|e| OracleError::Parse { what: what.into(), why: e.to_string() })
        } else {
            crate::exam::fixture::parse_toml(what, text)
        }
    }
}
