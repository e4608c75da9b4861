//! `man` and `completions`: print what build.rs rendered from the clap definition.

use std::process::ExitCode;

use crate::cli::{CompletionsArgs, ManArgs, ManPage, Shell};
use crate::error::CliError;
use crate::output::print_text;

/// A file build.rs wrote into OUT_DIR.
macro_rules! generated {
    ($file:literal) => {
        include_str!(concat!(env!("OUT_DIR"), "/", $file))
    };
}

pub fn man(args: &ManArgs) -> Result<ExitCode, CliError> {
    print_text(man_page(args.command))?;
    Ok(ExitCode::SUCCESS)
}

pub fn completions(args: &CompletionsArgs) -> Result<ExitCode, CliError> {
    print_text(completion_script(args.shell))?;
    Ok(ExitCode::SUCCESS)
}

fn man_page(page: Option<ManPage>) -> &'static str {
    match page {
        None => generated!("tool-manip.1"),
        Some(ManPage::Plan) => generated!("tool-manip-plan.1"),
        Some(ManPage::Catalog) => generated!("tool-manip-catalog.1"),
        Some(ManPage::CheckDerivatives) => generated!("tool-manip-check-derivatives.1"),
        Some(ManPage::Simulate) => generated!("tool-manip-simulate.1"),
        Some(ManPage::Experiment) => generated!("tool-manip-experiment.1"),
        Some(ManPage::Animate) => generated!("tool-manip-animate.1"),
        Some(ManPage::Man) => generated!("tool-manip-man.1"),
        Some(ManPage::Completions) => generated!("tool-manip-completions.1"),
    }
}

fn completion_script(shell: Shell) -> &'static str {
    match shell {
        Shell::Bash => generated!("tool-manip.bash"),
        Shell::Zsh => generated!("_tool-manip"),
        Shell::Fish => generated!("tool-manip.fish"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::ValueEnum;

    #[test]
    fn every_page_is_a_man_page_of_its_command() {
        assert!(man_page(None).starts_with(".TH tool-manip"));
        for page in ManPage::value_variants() {
            let name = page.to_possible_value().map(|v| v.get_name().to_owned());
            let name = name.unwrap_or_default();
            let text = man_page(Some(*page));
            assert!(
                text.starts_with(&format!(".TH tool-manip-{name}")),
                "{name}: {}",
                &text[..40.min(text.len())]
            );
        }
    }

    #[test]
    fn completions_name_the_subcommands() {
        for shell in Shell::value_variants() {
            let script = completion_script(*shell);
            assert!(script.contains("check-derivatives"), "{shell:?}");
        }
    }
}
