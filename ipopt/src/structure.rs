//! The re-solve rule: when a solve may re-use the previous one's structure
//! (`ReOptimizeTNLP`) and why it may not.
//!
//! Ipopt 3.11 fixes on the first (fresh) solve, and keeps on every
//! re-optimisation: the dimensions and sparsity, which bounds are finite,
//! which variables are fixed and which rows are equalities (`TNLPAdapter::
//! GetSpaces`), the NLP scaling (`OrigIpoptNLP::InitializeStructures`) and
//! every algorithm object the options chose (`AlgorithmBuilder`). A re-solve is
//! therefore only the same problem to Ipopt if all of these match; the
//! [`Structure`] below holds each of them.

use crate::error::EvalError;
use crate::nlp::Nlp;
use crate::options::{self, OptionValue};
use crate::sparsity::Sparsity;
use crate::validate::ProblemData;

/// Why a solve built a fresh structure (`OptimizeTNLP`) instead of
/// re-optimising the previous one.
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum FreshReason {
    /// No previous structure: first solve, or the previous one did not finish
    /// normally (error, panic, invalid option).
    NoPrevious,
    /// [`crate::SolveControl::fresh_structure`].
    Requested,
    Dimensions,
    JacobianPattern,
    HessianPattern,
    /// A variable bound went between finite and infinite, or the variable
    /// became fixed (x_l = x_u) or stopped being fixed.
    VariableBound {
        index: usize,
    },
    /// A row bound went between finite and infinite, or the row went between
    /// equality (g_l = g_u) and inequality.
    ConstraintBound {
        index: usize,
    },
    /// The NLP scaling Ipopt would compute differs (user scaling values, or
    /// gradient-based factors at the start point), or cannot be predicted.
    Scaling,
    /// An option that Ipopt reads only when it builds the structure changed.
    Option {
        name: String,
    },
}

impl std::fmt::Display for FreshReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            FreshReason::NoPrevious => write!(f, "no previous structure"),
            FreshReason::Requested => write!(f, "fresh structure requested"),
            FreshReason::Dimensions => write!(f, "n or m changed"),
            FreshReason::JacobianPattern => write!(f, "Jacobian pattern changed"),
            FreshReason::HessianPattern => write!(f, "Hessian pattern changed"),
            FreshReason::VariableBound { index } => {
                write!(f, "variable {index}: finite bounds or fixing changed")
            }
            FreshReason::ConstraintBound { index } => {
                write!(f, "row {index}: finite bounds or equality changed")
            }
            FreshReason::Scaling => write!(f, "NLP scaling changed"),
            FreshReason::Option { name } => write!(f, "structural option `{name}` changed"),
        }
    }
}

/// How Ipopt classifies one variable or row (`TNLPAdapter::GetSpaces`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum BoundKind {
    /// x_l = x_u (fixed variable, equality row).
    Equal,
    Range {
        lower: bool,
        upper: bool,
    },
}

/// What the NLP scaling depends on; `Unknown` never equals anything.
#[derive(Clone, Debug, PartialEq)]
enum ScalingKey {
    None,
    User(Vec<u64>),
    /// Objective then row gradient maxima, 0 where Ipopt leaves the factor at 1.
    Gradient(Vec<u64>),
    Unknown,
}

/// Everything that must match for a re-optimisation to solve the new problem.
/// The sparsity patterns are compared with the problem's own (`ProblemData`)
/// and copied only when a fresh structure is kept ([`Structure::keep`]): a
/// re-solve, the common case, copies no pattern.
#[derive(Clone, Debug)]
pub(crate) struct Structure {
    n: usize,
    m: usize,
    /// `None` until kept; a structure being checked has no patterns of its own.
    patterns: Option<(Sparsity, Option<Sparsity>)>,
    variables: Vec<BoundKind>,
    rows: Vec<BoundKind>,
    scaling: ScalingKey,
    /// Structural options with their values, sorted by name.
    options: Vec<(String, OptionValue)>,
}

/// The option values the rule needs (user-set or Ipopt's default).
pub(crate) struct Settings<'a> {
    pub options: &'a [(String, OptionValue)],
    /// The Hessian mode the solve will use.
    pub hessian: &'static str,
}

