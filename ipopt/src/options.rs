//! Typed Ipopt option values and the errors for rejected ones.

use std::fmt;

/// Value of one Ipopt option; the variant decides which setter is called, so
/// a wrong type is rejected by Ipopt instead of silently converted.
#[derive(Clone, Debug, PartialEq)]
pub enum OptionValue {
    Str(String),
    Num(f64),
    Int(i32),
}

impl From<&str> for OptionValue {
    fn from(v: &str) -> Self {
        OptionValue::Str(v.to_owned())
    }
}
impl From<String> for OptionValue {
    fn from(v: String) -> Self {
        OptionValue::Str(v)
    }
}
impl From<f64> for OptionValue {
    fn from(v: f64) -> Self {
        OptionValue::Num(v)
    }
}
impl From<i32> for OptionValue {
    fn from(v: i32) -> Self {
        OptionValue::Int(v)
    }
}

impl fmt::Display for OptionValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            OptionValue::Str(s) => write!(f, "\"{s}\""),
            OptionValue::Num(x) => write!(f, "{x}"),
            OptionValue::Int(i) => write!(f, "{i}"),
        }
    }
}

/// Options of newer Ipopt releases that 3.11.9 does not have, with what to use.
const ABSENT_IN_3_11: &[(&str, &str)] = &[
    ("max_wall_time", "use SolveControl::deadline"),
    ("max_cpu_time_per_iteration", "use SolveControl::deadline"),
    ("timing_statistics", "timings are always in SolveStats"),
    ("mumps_mem_percent_init", "not available in 3.11"),
];

/// Options the solver sets itself on every solve; a user value would be
/// overridden, so setting them is an error saying what to use instead.
const MANAGED: &[(&str, &str)] = &[
    (
        "warm_start_init_point",
        "set per solve: use SolveControl::warm_start",
    ),
    (
        "warm_start_same_structure",
        "set per solve by the re-solve rule (see SolveStats::fresh_reason)",
    ),
];

/// Options that Ipopt 3.11 reads again on every (re-)optimisation (in the
/// `InitializeImpl` of the object that uses them), so changing one between
/// solves does not need a fresh structure. Every other option does: the
/// algorithm objects, the NLP adapter and the scaling are built once per
/// structure. Tested against fresh solvers in `tests/resolve_property.rs`.
const SAFE_TO_CHANGE: &[&str] = &[
    "tol",
    "max_iter",
    "max_cpu_time",
    "dual_inf_tol",
    "constr_viol_tol",
    "compl_inf_tol",
    "acceptable_tol",
    "acceptable_iter",
    "acceptable_dual_inf_tol",
    "acceptable_constr_viol_tol",
    "acceptable_compl_inf_tol",
    "acceptable_obj_change_tol",
    "mu_init",
    "warm_start_init_point",
    "warm_start_bound_push",
    "warm_start_bound_frac",
    "warm_start_slack_bound_push",
    "warm_start_slack_bound_frac",
    "warm_start_mult_bound_push",
    "min_refinement_steps",
    "max_refinement_steps",
    "print_level",
    "print_frequency_iter",
    "print_frequency_time",
];

pub(crate) fn safe_to_change(name: &str) -> bool {
    SAFE_TO_CHANGE.contains(&name)
}

/// Ipopt's registered type of an option.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum OptionType {
    Unknown,
    Number,
    Integer,
    String,
}

impl OptionType {
    pub(crate) fn from_code(code: i32) -> Self {
        match code {
            1 => OptionType::Number,
            2 => OptionType::Integer,
            3 => OptionType::String,
            _ => OptionType::Unknown,
        }
    }
}

impl OptionValue {
    /// The value converted to the option's type where no information is
    /// lost (an integer for a number option, a whole float for an integer one).
    pub(crate) fn coerced(&self, ty: OptionType) -> OptionValue {
        match (self, ty) {
            (OptionValue::Int(i), OptionType::Number) => OptionValue::Num(f64::from(*i)),
            (OptionValue::Num(x), OptionType::Integer)
                if x.fract() == 0.0 && (f64::from(i32::MIN)..=f64::from(i32::MAX)).contains(x) =>
            {
                OptionValue::Int(*x as i32)
            }
            (v, _) => v.clone(),
        }
    }
}

/// An option Ipopt would not take (or that this layer refuses), with the reason.
#[derive(Clone, Debug, PartialEq)]
pub struct OptionError {
    pub name: String,
    pub value: OptionValue,
    /// Ipopt's own message where it gave one, otherwise this layer's.
    pub reason: String,
}

impl OptionError {
    pub(crate) fn new(name: &str, value: &OptionValue, reason: impl Into<String>) -> Self {
        OptionError {
            name: name.to_owned(),
            value: value.clone(),
            reason: reason.into(),
        }
    }

    /// Refused before Ipopt sees it: unknown to 3.11, managed by the solver,
    /// or not representable (NaN, interior NUL).
    pub(crate) fn precheck(name: &str, value: &OptionValue, ty: OptionType) -> Option<Self> {
        let absent = ABSENT_IN_3_11.iter().find(|(absent, _)| *absent == name);
        if let Some((_, alt)) = absent {
            return Some(Self::new(
                name,
                value,
                format!("not an option of Ipopt 3.11 ({alt})"),
            ));
        }
        if let Some((_, why)) = MANAGED.iter().find(|(managed, _)| *managed == name) {
            return Some(Self::new(
                name,
                value,
                format!("managed by the solver: {why}"),
            ));
        }
        if ty == OptionType::Unknown {
            return Some(Self::new(name, value, "unknown option name in Ipopt 3.11"));
        }
        match value {
            OptionValue::Num(x) if !x.is_finite() => Some(Self::new(name, value, "not finite")),
            OptionValue::Str(s) if s.contains('\0') => {
                Some(Self::new(name, value, "contains a NUL byte"))
            }
            _ => None,
        }
    }

    /// Ipopt rejected the value; `message` is what it said (may be empty).
    pub(crate) fn rejected(name: &str, value: &OptionValue, ty: OptionType, message: &str) -> Self {
        let message = message.split_whitespace().collect::<Vec<_>>().join(" ");
        if !message.is_empty() {
            return Self::new(name, value, message);
        }
        let reason = match (ty, value) {
            (OptionType::Integer, OptionValue::Num(_)) => {
                "an integer option: the value is not whole"
            }
            (OptionType::Number | OptionType::Integer, OptionValue::Str(_)) => {
                "a numeric option: the value is a string"
            }
            (OptionType::String, _) => "a string option: the value is a number",
            _ => "rejected by Ipopt 3.11 (out of range)",
        };
        Self::new(name, value, reason)
    }
}

impl fmt::Display for OptionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "option `{}` = {}: {}",
            self.name, self.value, self.reason
        )
    }
}

impl std::error::Error for OptionError {}
