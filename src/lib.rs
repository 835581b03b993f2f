//! The `hvvt` command-line tool as a library: the spec (TOML) and the commands, so that the
//! integration tests and benchmarks drive exactly what the binary runs.
//!
//! Architecture invariant: only this package uses clap and reads the spec; the library crates
//! under `crates/` know nothing of either.

pub mod app;
mod args;
mod check;
pub mod compare;
pub mod optimise;
mod report;
pub mod spec;