impl Settings<'_> {
    fn num(&self, name: &str, default: f64) -> f64 {
        match self.find(name) {
            Some(OptionValue::Num(x)) => *x,
            Some(OptionValue::Int(i)) => f64::from(*i),
            _ => default,
        }
    }
    fn text(&self, name: &str, default: &'static str) -> String {
        match self.find(name) {
            Some(OptionValue::Str(s)) => s.clone(),
            _ => default.to_owned(),
        }
    }
    fn find(&self, name: &str) -> Option<&OptionValue> {
        self.options.iter().find(|(n, _)| n == name).map(|(_, v)| v)
    }
}

impl Structure {
    /// The structure of `data` solved from `x0` (start or warm-start point).
    pub(crate) fn of<P: Nlp + ?Sized>(
        nlp: &mut P,
        data: &ProblemData,
        x0: &[f64],
        settings: &Settings<'_>,
    ) -> Self {
        let inf = (
            settings.num("nlp_lower_bound_inf", -1e19),
            settings.num("nlp_upper_bound_inf", 1e19),
        );
        let variables = classify(&data.x_l, &data.x_u, inf);
        let rows = classify(&data.g_l, &data.g_u, inf);
        let scaling = scaling_key(nlp, data, x0, &variables, settings);
        let mut options: Vec<(String, OptionValue)> = settings
            .options
            .iter()
            .filter(|(name, _)| !options::safe_to_change(name))
            .cloned()
            .collect();
        options.push(("hessian_approximation".into(), settings.hessian.into()));
        options.sort_by(|a, b| a.0.cmp(&b.0));
        options.dedup_by(|a, b| a.0 == b.0);
        Self {
            n: data.n,
            m: data.m,
            patterns: None,
            variables,
            rows,
            scaling,
            options,
        }
    }

    /// This structure with `data`'s patterns, to compare later solves with.
    pub(crate) fn keep(mut self, data: ProblemData) -> Self {
        self.patterns = Some((data.jac, data.hess));
        self
    }

    /// False when Ipopt solved it without building an algorithm (every
    /// variable fixed and removed): there is nothing to re-optimise then.
    pub(crate) fn reusable(&self) -> bool {
        let removed = self.option_text("fixed_variable_treatment") != Some("make_constraint");
        !(removed && self.variables.iter().all(|v| *v == BoundKind::Equal))
    }

    fn option_text(&self, name: &str) -> Option<&str> {
        self.options.iter().find_map(|(n, v)| match v {
            OptionValue::Str(s) if n == name => Some(s.as_str()),
            _ => None,
        })
    }

    /// `None` if a re-optimisation of `previous` (a kept structure) solves
    /// `self`, the structure of `data`, otherwise the first difference found.
    pub(crate) fn differs_from(
        &self,
        data: &ProblemData,
        previous: &Structure,
    ) -> Option<FreshReason> {
        if (self.n, self.m) != (previous.n, previous.m) {
            return Some(FreshReason::Dimensions);
        }
        let Some((jac, hess)) = &previous.patterns else {
            return Some(FreshReason::NoPrevious);
        };
        if data.jac != *jac {
            return Some(FreshReason::JacobianPattern);
        }
        if data.hess != *hess {
            return Some(FreshReason::HessianPattern);
        }
        if let Some(name) = first_option_change(&self.options, &previous.options) {
            return Some(FreshReason::Option { name });
        }
        if let Some(index) = first_difference(&self.variables, &previous.variables) {
            return Some(FreshReason::VariableBound { index });
        }
        if let Some(index) = first_difference(&self.rows, &previous.rows) {
            return Some(FreshReason::ConstraintBound { index });
        }
        if self.scaling == ScalingKey::Unknown || self.scaling != previous.scaling {
            return Some(FreshReason::Scaling);
        }
        None
    }
}

fn classify(lower: &[f64], upper: &[f64], (lower_inf, upper_inf): (f64, f64)) -> Vec<BoundKind> {
    lower
        .iter()
        .zip(upper)
        .map(|(&l, &u)| {
            if l == u {
                BoundKind::Equal
            } else {
                BoundKind::Range {
                    lower: l > lower_inf,
                    upper: u < upper_inf,
                }
            }
        })
        .collect()
}

fn first_difference(a: &[BoundKind], b: &[BoundKind]) -> Option<usize> {
    a.iter().zip(b).position(|(x, y)| x != y)
}

