//! The files of a bundle, and where they are written: a zip (Gradescope uploads one) or a
//! folder (PrairieLearn's course files live in the course's repository).
//!
//! The harness's sources are the files of the workspace that building `midterm` needs: the
//! root `Cargo.toml` and `Cargo.lock` and every member (a workspace builds only with all its
//! members), with `fixtures/`, which the oracle and the harness compile in. They are the
//! files git tracks (`git ls-files`), read from the work tree, so the sources are those the
//! running `midterm` was built from, uncommitted edits included; outside a git checkout,
//! every file of those folders but `target/` and hidden ones. Symbolic links are followed
//! (`cli/fixtures` → `../fixtures`): a zip extractor need not know them.

use std::io::Write;
use std::path::{Path, PathBuf};

/// One file of a bundle.
pub struct File {
    /// Its path in the bundle, with `/`.
    pub path: String,
    pub bytes: Vec<u8>,
    pub executable: bool,
}

impl File {
    pub fn text(path: &str, text: &str) -> File {
        File { path: path.into(), bytes: text.as_bytes().to_vec(), executable: false }
    }
    pub fn script(path: &str, text: &str) -> File {
        File { path: path.into(), bytes: text.as_bytes().to_vec(), executable: true }
    }
}

/// What the workspace's build reads: the root manifest and lock, and these folders.
const SOURCE_FOLDERS: &[&str] = &["contract", "oracle", "properties", "sandbox", "cli", "example-submission", "adapters", "fixtures"];

/// The harness's sources (see the module's doc), under `prefix` in the bundle.
pub fn sources(root: &Path, prefix: &str) -> Result<Vec<File>, String> {
    if !root.join("Cargo.toml").is_file() || !root.join("properties/Cargo.toml").is_file() {
        return Err(format!(
            "the harness's sources are not at {} (where this midterm was built): run it from a checkout of the harness, or ship a prebuilt binary with --binary",
            root.display()
        ));
    }
    let mut paths = match tracked(root) {
        Some(paths) => paths,
        None => {
            let mut paths = vec!["Cargo.toml".to_string(), "Cargo.lock".to_string()];
            for folder in SOURCE_FOLDERS {
                walk(root, &root.join(folder), &mut paths)?;
            }
            paths
        }
    };
    paths.retain(|p| p == "Cargo.toml" || p == "Cargo.lock" || SOURCE_FOLDERS.iter().any(|f| p.starts_with(&format!("{f}/"))));
    let mut files = Vec::new();
    for rel in paths {
        let path = root.join(&rel);
        if path.is_dir() {
            // A link to a folder (`cli/fixtures`): its files, under the link's name.
            let mut inner = Vec::new();
            walk(&path, &path, &mut inner)?;
            for sub in inner {
                files.push(read(&path.join(&sub), &format!("{prefix}{rel}/{sub}"))?);
            }
        } else if path.exists() {
            files.push(read(&path, &format!("{prefix}{rel}"))?);
        }
    }
    files.sort_by(|a, b| a.path.cmp(&b.path));
    files.dedup_by(|a, b| a.path == b.path);
    Ok(files)
}

/// The files git tracks under `root`, if it is a git work tree.
fn tracked(root: &Path) -> Option<Vec<String>> {
    let out = std::process::Command::new("git").arg("-C").arg(root).args(["ls-files", "-z", "--cached"]).stderr(std::process::Stdio::null()).output().ok()?;
    if !out.status.success() || out.stdout.is_empty() {
        return None;
    }
    Some(String::from_utf8_lossy(&out.stdout).split('\0').filter(|p| !p.is_empty()).map(String::from).collect())
}

/// Every file under `dir` (no `target/`, nothing hidden), relative to `base`.
fn walk(base: &Path, dir: &Path, out: &mut Vec<String>) -> Result<(), String> {
    for entry in std::fs::read_dir(dir).map_err(|e| format!("cannot read {}: {e}", dir.display()))? {
        let path = entry.map_err(|e| format!("cannot read {}: {e}", dir.display()))?.path();
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or_default();
        if name.starts_with('.') || name == "target" {
            continue;
        }
        if path.is_dir() {
            walk(base, &path, out)?;
        } else {
            out.push(path.strip_prefix(base).unwrap_or(&path).to_string_lossy().replace('\\', "/"));
        }
    }
    Ok(())
}

fn read(path: &Path, name: &str) -> Result<File, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    Ok(File { path: name.to_string(), bytes, executable: is_executable(path) })
}

