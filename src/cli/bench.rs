//! `talus bench sph|dem [--aspect A] [--steps N] [--threads N] [--json]`: solver throughput.
//! `bench dem` steps the LAMMPS peer's settled column (bench/lammps/) unless
//! `--generated-column` asks for a poured one; a missing column file is an error.

use std::path::PathBuf;

use talus_sims::dem::bench::BenchColumn;
use talus_sims::scene::common::{aspect_ratio_in_range, MAX_ASPECT_RATIO};
use talus_sims::scene::Method;
use talus_sims::sim::BenchOptions;

use super::CliResult;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Which solver: `sph` or `dem`.
    #[arg(value_parser = parse_method)]
    pub method: Method,
    /// Aspect ratio a = h_i / r_i of the benchmark column, in (0, 20] (default: 2 for
    /// `sph`; 0.55, the settled column's, for `dem`, which takes 0.55, 1 or 2).
    #[arg(long = "aspect")]
    pub aspect_ratio: Option<f64>,
    /// Time steps to time (after setup), at least 1.
    #[arg(long, default_value_t = 100)]
    pub steps: u64,
    /// Worker threads (0: all cores).
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// Print one JSON line of the result.
    #[arg(long)]
    pub json: bool,
    /// `dem`: the LAMMPS data file of the column to step (default: the repository's
    /// bench/lammps/settled_a0.55.data.gz, or $TALUS_DEM_BENCH_DATA).
    #[arg(long, value_name = "PATH", conflicts_with = "generated_column")]
    pub column: Option<PathBuf>,
    /// `dem`: pour a column by pluviation instead of reading the settled one (another
    /// packing: its rate does not compare with the LAMMPS peer's).
    #[arg(long)]
    pub generated_column: bool,
}

fn parse_method(s: &str) -> Result<Method, String> {
    match s {
        "sph" => Ok(Method::Sph),
        "dem" => Ok(Method::Dem),
        _ => Err(format!("`{s}`: expected `sph` or `dem`")),
    }
}

pub fn main(args: Args) -> CliResult {
    let aspect_ratio = args.aspect_ratio.unwrap_or(match args.method {
        Method::Sph => 2.0,
        Method::Dem => 0.55,
    });
    if !aspect_ratio_in_range(aspect_ratio) {
        return Err(format!(
            "--aspect {aspect_ratio}: expected a number in (0, {MAX_ASPECT_RATIO}]"
        )
        .into());
    }
    if args.method == Method::Sph && (args.column.is_some() || args.generated_column) {
        return Err("--column and --generated-column apply to `talus bench dem` only".into());
    }
    if args.steps == 0 {
        return Err("--steps 0: expected at least 1 step".into());
    }
    let threads = if args.threads == 0 {
        std::thread::available_parallelism().map_or(1, |n| n.get())
    } else {
        args.threads
    };
    let opts = BenchOptions {
        aspect_ratio,
        steps: args.steps,
        threads,
    };
    let result = match args.method {
        Method::Sph => talus_sims::sph::bench(&opts)?,
        Method::Dem => {
            let column = match (&args.column, args.generated_column) {
                (_, true) => BenchColumn::Generated,
                (Some(p), false) => {
                    BenchColumn::File(talus_sims::dem::bench::find_column(Some(p))?)
                }
                (None, false) => talus_sims::dem::bench::default_column(aspect_ratio)?,
            };
            talus_sims::dem::bench::bench_on(&opts, &column)?
        }
    };
    if args.json {
        println!("{}", serde_json::to_string(&result)?);
    } else {
        println!(
            "{}: {} particles, {} steps in {:.3} s on {} threads: {:.4e} particle-steps/s",
            result.method,
            result.particles,
            result.steps,
            result.seconds,
            result.threads,
            result.particle_steps_per_second
        );
    }
    Ok(())
}
