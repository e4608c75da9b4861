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

/// An option Ipopt would not take.
#[derive(Clone, Debug, PartialEq)]
pub struct OptionError {
    pub name: String,
    pub value: OptionValue,
    pub reason: String,
}

impl OptionError {
    pub(crate) fn rejected(name: &str, value: &OptionValue) -> Self {
        let hint = ABSENT_IN_3_11
            .iter()
            .find(|(absent, _)| *absent == name)
            .map(|(_, alt)| format!("not an option of Ipopt 3.11 ({alt})"));
        OptionError {
            name: name.to_owned(),
            value: value.clone(),
            reason: hint.unwrap_or_else(|| {
                "rejected by Ipopt 3.11: unknown name, wrong type or value out of range".into()
            }),
        }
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
