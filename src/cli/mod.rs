//! One module per subcommand. Each exposes `Args` (clap) and `main(Args) -> CliResult`.

pub mod bench;
pub mod cache;
pub mod calibrate;
pub mod check;
pub mod export;
pub mod import;
pub mod report;
pub mod reproduce;
pub mod run;
pub mod scene;
pub mod spawn;
pub mod study;
pub mod theory;
pub mod throughput;

/// What a subcommand returns: `Err` is printed to stderr as `error: …`, exit code 1.
pub type CliResult = Result<(), Box<dyn std::error::Error>>;
