//! Column generation by pluviation (paper §2.2.3) and the on-disk packing cache.
//!
//! Protocol (the paper says only "free fall until equilibrium", so these are defaults): N_ins =
//! overfill × N grains, N from the target porosity, are placed on a jittered square lattice of
//! spacing 1.1 d_max inside the fixed cylinder of radius r_i, stacked upwards from the floor,
//! and rain down under gravity with the scene's contact law (deposition friction may differ).
//! The packing is settled once every grain had time to fall from the top of the lattice and the
//! kinetic energy (translational + rotational) is below `settle_ke_fraction` × the potential
//! energy. The top is then levelled: every grain whose centre lies above h_i − R/2 is removed
//! (R its radius) and the rest set at rest. Why there and not at the centre (z ≤ h_i) or the
//! top (z + R ≤ h_i): grains with centres spread below a cut z_c hold the solid volume of a
//! column levelled at z_c, while their tops (what the profile measures, highest top per bin,
//! `docs/run-directory.md`) reach z_c + R. A centre cut at h_i keeps the mass of π r_i² h_i but
//! leaves tops up to R above h_i (0.07 r_i for d = 0.8 mm: the measured h_f/r_i = 0.608 for a =
//! 0.55); a straightedge at h_i (z + R ≤ h_i) leaves the tops at h_i but takes half a grain
//! layer of mass off and, in a narrow centre bin, measured tops a full R low (0.495 r_i for d =
//! 0.6 mm). The cut at h_i − R/2 puts both the volume-equivalent height and the highest tops
//! within R/2 of h_i. The bulk porosity 1 − ΣV/(π r_i² h_i) then exceeds the interior one by
//! the wall and floor layers and about (1 − n) R / (2 h_i) from the top.

use super::grains::Grains;
use super::rng::{fnv1a64, SplitMix64};
use super::scene::DemScene;
use super::setup;
use super::solver::Solver;
use super::solver_state;
use super::vec3::V3;
use crate::output::checkpoint::{CheckpointReader, CheckpointWriter};
use crate::scene::common::GRAVITY;
use crate::sim::SetupError;
use crate::walls::{Cylinder, Motion};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

/// A settled column.
#[derive(Debug, Clone, PartialEq)]
pub struct Packing {
    pub pos: Vec<V3>,
    pub radius: Vec<f64>,
    /// Whether it came from the cache.
    pub from_cache: bool,
    /// Simulated settling time of the pluviation [s].
    pub settle_time_s: f64,
}

/// Where a pour stands, at each of its settle checks (every 200 steps): what a user watching a
/// pour of half an hour needs to see that it advances and how far it is from settling.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PourStatus {
    /// Grains poured (the overfilled count, before the top is levelled).
    pub grains: usize,
    /// Simulated time [s].
    pub time_s: f64,
    /// The pour cannot settle before this time [s]: 1.5 × the fall from the top of the lattice.
    pub t_fall_s: f64,
    /// E_k + E_rot [J].
    pub kinetic_j: f64,
    /// E_P above the floor [J].
    pub potential_j: f64,
    /// It settles once `time_s > t_fall_s` and E_k < this × E_P.
    pub settle_ke_fraction: f64,
    /// It fails past this simulated time [s].
    pub max_settle_time_s: f64,
}

impl PourStatus {
    /// Whether this check ends the pour (the product, not the ratio: the test of every
    /// earlier pour, so that no cached packing moves).
    pub fn settled(&self) -> bool {
        self.time_s > self.t_fall_s && self.kinetic_j < self.settle_ke_fraction * self.potential_j
    }

    /// One log line, `wall_s` seconds into the pour.
    pub fn line(&self, wall_s: f64) -> String {
        format!(
            "[pour {wall_s:>7.0} s] {} grains, t = {:.5} s simulated, E_k/E_P = {:.2e} \
             (settled once t > {:.4} s and E_k/E_P < {:.1e}; fails past t = {} s)",
            self.grains,
            self.time_s,
            self.kinetic_j / self.potential_j,
            self.t_fall_s,
            self.settle_ke_fraction,
            self.max_settle_time_s
        )
    }
}

