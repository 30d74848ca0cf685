//! Faults the simulated Boe-Bot injects on its side of the link (`--fault`).

use serde::Serialize;

/// A fault the simulated robot injects on its side of the link.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FaultKind {
    /// Flips a byte in lines, both directions, with probability `rate` per line.
    Corrupt,
    /// Loses lines, both directions, with probability `rate` per line.
    Drop,
    /// The radio goes silent after `after` waypoints, for `duration_s` (0 = for good).
    Disconnect,
    /// The robot resets (power glitch) after `after` waypoints: forgets its route and pose.
    Reset,
    /// Bursts of random bytes with probability `rate` per 20 ms tick.
    Garbage,
}

impl FaultKind {
    /// Every fault, in the order menus list them.
    pub const ALL: [FaultKind; 5] =
        [FaultKind::Corrupt, FaultKind::Drop, FaultKind::Disconnect, FaultKind::Reset, FaultKind::Garbage];

    /// The lowercase name used by the CLI and in JSON.
    pub fn name(self) -> &'static str {
        match self {
            FaultKind::Corrupt => "corrupt",
            FaultKind::Drop => "drop",
            FaultKind::Disconnect => "disconnect",
            FaultKind::Reset => "reset",
            FaultKind::Garbage => "garbage",
        }
    }

    /// One line on what the fault does (for `--help`, menus and tool tips).
    pub fn describe(self) -> &'static str {
        match self {
            FaultKind::Corrupt => "flips a byte in lines, both directions, with probability rate per line",
            FaultKind::Drop => "loses lines, both directions, with probability rate per line",
            FaultKind::Disconnect => "the radio goes silent after some waypoints, for a while (0 s = for good)",
            FaultKind::Reset => "the robot resets after some waypoints: forgets its route and pose",
            FaultKind::Garbage => "bursts of random bytes with probability rate per 20 ms tick",
        }
    }
}

impl std::str::FromStr for FaultKind {
    type Err = String;
    /// Parses a [`FaultKind::name`].
    fn from_str(s: &str) -> Result<Self, String> {
        Self::ALL.into_iter().find(|k| k.name() == s).ok_or_else(|| {
            let names: Vec<&str> = Self::ALL.iter().map(|k| k.name()).collect();
            format!("unknown fault '{s}' (expected one of {})", names.join(", "))
        })
    }
}

/// Which fault, how often, when.
#[derive(Clone, Debug, PartialEq)]
pub struct FaultPlan {
    /// The fault, if any.
    pub kind: Option<FaultKind>,
    /// Probability per line (corrupt, drop) or per tick (garbage).
    pub rate: f64,
    /// Waypoints reached before a one-shot fault (disconnect, reset).
    pub after: u16,
    /// How long the radio stays silent (real seconds); 0 = for good (the link is closed).
    pub duration_s: f64,
}

impl Default for FaultPlan {
    fn default() -> Self {
        Self { kind: None, rate: 0.1, after: 2, duration_s: 1.0 }
    }
}
