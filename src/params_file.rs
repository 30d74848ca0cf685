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
        why: ParamsTextError,
    },
}

/// What is wrong with a parameter file's text ([`ParamsFile::parse`], [`parse_params`]); each
/// names the field, or the line and column of a JSON syntax error.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ParamsTextError {
    /// Not JSON at all.
    #[error("not JSON: {0}")]
    NotJson(String),
    /// A field (or the whole text, `field` empty) is not the JSON type it must be.
    #[error("{}", if field.is_empty() { format!("expected {expected}") } else { format!("field `{field}` is {found}, expected {expected}") })]
    WrongType {
        /// The field's path (`params`, `version` …); empty for the top level.
        field: String,
        /// What it holds.
        found: String,
        /// What it must hold.
        expected: String,
    },
    /// A field this format does not have.
    #[error("unknown field `{field}` (known: {})", known.join(", "))]
    UnknownField {
        /// The field's path.
        field: String,
        /// The fields that are allowed there.
        known: Vec<String>,
    },
    /// A required field is missing.
    #[error("missing field `{field}`{}", hint.as_ref().map_or(String::new(), |h| format!(" ({h})")))]
    MissingField {
        /// The field's path.
        field: String,
        /// What it should hold, when that helps.
        hint: Option<String>,
    },
    /// A version this build does not read.
    #[error("field `version` is {found}; this acotc reads version {reads}")]
    Version {
        /// The file's version.
        found: u64,
        /// The version this build reads.
        reads: u32,
    },
    /// A field's value is rejected (wrong type inside, out of range, inconsistent).
    #[error("field `{field}`: {why}")]
    BadValue {
        /// The field's path (`params.ants`, `params`, `provenance`).
        field: String,
        /// Why.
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
    /// [`ParamsTextError`], naming the field (or the line and column of a JSON syntax error).
    pub fn parse(text: &str) -> Result<Self, ParamsTextError> {
        use ParamsTextError as E;
        let v: Value = serde_json::from_str(text).map_err(|e| E::NotJson(e.to_string()))?;
        let Value::Object(top) = v else {
            return Err(E::WrongType { field: String::new(), found: v.to_string(), expected: "a JSON object".into() });
        };
        const TOP: [&str; 4] = ["format", "version", "params", "provenance"];
        if let Some(k) = top.keys().find(|k| !TOP.contains(&k.as_str())) {
            return Err(E::UnknownField { field: k.clone(), known: TOP.map(String::from).to_vec() });
        }
        let wrong = |field: &str, found: &Value, expected: String| E::WrongType {
            field: field.into(),
            found: found.to_string(),
            expected,
        };
        match top.get("format") {
            Some(Value::String(f)) if f == FORMAT => {}
            Some(f) => return Err(wrong("format", f, format!("\"{FORMAT}\""))),
            None => return Err(E::MissingField { field: "format".into(), hint: Some(format!("\"{FORMAT}\"")) }),
        }
        let version = match top.get("version") {
            Some(n @ Value::Number(num)) => num.as_u64().ok_or_else(|| wrong("version", n, VERSION.to_string()))?,
            Some(other) => return Err(wrong("version", other, VERSION.to_string())),
            None => return Err(E::MissingField { field: "version".into(), hint: None }),
        };
        if version != u64::from(VERSION) {
            return Err(E::Version { found: version, reads: VERSION });
        }
        let params = parse_params(top.get("params").ok_or(E::MissingField { field: "params".into(), hint: None })?)?;
        let provenance = match top.get("provenance") {
            None | Some(Value::Null) => None,
            Some(p) => Some(
                Provenance::deserialize(p)
                    .map_err(|e| E::BadValue { field: "provenance".into(), why: e.to_string() })?,
            ),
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
/// [`ParamsTextError`] naming `params.FIELD`.
pub fn parse_params(v: &Value) -> Result<Params, ParamsTextError> {
    use ParamsTextError as E;
    let Value::Object(m) = v else {
        return Err(E::WrongType { field: "params".into(), found: v.to_string(), expected: "an object".into() });
    };
    let known = param_names();
    if let Some(k) = m.keys().find(|k| !known.contains(k)) {
        return Err(E::UnknownField { field: format!("params.{k}"), known });
    }
    let bad = |field: String, why: String| E::BadValue { field, why };
    // Each field alone first, so a wrong type names its field.
    for (k, x) in m {
        let one = serde_json::json!({ k.clone(): x.clone() });
        Params::deserialize(&one).map_err(|e| bad(format!("params.{k}"), e.to_string()))?;
    }
    let p = Params::deserialize(v).map_err(|e| bad("params".into(), e.to_string()))?;
    p.validate().map_err(|e| bad("params".into(), e.to_string()))?;
    Ok(p)
}
