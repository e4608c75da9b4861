//! Writing reports to stdout without panicking: `println!` panics when stdout is a closed pipe
//! (`tool-manip man | head`), which a command-line tool must survive.

use std::io::{self, Write};

use crate::error::CliError;

/// Writes `text` to stdout; a closed pipe ends the output quietly, other errors are reported.
pub fn print_text(text: &str) -> Result<(), CliError> {
    let mut out = io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() != io::ErrorKind::BrokenPipe => {
            Err(CliError::Other(format!("cannot write to stdout: {e}")))
        }
        _ => Ok(()),
    }
}

/// The command line of this run, for the manifest of its output directory.
pub fn run_description() -> String {
    std::env::args_os()
        .map(|a| a.to_string_lossy().into_owned())
        .collect::<Vec<_>>()
        .join(" ")
}