#[cfg(unix)]
fn is_executable(path: &Path) -> bool {
    use std::os::unix::fs::PermissionsExt;
    std::fs::metadata(path).is_ok_and(|m| m.permissions().mode() & 0o111 != 0)
}
#[cfg(not(unix))]
fn is_executable(_: &Path) -> bool {
    false
}

/// A prebuilt binary, checked to be a file that runs here (`--version`) when it can.
pub fn binary(path: &Path, name: &str) -> Result<File, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("--binary {}: {e}", path.display()))?;
    if bytes.get(..4) != Some(b"\x7fELF") {
        return Err(format!("--binary {}: not a Linux executable (no ELF header); the platforms run Linux x86-64", path.display()));
    }
    // Any ELF file is no midterm (`/bin/ls`): it must say so itself, and be this version.
    let version = std::process::Command::new(path).arg("--version").stdin(std::process::Stdio::null()).output().map_err(|e| format!("--binary {}: cannot run it here: {e}", path.display()))?;
    let said = String::from_utf8_lossy(&version.stdout).trim().to_string();
    let expected = format!("midterm {}", env!("CARGO_PKG_VERSION"));
    if !version.status.success() || said != expected {
        return Err(format!("--binary {}: not this midterm: `--version` says {:?}, expected {expected:?}", path.display(), said.chars().take(80).collect::<String>()));
    }
    Ok(File { path: name.into(), bytes, executable: true })
}

/// Refuses an `--out` that exists and is not a regular file (`/dev/full`, a folder): the
/// bundle would be renamed over it.
pub fn regular_file_out(out: &Path) -> Result<(), String> {
    match std::fs::symlink_metadata(out) {
        Ok(meta) if !meta.is_file() => Err(format!("--out {}: exists and is not a regular file; name a new file or a .zip to replace", out.display())),
        _ => Ok(()),
    }
}

/// Refuses an `--out` that exists and is not a folder.
pub fn folder_out(out: &Path) -> Result<(), String> {
    match std::fs::symlink_metadata(out) {
        Ok(meta) if !meta.is_dir() => Err(format!("--out {}: exists and is not a folder", out.display())),
        _ => Ok(()),
    }
}

/// A rustup toolchain name as setup.sh and the Dockerfile may use it: `stable`, `1.89`,
/// `nightly-2026-01-01`, letters, digits, `.`, `-` and `_` only (it is written into a
/// shell script and an image's tag).
pub fn toolchain_name(name: &str) -> Result<(), String> {
    if !name.is_empty() && name.len() <= 64 && name.chars().all(|c| c.is_ascii_alphanumeric() || ".-_".contains(c)) && name.starts_with(|c: char| c.is_ascii_alphanumeric()) {
        Ok(())
    } else {
        Err(format!("--rust-toolchain {name:?}: not a toolchain name (`stable`, `1.89`, `nightly-2026-01-01`: letters, digits, . - _)"))
    }
}

/// A Docker image reference, as Docker's grammar has it: `[host[:port]/]path[:tag][@digest]`,
/// each path component lowercase letters and digits with `.`, `_`, `__` or `-` runs between,
/// a tag of at most 128 characters.
pub fn image_reference(image: &str) -> Result<(), String> {
    let bad = |why: &str| Err(format!("--image {image:?}: not a Docker image reference ({why}); e.g. you/midterm-grader:1"));
    let (rest, digest) = match image.split_once('@') {
        Some((rest, digest)) => (rest, Some(digest)),
        None => (image, None),
    };
    if let Some(d) = digest {
        let Some((algorithm, hex)) = d.split_once(':') else { return bad("a digest is algorithm:hex") };
        if algorithm.is_empty() || hex.len() < 32 || !hex.chars().all(|c| c.is_ascii_hexdigit()) {
            return bad("a digest is algorithm:hex");
        }
    }
    let (path, tag) = match rest.rsplit_once(':') {
        Some((path, tag)) if !tag.contains('/') => (path, Some(tag)),
        _ => (rest, None),
    };
    if let Some(tag) = tag {
        if tag.is_empty() || tag.len() > 128 || !tag.starts_with(|c: char| c.is_ascii_alphanumeric() || c == '_') || !tag.chars().all(|c| c.is_ascii_alphanumeric() || "._-".contains(c)) {
            return bad("a tag is letters, digits, . _ -");
        }
    }
    let mut components: Vec<&str> = path.split('/').collect();
    // A first component with a `.` or a `:` or `localhost` is a registry host.
    if components.len() > 1 && (components[0].contains('.') || components[0].contains(':') || components[0] == "localhost") {
        components.remove(0);
    }
    let component_ok = |c: &str| !c.is_empty() && c.starts_with(|x: char| x.is_ascii_lowercase() || x.is_ascii_digit()) && c.ends_with(|x: char| x.is_ascii_lowercase() || x.is_ascii_digit()) && c.chars().all(|x| x.is_ascii_lowercase() || x.is_ascii_digit() || "._-".contains(x));
    if path.is_empty() || path.len() > 255 || !components.iter().all(|c| component_ok(c)) {
        return bad("path components are lowercase letters, digits and . _ -");
    }
    Ok(())
}

