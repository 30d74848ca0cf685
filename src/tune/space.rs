//! The search space of `acotc tune`: the algorithm and its parameters, each a dimension with a
//! range inside the CLI's accepted limits (`src/cli/limits.rs`), and a TPE sampler per dimension
//! (the `tpe` crate: Tree-structured Parzen Estimator, Bergstra et al. 2011).

use rand::Rng;

use crate::aco::{Algorithm, Params};

/// One dimension of the search.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dim {
    /// Which algorithm (categorical over the allowed ones).
    Algorithm,
    /// Ants per epoch.
    Ants,
    /// Maximum epochs.
    Epochs,
    /// Pheromone gain α.
    Alpha,
    /// Distance influence β.
    Beta,
    /// β decay per epoch.
    BetaDecay,
    /// Evaporation ρ.
    Rho,
    /// Memory γ.
    Gamma,
    /// Corridor local search radius.
    LocalSearch,
    /// Escape scale.
    EscapeScale,
    /// ACS greedy probability q0.
    Q0,
    /// ACS local evaporation ξ.
    LocalRho,
    /// MMAS p_best.
    PBest,
}

/// How a dimension's values are read.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Kind {
    /// A real number in `[lo, hi]`.
    Real,
    /// A whole number in `[lo, hi]`.
    Int,
    /// One of the allowed algorithms (index).
    Choice,
}

impl Dim {
    /// Every dimension.
    pub const ALL: [Dim; 13] = [
        Dim::Algorithm,
        Dim::Ants,
        Dim::Epochs,
        Dim::Alpha,
        Dim::Beta,
        Dim::BetaDecay,
        Dim::Rho,
        Dim::Gamma,
        Dim::LocalSearch,
        Dim::EscapeScale,
        Dim::Q0,
        Dim::LocalRho,
        Dim::PBest,
    ];

    /// The field of [`Params`] it sets.
    pub fn name(self) -> &'static str {
        match self {
            Dim::Algorithm => "algorithm",
            Dim::Ants => "ants",
            Dim::Epochs => "epochs",
            Dim::Alpha => "alpha",
            Dim::Beta => "beta",
            Dim::BetaDecay => "beta_decay",
            Dim::Rho => "rho",
            Dim::Gamma => "gamma",
            Dim::LocalSearch => "local_search",
            Dim::EscapeScale => "escape_scale",
            Dim::Q0 => "q0",
            Dim::LocalRho => "local_rho",
            Dim::PBest => "p_best",
        }
    }

    /// Its kind and range `[lo, hi]` (for [`Kind::Choice`], filled in by the space).
    pub fn range(self) -> (Kind, f64, f64) {
        match self {
            Dim::Algorithm => (Kind::Choice, 0.0, 0.0),
            Dim::Ants => (Kind::Int, 1.0, 16.0),
            Dim::Epochs => (Kind::Int, 2.0, 60.0),
            Dim::Alpha => (Kind::Real, 0.0, 4.0),
            Dim::Beta => (Kind::Real, 0.0, 2.0),
            Dim::BetaDecay => (Kind::Real, 0.0, 0.5),
            Dim::Rho => (Kind::Real, 0.02, 0.8),
            Dim::Gamma => (Kind::Int, 0.0, 16.0),
            Dim::LocalSearch => (Kind::Int, 0.0, 8.0),
            Dim::EscapeScale => (Kind::Int, 1.0, 40.0),
            Dim::Q0 => (Kind::Real, 0.0, 0.98),
            Dim::LocalRho => (Kind::Real, 0.0, 0.5),
            Dim::PBest => (Kind::Real, 0.005, 0.5),
        }
    }

    /// Whether the dimension matters for `algo` (q0 and ξ only for ACS, p_best only for MMAS,
    /// β, its decay and γ not for SACO).
    pub fn used_by(self, algo: Algorithm) -> bool {
        match self {
            Dim::Q0 | Dim::LocalRho => algo == Algorithm::Acs,
            Dim::PBest => algo == Algorithm::Mmas,
            Dim::Beta | Dim::BetaDecay | Dim::Gamma => algo != Algorithm::Saco,
            _ => true,
        }
    }
}

/// A point of the space: one value per [`Dim::ALL`] (NaN where the algorithm does not use it).
pub type Point = [f64; 13];

/// The space to search: which algorithms, and the TPE sampler of each dimension.
pub struct Space {
    algorithms: Vec<Algorithm>,
    samplers: Vec<tpe::TpeOptimizer>,
    pure: bool,
}

impl std::fmt::Debug for Space {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Space").field("algorithms", &self.algorithms).field("pure", &self.pure).finish_non_exhaustive()
    }
}

