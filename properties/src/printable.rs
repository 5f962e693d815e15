//! Text from a submission (its messages, its stderr, its student id) made safe to print:
//! control characters become visible escapes, so nothing a child writes can move the
//! cursor, clear a terminal, set its title, or reorder what is shown.

use std::borrow::Cow;

/// Whether `c` is shown as an escape: C0 and C1 controls but newline and tab, DEL, and the
/// bidirectional overrides and isolates (U+202A–U+202E, U+2066–U+2069).
fn hidden(c: char) -> bool {
    (c.is_control() && c != '\n' && c != '\t') || ('\u{202a}'..='\u{202e}').contains(&c) || ('\u{2066}'..='\u{2069}').contains(&c)
}

/// `text` with every control character written as `\u{…}` (ESC as `\u{1b}`); unchanged, and
/// not copied, when it has none.
pub fn printable(text: &str) -> Cow<'_, str> {
    if !text.chars().any(hidden) {
        return Cow::Borrowed(text);
    }
    Cow::Owned(text.chars().map(|c| if hidden(c) { c.escape_unicode().to_string() } else { c.to_string() }).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes_cannot_reach_a_terminal() {
        assert_eq!(printable("\u{1b}[2J\u{1b}[32m76/76"), "\\u{1b}[2J\\u{1b}[32m76/76");
        assert_eq!(printable("a\rb\u{9b}c\u{202e}d\0"), "a\\u{d}b\\u{9b}c\\u{202e}d\\u{0}");
        assert!(matches!(printable("line one\n\tline two: ü"), Cow::Borrowed(_)));
    }
}
