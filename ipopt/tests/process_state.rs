//! Tests that touch process-wide state (working directory, SIGINT), kept in
//! their own test binary.

use ipopt::test_problems::Hs071;
use ipopt::Solver;

#[test]
fn stray_ipopt_opt_is_ignored() {
    let dir = std::env::temp_dir().join(format!("stray-opt-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // Would stop the solve after one iteration if it were read.
    std::fs::write(dir.join("ipopt.opt"), "max_iter 1\n").unwrap();
    std::env::set_current_dir(&dir).unwrap();
    let sol = Solver::new().unwrap().solve(&mut Hs071::default());
    std::fs::remove_dir_all(&dir).unwrap();
    let sol = sol.expect("the options file must be ignored");
    assert!(sol.stats.iterations > 1);
}

#[cfg(unix)]
#[test]
fn ctrl_c_stops_a_running_solve() {
    use ipopt::{Control, SolveControl, StopReason, StopToken};
    extern "C" {
        fn raise(sig: i32) -> i32;
    }
    let token = StopToken::ctrl_c();
    let mut raised = false;
    let mut obs = |it: &ipopt::Iteration<'_>| {
        if it.iteration == 1 && !raised {
            raised = true;
            // SAFETY: sends SIGINT to this process; the installed handler only sets a flag.
            unsafe { raise(2) };
        }
        Control::Continue
    };
    let control = SolveControl::new()
        .stop_token(token.clone())
        .observer(&mut obs);
    let err = Solver::new()
        .unwrap()
        .solve_with(&mut Hs071::default(), control)
        .unwrap_err();
    assert_eq!(err.stop_reason(), Some(StopReason::StopToken));
    token.reset();
}

/// Ipopt's BLAS calls reach the shim's kernels (ipopt-sys/shim/tm_blas.cpp), not
/// libblas's: the process's global lookup of `idamax_`, `dcopy_` and `dscal_` (the
/// one libipopt's PLT uses) finds the executable's definitions, though this binary
/// names none of them; `ddot_`, which the shim does not define, stays libblas's.
#[cfg(all(target_os = "linux", target_arch = "x86_64"))]
#[test]
fn ipopt_reaches_the_shims_blas_kernels() {
    use std::ffi::{c_char, c_void, CString};
    extern "C" {
        fn dlopen(file: *const c_char, mode: i32) -> *mut c_void;
        fn dlsym(handle: *mut c_void, name: *const c_char) -> *mut c_void;
    }
    const RTLD_NOW: i32 = 2;
    let default = std::ptr::null_mut(); // RTLD_DEFAULT
    let sol = Solver::new().unwrap().solve(&mut Hs071::default());
    assert!(sol.is_ok(), "the solve that loads libipopt and its BLAS");
    let blas = CString::new("libblas.so.3").unwrap();
    // SAFETY: dlopen/dlsym with NUL-terminated names; the pointers are only compared.
    let handle = unsafe { dlopen(blas.as_ptr(), RTLD_NOW) };
    assert!(!handle.is_null(), "libblas.so.3 is loaded with libipopt");
    for name in ["idamax_", "dcopy_", "dscal_", "ddot_"] {
        let c = CString::new(name).unwrap();
        // SAFETY: as above.
        let (global, library) = unsafe { (dlsym(default, c.as_ptr()), dlsym(handle, c.as_ptr())) };
        assert!(!global.is_null() && !library.is_null(), "{name} resolves");
        let interposed = global != library;
        assert_eq!(
            interposed,
            name != "ddot_",
            "{name}: the shim's iff it defines it"
        );
    }
}