/// Porosities of a column of radius `r_i`, height `h_i`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Porosity {
    /// 1 − Σ V_grain / (π r_i² h_i): includes the looser layers at the wall, the floor and
    /// the levelled top, so it exceeds the packing's own porosity in a column only a few
    /// grains across.
    pub bulk: f64,
    /// The packing's porosity (what PFC's measurement spheres report): the void fraction of
    /// the interior r < r_i − d̄, d̄ < z < h_i − d̄, from quasi-random points tested
    /// against the spheres (exact up to sampling, whatever the layering). NaN when that
    /// region is empty.
    pub interior: f64,
}

/// Most sample points of [`porosity`]'s interior estimate (bounds its cost).
const MAX_SAMPLES: f64 = 2.0e6;

pub fn porosity(pos: &[V3], radius: &[f64], r_i: f64, h_i: f64) -> Porosity {
    let vol = |r: f64| 4.0 / 3.0 * std::f64::consts::PI * r * r * r;
    let v_col = std::f64::consts::PI * r_i * r_i * h_i;
    let solid: f64 = radius.iter().map(|&r| vol(r)).sum();
    let d = 2.0 * radius.iter().sum::<f64>() / radius.len().max(1) as f64;
    Porosity {
        bulk: 1.0 - solid / v_col,
        interior: sampled_void_fraction(pos, radius, r_i - d, d, h_i - d),
    }
}

/// Void fraction of the cylinder r < `rs`, `z0` < z < `z1` from a regular grid of points
/// (about one per (d̄/8)³), each tested against the spheres of its 3×3×3 cell block.
fn sampled_void_fraction(pos: &[V3], radius: &[f64], rs: f64, z0: f64, z1: f64) -> f64 {
    let r_max = radius.iter().cloned().fold(0.0, f64::max);
    if rs <= 0.0 || z1 <= z0 || r_max <= 0.0 {
        return f64::NAN;
    }
    let v = std::f64::consts::PI * rs * rs * (z1 - z0);
    let d = 2.0 * radius.iter().sum::<f64>() / radius.len() as f64;
    let h = (d / 8.0).max((v / MAX_SAMPLES).cbrt());
    // Cells of edge 2 R_max over the box around the region (grains outside it ignored).
    let c = 2.0 * r_max;
    let lo = [-rs - c, -rs - c, z0 - c];
    let dims = [
        ((2.0 * rs + 2.0 * c) / c).ceil() as usize + 1,
        ((2.0 * rs + 2.0 * c) / c).ceil() as usize + 1,
        ((z1 - z0 + 2.0 * c) / c).ceil() as usize + 1,
    ];
    let cell = |p: &V3| -> Option<usize> {
        let mut k = [0usize; 3];
        for a in 0..3 {
            let f = ((p[a] - lo[a]) / c).floor();
            if f < 0.0 || f >= dims[a] as f64 {
                return None;
            }
            k[a] = f as usize;
        }
        Some((k[2] * dims[1] + k[1]) * dims[0] + k[0])
    };
    let n_cells = dims[0] * dims[1] * dims[2];
    let mut start = vec![0usize; n_cells + 1];
    for p in pos {
        if let Some(k) = cell(p) {
            start[k + 1] += 1;
        }
    }
    for k in 0..n_cells {
        start[k + 1] += start[k];
    }
    let mut fill = start.clone();
    let mut members = vec![0usize; start[n_cells]];
    for (i, p) in pos.iter().enumerate() {
        if let Some(k) = cell(p) {
            members[fill[k]] = i;
            fill[k] += 1;
        }
    }
    // Quasi-random points of the R3 sequence (Roberts 2018: additive recurrence with
    // 1/φ₃ᵏ, φ₃ the plastic number) over the box: low discrepancy, and unlike a regular grid
    // never commensurate with a lattice packing (no aliasing).
    let g = 1.220_744_084_605_759_5_f64;
    let alpha = [1.0 / g, 1.0 / (g * g), 1.0 / (g * g * g)];
    let n_box = (4.0 * rs * rs * (z1 - z0) / (h * h * h)).ceil() as u64;
    let (mut inside, mut total) = (0u64, 0u64);
    for m in 0..n_box {
        let u = |a: usize| (0.5 + m as f64 * alpha[a]).fract();
        let (x, y, z) = (
            rs * (2.0 * u(0) - 1.0),
            rs * (2.0 * u(1) - 1.0),
            z0 + (z1 - z0) * u(2),
        );
        if x * x + y * y >= rs * rs {
            continue;
        }
        total += 1;
        let k = [
            ((x - lo[0]) / c) as usize,
            ((y - lo[1]) / c) as usize,
            ((z - lo[2]) / c) as usize,
        ];
        let hit = (k[2] - 1..=k[2] + 1).any(|kz| {
            (k[1] - 1..=k[1] + 1).any(|ky| {
                (k[0] - 1..=k[0] + 1).any(|kx| {
                    let q = (kz * dims[1] + ky) * dims[0] + kx;
                    members[start[q]..start[q + 1]].iter().any(|&i| {
                        let p = pos[i];
                        let r = radius[i];
                        (p[0] - x).powi(2) + (p[1] - y).powi(2) + (p[2] - z).powi(2) < r * r
                    })
                })
            })
        });
        inside += hit as u64;
    }
    if total == 0 {
        return f64::NAN;
    }
    1.0 - inside as f64 / total as f64
}

