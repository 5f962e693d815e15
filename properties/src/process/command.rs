//! The `--cmd` line as a shell user means it. The child runs in its own empty folder, so a
//! relative path in the command (`python3 student.py`, `./solution`) would name a file
//! there; it is made absolute first, relative to the harness's current directory.

use std::path::{Path, PathBuf};

/// `command` with each word that names an existing file or folder relative to `cwd` made
/// absolute (and single-quoted); everything else is left byte for byte. Words are split as
/// `sh` splits them (blanks, quotes, backslashes, the operators `| & ; < > ( )`, `#`
/// comments). A word is rewritten only as a whole, and not if it holds an expansion
/// (`$`, a backquote, a glob character, a leading `~`), starts with `-`, is an assignment,
/// or is a command name without a `/` (the shell looks that up in `PATH`).
pub fn absolute_paths(command: &str, cwd: &Path) -> String {
    let Some(base) = cwd.to_str() else { return command.to_string() };
    let mut out = String::with_capacity(command.len());
    let mut copied = 0;
    for word in words(command) {
        let Some(text) = &word.literal else { continue };
        if text.is_empty() || text.starts_with('-') || Path::new(text).is_absolute() || (word.command_name && !text.contains('/')) {
            continue;
        }
        let path: PathBuf = Path::new(base).join(text).components().collect();
        if !path.exists() {
            continue;
        }
        let Some(path) = path.to_str() else { continue };
        out.push_str(&command[copied..word.start]);
        out.push('\'');
        out.push_str(&path.replace('\'', r"'\''"));
        out.push('\'');
        copied = word.end;
    }
    out.push_str(&command[copied..]);
    out
}

/// One shell word: its byte range, its text after quote removal if it has no expansion,
/// and whether it stands where a command name does.
struct Word {
    start: usize,
    end: usize,
    literal: Option<String>,
    command_name: bool,
}

/// Words after which the next word is still a command name.
const PREFIXES: &[&str] = &["exec", "command", "nohup", "time", "!", "{", "if", "then", "else", "elif", "do", "while", "until"];

fn words(command: &str) -> Vec<Word> {
    let chars: Vec<(usize, char)> = command.char_indices().collect();
    let at = |i: usize| chars.get(i).map(|&(_, c)| c);
    let offset = |i: usize| chars.get(i).map_or(command.len(), |&(o, _)| o);
    let mut words = Vec::new();
    let (mut i, mut command_position, mut redirect_target) = (0, true, false);
    while let Some(c) = at(i) {
        match c {
            ' ' | '\t' => i += 1,
            '\n' | ';' | '&' | '|' | '(' | ')' => {
                command_position = true;
                i += 1;
            }
            '<' | '>' => {
                while matches!(at(i), Some('<' | '>' | '&' | '|')) {
                    i += 1;
                }
                redirect_target = true;
            }
            '#' => {
                while !matches!(at(i), None | Some('\n')) {
                    i += 1;
                }
            }
            _ => {
                let start = i;
                let (mut text, mut literal, mut quoted) = (String::new(), true, false);
                while let Some(c) = at(i) {
                    match c {
                        ' ' | '\t' | '\n' | ';' | '&' | '|' | '(' | ')' | '<' | '>' => break,
                        quote @ ('\'' | '"') => {
                            // Inside "…", a backslash escapes $ ` " \ and newline; $ and ` expand.
                            quoted = true;
                            i += 1;
                            while let Some(c) = at(i).filter(|&c| c != quote) {
                                match (quote, c, at(i + 1)) {
                                    ('"', '\\', Some(next @ ('$' | '`' | '"' | '\\' | '\n'))) => {
                                        text.push(next);
                                        i += 2;
                                        continue;
                                    }
                                    ('"', '$' | '`', _) => literal = false,
                                    _ => {}
                                }
                                text.push(c);
                                i += 1;
                            }
                            literal &= at(i).is_some();
                            i += 1;
                        }
                        '\\' => {
                            quoted = true;
                            text.extend(at(i + 1));
                            i += 2;
                        }
                        '$' | '`' => {
                            literal = false;
                            i = skip_expansion(&chars, i);
                        }
                        '*' | '?' | '[' => {
                            literal = false;
                            i += 1;
                        }
                        '~' if i == start => {
                            literal = false;
                            i += 1;
                        }
                        _ => {
                            text.push(c);
                            i += 1;
                        }
                    }
                }
                let end = offset(i.min(chars.len()));
                // `2>file`: the digits are a file descriptor, not a word.
                if !quoted && matches!(at(i), Some('<' | '>')) && !text.is_empty() && text.bytes().all(|b| b.is_ascii_digit()) {
                    continue;
                }
                let assignment = command_position && !quoted && text.split_once('=').is_some_and(|(name, _)| is_name(name));
                let command_name = command_position && !assignment && !redirect_target;
                words.push(Word { start: offset(start), end, literal: literal.then(|| text.clone()), command_name });
                if command_name && !PREFIXES.contains(&text.as_str()) {
                    command_position = false;
                }
                redirect_target = false;
            }
        }
    }
    words
}

fn is_name(s: &str) -> bool {
    s.chars().next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_') && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// The index after the expansion starting at `i` (`$name`, `${…}`, `$(…)`, `` `…` ``),
/// nesting counted, quotes inside not interpreted.
fn skip_expansion(chars: &[(usize, char)], i: usize) -> usize {
    let at = |i: usize| chars.get(i).map(|&(_, c)| c);
    let close = match (at(i), at(i + 1)) {
        (Some('`'), _) => {
            let mut j = i + 1;
            while let Some(c) = at(j) {
                j += if c == '\\' { 2 } else { 1 };
                if c == '`' {
                    return j;
                }
            }
            return j;
        }
        (_, Some('(')) => ')',
        (_, Some('{')) => '}',
        _ => {
            let mut j = i + 1;
            while at(j).is_some_and(|c| c.is_ascii_alphanumeric() || c == '_') {
                j += 1;
            }
            return j.max(i + 1);
        }
    };
    let open = at(i + 1).expect("matched above");
    let (mut depth, mut j) = (0, i + 1);
    while let Some(c) = at(j) {
        j += 1;
        if c == open {
            depth += 1;
        } else if c == close {
            depth -= 1;
            if depth == 0 {
                break;
            }
        }
    }
    j
}
