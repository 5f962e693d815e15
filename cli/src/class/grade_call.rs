//! What a Rust hand-in asks to be graded as: its `properties::grade!(EXPR, only: [...])`
//! call in `tests/*.rs`, read the way the compiler reads it — across lines, past comments
//! and string literals — with the `use` declarations that give `EXPR` its meaning
//! (`use gus_b::MySolution; grade!(MySolution, …)`), so the runner names the same type.

use std::path::Path;

/// A `grade!` call found in a test file.
#[derive(Clone, Debug, PartialEq)]
pub struct GradeCall {
    /// The submission expression, as written.
    pub submission: String,
    /// The contracts of `only:` (all four when it is absent).
    pub contracts: Vec<String>,
    /// The file's `use` declarations rooted at the hand-in's library, which the runner
    /// repeats so that the expression names what it names in the test file.
    pub uses: Vec<String>,
}

/// `text` with comments replaced by spaces (string and character literals kept), so that
/// offsets, and so line numbers, are unchanged.
fn without_comments(text: &str) -> String {
    let bytes: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < bytes.len() {
        let (c, next) = (bytes[i], bytes.get(i + 1).copied());
        if c == '/' && next == Some('/') {
            while i < bytes.len() && bytes[i] != '\n' {
                out.push(' ');
                i += 1;
            }
        } else if c == '/' && next == Some('*') {
            let mut depth = 0;
            while i < bytes.len() {
                if bytes[i] == '/' && bytes.get(i + 1) == Some(&'*') {
                    depth += 1;
                    out.push_str("  ");
                    i += 2;
                } else if bytes[i] == '*' && bytes.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    out.push_str("  ");
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    out.push(if bytes[i] == '\n' { '\n' } else { ' ' });
                    i += 1;
                }
            }
        } else if c == '"' {
            out.push(c);
            i += 1;
            while i < bytes.len() && bytes[i] != '"' {
                if bytes[i] == '\\' && i + 1 < bytes.len() {
                    out.push(bytes[i]);
                    i += 1;
                }
                out.push(bytes[i]);
                i += 1;
            }
            if i < bytes.len() {
                out.push('"');
                i += 1;
            }
        } else {
            out.push(c);
            i += 1;
        }
    }
    out
}

/// The text inside the brackets that open at `open` (an index of `(`, `[` or `{`), nesting
/// counted and string literals skipped; `None` when they never close.
fn bracketed(code: &[char], open: usize) -> Option<(usize, usize)> {
    let mut depth = 0;
    let mut i = open;
    while i < code.len() {
        match code[i] {
            '(' | '[' | '{' => depth += 1,
            ')' | ']' | '}' => {
                depth -= 1;
                if depth == 0 {
                    return Some((open + 1, i));
                }
            }
            '"' => {
                i += 1;
                while i < code.len() && code[i] != '"' {
                    i += if code[i] == '\\' { 2 } else { 1 };
                }
            }
            _ => {}
        }
        i += 1;
    }
    None
}

/// `args` split at its top-level commas.
fn split_top(args: &str) -> Vec<String> {
    let (mut parts, mut part, mut depth) = (Vec::new(), String::new(), 0i32);
    for c in args.chars() {
        match c {
            '(' | '[' | '{' | '<' => depth += 1,
            ')' | ']' | '}' | '>' => depth -= 1,
            ',' if depth == 0 => {
                parts.push(std::mem::take(&mut part));
                continue;
            }
            _ => {}
        }
        part.push(c);
    }
    parts.push(part);
    parts.into_iter().map(|p| p.trim().to_string()).filter(|p| !p.is_empty()).collect()
}

/// The names a `use` declaration brings into scope (`use a::{B, C as D}` → B, D), and
/// whether it is a glob (`use a::*`).
fn brought(tree: &str) -> (Vec<String>, bool) {
    let mut names = Vec::new();
    let mut glob = false;
    for leaf in tree.replace(['{', '}'], ",").split(',') {
        let leaf = leaf.trim();
        let name = match leaf.split_once(" as ") {
            Some((_, alias)) => alias.trim(),
            None => leaf.rsplit("::").next().unwrap_or(leaf).trim(),
        };
        match name {
            "*" => glob = true,
            "" | "self" => {}
            name => names.push(name.to_string()),
        }
    }
    (names, glob)
}

/// Whether `text` calls `grade!` outside its comments (a test file, in a flat upload).
pub fn mentions_grade(text: &str) -> bool {
    without_comments(text).contains("grade!")
}

/// The first `grade!` call of the test files of the crate in `dir`, or why there is none
/// that the runner can use; `file:line` in a message is the student's own.
pub fn find(dir: &Path, library: &str) -> Result<GradeCall, String> {
    let mut files: Vec<std::path::PathBuf> = std::fs::read_dir(dir.join("tests")).into_iter().flatten().flatten().map(|e| e.path()).filter(|p| p.extension().is_some_and(|e| e == "rs")).collect();
    files.sort();
    for file in files {
        let text = std::fs::read_to_string(&file).unwrap_or_default();
        let shown = format!("tests/{}", file.file_name().map(|n| n.to_string_lossy()).unwrap_or_default());
        if let Some(call) = parse(&text, library, &shown)? {
            return Ok(call);
        }
    }
    Err(format!(
        "no `properties::grade!(…)` call in tests/*.rs, and no `rust_type` in submission.toml: add tests/grade.rs with `properties::grade!({library}::MySolution, only: [Redundancy]);`"
    ))
}

