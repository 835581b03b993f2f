//! The integration tests of hvvt: one test binary, one module per capability.

// Tests fail loudly by design; the workspace lint against unwrap is for library code.
#![allow(clippy::unwrap_used)]

mod check;
mod compare;
mod dynamics;
mod engine;
mod errors;
mod events;
mod fuzz;
mod guides;
mod hostile;
mod lever_body;
mod loads;
mod optimise;
mod outputs;
mod pair;
mod pipeline;
mod ramps;
mod readme;
mod refuse;
mod regression;
mod report;
mod reread;
mod shop;
mod snapshot;
mod strategies;
mod tolerance;
mod univalve;

use hvvt::spec::Loaded;
use hvvt_kinematics::Mechanism;
use hvvt_synthesis::Design;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

/// The repository root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A profile under `profiles/`.
pub fn profile(name: &str) -> PathBuf {
    root().join("profiles").join(name)
}

/// The built `hvvt` binary with these arguments.
pub fn hvvt(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_hvvt"))
        .args(args)
        .output()
        .expect("hvvt runs")
}

/// The reference design, synthesised once for all tests.
pub fn reference() -> &'static (Design, Mechanism) {
    static R: OnceLock<(Design, Mechanism)> = OnceLock::new();
    R.get_or_init(|| {
        let loaded =
            Loaded::read(&profile("opening-duration.toml")).expect("reference spec parses");
        let design = loaded.synthesize().expect("reference synthesises");
        let mech = Mechanism::from_design(&design);
        (design, mech)
    })
}

/// Writes a spec variant into a temporary directory: the reference text with `from` replaced
/// by `to` (which must occur).
pub fn variant(dir: &Path, from: &str, to: &str) -> PathBuf {
    let src = std::fs::read_to_string(profile("opening-duration.toml")).unwrap();
    assert!(src.contains(from), "reference spec has no {from:?}");
    let p = dir.join("variant.toml");
    std::fs::write(&p, src.replacen(from, to, 1)).unwrap();
    p
}
