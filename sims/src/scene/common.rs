//! Scene sections shared by SPH and DEM: `[scene]`, `[geometry]`, `[wall]`, `[stop]`, `[output]`.

use serde::{Deserialize, Serialize};

/// Gravity g [m/s²], along −z, of every solver in this crate: the theory crate's
/// [`talus_theory::G`] = 9.81 (standard gravity, 9.80665 m/s², to three figures), so the
/// simulations and the theory's wall speed (Eq. 19) and energies (Eqs. 25–26) share one value.
pub const GRAVITY: f64 = talus_theory::G;

/// A validation failure of one field, before the loader adds file, line and column.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field} = {value}: expected {expected}")]
pub struct FieldError {
    /// Dotted TOML path, e.g. `material.poisson_ratio`.
    pub field: String,
    /// The offending value as written.
    pub value: String,
    /// The valid range or set, e.g. `a number in (0, 0.5)`.
    pub expected: String,
}

impl FieldError {
    pub fn new(field: &str, value: impl ToString, expected: &str) -> Self {
        let mut value = value.to_string();
        // A float's Display writes 1e-300 with 300 digits: shorten it, exactly.
        if let Some(x) = value.parse::<f64>().ok().filter(|_| value.len() > 24) {
            value = crate::output::number::f64_text(x);
        }
        Self {
            field: field.to_string(),
            value,
            expected: expected.to_string(),
        }
    }
}

// The range checks every spec's validation is written with.

/// `Ok` if `ok`, else the error naming `field`, its `value` and the valid range `expected`.
pub fn check(
    ok: bool,
    field: &str,
    value: impl ToString,
    expected: &str,
) -> Result<(), FieldError> {
    if ok {
        Ok(())
    } else {
        Err(FieldError::new(field, value, expected))
    }
}

/// `v` is a finite number > 0.
pub fn finite_pos(v: f64) -> bool {
    v.is_finite() && v > 0.0
}

/// `v` is a finite number ≥ 0.
pub fn finite_nonneg(v: f64) -> bool {
    v.is_finite() && v >= 0.0
}

/// [`check`] that `v` is a finite number > 0.
pub fn positive(field: &str, v: f64) -> Result<(), FieldError> {
    check(finite_pos(v), field, v, "a finite number > 0")
}

/// [`check`] that `v` is finite and in [lo, hi].
pub fn in_range(field: &str, v: f64, lo: f64, hi: f64, expected: &str) -> Result<(), FieldError> {
    check(v >= lo && v <= hi && v.is_finite(), field, v, expected)
}

/// Which solver a scene runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    Sph,
    Dem,
}

impl Method {
    pub fn as_str(self) -> &'static str {
        match self {
            Method::Sph => "sph",
            Method::Dem => "dem",
        }
    }
}

/// `[scene]`: what is run and with which seed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneHeader {
    /// `"sph"` or `"dem"`.
    pub method: Method,
    /// Human-readable name; defaults to the file stem.
    #[serde(default)]
    pub name: Option<String>,
    /// Seed of every random choice (DEM pluviation, jitter). Same seed, same bits.
    #[serde(default)]
    pub seed: u64,
    /// What the scene's shortcuts cost, measured (the quick presets): the deposit of the same
    /// column without them. `talus run` and `talus report` print each result of the scene
    /// beside it. A `--set` of any key but `[output]`, `scene.name` and the reference's own
    /// drops it, since it was measured for the scene as written.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference: Option<ReferenceSpec>,
}

/// `[scene.reference]`: the same column without the scene's shortcuts, as measured.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceSpec {
    /// The `--set` arguments that undo the scene's shortcuts (e.g.
    /// `"material.bulk_modulus_pa=5e6"`). The table states the measured deposit of the scene
    /// as written, which `talus run` and `talus report` print beside each result: a `--set`
    /// of any key but `[output]`, `scene.name` and the reference's own drops it.
    pub overrides: Vec<String>,
    /// Where the measured pair of runs is kept (a directory of the repository).
    pub measured_in: String,
    /// α_r of the reference run.
    pub repose_deg: f64,
    /// h_f/r_i of the reference run.
    pub final_height_ratio: f64,
    /// (r_f − r_i)/r_i of the reference run.
    pub runout_ratio: f64,
}