fn first_option_change(
    now: &[(String, OptionValue)],
    before: &[(String, OptionValue)],
) -> Option<String> {
    let value = |list: &[(String, OptionValue)], name: &str| {
        list.iter().find(|(n, _)| n == name).map(|(_, v)| v.clone())
    };
    now.iter()
        .chain(before)
        .map(|(name, _)| name)
        .find(|name| value(now, name) != value(before, name))
        .cloned()
}

fn bits(values: &[f64]) -> Vec<u64> {
    values.iter().map(|v| v.to_bits()).collect()
}

fn scaling_key<P: Nlp + ?Sized>(
    nlp: &mut P,
    data: &ProblemData,
    x0: &[f64],
    variables: &[BoundKind],
    settings: &Settings<'_>,
) -> ScalingKey {
    match settings
        .text("nlp_scaling_method", "gradient-based")
        .as_str()
    {
        "none" => ScalingKey::None,
        "user-scaling" => match &data.scaling {
            None => ScalingKey::None,
            Some(s) => {
                let mut key = vec![s.objective.to_bits()];
                key.extend(s.variables.as_deref().map(bits).unwrap_or_default());
                key.push(u64::MAX); // separates the two optional vectors
                key.extend(s.constraints.as_deref().map(bits).unwrap_or_default());
                ScalingKey::User(key)
            }
        },
        "gradient-based" => {
            gradient_key(nlp, data, x0, variables, settings).unwrap_or(ScalingKey::Unknown)
        }
        _ => ScalingKey::Unknown,
    }
}

/// Ipopt's gradient-based scaling (`GradientScaling`) is a function of the
/// largest |∂f/∂x_j| and of each row's largest |∂g_i/∂x_j| over the free
/// variables at the start point (fixed ones at their value), and leaves the
/// factor at 1 up to `nlp_scaling_max_gradient`. Equal keys, equal scaling.
fn gradient_key<P: Nlp + ?Sized>(
    nlp: &mut P,
    data: &ProblemData,
    x0: &[f64],
    variables: &[BoundKind],
    settings: &Settings<'_>,
) -> Option<ScalingKey> {
    let targets = [
        "nlp_scaling_obj_target_gradient",
        "nlp_scaling_constr_target_gradient",
    ];
    let threshold = if targets.iter().any(|t| settings.num(t, 0.0) != 0.0) {
        0.0 // every factor depends on the exact maximum
    } else {
        settings.num("nlp_scaling_max_gradient", 100.0)
    };
    let parameter = settings.text("fixed_variable_treatment", "make_parameter") == "make_parameter";
    let counts = |j: usize| !(parameter && variables[j] == BoundKind::Equal);
    let mut x = x0.to_vec();
    if parameter {
        for (j, kind) in variables.iter().enumerate() {
            if *kind == BoundKind::Equal {
                x[j] = data.x_l[j];
            }
        }
    }
    let (grad, jac) = evaluate_first_derivatives(nlp, data, &x).ok()?;
    let clamp = |v: f64| if v > threshold { v } else { 0.0 };
    let grad_max = (0..data.n)
        .filter(|&j| counts(j))
        .map(|j| grad[j].abs())
        .fold(0.0, f64::max);
    let mut row_max = vec![0.0f64; data.m];
    for (k, value) in jac.iter().enumerate() {
        let (row, col) = data.jac.entry(k);
        if counts(col) {
            row_max[row] = row_max[row].max(value.abs());
        }
    }
    let mut key = vec![clamp(grad_max).to_bits()];
    key.extend(row_max.into_iter().map(|v| clamp(v).to_bits()));
    Some(ScalingKey::Gradient(key))
}

fn evaluate_first_derivatives<P: Nlp + ?Sized>(
    nlp: &mut P,
    data: &ProblemData,
    x: &[f64],
) -> Result<(Vec<f64>, Vec<f64>), EvalError> {
    let mut grad = vec![0.0; data.n];
    nlp.gradient(x, true, &mut grad)?;
    let mut jac = vec![0.0; data.jac.nnz()];
    if data.m > 0 {
        nlp.jacobian_values(x, false, &mut jac)?;
    }
    if grad.iter().chain(&jac).all(|v| v.is_finite()) {
        Ok((grad, jac))
    } else {
        Err(EvalError("non-finite derivative at the start point".into()))
    }
}
