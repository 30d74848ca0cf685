//! The error type of the fuzzy module.

use thiserror::Error;

/// Everything that can go wrong when building, tuning or evaluating a fuzzy system.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FuzzyError {
    /// A membership function has a non-finite or out-of-order parameter.
    #[error("invalid membership function {mf}: {reason}")]
    InvalidMf {
        /// The offending membership function, printed with `Debug`.
        mf: String,
        /// What is wrong with it.
        reason: &'static str,
    },
    /// `Mf::with_points` was given the wrong number of points.
    #[error("membership function needs {expected} points, got {found}")]
    PointCount {
        /// Points the membership function has.
        expected: usize,
        /// Points that were given.
        found: usize,
    },
    /// A membership function of a variable is invalid.
    #[error("term '{term}' of variable '{variable}': {source}")]
    InvalidTerm {
        /// Name of the variable.
        variable: String,
        /// Name of the term.
        term: String,
        /// The membership-function error.
        #[source]
        source: Box<FuzzyError>,
    },
    /// A variable's universe is empty, reversed or not finite.
    #[error("variable '{variable}' has an empty or non-finite range [{lo}, {hi}]")]
    EmptyRange {
        /// Name of the variable.
        variable: String,
        /// Lower end of the range.
        lo: f64,
        /// Upper end of the range.
        hi: f64,
    },
    /// A variable has no terms.
    #[error("variable '{variable}' has no terms")]
    NoTerms {
        /// Name of the variable.
        variable: String,
    },
    /// A variable has more terms than the inference engine supports.
    #[error("variable '{variable}' has {count} terms, at most {max} are supported")]
    TooManyTerms {
        /// Name of the variable.
        variable: String,
        /// Number of terms it has.
        count: usize,
        /// Supported maximum.
        max: usize,
    },
    /// The system has no input variables.
    #[error("a fuzzy system needs at least one input variable")]
    NoInputs,
    /// The system has more inputs than the inference engine supports.
    #[error("{count} input variables, at most {max} are supported")]
    TooManyInputs {
        /// Number of inputs given.
        count: usize,
        /// Supported maximum.
        max: usize,
    },
    /// The system has no rules.
    #[error("a fuzzy system needs at least one rule")]
    NoRules,
    /// A rule has the wrong number of antecedents.
    #[error("rule {rule} has {found} antecedents, the system has {expected} inputs")]
    AntecedentCount {
        /// Index of the rule.
        rule: usize,
        /// Number of inputs of the system.
        expected: usize,
        /// Number of antecedents of the rule.
        found: usize,
    },
    /// A rule antecedent refers to a term the input variable does not have.
    #[error("rule {rule} uses term {term} of input '{variable}', which has only {count} terms")]
    UnknownTerm {
        /// Index of the rule.
        rule: usize,
        /// Name of the input variable.
        variable: String,
        /// The term index used.
        term: usize,
        /// Number of terms of the variable.
        count: usize,
    },
    /// A rule consequent refers to a term the output variable does not have.
    #[error("rule {rule} concludes term {term} of output '{variable}', which has only {count} terms")]
    UnknownConsequent {
        /// Index of the rule.
        rule: usize,
        /// Name of the output variable.
        variable: String,
        /// The term index used.
        term: usize,
        /// Number of terms of the output.
        count: usize,
    },
    /// The defuzzification resolution is out of the supported range.
    #[error("defuzzification resolution {resolution} is outside [{min}, {max}]")]
    BadResolution {
        /// The resolution asked for.
        resolution: usize,
        /// Smallest supported resolution.
        min: usize,
        /// Largest supported resolution.
        max: usize,
    },
    /// `Fis::try_evaluate` was given the wrong number of inputs.
    #[error("the system has {expected} inputs, got {found} values")]
    InputCount {
        /// Number of inputs of the system.
        expected: usize,
        /// Number of values given.
        found: usize,
    },
    /// A path-cost system must have exactly two inputs (effort, distance).
    #[error("a path-cost system needs exactly 2 inputs (effort, distance), this one has {found}")]
    NotPathCost {
        /// Number of inputs of the system given.
        found: usize,
    },
}
