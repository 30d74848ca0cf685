//! The parameter file: a colony's [`Params`] as JSON, with a format version and where
//! the values came from. `acotc tune --out FILE` writes one; `run`, `experiment`, `scen`,
//! `compare`, `navigate` (`--params FILE`) and the window (File → Load parameters) read it.
//!
//! ```json
//! {
//!   "format": "acotc-params",
//!   "version": 1,
//!   "params": { "algorithm": "acs", "ants": 6, "epochs": 20, "beta": 0.4, "...": "..." },
//!   "provenance": { "tool": "acotc tune", "seed": 1, "trials": 40, "budget_ms": 5.0, "...": "..." }
//! }
//! ```
//!
//! - `params`: any subset of the fields of [`Params`] (JSON names as in `acotc run --json`);
//!   a field left out takes its value from `Params::default()` (the recommended MMAS settings).
//! - `provenance`: optional; what tuned the values (see [`Provenance`]).
//!
//! Reading is strict: an unknown field anywhere, a value of the wrong type or out of its range is
//! an error that names the file and the field (`params.beta`), never a silent default.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::aco::Params;

/// The value of the `format` field.
pub const FORMAT: &str = "acotc-params";
/// The format version this build writes and reads.
pub const VERSION: u32 = 1;

/// Figures of one set of queries (the training or the held-out split).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SplitFigures {
    /// Queries in the split.
    pub queries: usize,
    /// Queries a route was found for.
    pub answered: usize,
    /// Mean of length / optimal over the answered queries (what `acotc scen` prints).
    pub mean_ratio: Option<f64>,
    /// Mean planning time per query in ms (measured, so it varies with the machine's load).
    pub mean_ms: f64,
}

/// Where a parameter file's values came from.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Provenance {
    /// What wrote the file (`acotc tune`, `acotc window`).
    pub tool: String,
    /// The acotc version that wrote it.
    pub acotc_version: String,
    /// Seconds since 1970-01-01 UTC when it was written.
    pub created_unix: u64,
    /// The scenario files tuned on.
    pub scenarios: Vec<String>,
    /// Their maps.
    pub maps: Vec<String>,
    /// The seed of the search and of the colonies (query `i` runs with seed + i).
    pub seed: u64,
    /// Trials run.
    pub trials: usize,
    /// The budget: mean planning time per query in ms.
    pub budget_ms: Option<f64>,
    /// The chosen parameters on the training split.
    pub training: Option<SplitFigures>,
    /// The chosen parameters on the held-out split.
    pub held_out: Option<SplitFigures>,
    /// The defaults on the training split.
    pub defaults_training: Option<SplitFigures>,
    /// The defaults on the held-out split.
    pub defaults_held_out: Option<SplitFigures>,
    /// How to reproduce the held-out figures with `acotc scen`.
    pub reproduce: Vec<String>,
}

/// A parameter file's contents.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ParamsFile {
    /// Always [`FORMAT`].
    pub format: String,
    /// Always [`VERSION`] when written by this build.
    pub version: u32,
    /// The colony's parameters.
    pub params: Params,
    /// Where they came from.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub provenance: Option<Provenance>,
}

/// What went wrong reading or writing a parameter file; the message names the file.
#[derive(Debug, thiserror::Error)]
pub enum ParamsFileError {
    /// The file cannot be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The file is not valid or not a parameter file.
    #[error("{}: {why}", path.display())]
    Invalid {
        /// The file.
        path: PathBuf,
        /// What is wrong, naming the field.
        why: String,
    },
}

impl ParamsFile {
    /// A file holding `params`, with `provenance`.
    pub fn new(params: Params, provenance: Option<Provenance>) -> Self {
        Self { format: FORMAT.to_string(), version: VERSION, params, provenance }
    }

    /// The file as pretty JSON text.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_else(|_| "{}".to_string()) + "\n"
    }

    /// Writes the file.
    ///
    /// # Errors
    /// [`ParamsFileError::Io`] naming the file.
    pub fn save(&self, path: &Path) -> Result<(), ParamsFileError> {
        std::fs::write(path, self.to_json()).map_err(|source| ParamsFileError::Io { path: path.into(), source })
    }

    /// Reads and checks a file.
    ///
    /// # Errors
    /// [`ParamsFileError`] naming the file and the field.
    pub fn load(path: &Path) -> Result<Self, ParamsFileError> {
        let text = std::fs::read_to_string(path).map_err(|source| ParamsFileError::Io { path: path.into(), source })?;
        Self::parse(&text).map_err(|why| ParamsFileError::Invalid { path: path.into(), why })
    }

    /// Parses and checks file text.
    ///
    /// # Errors
    /// A message naming the field (or the line and column of a JSON syntax error).
    pub fn parse(text: &str) -> Result<Self, String> {
        let v: Value = serde_json::from_str(text).map_err(|e| format!("not JSON: {e}"))?;
        let Value::Object(top) = v else { return Err("expected a JSON object".into()) };
        const TOP: [&str; 4] = ["format", "version", "params", "provenance"];
        if let Some(k) = top.keys().find(|k| !TOP.contains(&k.as_str())) {
            return Err(format!("unknown field `{k}` (known: {})", TOP.join(", ")));
        }
        match top.get("format") {
            Some(Value::String(f)) if f == FORMAT => {}
            Some(f) => return Err(format!("field `format` is {f}, expected \"{FORMAT}\"")),
            None => return Err(format!("missing field `format` (\"{FORMAT}\")")),
        }
        let version = match top.get("version") {
            Some(Value::Number(n)) => {
                n.as_u64().ok_or_else(|| format!("field `version` is {n}, expected {VERSION}"))?
            }
            Some(other) => return Err(format!("field `version` is {other}, expected {VERSION}")),
            None => return Err("missing field `version`".into()),
        };
        if version != u64::from(VERSION) {
            return Err(format!("field `version` is {version}; this acotc reads version {VERSION}"));
        }
        let params = parse_params(top.get("params").ok_or("missing field `params`")?)?;
        let provenance = match top.get("provenance") {
            None | Some(Value::Null) => None,
            Some(p) => Some(Provenance::deserialize(p).map_err(|e| format!("field `provenance`: {e}"))?),
        };
        Ok(Self { format: FORMAT.to_string(), version: VERSION, params, provenance })
    }
}

/// The names of every field of [`Params`], as JSON writes them.
pub fn param_names() -> Vec<String> {
    match serde_json::to_value(Params::default()) {
        Ok(Value::Object(m)) => m.keys().cloned().collect(),
        _ => Vec::new(),
    }
}

/// Parses the `params` object strictly: unknown fields and bad values name the field.
///
/// # Errors
/// A message naming `params.FIELD`.
pub fn parse_params(v: &Value) -> Result<Params, String> {
    let Value::Object(m) = v else { return Err(format!("field `params` is {v}, expected an object")) };
    let known = param_names();
    if let Some(k) = m.keys().find(|k| !known.contains(k)) {
        return Err(format!("unknown field `params.{k}` (known: {})", known.join(", ")));
    }
    // Each field alone first, so a wrong type names its field.
    for (k, x) in m {
        let one = serde_json::json!({ k.clone(): x.clone() });
        Params::deserialize(&one).map_err(|e| format!("field `params.{k}`: {e}"))?;
    }
    let p = Params::deserialize(v).map_err(|e| format!("field `params`: {e}"))?;
    p.validate().map_err(|e| format!("field `params`: {e}"))?;
    Ok(p)
}