/// Where a pour saves its state, so that an interrupted pour resumes instead of starting
/// again: `path` (`RUN_DIR/dem-pour-KEY.ckpt`), every `interval_s` of wall-clock time (0:
/// only when interrupted). The file is removed once the column has settled.
#[derive(Debug, Clone)]
pub struct PourCheckpoint {
    pub path: PathBuf,
    pub interval_s: f64,
    /// The packing's hash ([`cache_key`]), the checkpoint's scene hash: a pour checkpoint
    /// is read only by a pour of the same packing.
    pub hash: u64,
}

impl PourCheckpoint {
    /// The pour checkpoint of `s` in `run_dir`, at the scene's `output.checkpoint_interval_s`.
    pub fn in_run_dir(s: &DemScene, run_dir: &Path) -> Self {
        let hash = cache_hash(s);
        Self {
            path: run_dir.join(format!("dem-pour-{hash:016x}.ckpt")),
            interval_s: s.output.checkpoint_interval_s,
            hash,
        }
    }
}

/// Rain and settle the scene's column (no cache). `on_check` sees every settle check, the
/// last one (settled) included; it only reads, so it cannot change the packing's bits.
pub fn pluviate(
    s: &DemScene,
    interrupt: Option<&AtomicBool>,
    on_check: &mut dyn FnMut(&PourStatus),
) -> Result<Packing, SetupError> {
    pluviate_resumable(s, interrupt, on_check, None)
}