/// The `grade!` call in `text` (a file shown as `shown`), if there is one.
pub fn parse(text: &str, library: &str, shown: &str) -> Result<Option<GradeCall>, String> {
    let code: Vec<char> = without_comments(text).chars().collect();
    let flat: String = code.iter().collect();
    let line_of = |offset: usize| flat[..flat.char_indices().nth(offset).map_or(flat.len(), |(b, _)| b)].matches('\n').count() + 1;
    // `use` declarations rooted at the library (or `::library`).
    let mut uses = Vec::new();
    let mut names = Vec::new();
    let mut glob = false;
    for statement in flat.split(';') {
        let statement = statement.trim();
        let Some(tree) = statement.strip_prefix("use ").or_else(|| statement.strip_prefix("pub use ")) else { continue };
        let tree = tree.trim().trim_start_matches("::");
        if tree.starts_with(&format!("{library}::")) || tree.starts_with(&format!("{library} ")) {
            uses.push(format!("use {tree};"));
            let (found, is_glob) = brought(tree);
            names.extend(found);
            glob |= is_glob;
        }
    }
    let Some(at) = flat.find("grade!") else { return Ok(None) };
    let at = flat[..at].chars().count();
    let line = line_of(at);
    let open = (at + "grade!".len()..code.len()).find(|&i| !code[i].is_whitespace()).filter(|&i| code[i] == '(');
    let (start, end) = open.and_then(|o| bracketed(&code, o)).ok_or_else(|| format!("{shown}:{line}: the grade! call has no closing parenthesis"))?;
    let args = split_top(&code[start..end].iter().collect::<String>());
    let mut submission = None;
    let mut contracts = None;
    for arg in args {
        if let Some(list) = arg.strip_prefix("only:").map(str::trim) {
            let inner = list.trim_start_matches('[').trim_end_matches(']');
            let listed: Vec<String> = inner.split(',').map(|c| c.trim().to_string()).filter(|c| !c.is_empty()).collect();
            if listed.is_empty() {
                return Err(format!("{shown}:{line}: `only: []` grades nothing; name the contracts the crate implements, e.g. `only: [Redundancy]`"));
            }
            contracts = Some(listed);
        } else if let Some(list) = arg.strip_prefix("checks:").map(str::trim) {
            if list.trim_start_matches('[').trim_end_matches(']').trim().is_empty() {
                return Err(format!("{shown}:{line}: `checks: []` grades nothing; leave `checks:` out to be graded on every check of the contracts"));
            }
        } else if submission.is_none() {
            submission = Some(arg);
        }
    }
    let submission = submission.ok_or_else(|| format!("{shown}:{line}: the grade! call names no submission"))?;
    // The expression's first name must reach the hand-in's library: by its path, or by a
    // `use` of the file.
    let head: String = submission.trim_start_matches("::").chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
    let reaches = head == library || names.contains(&head) || glob || ["std", "core", "alloc"].contains(&head.as_str());
    if !reaches {
        return Err(format!(
            "{shown}:{line}: `{head}` is neither a path into the crate `{library}` nor brought in by a `use {library}::…;` of the file: write `properties::grade!({library}::{submission}, …)`"
        ));
    }
    Ok(Some(GradeCall { submission, contracts: contracts.unwrap_or_else(|| super::handin::CONTRACTS.map(String::from).to_vec()), uses }))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn call(text: &str) -> Result<Option<GradeCall>, String> {
        parse(text, "gus_b", "tests/grade.rs")
    }

    #[test]
    fn a_call_over_several_lines_and_past_comments_is_read_whole() {
        let text = "// properties::grade!(not::This);\n/* grade!(nor::That) */\nproperties::grade!(\n    gus_b::MySolution, // the type\n    only: [Redundancy,\n           EnergyDecrease],\n);\n";
        let found = call(text).unwrap().unwrap();
        assert_eq!(found.submission, "gus_b::MySolution");
        assert_eq!(found.contracts, ["Redundancy", "EnergyDecrease"]);
    }

    #[test]
    fn a_type_brought_by_use_is_named_as_in_the_file() {
        let found = call("use gus_b::MySolution;\nproperties::grade!(MySolution, only: [EnergyDecrease]);\n").unwrap().unwrap();
        assert_eq!((found.submission.as_str(), found.uses.as_slice()), ("MySolution", &["use gus_b::MySolution;".to_string()][..]));
        let aliased = call("use gus_b::{solution::Mine as Sol, Other};\nproperties::grade!(Sol::new());\n").unwrap().unwrap();
        assert_eq!(aliased.uses, ["use gus_b::{solution::Mine as Sol, Other};"]);
        assert!(call("use gus_b::*;\nproperties::grade!(Mine);").unwrap().is_some());
    }

    #[test]
    fn what_cannot_be_resolved_or_grades_nothing_names_the_students_line() {
        let why = call("use other::Mine;\n\nproperties::grade!(Mine);\n").unwrap_err();
        assert!(why.starts_with("tests/grade.rs:3:") && why.contains("write `properties::grade!(gus_b::Mine, …)`"), "{why}");
        let why = call("properties::grade!(gus_b::Mine, only: []);").unwrap_err();
        assert!(why.contains("`only: []` grades nothing"), "{why}");
        let why = call("properties::grade!(gus_b::Mine, only: [Dynamics], checks: []);").unwrap_err();
        assert!(why.contains("`checks: []` grades nothing"), "{why}");
        assert_eq!(call("fn main() {}").unwrap(), None);
    }
}
