//! Input validation: every range rule on the real SPH and DEM scenes, one test per rule.
//! Each breaks one value of a preset by `--set` and expects the error to name the file, the
//! `--set`, the field, the value and the valid range; one breaks the file itself and expects
//! its line and column. None may panic.

use std::path::Path;

use talus_sims::dem::DemScene;
use talus_sims::scene::{Method, SceneSource};
use talus_sims::sph::SphScene;

/// The loader's message for `preset` with `sets` applied (panics if it loads).
fn error(preset: &str, text: Option<String>, sets: &[&str]) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../scenes")
        .join(preset);
    let text = text.unwrap_or_else(|| std::fs::read_to_string(&path).unwrap());
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let src = match SceneSource::from_text(Path::new(preset), text, &sets) {
        Ok(s) => s,
        Err(e) => return e.to_string(),
    };
    let r = match src.method() {
        Ok(Method::Sph) => src.scene::<SphScene>().map(|_| ()),
        Ok(Method::Dem) => src.scene::<DemScene>().map(|_| ()),
        Err(e) => Err(e),
    };
    match r {
        Ok(()) => panic!("{preset} with {sets:?} loaded"),
        Err(e) => e.to_string(),
    }
}

/// `--set field=value` on `preset` fails with `preset: --set field=value: field = shown:
/// expected <range…>`.
fn rejects(preset: &str, set: &str, shown: &str, range: &str) {
    let e = error(preset, None, &[set]);
    let field = set.split('=').next().unwrap();
    let want = format!("{preset}: --set {set}: {field} = {shown}: expected {range}");
    assert!(e.starts_with(&want), "\n got: {e}\nwant: {want}…");
}

macro_rules! rule {
    ($name:ident, $preset:literal, $set:literal, $shown:literal, $range:literal) => {
        #[test]
        fn $name() {
            rejects($preset, $set, $shown, $range);
        }
    };
}

const SPH: &str = "quick-sph-a2.toml";

// Moduli > 0.
rule!(
    sph_bulk_modulus_positive,
    "quick-sph-a2.toml",
    "material.bulk_modulus_pa=0",
    "0",
    "K > 0 [Pa]"
);
rule!(
    dem_normal_stiffness_positive,
    "quick-dem-a0.55.toml",
    "contact.k_n_n_per_m=-1",
    "-1",
    "a finite number > 0"
);
rule!(
    dem_shear_stiffness_positive,
    "quick-dem-a0.55.toml",
    "contact.k_s_n_per_m=0",
    "0",
    "a finite number > 0"
);
// 0 < ν < 0.5.
rule!(
    sph_poisson_below_half,
    "quick-sph-a2.toml",
    "material.poisson_ratio=0.5",
    "0.5",
    "a number in (0, 0.5)"
);
rule!(
    sph_poisson_positive,
    "quick-sph-a2.toml",
    "material.poisson_ratio=0",
    "0",
    "a number in (0, 0.5)"
);
// 0° < φ < 90°.
rule!(
    sph_friction_below_90,
    "quick-sph-a2.toml",
    "material.friction_deg=90",
    "90",
    "an angle in (0, 90) [deg]"
);
rule!(
    sph_friction_positive,
    "quick-sph-a2.toml",
    "material.friction_deg=0",
    "0",
    "an angle in (0, 90) [deg]"
);
rule!(
    dem_friction_at_most_89,
    "quick-dem-a0.55.toml",
    "material.friction_deg=90",
    "90",
    "an angle in [0, 89] degrees"
);
// 0 ≤ ψ ≤ φ.
rule!(
    sph_dilatancy_at_most_friction,
    "quick-sph-a2.toml",
    "material.dilatancy_deg=31",
    "31",
    "an angle in [0, friction_deg = 30] [deg]"
);
rule!(
    sph_dilatancy_not_negative,
    "quick-sph-a2.toml",
    "material.dilatancy_deg=-1",
    "-1",
    "an angle in [0, friction_deg = 30] [deg]"
);
// Restitution in (0, 1].
rule!(
    dem_restitution_positive,
    "quick-dem-a0.55.toml",
    "material.restitution=0",
    "0",
    "a number in (0, 1]"
);
rule!(
    dem_restitution_at_most_one,
    "quick-dem-a0.55.toml",
    "material.restitution=1.5",
    "1.5",
    "a number in (0, 1]"
);
// a > 0.
rule!(
    sph_aspect_positive,
    "quick-sph-a2.toml",
    "geometry.aspect_ratio=0",
    "0",
    "a number in (0, 20]"
);
// 0 ≤ α < 1: α = 1 would cancel every force that accelerates a grain.
rule!(
    dem_local_damping_below_one,
    "quick-dem-a0.55.toml",
    "effects.local_damping=1",
    "1",
    "a coefficient in [0, 0.99]"
);
rule!(
    dem_aspect_positive,
    "quick-dem-a0.55.toml",
    "geometry.aspect_ratio=-2",
    "-2",
    "a number in (0, 20]"
);
rule!(
    sph_radius_positive,
    "quick-sph-a2.toml",
    "geometry.r_i_m=0",
    "0",
    "a radius > 0 [m]"
);
// A time step over the stability bound.
rule!(
    sph_time_step_factor_within_eq18,
    "quick-sph-a2.toml",
    "numerics.time_step_factor=1.5",
    "1.5",
    "a number in (0, 1] (1 = the Eq. 18 bound)"
);
rule!(
    sph_courant_within_one,
    "quick-sph-a2.toml",
    "numerics.courant=2",
    "2",
    "a number in (0, 1]"
);
rule!(
    dem_dt_factor_within_verlet_bound,
    "quick-dem-a0.55.toml",
    "numerics.dt_factor=0.5",
    "0.5",
    "a number in (0, "
);
// A column that does not fit its resolution (there is no separate domain box: SPH needs
// three rings and two layers, DEM four grains across).
rule!(
    sph_column_needs_three_rings,
    "quick-sph-a2.toml",
    "numerics.dx_m=0.03",
    "0.03",
    "at most r_i / 2.5 = "
);
rule!(
    dem_column_needs_four_grains_across,
    "quick-dem-a0.55.toml",
    "material.diameter_m=0.004",
    "0.004",
    "at most r_i / 2 (a column at least 4 grains across)"
);
// A wall speed of zero (and other wall values).
rule!(
    sph_wall_speed_not_zero,
    "quick-sph-a2.toml",
    "wall.u_r_m_per_s=0",
    "0",
    "u_r in (0, 10] [m/s]"
);
rule!(
    dem_wall_speed_not_zero,
    "quick-dem-a0.55.toml",
    "wall.u_r_m_per_s=0",
    "0",
    "a speed > 0 [m/s]"
);

