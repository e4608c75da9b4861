//! Which KKT solver answers Ipopt's linear-algebra calls: the native sparse
//! LDLᵀ of `ipopt_sys::kkt` (the default) or MUMPS, plugged in through the
//! shim's `dmumps_c` interposition (see `docs/kkt-solver.md`). Ipopt keeps
//! `linear_solver mumps` either way; the native solver hands any
//! factorisation it does not trust to MUMPS, counted in [`KktStats`].

use std::fmt;
use std::str::FromStr;
use std::time::Duration;

use ipopt_sys as sys;

/// Name of the solver option (not an Ipopt option: this layer handles it).
pub const KKT_SOLVER_OPTION: &str = "kkt_solver";

/// Environment variable giving the default of new solvers (`mumps` or
/// `native`); an explicit `kkt_solver` option wins. Read once per process.
pub const KKT_SOLVER_ENV: &str = "TM_KKT_SOLVER";

/// The KKT solver of one [`crate::Solver`]. The native solver is the default: the
/// same iterates as MUMPS on every problem checked (P0, the catalogue, the classics,
/// whole closed-loop trials) at a sixth of the factorisation time; MUMPS stays for
/// comparison and as the native solver's fallback.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum KktSolver {
    Mumps,
    #[default]
    Native,
}

/// A `kkt_solver` value that names no solver.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnknownKktSolver {
    pub value: String,
}

impl fmt::Display for UnknownKktSolver {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "unknown KKT solver `{}` (mumps or native)", self.value)
    }
}

impl std::error::Error for UnknownKktSolver {}

impl KktSolver {
    pub fn name(self) -> &'static str {
        match self {
            KktSolver::Mumps => "mumps",
            KktSolver::Native => "native",
        }
    }

    /// The default of new solvers: `TM_KKT_SOLVER` if set and valid, else
    /// [`KktSolver::default`] (an invalid value is reported once on stderr).
    pub fn process_default() -> KktSolver {
        static DEFAULT: std::sync::OnceLock<KktSolver> = std::sync::OnceLock::new();
        *DEFAULT.get_or_init(|| match std::env::var(KKT_SOLVER_ENV) {
            Err(_) => KktSolver::default(),
            Ok(v) => v.parse().unwrap_or_else(|e| {
                let fallback = KktSolver::default();
                eprintln!("warning: {KKT_SOLVER_ENV}: {e}; using {fallback}");
                fallback
            }),
        })
    }

    /// Installs this solver in the shim for the next solve. Call under the
    /// Ipopt lock.
    pub(crate) fn select(self) {
        match self {
            KktSolver::Mumps => {
                // SAFETY: NULL selects MUMPS; the caller holds the Ipopt lock.
                unsafe { sys::tm_kkt_use(std::ptr::null()) }
            }
            KktSolver::Native => {
                let table = sys::kkt::native_backend();
                // SAFETY: the shim copies the table; its functions are 'static.
                unsafe { sys::tm_kkt_use(&table) }
            }
        }
    }
}

impl FromStr for KktSolver {
    type Err = UnknownKktSolver;
    fn from_str(s: &str) -> Result<Self, UnknownKktSolver> {
        match s {
            "mumps" => Ok(KktSolver::Mumps),
            "native" => Ok(KktSolver::Native),
            other => Err(UnknownKktSolver {
                value: other.to_owned(),
            }),
        }
    }
}

impl fmt::Display for KktSolver {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// What the native KKT solver did in one solve (all zero with MUMPS).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct KktStats {
    /// The solver selected for the solve.
    pub solver: KktSolver,
    /// Native symbolic analyses run, and skipped on an unchanged structure.
    pub analyses: usize,
    pub analyses_reused: usize,
    /// Native numeric factorisations and solves.
    pub factorizations: usize,
    pub solves: usize,
    /// Factorisations handed to MUMPS: a zero or cancelled pivot that could
    /// not open a trusted 2×2 block (or a value not finite), a solve whose refinement did not converge, or a
    /// pivot tolerance raised by Ipopt (its request for more accuracy).
    pub fallback_pivot: usize,
    pub fallback_refinement: usize,
    pub fallback_quality: usize,
    /// Refinement fallbacks after which MUMPS counted other negative
    /// eigenvalues than the native factorisation had reported to Ipopt.
    pub inertia_mismatches: usize,
    pub analysis_time: Duration,
    pub factorization_time: Duration,
    pub solve_time: Duration,
}

impl KktStats {
    /// Every fallback to MUMPS in the solve.
    pub fn fallbacks(&self) -> usize {
        self.fallback_pivot + self.fallback_refinement + self.fallback_quality
    }
}