impl ReferenceSpec {
    pub fn check(&self) -> Result<(), FieldError> {
        let f = "scene.reference";
        check(
            !self.overrides.is_empty(),
            &format!("{f}.overrides"),
            "[]",
            "one `key.path=value` or more: the shortcuts the reference run undid",
        )?;
        for o in &self.overrides {
            let key = o.split_once('=').map(|(k, _)| k.trim());
            check(
                key.is_some_and(|k| !k.is_empty() && !k.starts_with("output.")),
                &format!("{f}.overrides"),
                o,
                "`key.path=value` of a key outside [output] (as `--set` takes it)",
            )?;
        }
        check(
            !self.measured_in.trim().is_empty(),
            &format!("{f}.measured_in"),
            "\"\"",
            "the directory where the measured runs are kept",
        )?;
        check(
            self.repose_deg > 0.0 && self.repose_deg < 90.0,
            &format!("{f}.repose_deg"),
            self.repose_deg,
            "an angle in (0, 90) [°]",
        )?;
        positive(&format!("{f}.final_height_ratio"), self.final_height_ratio)?;
        check(
            finite_nonneg(self.runout_ratio),
            &format!("{f}.runout_ratio"),
            self.runout_ratio,
            "a finite number ≥ 0",
        )
    }
}

/// `[geometry]`: the initial column.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeometrySpec {
    /// Initial aspect ratio a = h_i / r_i, in (0, 20].
    pub aspect_ratio: f64,
    /// Initial column radius r_i [m] (paper: 0.0498 SPH, 0.00568 DEM).
    pub r_i_m: f64,
}

impl GeometrySpec {
    /// Initial height h_i = a r_i [m].
    pub fn h_i_m(&self) -> f64 {
        self.aspect_ratio * self.r_i_m
    }

    /// The Midi number of Eq. 19, I = u_r d_p / (r_i √(g h_i)), of this column for a wall
    /// speed `u_r` [m/s] and particle size `d_p` [m].
    pub fn midi_number(&self, u_r: f64, d_p: f64) -> f64 {
        talus_theory::midi_number(u_r, d_p, self.r_i_m, self.h_i_m(), GRAVITY)
    }

    /// How long a released column flows [s]: Lube et al. (2004) report that it stops after
    /// t_∞ ≈ 3 √(h_i/g). Every method's cost estimate for `release` [U].
    pub fn release_duration_s(&self) -> f64 {
        3.0 * (self.h_i_m() / GRAVITY).sqrt()
    }

    /// Check the ranges of `[geometry]`: a in (0, [`MAX_ASPECT_RATIO`]], r_i > 0.
    pub fn check(&self) -> Result<(), FieldError> {
        let a = self.aspect_ratio;
        if !aspect_ratio_in_range(a) {
            return Err(FieldError::new(
                "geometry.aspect_ratio",
                a,
                &format!("a number in (0, {MAX_ASPECT_RATIO}]"),
            ));
        }
        let r = self.r_i_m;
        if !finite_pos(r) {
            return Err(FieldError::new("geometry.r_i_m", r, "a radius > 0 [m]"));
        }
        Ok(())
    }
}

/// The tallest column a scene (or `talus bench --aspect`) may ask for, a = h_i / r_i (the
/// paper's go to 5.5).
pub const MAX_ASPECT_RATIO: f64 = 20.0;

/// Whether `a` is an aspect ratio a scene may have: in (0, [`MAX_ASPECT_RATIO`]].
pub fn aspect_ratio_in_range(a: f64) -> bool {
    a > 0.0 && a <= MAX_ASPECT_RATIO
}

/// How the cylindrical wall moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WallMotion {
    /// Quasi-static: the wall expands radially at u_r (paper §2.3).
    #[default]
    Radial,
    /// Dynamic: the wall is removed at t = 0 (Lube et al. 2004, Lajeunesse et al. 2004).
    Release,
}

/// `[wall]`: the cylinder's motion. For `radial`, give `u_r_m_per_s` directly or a Midi
/// number (Eq. 19, default 1e-3) from which u_r = I r_i √(g h_i) / d_p.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallSpec {
    #[serde(default)]
    pub motion: WallMotion,
    /// Midi (inertial) number I of Eq. 19; used when `u_r_m_per_s` is absent. Default 1e-3.
    #[serde(default)]
    pub midi_number: Option<f64>,
    /// Radial wall speed u_r [m/s]; overrides `midi_number`.
    #[serde(default)]
    pub u_r_m_per_s: Option<f64>,
    /// Particle size d_p in Eq. 19 [m]; default: SPH Δx, DEM grain diameter.
    #[serde(default)]
    pub midi_grain_size_m: Option<f64>,
}

