//! Every error type says its kind where it is defined; the kinds follow the variants, not the text.

use acotc::aco::PlanError;
use acotc::error::{ErrorKind, Kind};
use acotc::map::MapError;
use acotc::robot::events::Outcome;
use acotc::robot::link::LinkError;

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
    assert_eq!(Outcome::NoRoute("walled in".into()).failure_kind(), Some(ErrorKind::NoRoute));
}
