//! Lines on standard output that fail as errors: a closed pipe comes back as the io::Error it is,
//! which `cli::main` turns into a quiet exit 141, where `println!` would panic.

use std::io::Write;

/// One line on standard output, flushed.
pub fn say(line: impl std::fmt::Display) -> std::io::Result<()> {
    let mut out = std::io::stdout().lock();
    writeln!(out, "{line}")?;
    out.flush()
}

/// Bytes on standard output (a completion script, a man page), flushed.
pub fn write(bytes: &[u8]) -> std::io::Result<()> {
    let mut out = std::io::stdout().lock();
    out.write_all(bytes)?;
    out.flush()
}
