//! `talus scene --reference`: every scene key with its unit, default, valid range and
//! meaning, as the Markdown of docs/scenes.md (built from the code: `sims::scene::reference`).

use super::CliResult;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Print the Markdown reference of every SPH and DEM scene key (docs/scenes.md).
    #[arg(long, required = true)]
    pub reference: bool,
}

pub fn main(args: Args) -> CliResult {
    if args.reference {
        print!("{}", talus_sims::scene::reference::markdown());
    }
    Ok(())
}
