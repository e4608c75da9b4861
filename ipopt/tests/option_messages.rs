//! Ipopt prints its reason for rejecting an option to stdout, even at
//! print_level 0; the layer captures it into the error instead. Own test
//! binary: it redirects the process's stdout (fd 1) to a file.

use std::fs::File;
use std::os::fd::AsRawFd;

use ipopt::Solver;

extern "C" {
    fn dup(fd: i32) -> i32;
    fn dup2(from: i32, to: i32) -> i32;
    fn close(fd: i32) -> i32;
    fn fflush(stream: *mut std::ffi::c_void) -> i32;
}

/// Runs `f` with fd 1 sent to a file; returns what was written there.
fn stdout_of(f: impl FnOnce()) -> String {
    let path = std::env::temp_dir().join(format!("ipopt-stdout-{}.txt", std::process::id()));
    let file = File::create(&path).unwrap();
    // SAFETY: plain POSIX descriptor calls on descriptors this function owns;
    // fflush(NULL) flushes every C stream before each switch.
    let saved = unsafe {
        fflush(std::ptr::null_mut());
        let saved = dup(1);
        dup2(file.as_raw_fd(), 1);
        saved
    };
    f();
    unsafe {
        fflush(std::ptr::null_mut());
        dup2(saved, 1);
        close(saved);
    }
    let text = std::fs::read_to_string(&path).unwrap();
    let _ = std::fs::remove_file(&path);
    text
}

#[test]
fn rejected_options_print_nothing_and_the_reason_is_in_the_error() {
    let mut errors = Vec::new();
    let printed = stdout_of(|| {
        let mut s = Solver::new().unwrap();
        errors.push(s.set_option("tol", -1.0).unwrap_err());
        errors.push(s.set_option("mu_strategy", "sometimes").unwrap_err());
        errors.push(s.set_option("max_iter", "ten").unwrap_err());
    });
    assert_eq!(printed, "", "Ipopt printed: {printed}");
    // What Ipopt would have printed is in the errors (it names the value).
    assert!(errors[0].reason.contains("-1"), "{}", errors[0]);
    assert!(errors[1].reason.contains("sometimes"), "{}", errors[1]);
    // The console is restored for a user who asks for output.
    let printed = stdout_of(|| {
        let mut s = Solver::new().unwrap();
        s.set_option("print_level", 5).unwrap();
        let _ = s.set_option("tol", -1.0);
        s.solve(&mut ipopt::test_problems::Hs071::default())
            .unwrap();
    });
    assert!(
        printed.contains("EXIT: Optimal Solution Found"),
        "{printed}"
    );
}
