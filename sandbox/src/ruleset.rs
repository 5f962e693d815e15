//! The Landlock ruleset of a policy: [`crate::Layer::LandlockFiles`],
//! [`crate::Layer::LandlockNetwork`] and [`crate::Layer::LandlockScopes`] in one domain.
//!
//! The access rights are those of Landlock ABI 7, the newest this project is tested on
//! (file rights up to device ioctls, TCP bind and connect, both scopes); an older kernel
//! enforces the subset it knows (best effort), and [`restrict`] reports the effective ABI,
//! so the launcher can refuse to start a program whose required layer did not apply.

use crate::policy::{Layer, Paths};
use landlock::{Access, AccessFs, AccessNet, BitFlags, LandlockStatus, PathBeneath, PathFd, Ruleset, RulesetAttr, RulesetCreatedAttr, Scope, ABI};
use std::path::Path;

/// The ABI whose rights are requested.
const TESTED: ABI = ABI::V7;

/// Device files every program may use: `/dev/null` read and write, the zero and random
/// sources read.
const DEVICES: [(&str, bool); 4] = [("/dev/null", true), ("/dev/zero", false), ("/dev/urandom", false), ("/dev/random", false)];

/// The layers a Landlock ABI provides.
pub fn layers_of(abi: u32) -> Vec<Layer> {
    let mut layers = Vec::new();
    if abi >= 1 {
        layers.push(Layer::LandlockFiles);
    }
    if abi >= 4 {
        layers.push(Layer::LandlockNetwork);
    }
    if abi >= 6 {
        layers.push(Layer::LandlockScopes);
    }
    layers
}

/// The effective ABI of a restriction (0: Landlock is not there).
fn effective(status: LandlockStatus) -> u32 {
    match status {
        LandlockStatus::Available { effective_abi, .. } => effective_abi as u32,
        _ => 0,
    }
}

fn rule(path: &Path, access: BitFlags<AccessFs>) -> Result<Option<PathBeneath<PathFd>>, String> {
    let fd = match PathFd::new(path) {
        Ok(fd) => fd,
        // A system directory this distribution does not have (`/lib32`).
        Err(_) if !path.exists() => return Ok(None),
        Err(e) => return Err(format!("{}: {e}", path.display())),
    };
    // A rule on a file may carry file rights only.
    let access = if path.is_dir() { access } else { access & AccessFs::from_file(TESTED) };
    Ok(Some(PathBeneath::new(fd, access)))
}

/// Restricts the calling thread (and everything it starts) to `paths`, no TCP, and the
/// sandbox's own scope, as far as the kernel allows; returns the effective Landlock ABI.
/// `no_new_privs` is set as part of it.
pub fn restrict(paths: &Paths) -> Result<u32, String> {
    let read_exec = AccessFs::from_read(TESTED);
    let read = read_exec & !AccessFs::Execute;
    let read_write = AccessFs::from_all(TESTED);
    let ruleset = Ruleset::default()
        .handle_access(AccessFs::from_all(TESTED))
        .and_then(|r| r.handle_access(AccessNet::from_all(TESTED)))
        .and_then(|r| r.scope(Scope::from_all(TESTED)))
        .map_err(|e| format!("landlock: {e}"))?;
    let mut created = ruleset.create().map_err(|e| format!("landlock: {e}"))?;
    let lists: [(&[std::path::PathBuf], BitFlags<AccessFs>); 3] = [(&paths.read_exec, read_exec), (&paths.read, read), (&paths.read_write, read_write)];
    for (list, access) in lists {
        for path in list {
            if let Some(rule) = rule(path, access)? {
                created = created.add_rule(rule).map_err(|e| format!("landlock: {}: {e}", path.display()))?;
            }
        }
    }
    for (device, write) in DEVICES {
        let mut access = AccessFs::ReadFile | AccessFs::IoctlDev;
        if write {
            access |= AccessFs::WriteFile | AccessFs::Truncate;
        }
        if let Some(rule) = rule(Path::new(device), access)? {
            created = created.add_rule(rule).map_err(|e| format!("landlock: {device}: {e}"))?;
        }
    }
    let status = created.restrict_self().map_err(|e| format!("landlock: {e}"))?;
    if !status.no_new_privs {
        return Err("landlock: no_new_privs could not be set".into());
    }
    Ok(match status.ruleset {
        landlock::RulesetStatus::NotEnforced => 0,
        _ => effective(status.landlock),
    })
}