impl Default for WallSpec {
    fn default() -> Self {
        Self {
            motion: WallMotion::Radial,
            midi_number: None,
            u_r_m_per_s: None,
            midi_grain_size_m: None,
        }
    }
}

/// I when `[wall]` gives neither a speed nor a Midi number: the paper's quasi-static wall.
pub const DEFAULT_MIDI_NUMBER: f64 = 1e-3;

impl WallSpec {
    /// I as given, else [`DEFAULT_MIDI_NUMBER`].
    pub fn midi_number_or_default(&self) -> f64 {
        self.midi_number.unwrap_or(DEFAULT_MIDI_NUMBER)
    }

    /// The wall speed u_r [m/s]: 0 for `release`; `u_r_m_per_s` where given; else Eq. 19
    /// solved for it, u_r = I r_i √(g h_i) / d_p, at [`Self::midi_number_or_default`] for
    /// the column `g` and particle size `d_p` [m].
    pub fn speed_m_per_s(&self, g: &GeometrySpec, d_p: f64) -> f64 {
        if self.motion == WallMotion::Release {
            return 0.0;
        }
        if let Some(u) = self.u_r_m_per_s {
            return u;
        }
        talus_theory::wall_speed_from_midi(
            self.midi_number_or_default(),
            d_p,
            g.r_i_m,
            g.h_i_m(),
            GRAVITY,
        )
    }

    /// How long the collapse lasts, for every method's cost estimate [s]: the wall's travel
    /// at [`Self::speed_m_per_s`] from r_i to the theory's runout at α_r = 25° (Eqs. 21b and
    /// 22b), or for `release` [`GeometrySpec::release_duration_s`] [U].
    pub fn collapse_duration_s(&self, g: &GeometrySpec, d_p: f64) -> f64 {
        match self.motion {
            WallMotion::Radial => {
                let runout = talus_theory::cone_runout_ratio(g.aspect_ratio, 25.0) - 1.0;
                runout * g.r_i_m / self.speed_m_per_s(g, d_p).max(f64::MIN_POSITIVE)
            }
            WallMotion::Release => g.release_duration_s(),
        }
    }

    /// Check the ranges of `[wall]` every method shares: u_r > 0, I in (0, 1], d_p > 0 (a
    /// method may bound u_r further before it calls this).
    pub fn check(&self) -> Result<(), FieldError> {
        let pos = finite_pos;
        if let Some(u) = self.u_r_m_per_s {
            if !pos(u) {
                return Err(FieldError::new(
                    "wall.u_r_m_per_s",
                    u,
                    "a speed > 0 [m/s] (a wall that does not move never lets the column go; \
                     wall.motion = \"release\" removes it at t = 0)",
                ));
            }
        }
        if let Some(i) = self.midi_number {
            if !(pos(i) && i <= 1.0) {
                return Err(FieldError::new("wall.midi_number", i, "I in (0, 1]"));
            }
        }
        if let Some(d) = self.midi_grain_size_m {
            if !pos(d) {
                return Err(FieldError::new(
                    "wall.midi_grain_size_m",
                    d,
                    "a size > 0 [m]",
                ));
            }
        }
        Ok(())
    }
}

/// `[stop]`: the §3.1 stop rule (no wall contact and the deposit at rest) and safety limits.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StopSpec {
    /// "At rest": kinetic energy below this fraction of the initial potential energy E_Pi.
    pub kinetic_energy_fraction: f64,
    /// "At rest" also needs the deposit to have stopped creeping: the potential energy it
    /// released over the hold, extrapolated at that rate over the whole run so far, must be
    /// at most this fraction of all it has released, E_Pi − E_P. Scale-free, so one value
    /// serves every method and size. Left out of scene.toml when default, so it does not
    /// change packing-cache keys or the scene hash of older checkpoints.
    #[serde(skip_serializing_if = "is_default_creep_fraction")]
    pub creep_fraction: f64,
    /// How long the rest conditions must hold before the run stops [s]. Default: the
    /// column's free-fall time √(2 h_i / g).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hold_time_s: Option<f64>,
    /// Give up (status "failed") after this much simulated time [s], if set.
    pub max_time_s: Option<f64>,
    /// Give up (status "failed") after this many steps, if set.
    pub max_steps: Option<u64>,
}

