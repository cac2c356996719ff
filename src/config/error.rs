//! Configuration errors users can act on: file, line, column, what was wrong.
//!
//! A [`ConfigError`] collects every problem found (all cells, all fields), so
//! a user fixes a file in one pass rather than one error per run.

use std::fmt;

/// One problem in one file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Problem {
    /// The file (experiment, graph or CSV), as the user named it.
    pub file: String,
    /// 1-based line, where known.
    pub line: Option<usize>,
    /// 1-based column, where known.
    pub column: Option<usize>,
    /// What is wrong and what was expected.
    pub message: String,
    /// Where the value came from, if not from the file itself (`--set`, a sweep cell).
    pub note: Option<String>,
}

impl Problem {
    /// A problem without a location.
    pub fn new(file: impl Into<String>, message: impl Into<String>) -> Self {
        Problem {
            file: file.into(),
            line: None,
            column: None,
            message: message.into(),
            note: None,
        }
    }
    /// Sets the line (and column).
    pub fn at(mut self, line: Option<usize>, column: Option<usize>) -> Self {
        self.line = line;
        self.column = column;
        self
    }
    /// Adds a note on where the value came from.
    pub fn note(mut self, note: impl Into<String>) -> Self {
        self.note = Some(note.into());
        self
    }
    /// A problem from a serde_yaml error, with its location.
    pub fn from_yaml(file: &str, e: &serde_yaml::Error) -> Self {
        let (line, column) = match e.location() {
            Some(l) => (Some(l.line()), Some(l.column())),
            None => (None, None),
        };
        Problem::new(file, strip_location(&e.to_string())).at(line, column)
    }
}

/// Removes serde_yaml's " at line L column C" (we print the location up front).
pub fn strip_location(msg: &str) -> String {
    let mut out = msg.to_string();
    while let Some(i) = out.find(" at line ") {
        let rest = &out[i + " at line ".len()..];
        let digits = |s: &str| s.find(|c: char| !c.is_ascii_digit()).unwrap_or(s.len());
        let l = digits(rest);
        let Some(after) = rest[l..].strip_prefix(" column ") else {
            break;
        };
        let c = digits(after);
        if l == 0 || c == 0 {
            break;
        }
        let end = i + " at line ".len() + l + " column ".len() + c;
        out.replace_range(i..end, "");
    }
    out
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some(l) = self.line {
            write!(f, ":{l}")?;
            if let Some(c) = self.column {
                write!(f, ":{c}")?;
            }
        }
        write!(f, ": {}", self.message)?;
        if let Some(n) = &self.note {
            write!(f, "\n    note: {n}")?;
        }
        Ok(())
    }
}

/// Every problem found in an experiment.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ConfigError {
    /// The problems, in the order found, without repeats.
    pub problems: Vec<Problem>,
}

impl ConfigError {
    /// An error with one problem.
    pub fn one(p: Problem) -> Self {
        ConfigError { problems: vec![p] }
    }
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, p) in self.problems.iter().enumerate() {
            if i > 0 {
                writeln!(f)?;
            }
            write!(f, "{p}")?;
        }
        if self.problems.len() > 1 {
            write!(f, "\n({} problems)", self.problems.len())?;
        }
        Ok(())
    }
}

impl std::error::Error for ConfigError {}

impl From<Problem> for ConfigError {
    fn from(p: Problem) -> Self {
        ConfigError::one(p)
    }
}

/// Collects problems, dropping exact repeats (the same mistake in every sweep cell).
#[derive(Debug, Default)]
pub struct Problems(Vec<Problem>);

impl Problems {
    /// Adds a problem unless it is already there (ignoring its note).
    pub fn push(&mut self, p: Problem) {
        if !self
            .0
            .iter()
            .any(|q| q.file == p.file && q.line == p.line && q.message == p.message)
        {
            self.0.push(p);
        }
    }
    /// Ok if empty, else the error.
    pub fn finish(self) -> Result<(), ConfigError> {
        if self.0.is_empty() {
            Ok(())
        } else {
            Err(ConfigError { problems: self.0 })
        }
    }
}
