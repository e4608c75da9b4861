//! Shared by the test binaries: the crate's own `forward_to_inner!` for wrapper problems, so
//! each wrapper writes only what it changes, and the fingerprint of a solve.

use ipopt::{Solution, SolveError};

#[allow(unused_imports)] // not every test binary wraps a problem
pub use ipopt::forward_to_inner;

/// Everything a solve returns that must not depend on the solver's history.
#[allow(dead_code)] // not every test binary compares solves
pub fn fingerprint(r: &Result<Solution, SolveError>) -> String {
    let (status, it, iterate) = match r {
        Ok(s) => (
            format!("Ok {}", s.status),
            s.stats.iterations,
            Some(&s.iterate),
        ),
        Err(SolveError::Failed(f)) => (
            format!("Err {}", f.status),
            f.stats.iterations,
            f.last_iterate.as_ref(),
        ),
        Err(e) => (format!("Err {e}"), 0, None),
    };
    let bits = iterate.map(|i| {
        [&i.x, &i.g, &i.lambda, &i.z_l, &i.z_u]
            .iter()
            .flat_map(|v| v.iter().map(|x| x.to_bits()))
            .chain([i.objective.to_bits()])
            .collect::<Vec<_>>()
    });
    format!("{status} after {it}: {bits:?}")
}
