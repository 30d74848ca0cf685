//! What kind of failure an error is: the one classification every front end maps to its own
//! signal (the CLI to an exit code, the window to a colour), so nobody searches error text.

use crate::aco::PlanError;
use crate::map::MapError;
use crate::robot::link::LinkError;
use crate::robot::navigator::{NavError, Outcome};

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

impl Kind for MapError {
    /// Every map error is bad input: a file, a size, a value.
    fn kind(&self) -> ErrorKind {
        ErrorKind::BadInput
    }
}

impl Kind for PlanError {
    /// Bad parameters are bad input; a blocked end, an unreachable target or an exhausted step
    /// budget mean no route; a cancel is a cancel. A start or target off the map is bad input, but
    /// front ends check that before planning ([`crate::map::GridMap::check_on_map`]), so a blocked
    /// end here is one the robot cannot stand on.
    fn kind(&self) -> ErrorKind {
        match self {
            PlanError::BadParams(_) => ErrorKind::BadInput,
            PlanError::StartBlocked { .. }
            | PlanError::TargetBlocked { .. }
            | PlanError::Unreachable { .. }
            | PlanError::BudgetExhausted { .. } => ErrorKind::NoRoute,
            PlanError::Cancelled => ErrorKind::Cancelled,
        }
    }
}

impl Kind for NavError {
    fn kind(&self) -> ErrorKind {
        match self {
            NavError::Plan(e) => e.kind(),
        }
    }
}

impl Kind for LinkError {
    /// Every link error is a link failure (bad link *specs* are caught before a link opens).
    fn kind(&self) -> ErrorKind {
        ErrorKind::LinkFailure
    }
}

impl Outcome {
    /// The kind of failure this outcome is, or `None` when the robot arrived.
    pub fn failure_kind(&self) -> Option<ErrorKind> {
        match self {
            Outcome::Reached => None,
            Outcome::NoRoute(_) => Some(ErrorKind::NoRoute),
            Outcome::LinkFailure(_) => Some(ErrorKind::LinkFailure),
            Outcome::Cancelled => Some(ErrorKind::Cancelled),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kinds_follow_the_variants_not_the_text() {
        let blocked = PlanError::StartBlocked { cell: (0, 0), why: "it is off the map".into() };
        assert_eq!(blocked.kind(), ErrorKind::NoRoute);
        assert_eq!(PlanError::BadParams("ants = 0".into()).kind(), ErrorKind::BadInput);
        assert_eq!(PlanError::Cancelled.kind(), ErrorKind::Cancelled);
        assert_eq!(LinkError::Closed("x".into()).kind(), ErrorKind::LinkFailure);
        assert_eq!(MapError::Invalid("x".into()).kind(), ErrorKind::BadInput);
        assert_eq!(Outcome::Reached.failure_kind(), None);
        assert_eq!(Outcome::Cancelled.failure_kind(), Some(ErrorKind::Cancelled));
    }
}