/// [`pluviate`], saving its state to `ckpt` (periodically, and when interrupted) and
/// continuing from it when it holds a pour of this scene. A resumed pour ends with the same
/// bits as one never stopped: the grains are inserted again from the seed, then the
/// solver's whole state is read over them ([`solver_state`]), at a settle check, where the
/// pour was stopped.
pub fn pluviate_resumable(
    s: &DemScene,
    interrupt: Option<&AtomicBool>,
    on_check: &mut dyn FnMut(&PourStatus),
    ckpt: Option<&PourCheckpoint>,
) -> Result<Packing, SetupError> {
    let pour = s.pour_scene();
    let s: &DemScene = &pour;
    let m = &s.material;
    let (r_i, h_i) = (s.geometry.r_i_m, s.geometry.h_i_m());
    let mut rng = SplitMix64::new(s.scene.seed);
    let n_ins = (s.packing.overfill * s.particle_count() as f64).ceil() as usize;
    let r_max = 0.5 * m.diameter_m * (1.0 + m.diameter_spread);
    let a = 2.2 * r_max;
    let jitter = 0.04 * m.diameter_m;
    let lim = r_i - r_max - jitter;
    let cells = (lim / a).floor() as i64;
    let mut layer: Vec<[f64; 2]> = Vec::new();
    for iy in -cells..=cells {
        for ix in -cells..=cells {
            let (x, y) = (ix as f64 * a, iy as f64 * a);
            if x * x + y * y <= lim * lim {
                layer.push([x, y]);
            }
        }
    }
    if layer.is_empty() {
        return Err(SetupError("the column is too narrow for one grain".into()));
    }
    let mut pos = Vec::with_capacity(n_ins);
    let mut radius = Vec::with_capacity(n_ins);
    let mut k = 0usize;
    while pos.len() < n_ins {
        let z = r_max + jitter + (k / layer.len()) as f64 * a;
        let [x, y] = layer[k % layer.len()];
        let mut j = || (2.0 * rng.uniform() - 1.0) * jitter;
        pos.push([x + j(), y + j(), z + j()]);
        radius.push(0.5 * m.diameter_m * (1.0 + m.diameter_spread * (2.0 * rng.uniform() - 1.0)));
        k += 1;
    }
    let z_top = pos.iter().map(|p| p[2]).fold(0.0, f64::max);
    let phi = s.packing.friction_deg.unwrap_or(m.friction_deg);
    let laws = setup::laws(s, phi);
    let grains = Grains::new(pos, radius, m.density_kg_per_m3, laws.torques());
    let wall = Cylinder {
        r0_m: r_i,
        motion: Motion::Radial { u_r_m_per_s: 0.0 },
    };
    let mut sol = Solver::new(
        grains,
        laws,
        wall,
        [0.0, 0.0, -GRAVITY],
        s.dt_s(),
        s.numerics.skin_fraction * m.diameter_m,
        setup::omega_factor(s),
        false,
    );
    if let Some(c) = ckpt {
        resume_pour(&mut sol, c);
    }
    // Every grain has had time to fall from the top and to bounce a few times.
    let t_fall = 1.5 * (2.0 * z_top / GRAVITY).sqrt();
    let check_every = 200u64;
    let mut last_save = std::time::Instant::now();
    loop {
        for _ in 0..check_every {
            sol.step()
                .map_err(|e| SetupError(format!("pluviation failed: {e}")))?;
        }
        // Three reductions over the grains (E_k, E_rot, E_P) per 200 steps of contact passes:
        // well under 1 % of the pour's cost.
        let ke = sol.kinetic_j() + sol.kinetic_rot_j().unwrap_or(0.0);
        let status = PourStatus {
            grains: sol.grains().pos.len(),
            time_s: sol.time,
            t_fall_s: t_fall,
            kinetic_j: ke,
            potential_j: sol.potential_j(),
            settle_ke_fraction: s.packing.settle_ke_fraction,
            max_settle_time_s: s.packing.max_settle_time_s,
        };
        on_check(&status);
        if status.settled() {
            break;
        }
        if sol.time > s.packing.max_settle_time_s {
            return Err(SetupError(format!(
                "pluviation did not settle within packing.max_settle_time_s = {} s (raise it, or packing.settle_ke_fraction)",
                s.packing.max_settle_time_s
            )));
        }
        // Saved after the settle check, so that a resumed pour goes on with the next steps
        // exactly as this one would have.
        if interrupt.is_some_and(|f| f.load(Ordering::Relaxed)) {
            let saved = match ckpt {
                Some(c) => {
                    save_pour(&sol, c)?;
                    format!("its state is saved in {}", c.path.display())
                }
                None => "the pour was not saved".into(),
            };
            return Err(SetupError(format!(
                "interrupted during the pour at t = {:.4} s simulated; {saved}",
                sol.time
            )));
        }
        if let Some(c) =
            ckpt.filter(|c| c.interval_s > 0.0 && last_save.elapsed().as_secs_f64() >= c.interval_s)
        {
            save_pour(&sol, c)?;
            last_save = std::time::Instant::now();
        }
    }
    if let Some(c) = ckpt {
        // Settled: the packing is what is kept now (cache and run directory).
        let _ = std::fs::remove_file(&c.path);
    }
    let g = sol.grains();
    let top = g
        .pos
        .iter()
        .zip(&g.radius)
        .map(|(p, r)| p[2] + r)
        .fold(0.0, f64::max);
    if top < h_i {
        return Err(SetupError(format!(
            "the settled bed ({top:.3e} m) is lower than h_i = {h_i:.3e} m: raise packing.overfill"
        )));
    }
    let keep: Vec<(V3, f64)> = g
        .pos
        .iter()
        .zip(&g.radius)
        .filter(|(p, r)| p[2] + 0.5 * *r <= h_i)
        .map(|(p, r)| (*p, *r))
        .collect();
    Ok(Packing {
        pos: keep.iter().map(|k| k.0).collect(),
        radius: keep.iter().map(|k| k.1).collect(),
        from_cache: false,
        settle_time_s: sol.time,
    })
}

/// Write the pour's state to `c.path` atomically (the checkpoints' format, keyed by the
/// packing's hash).
fn save_pour(sol: &Solver, c: &PourCheckpoint) -> Result<(), SetupError> {
    let mut w = CheckpointWriter::new();
    w.section("pour");
    solver_state::save(sol, &mut w);
    let bytes = w.finish(c.hash, sol.step);
    crate::output::write_atomic(&c.path, &bytes).map_err(|e| {
        SetupError(format!(
            "cannot write the pour checkpoint {}: {e}",
            c.path.display()
        ))
    })
}