impl Default for StopSpec {
    fn default() -> Self {
        Self {
            kinetic_energy_fraction: 1e-6,
            creep_fraction: DEFAULT_CREEP_FRACTION,
            hold_time_s: None,
            max_time_s: None,
            max_steps: None,
        }
    }
}

/// Default `[stop] creep_fraction`: the present creep, kept up for as long again as the
/// run has lasted, would add at most 5 % to the energy the collapse has released.
pub const DEFAULT_CREEP_FRACTION: f64 = 0.05;

fn is_default_creep_fraction(x: &f64) -> bool {
    x.to_bits() == DEFAULT_CREEP_FRACTION.to_bits()
}

/// `[output]`: what is written and how often.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OutputSpec {
    /// Number of VTU frames, evenly spaced in t_n (first at t_n = 0, last at t_n = 1).
    pub frames: u32,
    /// Rows of history.csv over the run (probe cadence).
    pub history_rows: u32,
    /// Wall-clock seconds between two checkpoints (`talus run --resume`), in [0, 1e7];
    /// 0 = none during the run (the one at the stop is still written). Default 600.
    /// Left out of scene.toml when default, so it does not change packing-cache keys.
    #[serde(skip_serializing_if = "is_default_checkpoint_interval")]
    pub checkpoint_interval_s: f64,
    /// Also a checkpoint every this many steps (≥ 1; deterministic, for tests and
    /// short runs). Default: none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub checkpoint_every_steps: Option<u64>,
    /// How the VTU frames store their arrays: `"binary"` (default: base64 of the raw
    /// little-endian values, about a third of the text's size) or `"ascii"` (text, every
    /// value in its shortest round-trip form). Left out of scene.toml when default.
    #[serde(skip_serializing_if = "VtuFormat::is_binary")]
    pub vtu_format: VtuFormat,
}

/// `[output] vtu_format`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum VtuFormat {
    #[default]
    Binary,
    Ascii,
}

impl VtuFormat {
    fn is_binary(&self) -> bool {
        *self == VtuFormat::Binary
    }
}

/// Default `[output] checkpoint_interval_s`: ten minutes of wall-clock time.
pub const DEFAULT_CHECKPOINT_INTERVAL_S: f64 = 600.0;

fn is_default_checkpoint_interval(x: &f64) -> bool {
    x.to_bits() == DEFAULT_CHECKPOINT_INTERVAL_S.to_bits()
}

impl Default for OutputSpec {
    fn default() -> Self {
        Self {
            frames: 11,
            history_rows: 400,
            checkpoint_interval_s: DEFAULT_CHECKPOINT_INTERVAL_S,
            checkpoint_every_steps: None,
            vtu_format: VtuFormat::Binary,
        }
    }
}

/// What every method's scene provides to the loader, the runner and `talus check`.
///
/// Implemented by `sph::SphScene` and `dem::DemScene`. `validate` does every range check
/// once, with the physical meaning of each field, and reports the first failure with its
/// dotted path; the loader adds file, line and column.
pub trait SceneSpec: serde::de::DeserializeOwned + Serialize + Clone + Send + Sync {
    fn header(&self) -> &SceneHeader;
    fn geometry(&self) -> &GeometrySpec;
    fn wall(&self) -> &WallSpec;
    fn stop(&self) -> &StopSpec;
    fn output(&self) -> &OutputSpec;
    fn validate(&self) -> Result<(), FieldError>;
    /// Make the scene's relative file paths relative to `scene_dir`, the directory of the
    /// scene file (before validation, so that the scene as run names them absolutely when
    /// the file was named so, whatever the working directory of a later `--resume`).
    fn resolve_paths(&mut self, _scene_dir: &std::path::Path) {}
    /// What the run will cost, before paying for it (`talus check --json`).
    fn estimate(&self) -> CostEstimate;
    /// Method-specific derived quantities that `talus check` reports beside the cost, as
    /// (JSON key with its unit, value).
    fn derived(&self) -> Vec<(&'static str, f64)> {
        Vec::new()
    }
    /// Valid but questionable choices, each naming its field, for `talus check` to warn of.
    fn warnings(&self) -> Vec<String> {
        Vec::new()
    }
}

