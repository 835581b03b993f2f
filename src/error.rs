//! The binary's one error, its exit codes, and the writing of a command's output set.

use crate::spec::SpecError;
use hvvt_export::table::Outputs;
use std::fmt;
use std::io::Write;
use std::sync::atomic::{AtomicBool, Ordering};

/// Exit code for bad input, an infeasible layout, a failed solve or an I/O failure.
pub const EXIT_ERROR: u8 = 2;

/// Exit code of `check` when a limit is exceeded.
pub const EXIT_LIMIT: u8 = 1;

/// An error of a command: one message, exit code 2.
#[derive(Debug)]
pub struct AppError(pub String);

impl fmt::Display for AppError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for AppError {}

impl From<SpecError> for AppError {
    fn from(e: SpecError) -> AppError {
        AppError(e.message)
    }
}

impl From<hvvt_kinematics::KinematicsError> for AppError {
    fn from(e: hvvt_kinematics::KinematicsError) -> AppError {
        AppError(e.to_string())
    }
}

/// Longest line of an error message as printed, bytes. Values are quoted short where they are
/// formatted (`bounds::short`); this bound holds for every message whatever produced it (a
/// library's error that echoes an input whole, a path of 4 kB).
pub const MAX_MESSAGE_LINE: usize = 1000;

/// `message` with every line longer than [`MAX_MESSAGE_LINE`] cut in the middle, its start
/// and end kept and the number of bytes left out said.
pub fn bounded_message(message: &str) -> String {
    let cut = |l: &str| -> String {
        if l.len() <= MAX_MESSAGE_LINE {
            return l.to_string();
        }
        let head = floor_boundary(l, MAX_MESSAGE_LINE * 3 / 4);
        let tail = ceil_boundary(l, l.len() - MAX_MESSAGE_LINE / 5);
        format!(
            "{} … ({} bytes left out) … {}",
            &l[..head],
            tail - head,
            &l[tail..]
        )
    };
    message.lines().map(cut).collect::<Vec<_>>().join("\n")
}

fn floor_boundary(s: &str, mut i: usize) -> usize {
    while !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

fn ceil_boundary(s: &str, mut i: usize) -> usize {
    while !s.is_char_boundary(i) {
        i += 1;
    }
    i
}

/// Writes an output set, all files or none; returns how many were written. A set that would
/// replace a file this run read is refused before anything is written.
///
/// # Errors
///
/// The first file that cannot be written; nothing was changed then (files written before it
/// are removed, files replaced before it restored).
pub fn commit(mut out: Outputs) -> Result<usize, AppError> {
    for input in crate::bounds::inputs_read() {
        out.reads(input);
    }
    out.commit().map(|v| v.len()).map_err(|(p, e)| {
        AppError(format!(
            "{}: cannot write: {e} (nothing was written; files that existed are unchanged)",
            p.display()
        ))
    })
}

/// Set once stdout's reader has gone away: the rest of the output is dropped.
static STDOUT_CLOSED: AtomicBool = AtomicBool::new(false);

/// Writes to stdout. A closed pipe (`hvvt check … | head`) is not an error: the rest of the
/// output is dropped and the command finishes with its own exit code (its files are already
/// written, all or nothing), as `cat` or `grep` would end without a panic.
///
/// # Errors
///
/// Any other write failure, naming stdout.
pub fn write_stdout(args: fmt::Arguments<'_>) -> Result<(), AppError> {
    if STDOUT_CLOSED.load(Ordering::Relaxed) {
        return Ok(());
    }
    let mut out = std::io::stdout().lock();
    match out.write_fmt(args).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {
            STDOUT_CLOSED.store(true, Ordering::Relaxed);
            Ok(())
        }
        Err(e) => Err(AppError(format!("stdout: cannot write: {e}"))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_lines_are_cut_short_ones_kept() {
        assert_eq!(bounded_message("a: b\nc"), "a: b\nc");
        let long = format!("line 3: {} is not a number", "7".repeat(10_000_000));
        let m = bounded_message(&format!("head\n{long}"));
        let lines: Vec<&str> = m.lines().collect();
        assert_eq!(lines[0], "head");
        assert!(
            lines[1].len() <= MAX_MESSAGE_LINE + 60,
            "{}",
            lines[1].len()
        );
        assert!(lines[1].starts_with("line 3: 777"));
        assert!(lines[1].ends_with("is not a number"));
        assert!(lines[1].contains("bytes left out"));
        // Multi-byte characters are never split.
        let wide = "µ".repeat(5000);
        assert!(bounded_message(&wide).contains("bytes left out"));
    }
}
