//! Arc fitting.
