//! Re-measure a finished SPH run with the current deposit rules (`sims::observables`), from
//! its last frame and `scene.toml`: for runs written before a rule changed.

use std::path::Path;

use talus_reports::records::vtu::{read_frame, read_pvd};
use talus_sims::observables::{deposit_profile, Deposit};
use talus_sims::scene::load_file;
use talus_sims::sim::ParticleView;
use talus_sims::sph::SphScene;

/// The deposit of SPH run `dir` measured on its last frame (positions only: the rules need
/// no more), and r_i [m].
pub fn remeasure_sph(dir: &Path) -> Result<(Deposit, f64), Box<dyn std::error::Error>> {
    let scene: SphScene = load_file(&dir.join("scene.toml"), &[])?;
    let (dx, r_i) = (scene.numerics.dx_m, scene.geometry.r_i_m);
    let last = read_pvd(dir)?
        .pop()
        .ok_or_else(|| format!("{}: frames.pvd lists no frame", dir.display()))?;
    let f = read_frame(&last.path)?;
    let position: Vec<[f64; 3]> = (0..f.x.len()).map(|i| [f.x[i], f.y[i], f.z[i]]).collect();
    let velocity = vec![[0.0; 3]; position.len()];
    let mass = vec![1.0; position.len()];
    let view = ParticleView {
        position: &position,
        velocity: &velocity,
        mass: &mass,
        radius: None,
        spacing_m: dx,
        layer_h: None,
        layer_v: None,
        plastic_strain: None,
        extra: Vec::new(),
    };
    let profile = deposit_profile(&view, r_i, dx);
    Ok((Deposit::from_view(&view, &profile)?, r_i))
}