/// Continue from the pour checkpoint at `c.path`, if there is one. One that cannot be used
/// (corrupt, or not this pour's) is reported, renamed `*.ckpt.corrupt`, and the pour starts
/// from the beginning: nothing but time is lost.
fn resume_pour(sol: &mut Solver, c: &PourCheckpoint) {
    let Ok(bytes) = std::fs::read(&c.path) else {
        return;
    };
    let loaded = CheckpointReader::open(&bytes, c.hash).and_then(|mut r| {
        r.section("pour")?;
        solver_state::load(sol, &mut r)
    });
    match loaded {
        Ok(()) => crate::note!(
            "resuming the pour from {} (t = {:.4} s simulated)",
            c.path.display(),
            sol.time
        ),
        Err(e) => {
            let aside = c.path.with_extension("ckpt.corrupt");
            let _ = std::fs::rename(&c.path, &aside);
            crate::note!(
                "warning: the pour checkpoint {} cannot be used ({e}; moved to {}): pouring from the start",
                c.path.display(),
                aside.display()
            );
        }
    }
}

/// Bump when the pluviation's bits or the file layout change (4: the DEM forces' summation
/// order changed with their direct scatter).
const CACHE_FORMAT: u32 = 4;
/// The file layout: [`CACHE_FORMAT`]'s, then an FNV-1a 64 checksum of all bytes before it
/// (the checkpoints' own), so that one flipped bit is found instead of run from. Files of
/// layout [`CACHE_FORMAT`] (no checksum) are still read.
const FILE_LAYOUT: u32 = 5;
const MAGIC: &[u8; 8] = b"TALUSDEM";

/// The hash of everything the packing depends on (the scene without the collapse-only
/// parts: wall motion, stop, output, energy, local damping and layer tags, name; nor the
/// pair list's skin, which never changes the bits: `sims/tests/dem_bench.rs`, the skin
/// test).
pub fn cache_key(s: &DemScene) -> String {
    format!("{:016x}", cache_hash(s))
}

/// [`cache_key`] as a number.
fn cache_hash(s: &DemScene) -> u64 {
    let mut k = s.pour_scene().into_owned();
    // A fixed value (an earlier default), so that no key moves with the default.
    k.numerics.skin_fraction = 0.2;
    k.wall = Default::default();
    k.stop = Default::default();
    k.output = Default::default();
    k.effects.energy = false;
    k.effects.local_damping = None;
    k.effects.layer_tags = None;
    k.scene.name = None;
    k.packing.cache = true;
    // The per-step factor was spelled "angular_velocity_factor" when these keys were made;
    // hash it by that name so that its packings keep their keys.
    let json = serde_json::to_string(&(CACHE_FORMAT, &k))
        .unwrap_or_default()
        .replace(
            "\"model\":\"angular_velocity_factor_per_step\"",
            "\"model\":\"angular_velocity_factor\"",
        );
    fnv1a64(json.as_bytes())
}

/// Where settled packings are cached, unless `given`: `$TALUS_CACHE`, else
/// `$XDG_CACHE_HOME/talus`, else `~/.cache/talus` (the XDG base-directory rule), else, with
/// no home directory, `talus-cache` in the system's temporary directory.
pub fn cache_dir(given: Option<&Path>) -> PathBuf {
    given.map(Path::to_path_buf).unwrap_or_else(|| {
        let var = |name| std::env::var_os(name).filter(|v| !v.is_empty());
        cache_dir_from(var("TALUS_CACHE"), var("XDG_CACHE_HOME"), var("HOME"))
    })
}

/// [`cache_dir`]'s rule on the variables' values. A relative `XDG_CACHE_HOME` is ignored, as
/// the XDG specification says.
fn cache_dir_from(
    talus_cache: Option<std::ffi::OsString>,
    xdg_cache_home: Option<std::ffi::OsString>,
    home: Option<std::ffi::OsString>,
) -> PathBuf {
    if let Some(c) = talus_cache {
        return PathBuf::from(c);
    }
    if let Some(x) = xdg_cache_home
        .map(PathBuf::from)
        .filter(|p| p.is_absolute())
    {
        return x.join("talus");
    }
    match home {
        Some(h) => PathBuf::from(h).join(".cache").join("talus"),
        None => std::env::temp_dir().join("talus-cache"),
    }
}

