//! Student ids: data from a hand-in (a manifest's `student_id`, an entry's name), checked
//! before anything is named after them.
//!
//! An id is 1 to 64 characters: letters and digits of any script, and `-`, `_`, `.`, `@`,
//! `+`, starting with a letter or a digit. So it is one path component that is not `.` or
//! `..`, no option (`-x`), and no shell or spreadsheet metacharacter. It is kept in
//! Unicode NFC form, so `José` typed either way is one id; two ids that are equal after NFKC
//! and lowercasing (`Alice`, `alice`; `ﬁle`, `file`) are one student's, and the hand-ins
//! that claim it are refused together.

use unicode_normalization::UnicodeNormalization;

/// The longest id, in characters.
pub const MAX_LEN: usize = 64;

/// A checked student id.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct StudentId(String);

impl StudentId {
    /// `text` as an id, or why it is not one.
    pub fn parse(text: &str) -> Result<StudentId, String> {
        let id: String = text.nfc().collect();
        let shown = crate::class::printable(text);
        let count = id.chars().count();
        if count == 0 {
            return Err("the student id is empty".into());
        }
        if count > MAX_LEN {
            return Err(format!("the student id {shown:?} is longer than {MAX_LEN} characters"));
        }
        if !id.chars().next().is_some_and(char::is_alphanumeric) {
            return Err(format!("the student id {shown:?} must start with a letter or a digit"));
        }
        if let Some(bad) = id.chars().find(|&c| !(c.is_alphanumeric() || "-_.@+".contains(c))) {
            return Err(format!("the student id {shown:?} has the character {:?}; ids are letters, digits and - _ . @ +", bad.escape_unicode().to_string()));
        }
        Ok(StudentId(id))
    }

    /// The id (NFC).
    pub fn as_str(&self) -> &str {
        &self.0
    }

    /// Equal for ids of one student: NFKC, lowercased.
    pub fn fold(&self) -> String {
        self.0.nfkc().collect::<String>().to_lowercase()
    }
}

impl std::fmt::Display for StudentId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_options_and_markup_are_not_ids() {
        for bad in ["", "../x", "/etc", "alice/", "-x", "--help", ".", "..", ".hidden", "a b", "=1+1", "a\u{1b}[2J", "x;rm", &"a".repeat(65)] {
            assert!(StudentId::parse(bad).is_err(), "{bad:?} was accepted");
        }
        for good in ["alice", "s123456", "Gus-1", "gus_1", "李雷", "José", "a.b@c+d"] {
            assert_eq!(StudentId::parse(good).unwrap().as_str().chars().count(), good.nfc().count(), "{good}");
        }
    }

    #[test]
    fn one_student_whatever_the_case_or_the_normal_form() {
        let nfc = StudentId::parse("Jos\u{e9}").unwrap();
        let nfd = StudentId::parse("Jose\u{301}").unwrap();
        assert_eq!(nfc, nfd);
        assert_eq!(StudentId::parse("Alice").unwrap().fold(), StudentId::parse("alice").unwrap().fold());
        assert_ne!(StudentId::parse("Gus-1").unwrap().fold(), StudentId::parse("gus_1").unwrap().fold());
    }
}