/// The `[wall]`, `[stop]` and `[output]` rules every method shares, checked by the loader
/// after the method's own [`SceneSpec::validate`] (so a method may be stricter first).
pub fn validate_common<S: SceneSpec>(s: &S) -> Result<(), FieldError> {
    let pos = finite_pos;
    if let Some(r) = &s.header().reference {
        r.check()?;
    }
    let w = s.wall();
    w.check()?;
    if let (Some(u), Some(i)) = (w.u_r_m_per_s, w.midi_number) {
        return Err(FieldError::new(
            "wall.u_r_m_per_s",
            u,
            &format!(
                "no speed together with wall.midi_number = {i}: give one of them (u_r, or I from which Eq. 19 gives u_r)"
            ),
        ));
    }
    // A Midi number with `release` is only unused (a preset may keep it for a radial
    // variant), but a speed given for a wall that does not move is a contradiction.
    if let (WallMotion::Release, Some(u)) = (w.motion, w.u_r_m_per_s) {
        return Err(FieldError::new(
            "wall.u_r_m_per_s",
            u,
            "none with wall.motion = \"release\" (the wall is removed at t = 0, it has no speed)",
        ));
    }
    let st = s.stop();
    let f = st.kinetic_energy_fraction;
    if !(pos(f) && f < 1.0) {
        return Err(FieldError::new(
            "stop.kinetic_energy_fraction",
            f,
            "a fraction in (0, 1)",
        ));
    }
    let f = st.creep_fraction;
    if !(pos(f) && f <= 1.0) {
        return Err(FieldError::new(
            "stop.creep_fraction",
            f,
            "a fraction in (0, 1]",
        ));
    }
    if let Some(t) = st.hold_time_s {
        if !pos(t) {
            return Err(FieldError::new("stop.hold_time_s", t, "a time > 0 [s]"));
        }
    }
    if let Some(t) = st.max_time_s {
        if !pos(t) {
            return Err(FieldError::new("stop.max_time_s", t, "a time > 0 [s]"));
        }
    }
    if let (Some(hold), Some(max)) = (st.hold_time_s, st.max_time_s) {
        if hold > max {
            return Err(FieldError::new(
                "stop.hold_time_s",
                hold,
                &format!("a time <= stop.max_time_s = {max} [s] (the rest must hold before the run gives up)"),
            ));
        }
    }
    if let Some(n) = st.max_steps {
        if !(1..=MAX_STEPS).contains(&n) {
            return Err(FieldError::new(
                "stop.max_steps",
                n,
                &format!("an integer in [1, {MAX_STEPS:.0e}]"),
            ));
        }
    }
    let o = s.output();
    if o.frames > 100_000 {
        return Err(FieldError::new(
            "output.frames",
            o.frames,
            "an integer in [0, 100000]",
        ));
    }
    if o.history_rows > 10_000_000 {
        return Err(FieldError::new(
            "output.history_rows",
            o.history_rows,
            "an integer in [0, 10000000]",
        ));
    }
    let c = o.checkpoint_interval_s;
    if !(c.is_finite() && (0.0..=1e7).contains(&c)) {
        return Err(FieldError::new(
            "output.checkpoint_interval_s",
            c,
            "wall-clock seconds in [0, 1e7] (0: no checkpoints during the run)",
        ));
    }
    if let Some(n) = o.checkpoint_every_steps {
        if !(1..=MAX_STEPS).contains(&n) {
            return Err(FieldError::new(
                "output.checkpoint_every_steps",
                n,
                &format!("an integer in [1, {MAX_STEPS:.0e}] (leave it out for none)"),
            ));
        }
    }
    let e = s.estimate();
    if e.midi_number > 1.0 {
        let (field, value) = match w.u_r_m_per_s {
            Some(u) => ("wall.u_r_m_per_s", u),
            None => ("wall.midi_number", e.midi_number),
        };
        return Err(FieldError::new(
            field,
            value,
            &format!(
                "a speed whose Midi number (Eq. 19) is at most 1; this one gives I = {:.3e}, not a quasi-static collapse",
                e.midi_number
            ),
        ));
    }
    Ok(())
}

/// Most layers of tags (SPH `[layers]`, DEM `effects.layer_tags`) in each direction: far
/// more than a frame can show, and small enough that a tag fits any integer column.
pub const MAX_LAYER_TAGS: u32 = 1000;

