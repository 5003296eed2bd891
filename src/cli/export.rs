//! `talus export lammps SCENE.toml --out DIR [--set k=v]...`: a DEM scene as LAMMPS input
//! (`sims::dem::lammps_input`): the poured column (`column.data`, from `packing.source`, the
//! packing cache, or poured first), the input script `in.talus` with the same physics, and
//! `omega_decay.py` where the scene decays ω.

use std::path::{Path, PathBuf};

use talus_sims::dem::packing::settled_column;
use talus_sims::dem::{lammps_input, DemScene};
use talus_sims::scene::{Method, SceneSource};

use super::run::file_stem;
use super::CliResult;

#[derive(clap::Args, Debug)]
#[command(after_help = "Example:
  talus export lammps scenes/quick-dem-a0.55.toml --out out/lammps-a0.55
  cd out/lammps-a0.55 && mpirun -np 4 lmp -in in.talus
  talus import lammps --scene scenes/quick-dem-a0.55.toml frames/dump.*.txt final.dump --out runs/lammps-a0.55

Writes DIR/column.data (LAMMPS data file, atom_style sphere, SI units: id type diameter [m]
density [kg/m^3] x y z [m]), DIR/in.talus (the input script: its comments state how each of
talus's terms maps to LAMMPS's and what this LAMMPS version cannot do alike) and, for a
rotational resistance that decays omega, DIR/omega_decay.py (fix python/invoke; needs the
lammps Python module, Debian: python3-lammps). Prints the directory, the grain count, the
time step [s], the dump interval [steps] and the end time [s]. The LAMMPS run writes
DIR/frames/dump.STEP.txt at talus's frame cadence and DIR/final.dump at the end.")]
pub struct Args {
    #[command(subcommand)]
    pub engine: Engine,
}

#[derive(clap::Subcommand, Debug)]
pub enum Engine {
    /// LAMMPS (7 Jan 2022 or later, GRANULAR package): data file and input script.
    Lammps(LammpsArgs),
}

#[derive(clap::Args, Debug)]
pub struct LammpsArgs {
    /// The DEM scene file (TOML).
    pub scene: PathBuf,
    /// The directory to write (created if needed; its files of these names are replaced).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Override a scene value by its dotted path (repeatable), as for `talus run`.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
}

/// The DEM scene at `path` with `sets`, and its name (`[scene] name`, else the file stem);
/// an SPH scene is refused, naming the file and the field.
pub(crate) fn dem_scene(
    path: &Path,
    sets: &[String],
) -> Result<(DemScene, String), Box<dyn std::error::Error>> {
    let source = SceneSource::read(path, sets)?;
    if source.method()? != Method::Dem {
        return Err(format!(
            "{}: scene.method: LAMMPS runs DEM scenes (\"dem\"); this one is SPH",
            path.display()
        )
        .into());
    }
    let scene: DemScene = source.scene()?;
    let name = scene.scene.name.clone().unwrap_or_else(|| file_stem(path));
    Ok((scene, name))
}

pub fn main(args: Args) -> CliResult {
    let Engine::Lammps(a) = args.engine;
    let (scene, label) = dem_scene(&a.scene, &a.sets)?;
    let p = settled_column(&scene, None, None, None, &mut |_| {})?;
    let x = lammps_input::export(&scene, &p.pos, &p.radius, &label);
    std::fs::create_dir_all(&a.out)
        .map_err(|e| format!("{}: cannot create: {e}", a.out.display()))?;
    let write = |name: &str, text: &str| -> Result<(), String> {
        let path = a.out.join(name);
        talus_sims::output::write_atomic(&path, text.as_bytes())
            .map_err(|e| format!("{}: cannot write: {e}", path.display()))
    };
    write("column.data", &x.data)?;
    write("in.talus", &x.input)?;
    if let Some(py) = &x.python {
        write("omega_decay.py", py)?;
    }
    println!(
        "{}: {} grains, dt = {:.4e} s, a dump every {} steps, t_end = {:.4} s",
        a.out.display(),
        p.pos.len(),
        scene.dt_s(),
        x.dump_every,
        lammps_input::default_end_time_s(&scene)
    );
    Ok(())
}
