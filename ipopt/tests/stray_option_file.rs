//! A stray `ipopt.opt` in the working directory must not be read.
//! Its own test binary: it changes the process's working directory.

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
