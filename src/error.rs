//! Typed library errors. The binary maps [`Error::is_user_error`] to exit status 2 (bad input) and
//! everything else to 1 (a failure of the run itself).

use std::path::PathBuf;

/// Result alias used throughout the library.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Every error the library can return.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A study file could not be read or parsed, or a field broke a rule.
    #[error("study {source_name}: {field}{value}: {rule}", value = value.as_ref().map(|v| format!(" = {v}")).unwrap_or_default())]
    Config {
        /// File name (or `<embedded quick>`).
        source_name: String,
        /// Dotted path of the offending field, e.g. `minerals[2].area_fraction`.
        field: String,
        /// The offending value as written, if there is one.
        value: Option<String>,
        /// The rule it broke.
        rule: String,
    },
    /// The user named something that does not exist (a stage, a study file).
    #[error("{what}")]
    Usage {
        /// What was wrong.
        what: String,
    },
    /// A cache entry failed verification. Reported, discarded and recomputed by the executor.
    #[error("cache entry {path}: {why}")]
    CorruptEntry {
        /// The entry directory.
        path: PathBuf,
        /// What failed (missing manifest, digest mismatch, ...).
        why: String,
    },
    /// The simulation became unphysical (non-finite values, runaway velocity).
    #[error("simulation unstable at step {step}, ball {ball}: {what}")]
    Unstable {
        /// Step index at which the check fired.
        step: u64,
        /// Ball index.
        ball: usize,
        /// What was found.
        what: String,
    },
    /// A geometric construction failed (degenerate tessellation, packing that cannot reach its target).
    #[error("{stage}: {what}")]
    Geometry {
        /// Stage or step that failed.
        stage: &'static str,
        /// What failed.
        what: String,
    },
    /// A stage's input from upstream is missing or malformed (a bug or a damaged cache).
    #[error("{stage}: bad upstream data {file}: {what}")]
    Upstream {
        /// The stage reading.
        stage: &'static str,
        /// The file read.
        file: String,
        /// What was wrong.
        what: String,
    },
    /// A stage computed a number that is not finite; nothing is published.
    #[error("{file}: {path} = {value} is not a finite number; nothing was cached ({likely})")]
    NonFinite {
        /// The output file.
        file: String,
        /// Path of the value inside it, e.g. `young_modulus`.
        path: String,
        /// The value (NaN or ±∞).
        value: f64,
        /// The study field that most likely caused it, in words.
        likely: String,
    },
    /// File-system failure with the path involved.
    #[error("{path}: {source}")]
    Io {
        /// File or directory.
        path: PathBuf,
        /// Underlying error.
        source: std::io::Error,
    },
    /// Table or figure output failed.
    #[error("output {file}: {what}")]
    Output {
        /// File being written.
        file: String,
        /// What failed.
        what: String,
    },
}

impl Error {
    /// True for errors caused by the user's input (exit status 2).
    pub fn is_user_error(&self) -> bool {
        matches!(self, Error::Config { .. } | Error::Usage { .. })
    }

    /// Shorthand for a config error.
    pub fn config(
        source_name: &str,
        field: impl Into<String>,
        value: Option<String>,
        rule: impl Into<String>,
    ) -> Self {
        Error::Config {
            source_name: printable(source_name),
            field: printable(&field.into()),
            value: value.as_deref().map(printable),
            rule: printable(&rule.into()),
        }
    }
}

/// `s` with control characters escaped (`\n`, `\u{0}`): a message naming a user's text stays
/// on one line.
fn printable(s: &str) -> String {
    s.chars()
        .flat_map(|c| {
            if c.is_control() {
                c.escape_default().collect::<Vec<_>>()
            } else {
                vec![c]
            }
        })
        .collect()
}

/// Attach a path to an `io::Error`.
pub trait IoContext<T> {
    /// Wrap the error with the path it concerns.
    fn at(self, path: impl Into<PathBuf>) -> Result<T>;
}

impl<T> IoContext<T> for std::io::Result<T> {
    fn at(self, path: impl Into<PathBuf>) -> Result<T> {
        self.map_err(|source| Error::Io {
            path: path.into(),
            source,
        })
    }
}