/// Check the layer-tag counts of the table `table` (SPH `layers`, DEM `effects.layer_tags`):
/// each in [1, [`MAX_LAYER_TAGS`]].
pub fn check_layer_tags(table: &str, horizontal: u32, vertical: u32) -> Result<(), FieldError> {
    for (side, n) in [("horizontal", horizontal), ("vertical", vertical)] {
        if !(1..=MAX_LAYER_TAGS).contains(&n) {
            return Err(FieldError::new(
                &format!("{table}.{side}"),
                n,
                &format!("an integer in [1, {MAX_LAYER_TAGS}]"),
            ));
        }
    }
    Ok(())
}

/// Most particles (SPH soil particles, DEM grains) a scene may have; what fits the machine
/// is `talus check`'s memory estimate.
pub const MAX_PARTICLES: usize = 50_000_000;

/// Most steps a run may be estimated at (`stop.max_steps` and the estimate itself): far
/// beyond any run a machine finishes (1e13 steps at 1e4 steps/s are 30 000 years), so a
/// scene above it has a time step that underflows against its duration.
pub const MAX_STEPS: u64 = 10_000_000_000_000;

/// The time step and step count every method's `validate` checks once its own fields are in
/// range: `dt` must be at least 1e-12 s and the estimated run at most [`MAX_STEPS`] of it.
/// The error names `dt_field` (at `dt_value`; `dt_from` says what else sets dt) when dt
/// itself underflows, else the wall's speed, which makes the run that long.
pub fn check_time_step(
    (dt_field, dt_value, dt_from): (&str, f64, &str),
    wall: &WallSpec,
    dt_s: f64,
    steps: f64,
) -> Result<(), FieldError> {
    let dt_ok = dt_s.is_finite() && dt_s >= 1e-12;
    if dt_ok && steps <= MAX_STEPS as f64 {
        return Ok(());
    }
    let (field, value) = match (dt_ok, wall.u_r_m_per_s) {
        (false, _) => (dt_field, dt_value),
        (true, Some(u)) => ("wall.u_r_m_per_s", u),
        (true, None) => ("wall.midi_number", wall.midi_number_or_default()),
    };
    Err(FieldError::new(
        field,
        value,
        &format!(
            "a value giving a time step dt >= 1e-12 s (dt comes from {dt_from}) and at most \
             {MAX_STEPS:.0e} steps to the estimated stop; this scene gives dt = {dt_s:.3e} s \
             and {steps:.3e} steps"
        ),
    ))
}

/// The cost of a run, known before it starts.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CostEstimate {
    /// Soil particles (SPH) or grains (DEM).
    pub particles: usize,
    /// Initial (SPH: Eqs. 16–18 at rest) or fixed (DEM) time step [s].
    pub dt_seconds: f64,
    /// u_r [m/s] (0 for `release`).
    pub wall_speed_m_per_s: f64,
    /// I of Eq. 19.
    pub midi_number: f64,
    /// Steps to the stop, from the theory's runout (the wall must travel r_f − r_i).
    pub estimated_steps: u64,
    /// `particles × estimated_steps`.
    pub estimated_particle_steps: f64,
    /// Peak resident memory of the run [bytes] ([`super::limits`]).
    pub peak_memory_bytes: u64,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The wall's speed rule: none for `release`, a given u_r as given, else Eq. 19 at the
    /// given I or the default, and Eq. 19 back gives that I.
    #[test]
    fn wall_speed_is_given_or_from_the_midi_number() {
        let g = GeometrySpec {
            aspect_ratio: 0.55,
            r_i_m: 0.0498,
        };
        let d_p = 0.005;
        let mut w = WallSpec::default();
        // Eq. 19 by hand at I = 1e-3: u_r = 1e-3 × 0.0498 √(9.81 × 0.02739) / 0.005.
        let u = w.speed_m_per_s(&g, d_p);
        assert!((u - 5.1629e-3).abs() < 1e-7, "{u}");
        assert!((g.midi_number(u, d_p) - DEFAULT_MIDI_NUMBER).abs() < 1e-15);
        w.midi_number = Some(2e-3);
        assert!((w.speed_m_per_s(&g, d_p) - 2.0 * u).abs() < 1e-12);
        w.midi_number = None;
        w.u_r_m_per_s = Some(0.01);
        assert_eq!(w.speed_m_per_s(&g, d_p), 0.01);
        w.motion = WallMotion::Release;
        assert_eq!(w.speed_m_per_s(&g, d_p), 0.0);
    }
}
