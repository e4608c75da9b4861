//! Validated sparsity patterns (0-based), checked before Ipopt sees them.
//!
//! On Ipopt 3.11 an out-of-range index segfaults or yields a wrong "success",
//! so every pattern is built through a constructor that checks it.

use std::sync::Arc;

use crate::error::ProblemError;

/// Coordinate pattern of an `rows × cols` matrix: distinct (row, col) pairs.
/// Clones share the indices, so a problem can hand out its pattern every
/// solve for nothing, and comparing two clones does not read them.
#[derive(Clone, Debug)]
pub struct Sparsity {
    rows: usize,
    cols: usize,
    indices: Arc<Indices>,
}

#[derive(Debug, PartialEq, Eq)]
struct Indices {
    row: Vec<i32>,
    col: Vec<i32>,
}

impl PartialEq for Sparsity {
    fn eq(&self, other: &Self) -> bool {
        (self.rows, self.cols) == (other.rows, other.cols)
            && (Arc::ptr_eq(&self.indices, &other.indices) || self.indices == other.indices)
    }
}

impl Eq for Sparsity {}

impl Sparsity {
    /// Pattern of a general (Jacobian) matrix.
    pub fn new(rows: usize, cols: usize, entries: &[(usize, usize)]) -> Result<Self, ProblemError> {
        Self::build(rows, cols, entries, false, "jacobian")
    }

    /// Pattern of the lower triangle (row ≥ col) of a symmetric `n × n` matrix.
    pub fn lower_triangular(n: usize, entries: &[(usize, usize)]) -> Result<Self, ProblemError> {
        Self::build(n, n, entries, true, "hessian")
    }

    /// From C-style index arrays (may hold negative values, which are rejected).
    pub fn from_i32(
        rows: usize,
        cols: usize,
        row_idx: &[i32],
        col_idx: &[i32],
        lower_triangular: bool,
    ) -> Result<Self, ProblemError> {
        let what = if lower_triangular {
            "hessian"
        } else {
            "jacobian"
        };
        if row_idx.len() != col_idx.len() {
            return Err(ProblemError::Length {
                what: format!("{what} column indices"),
                expected: row_idx.len(),
                actual: col_idx.len(),
            });
        }
        let mut entries = Vec::with_capacity(row_idx.len());
        for (k, (&r, &c)) in row_idx.iter().zip(col_idx).enumerate() {
            if r < 0 || c < 0 {
                return Err(ProblemError::Sparsity {
                    what,
                    entry: k,
                    reason: format!("negative index ({r}, {c})"),
                });
            }
            entries.push((r as usize, c as usize));
        }
        Self::build(rows, cols, &entries, lower_triangular, what)
    }

    /// An empty pattern (e.g. the Jacobian of a problem with m = 0).
    pub fn empty(rows: usize, cols: usize) -> Self {
        Self::from_parts(rows, cols, Vec::new(), Vec::new())
    }

    fn from_parts(rows: usize, cols: usize, row: Vec<i32>, col: Vec<i32>) -> Self {
        Self {
            rows,
            cols,
            indices: Arc::new(Indices { row, col }),
        }
    }

    fn build(
        rows: usize,
        cols: usize,
        entries: &[(usize, usize)],
        lower: bool,
        what: &'static str,
    ) -> Result<Self, ProblemError> {
        let index_limit = i32::MAX as usize;
        if rows > index_limit || cols > index_limit || entries.len() > index_limit {
            return Err(ProblemError::TooLarge { what });
        }
        let mut seen = std::collections::HashSet::with_capacity(entries.len());
        for (k, &(r, c)) in entries.iter().enumerate() {
            let fail = |reason: String| ProblemError::Sparsity {
                what,
                entry: k,
                reason,
            };
            if r >= rows || c >= cols {
                return Err(fail(format!("({r}, {c}) outside {rows}×{cols}")));
            }
            if lower && c > r {
                return Err(fail(format!("({r}, {c}) is in the upper triangle")));
            }
            if !seen.insert((r, c)) {
                return Err(fail(format!("({r}, {c}) appears twice")));
            }
        }
        Ok(Self::from_parts(
            rows,
            cols,
            entries.iter().map(|e| e.0 as i32).collect(),
            entries.iter().map(|e| e.1 as i32).collect(),
        ))
    }

    pub fn rows(&self) -> usize {
        self.rows
    }
    pub fn cols(&self) -> usize {
        self.cols
    }
    /// Number of structural non-zeros.
    pub fn nnz(&self) -> usize {
        self.indices.row.len()
    }
    /// The k-th entry as (row, col).
    pub fn entry(&self, k: usize) -> (usize, usize) {
        (self.indices.row[k] as usize, self.indices.col[k] as usize)
    }
    /// All entries in order.
    pub fn entries(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        (0..self.nnz()).map(|k| self.entry(k))
    }
    pub(crate) fn row_ptr(&self) -> *const i32 {
        self.indices.row.as_ptr()
    }
    pub(crate) fn col_ptr(&self) -> *const i32 {
        self.indices.col.as_ptr()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equality_is_by_contents_whether_or_not_the_indices_are_shared() {
        let a = Sparsity::new(3, 2, &[(0, 0), (2, 1)]).unwrap();
        let same = Sparsity::new(3, 2, &[(0, 0), (2, 1)]).unwrap();
        assert_eq!(a, a.clone());
        assert_eq!(a, same);
        assert_ne!(a, Sparsity::new(3, 2, &[(0, 0), (1, 1)]).unwrap());
        assert_ne!(a, Sparsity::new(3, 2, &[(2, 1), (0, 0)]).unwrap());
        assert_ne!(a, Sparsity::new(4, 2, &[(0, 0), (2, 1)]).unwrap());
        assert_eq!(Sparsity::empty(2, 3), Sparsity::empty(2, 3));
        assert_ne!(Sparsity::empty(2, 3), Sparsity::empty(3, 2));
    }

    #[test]
    fn rejects_out_of_range_duplicates_upper_and_negative() {
        assert!(Sparsity::new(2, 2, &[(0, 0), (1, 1)]).is_ok());
        assert!(Sparsity::new(2, 2, &[(2, 0)]).is_err());
        assert!(Sparsity::new(2, 2, &[(0, 2)]).is_err());
        assert!(Sparsity::new(2, 2, &[(0, 1), (0, 1)]).is_err());
        assert!(Sparsity::lower_triangular(2, &[(0, 1)]).is_err());
        assert!(Sparsity::lower_triangular(2, &[(1, 0)]).is_ok());
        let err = Sparsity::from_i32(2, 2, &[0, -1], &[0, 0], false).unwrap_err();
        assert!(err.to_string().contains("negative"), "{err}");
        assert!(Sparsity::from_i32(2, 2, &[0], &[0, 1], false).is_err());
    }
}
