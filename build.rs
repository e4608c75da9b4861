// Why this build script exists: it renders the man pages (clap_mangen) and the shell
// completions (clap_complete) from the same clap definition the binary parses (src/cli.rs,
// included below), so `tool-manip man` and `tool-manip completions` can never drift from the
// real flags, and the generators stay out of the binary. Output goes to OUT_DIR, where
// src/commands/docs.rs picks it up with include_str!.

use std::path::{Path, PathBuf};
use std::{env, fs, io};

use clap::CommandFactory;
use clap_complete::Shell;

#[allow(dead_code)]
mod cli {
    include!("src/cli.rs");
}

fn main() -> io::Result<()> {
    println!("cargo:rerun-if-changed=src/cli.rs");
    println!("cargo:rerun-if-changed=build.rs");
    let out_dir = PathBuf::from(env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    let mut command = cli::Cli::command();
    command.build();
    write_man_page(&command, &out_dir.join("tool-manip.1"))?;
    for sub in command.get_subcommands().filter(|s| s.get_name() != "help") {
        // Named like git's pages: tool-manip-plan(1).
        let page = sub.clone().name(format!("tool-manip-{}", sub.get_name()));
        write_man_page(
            &page,
            &out_dir.join(format!("tool-manip-{}.1", sub.get_name())),
        )?;
    }
    for (shell, file) in [
        (Shell::Bash, "tool-manip.bash"),
        (Shell::Zsh, "_tool-manip"),
        (Shell::Fish, "tool-manip.fish"),
    ] {
        let mut script = Vec::new();
        clap_complete::generate(shell, &mut command.clone(), "tool-manip", &mut script);
        fs::write(out_dir.join(file), script)?;
    }
    Ok(())
}

fn write_man_page(command: &clap::Command, path: &Path) -> io::Result<()> {
    let mut page = Vec::new();
    clap_mangen::Man::new(command.clone()).render(&mut page)?;
    fs::write(path, title_first(&String::from_utf8_lossy(&page)))
}

/// clap_mangen puts its apostrophe-string definitions before `.TH`; man-pages(7) wants `.TH`
/// as the first command, so the header moves up (the definitions still precede every use).
fn title_first(page: &str) -> String {
    match page.find("\n.TH ") {
        Some(newline) => {
            let (preamble, rest) = page.split_at(newline + 1);
            let (title, body) = rest.split_at(rest.find('\n').map_or(rest.len(), |i| i + 1));
            format!("{title}{preamble}{body}")
        }
        None => page.to_owned(),
    }
}
