//! A hand-in is graded from a staged copy, never from the class folder: its regular files
//! and folders, read as bounded streams, into a folder of the grader's making that its
//! sandbox may read. What is not copied is said in a note:
//! - symbolic links (a `.venv`, an editor's lock file, a link out of the hand-in), FIFOs,
//!   sockets and devices;
//! - a file over [`MAX_FILE`], or any file once the hand-in reaches [`MAX_TOTAL`] or
//!   [`MAX_FILES`];
//! - `target/`, `.git/` and `__pycache__/`, silently (build output and history).
//!
//! The staged copy is what the grade's key hashes, so a key never reads more than the caps.

use std::io::Read;
use std::path::{Path, PathBuf};

/// The largest file copied, in bytes (64 MiB).
pub const MAX_FILE: u64 = 64 << 20;
/// The most bytes copied from one hand-in (256 MiB).
pub const MAX_TOTAL: u64 = 256 << 20;
/// The most files copied from one hand-in.
pub const MAX_FILES: usize = 10_000;

/// Folders never copied.
const SKIPPED: [&str; 3] = ["target", ".git", "__pycache__"];

/// A staged hand-in: its folder, the notes on what was left out, and a key of what was
/// copied.
#[derive(Debug)]
pub struct Staged {
    /// The staged folder (the hand-in's own folder, or the folder of a single-file entry).
    pub root: PathBuf,
    /// What was not copied, and why, one line each (relative paths).
    pub notes: Vec<String>,
    /// 64-bit FNV-1a of the names and contents, sorted by name, in hexadecimal.
    pub key: String,
}

struct Copy {
    notes: Vec<String>,
    files: Vec<(String, Vec<u8>)>,
    total: u64,
}

/// Copies the entry `entry` (a file or a folder) into the empty folder `into`.
pub fn stage(entry: &Path, into: &Path) -> Result<Staged, String> {
    let meta = std::fs::symlink_metadata(entry).map_err(|e| format!("cannot read {}: {e}", entry.display()))?;
    let mut copy = Copy { notes: Vec::new(), files: Vec::new(), total: 0 };
    if meta.is_dir() {
        copy.folder(entry, "", into)?;
    } else {
        let name = entry.file_name().and_then(|n| n.to_str()).unwrap_or("hand-in").to_string();
        std::fs::create_dir_all(into).map_err(|e| format!("cannot create {}: {e}", into.display()))?;
        copy.file(entry, &name, &meta, &into.join(&name))?;
    }
    copy.files.sort();
    let bytes = copy.files.iter().flat_map(|(name, contents)| name.bytes().chain([0]).chain(contents.iter().copied()).chain([0]));
    let hash = properties::config::fnv1a_64(bytes);
    Ok(Staged { root: into.to_path_buf(), notes: copy.notes, key: format!("{hash:016x}") })
}

