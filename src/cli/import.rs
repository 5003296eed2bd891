//! `talus import lammps --scene SCENE.toml DUMP... --out RUN_DIR`: LAMMPS dumps of a DEM
//! scene (as `talus export lammps` has LAMMPS write them) as a talus run directory
//! (`talus::lammps_import`), measured by talus's deposit rules, for `talus report`.

use std::path::PathBuf;

use talus::lammps_import;

use super::CliResult;

#[derive(clap::Args, Debug)]
#[command(after_help = "Example:
  talus import lammps --scene scenes/quick-dem-a0.55.toml out/lammps-a0.55/frames/dump.*.txt \\
      out/lammps-a0.55/final.dump --out runs/lammps-a0.55
  talus report runs/quick-dem-a0.55 runs/lammps-a0.55 --out report

The dumps (LAMMPS `dump custom` text, one snapshot per file or several) need the columns
id radius x y z vx vy vz (and, for the rotational energy and the frames' angular velocity,
omegax omegay omegaz; with mass, the masses are LAMMPS's, else rho 4/3 pi R^3 with the
scene's density). Step 0 must be among them. Time is step x the scene's dt [s]. Writes the
run directory of docs/run-directory.md (frames, history.csv, profile.csv, surface.csv,
summary.json with \"engine\": \"lammps\"; wall_seconds [s] and threads (MPI ranks) from --log, else 0)
and prints its summary line:
snapshots, t_f [s], h_f/r_i, (r_f - r_i)/r_i [-], the repose angle [deg], dE/E_Pi [-].")]
pub struct Args {
    #[command(subcommand)]
    pub engine: Engine,
}

#[derive(clap::Subcommand, Debug)]
pub enum Engine {
    /// LAMMPS `dump custom` text files.
    Lammps(LammpsArgs),
}

#[derive(clap::Args, Debug)]
pub struct LammpsArgs {
    /// The DEM scene the dumps were made from (its dt, walls, grain size and density).
    #[arg(long, value_name = "SCENE")]
    pub scene: PathBuf,
    /// The dump files, in any order (each step is read once).
    #[arg(required = true, num_args = 1..)]
    pub dumps: Vec<PathBuf>,
    /// The run directory to write (absent or empty, unless --force).
    #[arg(long, value_name = "RUN_DIR")]
    pub out: PathBuf,
    /// Override a scene value by its dotted path (repeatable), as for `talus run`.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// LAMMPS's log (log.lammps) of the run: its `Loop time` lines give summary.json's
    /// wall_seconds (their sum) and threads (the MPI ranks); without it both are 0.
    #[arg(long, value_name = "LOG")]
    pub log: Option<PathBuf>,
    /// Replace the files of a non-empty --out that holds a run directory.
    #[arg(long)]
    pub force: bool,
}

pub fn main(args: Args) -> CliResult {
    let Engine::Lammps(a) = args.engine;
    let (scene, name) = super::export::dem_scene(&a.scene, &a.sets)?;
    let snaps = lammps_import::snapshots(&a.dumps)?;
    let cost = a.log.as_deref().map(lammps_import::loop_time).transpose()?;
    let done = lammps_import::import(&scene, &name, &snaps, &a.out, a.force, cost)?;
    let s = &done.summary;
    println!(
        "{} snapshots, t_f = {:.4} s, h_f/r_i = {:.4}, (r_f - r_i)/r_i = {:.4}, alpha_r = {:.2} deg, dE/E_Pi = {:.4}: {}",
        done.snapshots,
        s.simulated_seconds,
        s.final_height_ratio,
        s.runout_ratio,
        s.repose_angle_deg,
        s.dissipated_energy_ratio,
        a.out.display()
    );
    Ok(())
}
