//! `talus`: the command-line front end. Each subcommand lives in `cli/<name>.rs`:
//! parse → call the library → print. Errors go to stderr with a non-zero exit.

use clap::{Parser, Subcommand};

mod cli;

/// talus: quasi-static axisymmetric collapse of granular columns.
///
/// Closed-form theory of the final deposit (paper Eqs. 19–26), SPH and DEM simulations
/// from scene files, and SVG/HTML comparison reports.
#[derive(Parser, Debug)]
#[command(name = "talus", version = env!("TALUS_BUILD"), about, long_about = None, propagate_version = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Closed-form final deposit: height, runout, a_t, d/V^(1/3), dissipated energy.
    Theory(cli::theory::Args),
    /// Run a scene (SPH or DEM) and write its run directory.
    Run(cli::run::Args),
    /// Validate a scene and print what its run will cost, without running it.
    Check(cli::check::Args),
    /// Fit and plot run directories into report.json, SVG figures and index.html.
    Report(cli::report::Args),
    /// Theory, the preset sweep and the report in one command.
    Reproduce(cli::reproduce::Args),
    /// Describe scene files: `--reference` prints every key (docs/scenes.md).
    Scene(cli::scene::Args),
    /// Measure solver throughput (particle-steps per second).
    Bench(cli::bench::Args),
    /// Accuracy against cost: sweep the numerical knobs of a scene and time each point.
    Study(cli::study::Args),
    /// Calibrate a model parameter against experiments (DEM rotational resistance against
    /// Lube et al. 2004's release collapses).
    Calibrate(cli::calibrate::Args),
    /// List or clear the DEM packing cache.
    Cache(cli::cache::Args),
    /// Write a DEM scene as input for another engine (LAMMPS).
    Export(cli::export::Args),
    /// Turn another engine's output (LAMMPS dumps) into a talus run directory.
    Import(cli::import::Args),
}

fn main() {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Theory(a) => cli::theory::main(a),
        Command::Run(a) => cli::run::main(a),
        Command::Check(a) => cli::check::main(a),
        Command::Report(a) => cli::report::main(a),
        Command::Reproduce(a) => cli::reproduce::main(a),
        Command::Scene(a) => cli::scene::main(a),
        Command::Bench(a) => cli::bench::main(a),
        Command::Study(a) => cli::study::main(a),
        Command::Calibrate(a) => cli::calibrate::main(a),
        Command::Cache(a) => cli::cache::main(a),
        Command::Export(a) => cli::export::main(a),
        Command::Import(a) => cli::import::main(a),
    };
    if let Err(e) = result {
        talus_sims::note!("error: {e}");
        std::process::exit(1);
    }
}
