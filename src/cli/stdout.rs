//! Lines on standard output that fail as errors: a closed pipe comes back as the io::Error it is,
//! which `cli::main` turns into a quiet exit 141, where `println!` would panic.

use std::io::Write;

/// One line on standard output, flushed.
pub fn say(line: impl std::fmt::Display) -> std::io::Result<()> {
    let mut out = std::io::stdout().lock();
    writeln!(out, "{line}")?;
    out.flush()
}
