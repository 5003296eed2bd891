//! `talus reproduce [--quick | --paper] [--jobs N] --out DIR`: the theory, the preset sweep
//! (each run a separate `talus run` process, `--jobs` at a time, complete runs skipped so an
//! interrupted sweep resumes) and the report, ending with the path of index.html.
//! `--shard K/N` runs only the K-th of N shares of the sweep (one node of a cluster; no
//! report: the last `talus reproduce` without `--shard`, which finds every run complete,
//! writes it); `--list` runs nothing and prints one self-contained `talus run` command per
//! run (docs/cluster.md).

use std::path::{Path, PathBuf};

use talus_reports::sweep::{self, Job, Outcome, Runner};

use super::spawn::{print_event, TalusProcess};
use super::CliResult;

#[derive(clap::Args, Debug)]
#[command(after_help = "Examples:
  talus reproduce --quick --jobs 2 --out out/reproduce
  talus reproduce --paper --shard 3/8 --out /shared/paper     (node 3 of 8)
  talus reproduce --paper --out /shared/paper                 (then: the report)
  talus reproduce --paper --list --out /shared/paper          (the commands, one per run)

Prints (stderr) the theory's d/V^(1/3) law, one line per run as it starts and ends, and
(stdout) the path of the report's index.html. With --shard K/N: runs K, K+N, K+2N, ... of
the sweep (in the order --list prints), writes theory.json and no report. With --list:
writes DIR/scenes/NAME.toml and prints `talus run DIR/scenes/NAME.toml --out DIR/runs/NAME`
per run (absolute paths, this executable), runs nothing. See docs/cluster.md for a Slurm
array over the shards.")]
pub struct Args {
    /// Small, fast presets (the default): a few minutes on 2 cores.
    #[arg(long, conflicts_with = "paper")]
    pub quick: bool,
    /// The paper's resolutions (hours to days: see `talus check` on each preset).
    #[arg(long)]
    pub paper: bool,
    /// Runs at a time; each gets (available cores / N) threads, at least 1.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=64))]
    pub jobs: u32,
    /// Output directory: runs/, scenes/, logs/, theory.json and report/.
    #[arg(long, value_name = "DIR", default_value = "out/reproduce")]
    pub out: PathBuf,
    /// Run only the K-th of N shares of the sweep (1 ≤ K ≤ N), and write no report.
    #[arg(long, value_name = "K/N", value_parser = sweep::parse_shard)]
    pub shard: Option<(usize, usize)>,
    /// Print one `talus run` command per run of the sweep (of the share, with --shard) and
    /// run nothing.
    #[arg(long)]
    pub list: bool,
}

/// One self-contained command per job: `EXE run SCENE --out RUN_DIR`, every path absolute
/// and shell-quoted, the scene files written to `out/scenes/`.
fn list(jobs: &[Job], out: &Path) -> CliResult {
    let scenes = out.join("scenes");
    std::fs::create_dir_all(&scenes)
        .map_err(|e| format!("{}: cannot create: {e}", scenes.display()))?;
    let out = std::fs::canonicalize(out)
        .map_err(|e| format!("{}: cannot resolve: {e}", out.display()))?;
    let exe = std::env::current_exe()?;
    let q = talus_sims::runner::run::shell_quote;
    for job in jobs {
        let (scene, run_dir) = sweep::job_paths(job, &out);
        std::fs::write(&scene, &job.toml)
            .map_err(|e| format!("{}: cannot write: {e}", scene.display()))?;
        println!("{} run {} --out {}", q(&exe), q(&scene), q(&run_dir));
    }
    Ok(())
}

/// The embedded preset scenes, (name, TOML): `scenes/quick-*.toml` or `scenes/paper-*.toml`.
fn presets(paper: bool) -> Vec<(String, String)> {
    let set = if paper {
        talus_sims::presets::paper()
    } else {
        talus_sims::presets::quick()
    };
    set.iter()
        .map(|(n, t)| (n.to_string(), t.to_string()))
        .collect()
}

/// Presets need no `--set`: a [`TalusProcess`] run as it is.
struct PresetRunner(TalusProcess);

impl Runner for PresetRunner {
    fn run(&self, scene: &Path, run_dir: &Path, log: &Path) -> Result<(), String> {
        self.0.run(scene, &[], run_dir, log)
    }
}

/// The theory step: the deposit at the paper's aspect ratios and the d/V^(1/3) law.
fn theory(out: &Path) -> CliResult {
    let t = talus_reports::report::theory_report(talus_reports::report::PAPER_A_RANGE, 25.0, 100)?;
    let law = &t.d_over_cbrt_v_law;
    talus_sims::note!(
        "theory (α_r = 25°): a_t = {:.3}; d/V^(1/3) ≈ {:.3} a^{:.3} (R² = {:.4}) over a ∈ [0.55, 5.5]; paper: 0.9 a^0.55, R² 0.99",
        t.a_t, law.k, law.n, law.r_squared
    );
    let table: Vec<_> = [0.55, 1.0, 2.0, 5.5]
        .iter()
        .map(|&a| talus_theory::predict(a, 25.0))
        .collect::<Result<_, _>>()?;
    let json = serde_json::json!({ "fit": t, "predictions": table });
    let path = out.join("theory.json");
    std::fs::write(&path, serde_json::to_string_pretty(&json)? + "\n")
        .map_err(|e| format!("{}: cannot write: {e}", path.display()))?;
    Ok(())
}

pub fn main(args: Args) -> CliResult {
    std::fs::create_dir_all(&args.out)
        .map_err(|e| format!("{}: cannot create: {e}", args.out.display()))?;
    let mut jobs: Vec<Job> = presets(args.paper)
        .into_iter()
        .map(|(name, toml)| Job { name, toml })
        .collect();
    if let Some((k, n)) = args.shard {
        jobs = sweep::shard(&jobs, k, n);
    }
    if args.list {
        return list(&jobs, &args.out);
    }
    theory(&args.out)?;
    let parallel = args.jobs as usize;
    let runner = PresetRunner(TalusProcess::for_jobs(parallel)?);
    talus_sims::note!(
        "sweep: {} {} presets, {parallel} at a time, {} threads each, into {}",
        jobs.len(),
        if args.paper { "paper" } else { "quick" },
        runner.0.threads,
        args.out.join("runs").display()
    );
    let results = sweep::sweep(&jobs, &args.out, parallel, &runner, &mut print_event)?;
    let failed = results
        .iter()
        .filter(|r| matches!(r.outcome, Outcome::Failed(_)))
        .count();
    if let Some((k, n)) = args.shard {
        talus_sims::note!(
            "shard {k}/{n}: {} of {} runs complete; once every shard is done, `talus reproduce{} --out {}` \
             (it finds them complete and runs nothing) writes the report",
            results.len() - failed,
            results.len(),
            if args.paper { " --paper" } else { "" },
            args.out.display()
        );
        return if failed == 0 {
            Ok(())
        } else {
            Err(format!(
                "shard {k}/{n}: {failed} runs did not complete (logs in {})",
                args.out.join("logs").display()
            )
            .into())
        };
    }
    let o = sweep::report_sweep(&results, &args.out)?;
    println!("{}", o.index_html.display());
    if o.report.missing.is_empty() {
        Ok(())
    } else {
        for m in &o.report.missing {
            talus_sims::note!("missing: {m}");
        }
        Err(format!(
            "the report at {} is incomplete: {failed} of {} runs did not complete (its missing parts are marked in the page)",
            o.index_html.display(),
            results.len()
        )
        .into())
    }
}
