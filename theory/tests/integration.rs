//! The integration tests of this crate, one module a file, built as one test binary
//! (one link instead of one per file).

mod common;
mod continuity;
mod printed_equations;
mod properties;
mod quadrature;