impl Copy {
    fn folder(&mut self, dir: &Path, relative: &str, into: &Path) -> Result<(), String> {
        std::fs::create_dir_all(into).map_err(|e| format!("cannot create {}: {e}", into.display()))?;
        let mut entries: Vec<(String, PathBuf)> = Vec::new();
        for entry in std::fs::read_dir(dir).map_err(|e| format!("cannot read {}: {e}", dir.display()))? {
            let entry = entry.map_err(|e| format!("cannot read {}: {e}", dir.display()))?;
            let name = entry.file_name();
            let Some(name) = name.to_str() else {
                self.notes.push(format!("{relative}{}: not copied (the name is not UTF-8)", name.to_string_lossy()));
                continue;
            };
            entries.push((name.to_string(), entry.path()));
        }
        entries.sort();
        for (name, path) in entries {
            let shown = format!("{relative}{name}");
            let meta = std::fs::symlink_metadata(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
            if meta.is_dir() {
                if !SKIPPED.contains(&name.as_str()) {
                    self.folder(&path, &format!("{shown}/"), &into.join(&name))?;
                }
            } else {
                self.file(&path, &shown, &meta, &into.join(&name))?;
            }
        }
        Ok(())
    }

    fn file(&mut self, path: &Path, shown: &str, meta: &std::fs::Metadata, to: &Path) -> Result<(), String> {
        use std::os::unix::fs::{FileTypeExt, OpenOptionsExt};
        let kind = meta.file_type();
        let skipped = if kind.is_symlink() {
            Some("a symbolic link")
        } else if kind.is_fifo() {
            Some("a FIFO")
        } else if kind.is_socket() {
            Some("a socket")
        } else if kind.is_block_device() || kind.is_char_device() {
            Some("a device")
        } else {
            None
        };
        if let Some(what) = skipped {
            self.notes.push(format!("{shown}: not copied ({what})"));
            return Ok(());
        }
        if self.files.len() >= MAX_FILES {
            self.notes.push(format!("{shown}: not copied (the hand-in has more than {MAX_FILES} files)"));
            return Ok(());
        }
        // O_NOFOLLOW and O_NONBLOCK: a file swapped for a link or a FIFO since it was looked
        // at is refused, not followed or waited on.
        let file = std::fs::OpenOptions::new().read(true).custom_flags(libc::O_NOFOLLOW | libc::O_NONBLOCK).open(path);
        let mut file = match file {
            Ok(f) if f.metadata().is_ok_and(|m| m.is_file()) => f,
            Ok(_) => {
                self.notes.push(format!("{shown}: not copied (not a regular file)"));
                return Ok(());
            }
            Err(e) => {
                self.notes.push(format!("{shown}: not copied ({e})"));
                return Ok(());
            }
        };
        let room = MAX_FILE.min(MAX_TOTAL - self.total);
        let mut contents = Vec::new();
        (&mut file).take(room + 1).read_to_end(&mut contents).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        if contents.len() as u64 > room {
            let why = if room < MAX_FILE { format!("the hand-in is over {} MiB", MAX_TOTAL >> 20) } else { format!("over {} MiB", MAX_FILE >> 20) };
            self.notes.push(format!("{shown}: not copied ({why})"));
            return Ok(());
        }
        std::fs::write(to, &contents).map_err(|e| format!("cannot write {}: {e}", to.display()))?;
        // An executable stays executable (a shipped binary, a script).
        if meta.permissions().mode_executable() {
            use std::os::unix::fs::PermissionsExt;
            let _ = std::fs::set_permissions(to, std::fs::Permissions::from_mode(0o755));
        }
        self.total += contents.len() as u64;
        self.files.push((shown.to_string(), contents));
        Ok(())
    }
}

trait Executable {
    fn mode_executable(&self) -> bool;
}

impl Executable for std::fs::Permissions {
    fn mode_executable(&self) -> bool {
        use std::os::unix::fs::PermissionsExt;
        self.mode() & 0o111 != 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn links_fifos_and_oversized_files_are_left_out_with_a_note() {
        let dir = std::env::temp_dir().join(format!("midterm-stage-unit-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let handin = dir.join("alice");
        std::fs::create_dir_all(handin.join("target")).unwrap();
        std::fs::write(handin.join("main.py"), "print(1)").unwrap();
        std::fs::write(handin.join("target/big"), "x").unwrap();
        std::os::unix::fs::symlink("/etc/passwd", handin.join("passwd")).unwrap();
        std::os::unix::fs::symlink(handin.join("nowhere"), handin.join(".venv")).unwrap();
        let fifo = std::ffi::CString::new(handin.join("pipe").to_str().unwrap()).unwrap();
        // SAFETY: mkfifo(3) with a NUL-terminated path.
        assert_eq!(unsafe { libc::mkfifo(fifo.as_ptr(), 0o600) }, 0);
        let sparse = std::fs::File::create(handin.join("core")).unwrap();
        sparse.set_len(6 << 30).unwrap();
        let staged = stage(&handin, &dir.join("staged")).unwrap();
        assert!(dir.join("staged/main.py").is_file());
        assert!(!dir.join("staged/target").exists() && !dir.join("staged/passwd").exists() && !dir.join("staged/pipe").exists());
        let notes = staged.notes.join("\n");
        for expected in ["passwd: not copied (a symbolic link)", ".venv: not copied (a symbolic link)", "pipe: not copied (a FIFO)", "core: not copied (over 64 MiB)"] {
            assert!(notes.contains(expected), "{expected} not in\n{notes}");
        }
        // The key is of what was copied: the same files elsewhere give the same key.
        let again = stage(&handin, &dir.join("staged-again")).unwrap();
        assert_eq!(staged.key, again.key);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