/// The scene's packing: the run directory's copy (`run_dir/dem-packing-KEY.bin`, written by an
/// earlier start of the same run), else the cache's (when `packing.cache`), else a fresh
/// pluviation, then stored in the cache (when `packing.cache`) and in the run directory.
/// The copy is what lets `talus run --resume` skip the pour from any working directory and
/// after the cache was cleared; the key in its name ties it to this scene's packing.
pub fn settled_column(
    s: &DemScene,
    dir: Option<&Path>,
    run_dir: Option<&Path>,
    interrupt: Option<&AtomicBool>,
    on_check: &mut dyn FnMut(&PourStatus),
) -> Result<Packing, SetupError> {
    let name = format!("dem-packing-{}.bin", cache_key(s));
    let copy = run_dir.map(|d| d.join(&name));
    if let Some(p) = copy.as_deref().and_then(read_or_set_aside) {
        return Ok(p);
    }
    if let Some(src) = &s.packing.source {
        // A column poured elsewhere: never poured nor cached here; the run directory keeps
        // its copy, so that `--resume` does not need the data file.
        let g = super::lammps::read_data(Path::new(src))?;
        super::lammps::check_column(s, &g)
            .map_err(|why| SetupError(format!("packing.source = {src}: {why}")))?;
        let p = Packing {
            pos: g.pos,
            radius: g.radius,
            from_cache: false,
            settle_time_s: 0.0,
        };
        if let Some(c) = &copy {
            write_cache(c, &p)?;
        }
        return Ok(p);
    }
    let path = s.packing.cache.then(|| cache_dir(dir).join(&name));
    let p = match path.as_deref().and_then(read_or_set_aside) {
        Some(p) => p,
        None => {
            let started = std::time::Instant::now();
            let mut last_status = None::<std::time::Instant>;
            let mut check = |st: &PourStatus| {
                on_check(st);
                // A pour of half an hour must show that it advances, --quiet or not.
                let due = last_status.is_none_or(|t| t.elapsed().as_secs_f64() >= 1.0);
                if let (Some(d), true) = (run_dir, due) {
                    crate::output::status::write_pour_progress(
                        d,
                        &st.line(started.elapsed().as_secs_f64()),
                    );
                    last_status = Some(std::time::Instant::now());
                }
            };
            let ckpt = run_dir.map(|d| PourCheckpoint::in_run_dir(s, d));
            let p = pluviate_resumable(s, interrupt, &mut check, ckpt.as_ref())?;
            if let Some(path) = &path {
                write_cache(path, &p)?;
            }
            p
        }
    };
    if let Some(c) = &copy {
        write_cache(c, &p)?;
    }
    Ok(p)
}

/// The packing at `path`; `None` when there is none, or when it fails its checks: then it
/// is reported on stderr and renamed `*.bin.corrupt`, and the caller pours again.
fn read_or_set_aside(path: &Path) -> Option<Packing> {
    if !path.exists() {
        return None;
    }
    match read_cache(path) {
        Ok(p) => Some(p),
        Err(e) => {
            let aside = path.with_extension("bin.corrupt");
            let _ = std::fs::rename(path, &aside);
            crate::note!("warning: {e}; moved to {}, pouring again", aside.display());
            None
        }
    }
}

fn write_cache(path: &Path, p: &Packing) -> Result<(), SetupError> {
    let err = |e: std::io::Error| SetupError(format!("cannot write cache {}: {e}", path.display()));
    if let Some(d) = path.parent() {
        std::fs::create_dir_all(d).map_err(err)?;
    }
    let mut b = Vec::with_capacity(36 + 32 * p.pos.len());
    b.extend_from_slice(MAGIC);
    b.extend_from_slice(&FILE_LAYOUT.to_le_bytes());
    b.extend_from_slice(&(p.pos.len() as u64).to_le_bytes());
    b.extend_from_slice(&p.settle_time_s.to_le_bytes());
    for (x, r) in p.pos.iter().zip(&p.radius) {
        for v in [x[0], x[1], x[2], *r] {
            b.extend_from_slice(&v.to_le_bytes());
        }
    }
    let sum = fnv1a64(&b);
    b.extend_from_slice(&sum.to_le_bytes());
    // The run directory's atomic write (fsynced, a dot-named temporary that readers skip):
    // a crash never leaves a half file under the final name, in the cache or in a run.
    crate::output::write_atomic(path, &b).map_err(err)
}

