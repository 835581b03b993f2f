//! `hvvt`: layout, synthesis, kinematic simulation and EDM export of a mechanically fully
//! variable valve train with two synchronously rotating cam disks.

mod app;
mod args;
mod check;
mod report;
mod spec;

use std::process::ExitCode;

fn main() -> ExitCode {
    match app::run() {
        Ok(code) => code,
        Err(e) => {
            eprintln!("hvvt: {e}");
            ExitCode::from(app::EXIT_ERROR)
        }
    }
}
