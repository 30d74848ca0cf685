//! What kind of failure an error is: the one classification every front end maps to its own
//! signal (the CLI to an exit code, the window to a colour), so nobody searches error text.
//!
//! This module sits below every layer that produces errors: each error type says its kind where
//! it is defined ([`Kind`] for `MapError` in `map`, `PlanError` in `aco`, `LinkError` and
//! `NavError` in `robot`).

/// The kind of a failure.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ErrorKind {
    /// The input is wrong: a file, an option, a value out of its range. Fix the input.
    BadInput,
    /// The input is fine, but no route exists (or is left) for this robot.
    NoRoute,
    /// The robot link failed: cannot open it, or it broke and did not come back.
    LinkFailure,
    /// The user cancelled.
    Cancelled,
}

impl ErrorKind {
    /// A few words for messages ("bad input", "no route", …).
    pub fn describe(self) -> &'static str {
        match self {
            ErrorKind::BadInput => "bad input",
            ErrorKind::NoRoute => "no route",
            ErrorKind::LinkFailure => "link failure",
            ErrorKind::Cancelled => "cancelled",
        }
    }
}

impl std::fmt::Display for ErrorKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.describe())
    }
}

/// An error that knows its [`ErrorKind`].
pub trait Kind {
    /// The kind of this error.
    fn kind(&self) -> ErrorKind;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kinds_have_their_words() {
        assert_eq!(ErrorKind::BadInput.to_string(), "bad input");
        assert_eq!(ErrorKind::NoRoute.describe(), "no route");
        assert_eq!(ErrorKind::LinkFailure.describe(), "link failure");
        assert_eq!(ErrorKind::Cancelled.describe(), "cancelled");
    }
}
