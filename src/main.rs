//! `hvvt`: layout, synthesis, kinematic simulation and EDM export of a mechanically fully
//! variable valve train with two synchronously rotating cam disks.

use std::process::ExitCode;

fn main() -> ExitCode {
    match hvvt::app::run() {
        Ok(code) => code,
        Err(e) => {
            eprintln!("hvvt: {}", hvvt::error::bounded_message(&e.to_string()));
            ExitCode::from(hvvt::app::EXIT_ERROR)
        }
    }
}
