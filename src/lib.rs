//! The `hvvt` command-line tool: the spec (TOML), the resolved settings and one module per
//! command. The engineering lives in the libraries under `crates/`; this package parses
//! arguments, loads the spec, calls the libraries and writes their outputs.
//!
//! Architecture invariant: only this package uses clap and reads the spec; the library crates
//! under `crates/` know nothing of either.

pub mod app;
mod args;
pub mod bounds;
pub mod commands;
pub mod error;
pub mod settings;
pub mod spec;
pub mod spec_dynamics;
pub mod spec_engine;
pub mod spec_lever;
pub mod spec_loads;
pub mod spec_tolerance;