fn read_cache(path: &Path) -> Result<Packing, SetupError> {
    let bad = |why: &str| SetupError(format!("bad packing {} ({why})", path.display()));
    let b = std::fs::read(path).map_err(|_| bad("cannot read"))?;
    if b.len() < 28 || &b[..8] != MAGIC {
        return Err(bad("not a talus packing"));
    }
    let u32_at = |o: usize| u32::from_le_bytes(b[o..o + 4].try_into().unwrap());
    let u64_at = |o: usize| u64::from_le_bytes(b[o..o + 8].try_into().unwrap());
    let f64_at = |o: usize| f64::from_bits(u64_at(o));
    let sum_len = match u32_at(8) {
        FILE_LAYOUT => 8,
        CACHE_FORMAT => 0,
        _ => return Err(bad("other format version")),
    };
    let n = u64_at(12) as usize;
    let body = n.checked_mul(32).and_then(|x| x.checked_add(28));
    if body.and_then(|x| x.checked_add(sum_len)) != Some(b.len()) {
        return Err(bad("truncated or extended"));
    }
    if sum_len == 8 && fnv1a64(&b[..b.len() - 8]) != u64_at(b.len() - 8) {
        return Err(bad("checksum mismatch: the file is corrupt"));
    }
    let mut pos = Vec::with_capacity(n);
    let mut radius = Vec::with_capacity(n);
    for i in 0..n {
        let o = 28 + 32 * i;
        pos.push([f64_at(o), f64_at(o + 8), f64_at(o + 16)]);
        radius.push(f64_at(o + 24));
    }
    Ok(Packing {
        pos,
        radius,
        from_cache: true,
        settle_time_s: f64_at(20),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The key changes with what the packing depends on, not with the collapse's settings
    /// or the skin (the packing's bits do not depend on it).
    #[test]
    fn the_cache_is_the_users_cache_directory() {
        let os = |s: &str| Some(std::ffi::OsString::from(s));
        assert_eq!(
            cache_dir_from(os("/c"), os("/x"), os("/h")),
            PathBuf::from("/c")
        );
        assert_eq!(
            cache_dir_from(None, os("/x"), os("/h")),
            PathBuf::from("/x/talus")
        );
        assert_eq!(
            cache_dir_from(None, os("rel"), os("/h")),
            PathBuf::from("/h/.cache/talus")
        );
        assert_eq!(
            cache_dir_from(None, None, os("/h")),
            PathBuf::from("/h/.cache/talus")
        );
        assert!(cache_dir_from(None, None, None).is_absolute());
        assert_eq!(cache_dir(Some(Path::new("/g"))), PathBuf::from("/g"));
    }

    #[test]
    fn cache_key_ignores_the_collapse_and_the_skin() {
        let s: DemScene = toml::from_str(
            "[scene]\nmethod = \"dem\"\n[geometry]\naspect_ratio = 0.55\nr_i_m = 5.68e-3\n",
        )
        .unwrap();
        let key = cache_key(&s);
        let mut t = s.clone();
        t.numerics.skin_fraction = 0.3;
        t.stop.kinetic_energy_fraction = 1e-3;
        t.scene.name = Some("other".into());
        assert_eq!(cache_key(&t), key);
        t.material.diameter_m *= 1.01;
        assert_ne!(cache_key(&t), key);
        let mut u = s.clone();
        u.numerics.dt_factor *= 0.5;
        assert_ne!(cache_key(&u), key);
    }

    /// The packing made for paper-dem-a0.55 with the per-step factor, when that model was
    /// spelled "angular_velocity_factor", was cached as `dem-packing-1bc1f99287470174.bin`:
    /// the scene still finds it under either spelling.
    #[test]
    fn cache_key_survives_the_per_step_factors_new_name() {
        let scene = |model: &str| -> DemScene {
            toml::from_str(&format!(
                "[scene]\nmethod = \"dem\"\nseed = 1\n[geometry]\naspect_ratio = 0.55\nr_i_m = 0.00568\n\
                 [effects]\nrotational_resistance = {{ model = \"{model}\", factor = 0.95 }}\n\
                 [packing]\nfriction_deg = 9.0\n"
            ))
            .unwrap()
        };
        assert_eq!(
            cache_key(&scene("angular_velocity_factor")),
            "1bc1f99287470174"
        );
        assert_eq!(
            cache_key(&scene("angular_velocity_factor_per_step")),
            "1bc1f99287470174"
        );
    }

    /// The paper presets collapse with rolling friction but pour with the per-step factor, so
    /// they still find the packings their earlier runs poured (and docs/measured kept) under
    /// those runs' file names.
    #[test]
    fn paper_presets_keep_their_packings_keys() {
        for (text, key) in [
            (
                include_str!("../../../scenes/paper-dem-a0.55.toml"),
                "1bc1f99287470174",
            ),
            (
                include_str!("../../../scenes/paper-dem-a1.toml"),
                "bd0bb820aea12fa7",
            ),
            (
                include_str!("../../../scenes/paper-dem-a2.toml"),
                "b4050a4aeee6a00e",
            ),
        ] {
            let scene: DemScene = toml::from_str(text).unwrap();
            assert_eq!(cache_key(&scene), key);
        }
    }

    /// A pour's own rotational resistance is what the key sees: a scene that pours with X and
    /// collapses with Y shares the packing of the scene that does both with X.
    #[test]
    fn cache_key_follows_the_pours_rotational_resistance() {
        use crate::dem::RotationalResistance;
        let s: DemScene = toml::from_str(
            "[scene]\nmethod = \"dem\"\n[geometry]\naspect_ratio = 0.55\nr_i_m = 5.68e-3\n",
        )
        .unwrap();
        let mut t = s.clone();
        t.effects.rotational_resistance = RotationalResistance::AngularVelocityDecay {
            rate_per_s: Some(3e4),
            factor: None,
            reference_dt_s: None,
        };
        assert_ne!(cache_key(&t), cache_key(&s));
        t.packing.rotational_resistance = Some(s.effects.rotational_resistance);
        assert_eq!(cache_key(&t), cache_key(&s));
        assert_eq!(t.pour_scene().effects, s.effects);
    }

    /// The log line says where the pour stands, in the numbers the settle test uses.
    #[test]
    fn a_pour_status_line_states_the_settle_test() {
        let st = PourStatus {
            grains: 38_923,
            time_s: 0.0412,
            t_fall_s: 0.0525,
            kinetic_j: 2.5e-6,
            potential_j: 1.0e-3,
            settle_ke_fraction: 1e-6,
            max_settle_time_s: 1.0,
        };
        assert!(!st.settled());
        assert_eq!(
            st.line(12.4),
            "[pour      12 s] 38923 grains, t = 0.04120 s simulated, E_k/E_P = 2.50e-3 \
             (settled once t > 0.0525 s and E_k/E_P < 1.0e-6; fails past t = 1 s)"
        );
        let late = PourStatus {
            time_s: 0.06,
            kinetic_j: 0.9e-9,
            ..st
        };
        assert!(late.settled());
        assert!(!PourStatus {
            time_s: 0.05,
            ..late
        }
        .settled());
    }

    /// A simple-cubic lattice of touching spheres has solid fraction π/6 exactly, so its
    /// porosity is 1 − π/6 = 0.4764 (sampling error well below 0.005 at d/8 spacing over
    /// thousands of cells).
    #[test]
    fn sampled_porosity_of_a_cubic_lattice() {
        let (d, r_i, h_i) = (1.0e-3, 10.0e-3, 10.0e-3);
        let mut pos = Vec::new();
        for k in 0..10 {
            for j in -10..10 {
                for i in -10..10 {
                    pos.push([
                        (i as f64 + 0.5) * d,
                        (j as f64 + 0.5) * d,
                        (k as f64 + 0.5) * d,
                    ]);
                }
            }
        }
        let radius = vec![0.5 * d; pos.len()];
        let p = porosity(&pos, &radius, r_i, h_i);
        let exact = 1.0 - std::f64::consts::PI / 6.0;
        assert!((p.interior - exact).abs() < 5e-3, "{p:?} vs {exact}");
        // No grains: all void; a region too thin: NaN.
        assert!(sampled_void_fraction(&pos[..0], &radius[..0], 1.0, 0.0, 1.0).is_nan());
        assert!(porosity(&pos, &radius, r_i, 1.5 * d).interior.is_nan());
    }
}
