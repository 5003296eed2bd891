//! The command line shared by `talus report` and the `talus-report` binary.

use std::path::PathBuf;

use crate::error::ReportError;

/// Fit and plot run directories into report.json, SVG figures and index.html.
#[derive(clap::Args, Debug, Clone)]
#[command(after_help = "Example:
  talus report docs/measured/paper-sph-a2 docs/measured/paper-sph-a0.55 --out out/report

Prints the path of index.html (stdout) and a note (stderr) for each part that could not be
made. A run directory is read when its status.json says \"complete\", or it has none and its
summary.json says so; without frames.pvd the figures drawn from frames are marked missing.
report.json and the page give lengths over r_i or h_i [-], angles in degrees, energies over
E_Pi [-], times in seconds; runs with a released wall are labelled dynamic and compared with
Lube et al. 2004.

With --markdown FILE (repeatable) only the Markdown results tables are written, and run
directories that are not complete are listed as such instead of refused; a directory of run
directories (docs/measured/per-step-factor) gets a table of its own. In an existing FILE only
the blocks between `<!-- BEGIN generated ... -->` and `<!-- END generated -->` are rewritten (a
BEGIN line with `(compact)` gets the short table); a new FILE gets one block. The docs' tables:
  talus report docs/measured/* --markdown docs/validation.md --markdown README.md")]
pub struct Args {
    /// Run directories written by `talus run` (any mix of SPH and DEM); each must be complete.
    #[arg(required = true, value_name = "RUN_DIR")]
    pub runs: Vec<PathBuf>,
    /// Output directory for report.json, figures/ and index.html.
    #[arg(long, value_name = "DIR", default_value = "out/report")]
    pub out: PathBuf,
    /// Write the results tables (talus, theory, paper, status, build) into FILE's generated
    /// blocks instead of a report directory.
    #[arg(long, value_name = "FILE")]
    pub markdown: Vec<PathBuf>,
}

/// Run the report and print the path of index.html.
pub fn main(args: Args) -> Result<(), ReportError> {
    if !args.markdown.is_empty() {
        crate::markdown::write_files(&args.runs, &args.markdown)?;
        for f in &args.markdown {
            println!("{}", f.display());
        }
        return Ok(());
    }
    let o = crate::output::report_dirs(&args.runs, &args.out)?;
    for m in &o.report.missing {
        eprintln!("note: missing: {m}");
    }
    println!("{}", o.index_html.display());
    Ok(())
}
