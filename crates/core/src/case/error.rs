//! Input errors: every one names the file, the key path, the offending value
//! and what is allowed.

use crate::irregularity::MeasuredError;
use std::fmt;

/// An error in a case, vehicle, grid or data file supplied by the user.
///
/// `file` is the label of the source (the path as given, or `<string>`), and
/// `path` the dotted key path inside it (`bridge.spans_m[0]`).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CaseError {
    /// The file could not be read.
    Io {
        /// File label.
        file: String,
        /// Operating-system message.
        message: String,
    },
    /// The file is not valid TOML (or CSV).
    Syntax {
        /// File label.
        file: String,
        /// Parser message, with line and column where known.
        message: String,
    },
    /// A key that the format does not have.
    UnknownKey {
        /// File label.
        file: String,
        /// Full dotted path of the unknown key.
        path: String,
        /// Closest allowed key, if one is close.
        suggestion: Option<String>,
        /// Keys allowed at that place.
        allowed: Vec<String>,
    },
    /// A value of the wrong type, a missing required key or an unknown
    /// variant name.
    Type {
        /// File label.
        file: String,
        /// Dotted key path.
        path: String,
        /// What was wrong.
        message: String,
    },
    /// A value of the right type outside its allowed range, or inconsistent
    /// with another key.
    Invalid {
        /// File label.
        file: String,
        /// Dotted key path.
        path: String,
        /// The value as written (or as resolved).
        value: String,
        /// What is allowed.
        allowed: String,
    },
    /// The file is another kind of input (a grid given as a case, a case
    /// as a grid, a vehicle as either): the message says which and what
    /// reads it.
    WrongKind {
        /// File label.
        file: String,
        /// What the file is and where it belongs.
        message: String,
    },
}

impl CaseError {
    /// An [`CaseError::Invalid`] error.
    pub fn invalid(
        file: impl Into<String>,
        path: impl Into<String>,
        value: impl fmt::Display,
        allowed: impl Into<String>,
    ) -> Self {
        CaseError::Invalid {
            file: file.into(),
            path: path.into(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }

    /// The dotted key path the error is about, if any.
    pub fn path(&self) -> Option<&str> {
        match self {
            CaseError::UnknownKey { path, .. }
            | CaseError::Type { path, .. }
            | CaseError::Invalid { path, .. } => Some(path),
            CaseError::Io { .. } | CaseError::Syntax { .. } | CaseError::WrongKind { .. } => None,
        }
    }

    /// The file label the error is about.
    pub fn file(&self) -> &str {
        match self {
            CaseError::Io { file, .. }
            | CaseError::Syntax { file, .. }
            | CaseError::UnknownKey { file, .. }
            | CaseError::Type { file, .. }
            | CaseError::Invalid { file, .. }
            | CaseError::WrongKind { file, .. } => file,
        }
    }

    /// Replaces the file label (used when an error found in a resolved tree
    /// is reported against the file the user wrote).
    pub fn with_file(mut self, label: &str) -> Self {
        match &mut self {
            CaseError::Io { file, .. }
            | CaseError::Syntax { file, .. }
            | CaseError::UnknownKey { file, .. }
            | CaseError::Type { file, .. }
            | CaseError::Invalid { file, .. }
            | CaseError::WrongKind { file, .. } => *file = label.to_string(),
        }
        self
    }

    /// The message without the file label.
    pub fn message(&self) -> String {
        let full = self.to_string();
        let prefix = format!("{}: ", self.file());
        full.strip_prefix(&prefix)
            .map(str::to_string)
            .unwrap_or(full)
    }
}

impl From<MeasuredError> for CaseError {
    /// A measured profile file as an input error: file, `line L, column C`,
    /// value and what is allowed.
    fn from(e: MeasuredError) -> Self {
        let file = e.file().to_string();
        match e {
            MeasuredError::Io { source, .. } => CaseError::Io {
                file,
                message: source.to_string(),
            },
            MeasuredError::Csv { source, .. } => CaseError::Syntax {
                file,
                message: source.to_string(),
            },
            MeasuredError::Invalid {
                place,
                value,
                allowed,
                ..
            } => CaseError::Invalid {
                file,
                path: place,
                value,
                allowed,
            },
            // The file's structure (empty, too few rows): its message.
            other => {
                let full = other.to_string();
                let message = full
                    .strip_prefix(&format!("{file}: "))
                    .map_or(full.clone(), str::to_string);
                CaseError::Syntax { file, message }
            }
        }
    }
}

/// Longest value echoed in an error, characters.
const MAX_ECHO_VALUE: usize = 120;
/// Longest line of a parser message echoed in an error, characters.
const MAX_ECHO_LINE: usize = 300;

/// `s` cut to `max` characters with an ellipsis: an error never echoes a
/// whole 200 kB line or value.
fn shorten(s: &str, max: usize) -> std::borrow::Cow<'_, str> {
    match s.char_indices().nth(max) {
        None => s.into(),
        Some((cut, _)) => {
            let n = s.chars().count();
            format!("{}… ({n} characters)", &s[..cut]).into()
        }
    }
}

/// Each line of `s` cut as by [`shorten`].
fn shorten_lines(s: &str) -> std::borrow::Cow<'_, str> {
    if s.lines().all(|l| l.len() <= MAX_ECHO_LINE) {
        return s.into();
    }
    let lines: Vec<_> = s.lines().map(|l| shorten(l, MAX_ECHO_LINE)).collect();
    lines.join("\n").into()
}

impl fmt::Display for CaseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CaseError::Io { file, message } => write!(
                f,
                "{file}: cannot read the file: {}",
                shorten_lines(message)
            ),
            CaseError::Syntax { file, message } => {
                write!(f, "{file}: syntax error: {}", shorten_lines(message))
            }
            CaseError::UnknownKey {
                file,
                path,
                suggestion,
                allowed,
            } => {
                write!(f, "{file}: unknown key `{path}`")?;
                if let Some(s) = suggestion {
                    write!(f, " (did you mean `{s}`?)")?;
                }
                if !allowed.is_empty() {
                    write!(f, "; allowed here: {}", allowed.join(", "))?;
                }
                Ok(())
            }
            CaseError::Type {
                file,
                path,
                message,
            } => write!(f, "{file}: key `{path}`: {}", shorten_lines(message)),
            CaseError::Invalid {
                file,
                path,
                value,
                allowed,
            } => write!(
                f,
                "{file}: key `{path}` = {}: {}",
                shorten(value, MAX_ECHO_VALUE),
                shorten_lines(allowed)
            ),
            CaseError::WrongKind { file, message } => write!(f, "{file}: {message}"),
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::case::Case;

    #[test]
    fn errors_do_not_echo_huge_lines_or_values() {
        // A 200 kB line was echoed whole by the syntax error.
        let long = "x".repeat(200_000);
        let e = Case::from_toml_str(&format!("title = {long}\n"), "c.toml", ".").unwrap_err();
        let msg = e.to_string();
        assert!(msg.len() < 2000, "{} characters", msg.len());
        assert!(msg.contains("c.toml") && msg.contains('…'), "{msg}");
        let e = crate::case::CaseError::invalid("c.toml", "title", &long, "too long");
        let msg = e.to_string();
        assert!(
            msg.contains("… (200000 characters): too long"),
            "{}",
            &msg[..200]
        );
        // Short messages are untouched.
        let e = crate::case::CaseError::invalid("c.toml", "a.b", 1.5, "must be 2");
        assert_eq!(e.to_string(), "c.toml: key `a.b` = 1.5: must be 2");
    }
}