/// Writes `files` into a zip at `out` (deflated; scripts and binaries executable). Times are
/// the zip format's earliest (1980-01-01), so the same inputs give the same bytes.
pub fn write_zip(out: &Path, files: &[File]) -> Result<(), String> {
    use zip::write::SimpleFileOptions;
    regular_file_out(out)?;
    let fail = |e: &dyn std::fmt::Display| format!("cannot write {}: {e}", out.display());
    if let Some(parent) = out.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(|e| fail(&e))?;
    }
    let tmp = out.with_extension("zip.tmp");
    let file = std::fs::File::create(&tmp).map_err(|e| fail(&e))?;
    let mut zip = zip::ZipWriter::new(std::io::BufWriter::new(file));
    for f in files {
        let options = SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Deflated)
            .unix_permissions(if f.executable { 0o755 } else { 0o644 })
            .large_file(f.bytes.len() >= u32::MAX as usize);
        zip.start_file(f.path.as_str(), options).map_err(|e| fail(&e))?;
        zip.write_all(&f.bytes).map_err(|e| fail(&e))?;
    }
    let mut inner = zip.finish().map_err(|e| fail(&e))?;
    inner.flush().map_err(|e| fail(&e))?;
    drop(inner);
    std::fs::rename(&tmp, out).map_err(|e| fail(&e))
}

/// Writes `files` under the folder `out` (scripts and binaries executable).
pub fn write_folder(out: &Path, files: &[File]) -> Result<(), String> {
    folder_out(out)?;
    for f in files {
        let path: PathBuf = out.join(&f.path);
        let fail = |e: std::io::Error| format!("cannot write {}: {e}", path.display());
        std::fs::create_dir_all(path.parent().expect("a file in a folder")).map_err(fail)?;
        std::fs::write(&path, &f.bytes).map_err(fail)?;
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let mode = if f.executable { 0o755 } else { 0o644 };
            std::fs::set_permissions(&path, std::fs::Permissions::from_mode(mode)).map_err(fail)?;
        }
    }
    Ok(())
}

/// Standard base64 (RFC 4648, with padding), for data URLs.
pub fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let n = chunk.iter().enumerate().fold(0u32, |n, (i, b)| n | u32::from(*b) << (16 - 8 * i));
        for i in 0..4 {
            if i <= chunk.len() {
                out.push(ALPHABET[(n >> (18 - 6 * i) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sources_hold_every_member_of_the_workspace() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let manifest: toml::Table = toml::from_str(&std::fs::read_to_string(root.join("Cargo.toml")).unwrap()).unwrap();
        for member in manifest["workspace"]["members"].as_array().unwrap() {
            let member = member.as_str().unwrap();
            assert!(SOURCE_FOLDERS.contains(&member), "the bundle would not build: {member} is a member of the workspace but not in SOURCE_FOLDERS");
        }
    }

    #[test]
    fn base64_is_rfc_4648() {
        for (plain, coded) in [("", ""), ("f", "Zg=="), ("fo", "Zm8="), ("foo", "Zm9v"), ("foob", "Zm9vYg=="), ("fooba", "Zm9vYmE="), ("foobar", "Zm9vYmFy")] {
            assert_eq!(base64(plain.as_bytes()), coded);
        }
    }

    #[test]
    fn the_sources_hold_what_the_build_reads() {
        let files = sources(&crate::class::harness_root(), "harness/").unwrap();
        let names: Vec<&str> = files.iter().map(|f| f.path.as_str()).collect();
        for needed in ["harness/Cargo.toml", "harness/Cargo.lock", "harness/cli/src/main.rs", "harness/properties/src/lib.rs", "harness/contract/Cargo.toml", "harness/contract/src/lib.rs", "harness/oracle/Cargo.toml", "harness/adapters/Cargo.toml", "harness/example-submission/Cargo.toml", "harness/fixtures/points.toml", "harness/properties/fixtures/points.toml", "harness/oracle/fixtures/ex1.toml"] {
            assert!(names.contains(&needed), "{needed} is not in the sources");
        }
        assert!(!names.iter().any(|n| n.contains("/target/") || n.contains("/.git/")), "build output in the sources");
    }
}
