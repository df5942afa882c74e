//! Input errors: every one names the file, the key path, the offending value
//! and what is allowed.

use crate::irregularity::MeasuredError;
use std::fmt;
use std::sync::Arc;

/// The cause of a [`CaseError::Io`] or [`CaseError::Syntax`]: the error of
/// the reader (an I/O error, the TOML or CSV parser's error) and its text as
/// the user sees it, each line cut to `MAX_ECHO_LINE` (300) characters (a parser
/// quotes the offending line, which may be 200 kB long).
///
/// Its `Display` is that text, the whole of the error's message, so its
/// `source()` is `None`: returning the reader's error too would print its
/// message twice in every chain (anyhow's `{:#}`, [`crate::error_chain`]).
/// The error itself is [`Cause::get_ref`]. Held in an `Arc` so that
/// `CaseError` stays `Clone`; two causes are equal when they read the same.
#[derive(Debug, Clone)]
pub struct Cause {
    /// The error's message, each line shortened.
    text: String,
    /// The reader's error.
    error: Arc<dyn std::error::Error + Send + Sync>,
}

impl Cause {
    /// The cause `error`, shown as its message and those of its own causes
    /// ([`crate::error_chain`]; a `Cause` has no source of its own), each
    /// line shortened.
    pub fn new(error: impl Into<Box<dyn std::error::Error + Send + Sync>>) -> Self {
        let error: Box<dyn std::error::Error + Send + Sync> = error.into();
        Self::with_text(crate::error::error_chain(&*error), error)
    }

    /// The cause `error`, shown as `text` (each line shortened) instead of
    /// its own message: its message with a trailing newline trimmed, or
    /// without the file label that the [`CaseError`] names already.
    pub(crate) fn with_text(
        text: impl AsRef<str>,
        error: impl Into<Box<dyn std::error::Error + Send + Sync>>,
    ) -> Self {
        Cause {
            text: shorten_lines(text.as_ref()).into_owned(),
            error: Arc::from(error.into()),
        }
    }

    /// The reader's error (`std::io::Error`, `toml::de::Error`, …), for a
    /// caller that wants its type (`downcast_ref`).
    pub fn get_ref(&self) -> &(dyn std::error::Error + Send + Sync + 'static) {
        &*self.error
    }
}

impl fmt::Display for Cause {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.text)
    }
}

impl std::error::Error for Cause {}

impl PartialEq for Cause {
    /// Equal when the user reads the same: the errors themselves are not
    /// comparable (`std::io::Error` is not `PartialEq`).
    fn eq(&self, other: &Self) -> bool {
        self.text == other.text
    }
}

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
        /// The I/O error.
        #[source]
        source: Cause,
    },
    /// The file is not valid TOML (or CSV).
    Syntax {
        /// File label.
        file: String,
        /// The parser's error, with line and column where known.
        #[source]
        source: Cause,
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

    /// A [`CaseError::Io`]: the file `file` cannot be read.
    pub(crate) fn io(file: impl Into<String>, e: std::io::Error) -> Self {
        CaseError::Io {
            file: file.into(),
            source: Cause::new(e),
        }
    }

    /// A [`CaseError::Syntax`]: the TOML parser's error `e` in `file`.
    pub(crate) fn syntax(file: impl Into<String>, e: toml::de::Error) -> Self {
        CaseError::Syntax {
            file: file.into(),
            // The parser's message ends with a newline.
            source: Cause::with_text(e.to_string().trim_end(), e),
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

    /// The message without the file label, with its cause
    /// ([`crate::error_chain`]).
    pub fn message(&self) -> String {
        let full = crate::error::error_chain(self);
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
                source: Cause::new(source),
            },
            MeasuredError::Csv { source, .. } => CaseError::Syntax {
                file,
                source: Cause::new(source),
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
                CaseError::Syntax {
                    source: Cause::with_text(message, other),
                    file,
                }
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
            // The cause is the source ([`Cause`]): not repeated here.
            CaseError::Io { file, .. } => write!(f, "{file}: cannot read the file"),
            CaseError::Syntax { file, .. } => write!(f, "{file}: syntax error"),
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
    use super::{CaseError, Cause};
    use crate::case::Case;
    use crate::error::error_chain;
    use std::error::Error as _;

    /// The reader's error behind `e`'s [`Cause`], as type `T`.
    fn cause<T: std::error::Error + 'static>(e: &CaseError) -> &T {
        let cause = e.source().expect("a source");
        let cause = cause.downcast_ref::<Cause>().expect("a Cause");
        cause
            .get_ref()
            .downcast_ref::<T>()
            .expect("the reader's error")
    }

    #[test]
    fn io_error_keeps_the_io_error_as_source() {
        let d = tempfile::tempdir().unwrap();
        let path = d.path().join("none.toml");
        let e = crate::case::read_toml_file(&path, "none.toml").unwrap_err();
        let io = cause::<std::io::Error>(&e);
        assert_eq!(io.kind(), std::io::ErrorKind::NotFound);
        // As the message was when the cause was text in it.
        let old = format!("none.toml: cannot read the file: {io}");
        assert_eq!(e.to_string(), "none.toml: cannot read the file");
        assert_eq!(error_chain(&e), old);
        assert_eq!(e.message(), old["none.toml: ".len()..]);
        assert_eq!(error_chain(&crate::Error::Case(e.clone())), old);
        assert_eq!(e.clone(), e);
    }

    #[test]
    fn syntax_error_keeps_the_parsers_error_as_source() {
        let text = "title = \"a\"\n[bridge\n";
        let e = Case::from_toml_str(text, "c.toml", ".").unwrap_err();
        let CaseError::Syntax { .. } = &e else {
            panic!("{e:?}")
        };
        let toml = cause::<toml::de::Error>(&e);
        let old = format!("c.toml: syntax error: {}", toml.to_string().trim_end());
        assert_eq!(e.to_string(), "c.toml: syntax error");
        assert_eq!(error_chain(&e), old);
        assert!(old.contains("line 2"), "{old}");
    }

    #[test]
    fn a_measured_profiles_errors_keep_theirs() {
        use crate::irregularity::MeasuredError;
        let d = tempfile::tempdir().unwrap();
        let e = CaseError::from(MeasuredError::Io {
            file: "p.csv".into(),
            source: std::fs::File::open(d.path().join("none")).unwrap_err(),
        });
        let io = cause::<std::io::Error>(&e);
        assert_eq!(
            error_chain(&e),
            format!("p.csv: cannot read the file: {io}")
        );
        // The file's structure: the measured error itself, its text
        // without the file label.
        let e = CaseError::from(MeasuredError::Empty {
            file: "p.csv".into(),
        });
        assert!(matches!(
            cause::<MeasuredError>(&e),
            MeasuredError::Empty { .. }
        ));
        assert_eq!(
            error_chain(&e),
            "p.csv: syntax error: the file is empty: expected a header row `x_m,<path>,...`"
        );
    }

    #[test]
    fn errors_do_not_echo_huge_lines_or_values() {
        // A 200 kB line was echoed whole by the syntax error.
        let long = "x".repeat(200_000);
        let e = Case::from_toml_str(&format!("title = {long}\n"), "c.toml", ".").unwrap_err();
        // Its cause is shortened: the error's message as users read it.
        let msg = error_chain(&e);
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