// [stop] and [output] (shared by both methods: scene::validate_common).
rule!(
    dem_rest_fraction_in_unit_interval,
    "quick-dem-a0.55.toml",
    "stop.kinetic_energy_fraction=1",
    "1",
    "a fraction in (0, 1)"
);
rule!(
    dem_creep_fraction_in_unit_interval,
    "quick-dem-a0.55.toml",
    "stop.creep_fraction=1.5",
    "1.5",
    "a fraction in (0, 1]"
);
rule!(
    sph_creep_fraction_positive,
    "quick-sph-a2.toml",
    "stop.creep_fraction=0",
    "0",
    "a fraction in (0, 1]"
);
rule!(
    sph_hold_time_positive,
    "quick-sph-a2.toml",
    "stop.hold_time_s=-0.1",
    "-0.1",
    "a time > 0 [s]"
);
rule!(
    dem_max_time_positive,
    "quick-dem-a0.55.toml",
    "stop.max_time_s=-3",
    "-3",
    "a time > 0 [s]"
);
rule!(
    dem_max_steps_positive,
    "quick-dem-a0.55.toml",
    "stop.max_steps=0",
    "0",
    "an integer in [1, 1e13]"
);
rule!(
    dem_layer_tags_bounded,
    "quick-dem-a0.55.toml",
    "effects.layer_tags.horizontal=4294967295",
    "4294967295",
    "an integer in [1, 1000]"
);
rule!(
    sph_layers_bounded,
    "quick-sph-a2.toml",
    "layers.vertical=1001",
    "1001",
    "an integer in [1, 1000]"
);
rule!(
    dem_midi_number_at_most_one,
    "quick-dem-a0.55.toml",
    "wall.midi_number=2",
    "2",
    "I in (0, 1]"
);
rule!(
    sph_frames_bounded,
    "quick-sph-a2.toml",
    "output.frames=1000000",
    "1000000",
    "an integer in [0, 100000]"
);
rule!(
    dem_history_rows_bounded,
    "quick-dem-a0.55.toml",
    "output.history_rows=99999999",
    "99999999",
    "an integer in [0, 10000000]"
);
rule!(
    sph_checkpoint_interval_not_negative,
    "quick-sph-a2.toml",
    "output.checkpoint_interval_s=-1",
    "-1",
    "wall-clock seconds in [0, 1e7]"
);
rule!(
    dem_checkpoint_every_steps_positive,
    "quick-dem-a0.55.toml",
    "output.checkpoint_every_steps=0",
    "0",
    "an integer in [1, 1e13] (leave it out for none)"
);

#[test]
fn a_value_in_the_file_is_named_with_its_line_and_column() {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../scenes")
            .join(SPH),
    )
    .unwrap();
    let line = text
        .lines()
        .position(|l| l.starts_with("poisson_ratio"))
        .unwrap()
        + 1;
    let broken = text.replace("poisson_ratio = 0.3", "poisson_ratio = 0.7");
    let e = error(SPH, Some(broken), &[]);
    assert_eq!(
        e,
        format!("{SPH}:{line}:1: material.poisson_ratio = 0.7: expected a number in (0, 0.5)")
    );
}

#[test]
fn nan_and_infinity_are_rejected_not_propagated() {
    for (set, field) in [
        ("material.bulk_modulus_pa=nan", "material.bulk_modulus_pa"),
        ("geometry.r_i_m=inf", "geometry.r_i_m"),
        ("stop.max_time_s=nan", "stop.max_time_s"),
        (
            "output.checkpoint_interval_s=inf",
            "output.checkpoint_interval_s",
        ),
    ] {
        let e = error(SPH, None, &[set]);
        assert!(e.contains(&format!("--set {set}: {field} = ")), "{e}");
    }
}
