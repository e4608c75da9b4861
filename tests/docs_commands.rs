//! `tool-manip man` and `tool-manip completions`: the pages build.rs rendered.

mod common;

use common::{assert_exit, run_in, stdout, Scratch};

#[test]
fn man_prints_roff_pages() {
    let dir = Scratch::new("man");
    let out = run_in(dir.path(), &["man"]);
    assert_exit(&out, 0);
    let page = stdout(&out);
    assert!(page.starts_with(".TH"), "{}", &page[..80.min(page.len())]);
    assert!(page.contains("catalog") && page.contains("check\\-derivatives"));
    let out = run_in(dir.path(), &["man", "plan"]);
    assert_exit(&out, 0);
    let page = stdout(&out);
    assert!(page.starts_with(".TH tool-manip-plan") && page.contains("KEYS.md"));
}

#[test]
fn completions_cover_every_shell() {
    let dir = Scratch::new("completions");
    for shell in ["bash", "zsh", "fish"] {
        let out = run_in(dir.path(), &["completions", shell]);
        assert_exit(&out, 0);
        assert!(stdout(&out).contains("check-derivatives"), "{shell}");
    }
    assert_exit(&run_in(dir.path(), &["completions", "tcsh"]), 2);
}