impl Space {
    /// A space over `algorithms` (all four when empty).
    pub fn new(algorithms: &[Algorithm]) -> Space {
        let algorithms = if algorithms.is_empty() { Algorithm::ALL.to_vec() } else { algorithms.to_vec() };
        let samplers = Dim::ALL
            .iter()
            .map(|&d| {
                let (kind, lo, hi) = d.range();
                let (estimator, range) = match kind {
                    Kind::Choice => (tpe::histogram_estimator(), tpe::categorical_range(algorithms.len())),
                    Kind::Int => (tpe::parzen_estimator(), tpe::range(lo, hi + 1.0)),
                    Kind::Real => (tpe::parzen_estimator(), tpe::range(lo, hi)),
                };
                let range = range.unwrap_or_else(|_| unreachable!("the ranges above are valid"));
                tpe::TpeOptimizerBuilder::new()
                    .gamma(0.25)
                    .build(estimator, range)
                    .unwrap_or_else(|_| unreachable!("gamma 0.25 and 24 candidates are valid"))
            })
            .collect();
        Space { algorithms, samplers, pure: false }
    }

    /// A space of pure colonies over `algorithms`: each point is the algorithm's
    /// [`Params::pure`] settings with the dimensions applied, and the corridor search (a helper)
    /// is not a dimension, so every candidate runs the ants alone.
    pub fn pure(algorithms: &[Algorithm]) -> Space {
        Space { pure: true, ..Space::new(algorithms) }
    }

    /// Whether `d` is searched for `algo` here ([`Dim::used_by`], and no helper in a pure space).
    fn searched(&self, d: Dim, algo: Algorithm) -> bool {
        d.used_by(algo) && !(self.pure && d == Dim::LocalSearch)
    }

    /// The algorithms searched.
    pub fn algorithms(&self) -> &[Algorithm] {
        &self.algorithms
    }

    /// The next point to try (TPE on what was told so far; the prior when nothing was).
    pub fn ask<R: Rng + ?Sized>(&mut self, rng: &mut R) -> Point {
        let mut p = [f64::NAN; 13];
        for (i, s) in self.samplers.iter_mut().enumerate() {
            let v = match s.ask(rng) {
                Ok(v) => v,
                Err(e) => match e {},
            };
            let (kind, lo, hi) = Dim::ALL[i].range();
            p[i] = match kind {
                Kind::Choice => v.floor().clamp(0.0, (self.algorithms.len() - 1) as f64),
                Kind::Int => v.floor().clamp(lo, hi),
                Kind::Real => v.clamp(lo, hi),
            };
        }
        let algo = self.algorithm_of(&p);
        for (i, &d) in Dim::ALL.iter().enumerate() {
            if !self.searched(d, algo) {
                p[i] = f64::NAN;
            }
        }
        p
    }

    /// Tells the samplers that `point` scored `value` (lower is better).
    pub fn tell(&mut self, point: &Point, value: f64) {
        for (s, &x) in self.samplers.iter_mut().zip(point) {
            // A value outside the range (the defaults may lie outside) is told as unused.
            if s.tell(x, value).is_err() {
                let _ = s.tell(f64::NAN, value);
            }
        }
    }

    fn algorithm_of(&self, p: &Point) -> Algorithm {
        let i = if p[0].is_finite() { p[0] as usize } else { 0 };
        self.algorithms[i.min(self.algorithms.len() - 1)]
    }

    /// The parameters of `point`: the algorithm's recommended settings (its pure ones in a
    /// [`Space::pure`]), then every dimension.
    pub fn params(&self, p: &Point) -> Params {
        let algo = self.algorithm_of(p);
        let mut q = if self.pure { Params::pure(algo) } else { Params::recommended(algo) };
        let int = |x: f64| x.max(0.0) as usize;
        for (i, d) in Dim::ALL.iter().enumerate() {
            let x = p[i];
            if !x.is_finite() || !self.searched(*d, algo) {
                continue;
            }
            match d {
                Dim::Algorithm => {}
                Dim::Ants => q.ants = int(x).max(1),
                Dim::Epochs => q.epochs = int(x).max(1),
                Dim::Alpha => q.alpha = x,
                Dim::Beta => q.beta = x,
                Dim::BetaDecay => q.beta_decay = x,
                Dim::Rho => q.rho = x,
                Dim::Gamma => q.gamma = int(x),
                Dim::LocalSearch => q.local_search = int(x),
                Dim::EscapeScale => q.escape_scale = int(x).max(1),
                Dim::Q0 => q.q0 = x,
                Dim::LocalRho => q.local_rho = x,
                Dim::PBest => q.p_best = x,
            }
        }
        q
    }

    /// The point of `params` (its algorithm must be one searched; else the first is told).
    pub fn point(&self, q: &Params) -> Point {
        let algo = self.algorithms.iter().position(|&a| a == q.algorithm).unwrap_or(0);
        let mut p = [f64::NAN; 13];
        for (i, d) in Dim::ALL.iter().enumerate() {
            if !self.searched(*d, q.algorithm) {
                continue;
            }
            p[i] = match d {
                Dim::Algorithm => algo as f64,
                Dim::Ants => q.ants as f64,
                Dim::Epochs => q.epochs as f64,
                Dim::Alpha => q.alpha,
                Dim::Beta => q.beta,
                Dim::BetaDecay => q.beta_decay,
                Dim::Rho => q.rho,
                Dim::Gamma => q.gamma as f64,
                Dim::LocalSearch => q.local_search as f64,
                Dim::EscapeScale => q.escape_scale as f64,
                Dim::Q0 => q.q0,
                Dim::LocalRho => q.local_rho,
                Dim::PBest => q.p_best,
            };
        }
        p
    }
}
