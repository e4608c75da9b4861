//! The C entry points the shim calls through `TmKktBackend`. Each catches a
//! panic and reports failure, so the shim falls back to MUMPS.

use super::KktSolver;
use crate::TmKktBackend;
use std::os::raw::{c_int, c_void};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// The function table to pass to `tm_kkt_use` to select the native solver.
pub fn native_backend() -> TmKktBackend {
    TmKktBackend {
        analyse: Some(analyse),
        factor: Some(factor),
        solve: Some(solve),
        release: Some(release),
    }
}

/// Returns a handle, or null if the structure cannot be analysed.
unsafe extern "C" fn analyse(
    n: c_int,
    nz: c_int,
    irn: *const c_int,
    jcn: *const c_int,
    a: *const f64,
) -> *mut c_void {
    if n <= 0 || nz < 0 || irn.is_null() || jcn.is_null() || a.is_null() {
        return std::ptr::null_mut();
    }
    let len = nz as usize;
    // SAFETY: the shim passes MUMPS's arrays, nz entries each.
    let (rows, cols, values) = unsafe {
        (
            std::slice::from_raw_parts(irn, len),
            std::slice::from_raw_parts(jcn, len),
            std::slice::from_raw_parts(a, len),
        )
    };
    let built = catch_unwind(|| KktSolver::analyse(n as usize, rows, cols, values));
    match built {
        Ok(Ok(solver)) => Box::into_raw(Box::new(solver)).cast(),
        _ => std::ptr::null_mut(),
    }
}

/// 0 with `*negevals` set, or a positive code: 1 untrusted pivot, 2 value not
/// finite, 3 bad call or panic.
unsafe extern "C" fn factor(
    handle: *mut c_void,
    nz: c_int,
    a: *const f64,
    negevals: *mut c_int,
) -> c_int {
    if handle.is_null() || a.is_null() || negevals.is_null() {
        return 3;
    }
    // SAFETY: handle came from `analyse` and is used by one thread (the
    // Ipopt lock); a has nz entries.
    let solver = unsafe { &mut *handle.cast::<KktSolver>() };
    if nz as usize != solver.triplets() {
        return 3;
    }
    let values = unsafe { std::slice::from_raw_parts(a, nz as usize) };
    match catch_unwind(AssertUnwindSafe(|| solver.factor(values))) {
        Ok(Ok(neg)) => {
            unsafe { *negevals = neg as c_int };
            0
        }
        Ok(Err(super::FactorError::UntrustedPivot { .. })) => 1,
        Ok(Err(super::FactorError::NotFinite)) => 2,
        Err(_) => 3,
    }
}

/// Solves in place: 0 converged, 1 refinement did not converge, 3 bad call or
/// panic.
unsafe extern "C" fn solve(handle: *mut c_void, rhs: *mut f64) -> c_int {
    if handle.is_null() || rhs.is_null() {
        return 3;
    }
    // SAFETY: as in `factor`; rhs has n entries.
    let solver = unsafe { &mut *handle.cast::<KktSolver>() };
    let x = unsafe { std::slice::from_raw_parts_mut(rhs, solver.dim()) };
    match catch_unwind(AssertUnwindSafe(|| solver.solve(x))) {
        Ok(report) if report.converged => 0,
        Ok(_) => 1,
        Err(_) => 3,
    }
}

unsafe extern "C" fn release(handle: *mut c_void) {
    if !handle.is_null() {
        // SAFETY: handle came from Box::into_raw in `analyse`, released once.
        drop(unsafe { Box::from_raw(handle.cast::<KktSolver>()) });
    }
}
