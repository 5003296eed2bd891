//! Every quick SPH preset that departs from the paper's numerics (bulk modulus 5 MPa, wall
//! Midi number 1e-3, the Eq. 18 step) carries what that costs, measured: its
//! `[scene.reference]` is the deposit of the same column with those shortcuts undone, and
//! both runs are kept in docs/measured/quick-shortcuts:
//!
//! - `<preset>/`: the preset as it is;
//! - `<preset>-without-shortcuts/`: `talus run scenes/<preset>.toml --set ...` with the
//!   reference's `overrides`.
//!
//! The test fails when the preset has changed since the pair was measured, when the kept
//! reference run is not the preset with those overrides, when the preset's numbers are not
//! the kept run's, and when the shortcuts move α_r by more than 1°: such a shortcut is to be
//! changed, not carried.

use std::path::{Path, PathBuf};

use talus_reports::records::{summary::read_summary, Summary};
use talus_sims::presets;
use talus_sims::scene::common::DEFAULT_MIDI_NUMBER;
use talus_sims::scene::{Method, ReferenceSpec, SceneSource, WallMotion};
use talus_sims::sph::SphScene;
use talus_sims::sph::{MaterialSpec, NumericsSpec};

/// Whether `s` departs from the paper's stiffness, wall speed (the default Midi number is the
/// paper's 1e-3) or time step.
fn takes_shortcuts(s: &SphScene) -> bool {
    let radial = s.wall.motion == WallMotion::Radial;
    s.material.bulk_modulus_pa != MaterialSpec::default().bulk_modulus_pa
        || s.numerics.time_step_factor != NumericsSpec::default().time_step_factor
        || (radial
            && (s.wall.u_r_m_per_s.is_some()
                || s.wall.midi_number_or_default() != DEFAULT_MIDI_NUMBER))
}

/// The most a quick preset's shortcuts may move α_r [°].
const MAX_REPOSE_SHIFT_DEG: f64 = 1.0;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// `text` (named `name` in errors) with `sets`, typed, its reference left out.
fn scene(name: &Path, text: &str, sets: &[String]) -> (SphScene, Option<ReferenceSpec>) {
    let mut s: SphScene = SceneSource::from_text(name, text.to_string(), sets)
        .and_then(|s| s.scene())
        .unwrap_or_else(|e| panic!("{e}"));
    let reference = s.scene.reference.take();
    (s, reference)
}

fn kept_scene(dir: &Path) -> SphScene {
    let path = dir.join("scene.toml");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    scene(&path, &text, &[]).0
}

fn summary(dir: &Path) -> Summary {
    read_summary(dir).unwrap_or_else(|e| panic!("{e}"))
}

fn sph_presets() -> Vec<(&'static str, &'static str)> {
    presets::quick()
        .iter()
        .chain(presets::release())
        .copied()
        .filter(|(_, text)| {
            SceneSource::from_text(Path::new("preset"), text.to_string(), &[])
                .and_then(|s| s.method())
                .is_ok_and(|m| m == Method::Sph)
        })
        .collect()
}

#[test]
fn every_quick_sph_preset_carries_its_measured_shortcut_error() {
    let presets = sph_presets();
    assert!(presets.len() >= 4, "{presets:?}");
    let mut carried = 0;
    for (name, text) in presets {
        let file = PathBuf::from(format!("scenes/{name}.toml"));
        let (preset, reference) = scene(&file, text, &[]);
        let Some(r) = reference else {
            assert!(
                !takes_shortcuts(&preset),
                "{name}: no [scene.reference]: measure its shortcuts (docs/measured/quick-shortcuts/README.md)"
            );
            continue;
        };
        carried += 1;
        let dir = root().join(&r.measured_in);
        assert_eq!(
            r.measured_in,
            format!("docs/measured/quick-shortcuts/{name}-without-shortcuts"),
            "{name}"
        );
        let own = root().join(format!("docs/measured/quick-shortcuts/{name}"));

        // Both kept runs are of the preset as it is now, the reference with its overrides.
        assert!(
            kept_scene(&own) == preset,
            "{name}: the preset changed since {} was run: measure the pair again",
            own.display()
        );
        let (undone, _) = scene(&file, text, &r.overrides);
        assert!(
            kept_scene(&dir) == undone,
            "{name}: {} is not the preset with --set {}",
            dir.display(),
            r.overrides.join(" --set ")
        );

        // The preset states the reference run's numbers.
        let (s, q) = (summary(&dir), summary(&own));
        for (what, stated, kept) in [
            ("repose_deg", r.repose_deg, s.repose_angle_deg),
            (
                "final_height_ratio",
                r.final_height_ratio,
                s.final_height_ratio,
            ),
            ("runout_ratio", r.runout_ratio, s.runout_ratio),
        ] {
            assert!(
                (stated - kept).abs() <= 5e-4 * kept.abs().max(1.0),
                "{name}: scene.reference.{what} = {stated}, the kept run gives {kept}"
            );
        }

        // A shortcut that moves α_r by more than the bound is changed, not carried.
        let shift = q.repose_angle_deg - s.repose_angle_deg;
        assert!(
            shift.abs() <= MAX_REPOSE_SHIFT_DEG,
            "{name}: its shortcuts move α_r by {shift:+.2}° (> {MAX_REPOSE_SHIFT_DEG}°)"
        );
    }
    assert!(
        carried > 0,
        "no quick SPH preset states its shortcuts' cost"
    );
}
