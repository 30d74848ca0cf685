//! The paper's experiments timed against the optimal planner on the shipped maps.
