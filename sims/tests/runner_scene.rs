//! Scene loading: every error names the file, the line and column (or the `--set`), the
//! dotted field, the value and the valid range.

use crate::runner_support;

use std::path::{Path, PathBuf};

use runner_support::{temp_dir, ToyScene, TOY_TOML};
use talus_sims::scene::{load_file, peek_method, Method, SceneErrorKind};

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn err(text: &str, sets: &[&str]) -> (String, SceneErrorKind, PathBuf) {
    // One directory per distinct (text, sets): tests run in parallel, and two texts of the
    // same length (the key used before) raced on one file.
    let mut key = 0xcbf2_9ce4_8422_2325u64;
    for b in text
        .bytes()
        .chain(sets.iter().flat_map(|s| s.bytes().chain([0])))
    {
        key = (key ^ b as u64).wrapping_mul(0x0100_0000_01b3);
    }
    let dir = temp_dir(&format!("scene-{key:016x}"));
    let p = write(&dir, "toy.toml", text);
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let e = load_file::<ToyScene>(&p, &sets).unwrap_err();
    (e.to_string(), e.kind, p)
}

#[test]
fn the_toy_scene_loads_and_sets_override_it() {
    let dir = temp_dir("scene-ok");
    let p = write(&dir, "toy.toml", TOY_TOML);
    let s: ToyScene = load_file(&p, &[]).unwrap();
    assert_eq!(s.material.repose_deg, 30.0);
    let sets = vec![
        "material.repose_deg=25".to_string(),
        "stop.max_steps=99".to_string(),
        "scene.name=x".to_string(),
    ];
    let s: ToyScene = load_file(&p, &sets).unwrap();
    assert_eq!(
        (
            s.material.repose_deg,
            s.stop.max_steps,
            s.scene.name.as_deref()
        ),
        (25.0, Some(99), Some("x"))
    );
    assert_eq!(peek_method(&p).unwrap(), Method::Sph);
}

#[test]
fn a_syntax_error_names_file_line_and_column() {
    let text = TOY_TOML.replace("repose_deg = 30.0", "repose_deg = = 30.0");
    let (msg, kind, p) = err(&text, &[]);
    assert_eq!(kind, SceneErrorKind::Syntax);
    assert!(msg.starts_with(&format!("{}:19:14:", p.display())), "{msg}");
    assert!(msg.contains("invalid TOML"), "{msg}");
}

#[test]
fn an_unknown_key_names_its_dotted_path_and_position() {
    let text = TOY_TOML.replace("restitution = 0.5", "restitution = 0.5\nfriction = 3");
    let (msg, kind, p) = err(&text, &[]);
    assert_eq!(kind, SceneErrorKind::Schema);
    assert!(
        msg.starts_with(&format!(
            "{}:22:1: material.friction = 3: unknown field `friction`",
            p.display()
        )),
        "{msg}"
    );
}

#[test]
fn a_wrong_type_names_the_value() {
    let text = TOY_TOML.replace("spacing_m = 0.0025", "spacing_m = \"fine\"");
    let (msg, kind, p) = err(&text, &[]);
    assert_eq!(kind, SceneErrorKind::Schema);
    assert!(msg.starts_with(&format!("{}:18:13:", p.display())), "{msg}");
    assert!(msg.contains("material.spacing_m = \"fine\""), "{msg}");
    assert!(msg.contains("invalid type"), "{msg}");
}

#[test]
fn a_missing_key_names_its_table_and_path() {
    let text = TOY_TOML.replace("drop_m = 0.002\n", "");
    let (msg, kind, p) = err(&text, &[]);
    assert_eq!(kind, SceneErrorKind::Schema);
    assert!(msg.contains(&format!("{}:", p.display())), "{msg}");
    assert!(
        msg.contains("material.drop_m") && msg.contains("missing field `drop_m`"),
        "{msg}"
    );
}

#[test]
fn an_out_of_range_value_names_field_value_and_range() {
    let text = TOY_TOML.replace("restitution = 0.5", "restitution = 1.5");
    let (msg, kind, p) = err(&text, &[]);
    assert_eq!(kind, SceneErrorKind::Invalid);
    assert_eq!(
        msg,
        format!(
            "{}:21:1: material.restitution = 1.5: expected a number in [0, 1)",
            p.display()
        )
    );
}

#[test]
fn an_invalid_default_says_it_is_not_in_the_file() {
    let text = TOY_TOML.replace("u_r_m_per_s = 0.05", "");
    let text = text.replace("[material]", "[stop]\nmax_steps = 5\n[material]");
    let (msg, _, _) = err(&text, &["stop.kinetic_energy_fraction=0"]);
    assert!(
        msg.contains("--set stop.kinetic_energy_fraction=0: stop.kinetic_energy_fraction = 0"),
        "{msg}"
    );
}

#[test]
fn bad_sets_name_the_set_argument() {
    let (msg, kind, _) = err(TOY_TOML, &["material.restitution=2"]);
    assert_eq!(kind, SceneErrorKind::Invalid);
    assert!(
        msg.contains(
            ": --set material.restitution=2: material.restitution = 2: expected a number in [0, 1)"
        ),
        "{msg}"
    );

    let (msg, kind, _) = err(TOY_TOML, &["material.frict=2"]);
    assert_eq!(kind, SceneErrorKind::Schema);
    assert!(
        msg.contains("--set material.frict=2: material.frict = 2: unknown field `frict`"),
        "{msg}"
    );

    let (msg, _, _) = err(TOY_TOML, &["material.spacing_m=fine"]);
    assert!(
        msg.contains("--set material.spacing_m=fine") && msg.contains("invalid type"),
        "{msg}"
    );

    let (msg, kind, _) = err(TOY_TOML, &["material.spacing_m.x=1"]);
    assert_eq!(kind, SceneErrorKind::Set);
    assert!(
        msg.contains("--set material.spacing_m.x=1: `material.spacing_m` is a value, not a table"),
        "{msg}"
    );

    let (msg, kind, _) = err(TOY_TOML, &["restitution"]);
    assert_eq!(kind, SceneErrorKind::Set);
    assert!(
        msg.contains("--set restitution: expected key.path=value"),
        "{msg}"
    );
}

#[test]
fn method_and_io_errors_are_clear() {
    let dir = temp_dir("scene-method");
    let p = write(
        &dir,
        "m.toml",
        &TOY_TOML.replace("method = \"sph\"", "method = \"fem\""),
    );
    let e = peek_method(&p).unwrap_err().to_string();
    assert_eq!(
        e,
        format!(
            "{}:3:1: scene.method = \"fem\": expected \"sph\" or \"dem\"",
            p.display()
        )
    );
    let p = write(&dir, "n.toml", "[geometry]\naspect_ratio = 1\n");
    let e = peek_method(&p).unwrap_err().to_string();
    assert!(e.contains("scene.method: missing"), "{e}");
    let e = peek_method(&dir.join("absent.toml")).unwrap_err();
    assert_eq!(e.kind, SceneErrorKind::Io);
    assert!(
        e.to_string()
            .contains("absent.toml: cannot read the scene file"),
        "{e}"
    );
}

#[test]
fn a_set_that_breaks_a_cross_field_range_is_named_with_the_field_it_breaks() {
    // spacing_m must be ≤ r_i / 4: shrinking r_i by --set invalidates the file's spacing.
    let (msg, kind, p) = err(TOY_TOML, &["output.frames=3", "geometry.r_i_m=0.005"]);
    assert_eq!(kind, SceneErrorKind::Invalid);
    assert_eq!(
        msg,
        format!("{}:18:1: --set geometry.r_i_m=0.005: material.spacing_m = 0.0025: expected a length in [r_i/40, r_i/4]", p.display())
    );
}

const REFERENCE: &str = r#"
[scene.reference]
overrides = ["material.spacing_m=0.002"]
measured_in = "docs/measured/quick-shortcuts/toy"
repose_deg = 25.5
final_height_ratio = 0.55
runout_ratio = 0.31
"#;

/// The toy scene with a `[scene.reference]` table after its `[scene]` table.
fn with_reference(table: &str) -> String {
    TOY_TOML.replace("seed = 7\n", &format!("seed = 7\n{table}"))
}

#[test]
fn a_reference_is_kept_as_written_and_dropped_by_a_set_that_changes_the_run() {
    let dir = temp_dir("scene-reference");
    let p = write(&dir, "toy.toml", &with_reference(REFERENCE));
    let load = |sets: &[&str]| {
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        load_file::<ToyScene>(&p, &sets).unwrap().scene.reference
    };
    let r = load(&[]).expect("the reference as written");
    assert_eq!(
        (
            r.overrides.as_slice(),
            r.repose_deg,
            r.final_height_ratio,
            r.runout_ratio
        ),
        (
            &["material.spacing_m=0.002".to_string()][..],
            25.5,
            0.55,
            0.31
        )
    );
    // Output and the name cannot change the deposit; the reference's own keys rewrite it.
    assert!(load(&["output.frames=3", "scene.name=x"]).is_some());
    assert_eq!(
        load(&["scene.reference.repose_deg=26"]).map(|r| r.repose_deg),
        Some(26.0)
    );
    // Anything else makes a different column from the one measured.
    for set in [
        "material.repose_deg=25",
        "wall.u_r_m_per_s=0.01",
        "scene.seed=1",
    ] {
        assert_eq!(load(&[set]), None, "--set {set}");
    }
}

#[test]
fn a_bad_reference_names_its_field_and_range() {
    // The file's lines: [scene] 2, [scene.reference] 6, overrides 7, repose_deg 9.
    let cases = [
        ("repose_deg = 25.5", "repose_deg = 95.0", ":9:1: scene.reference.repose_deg = 95: expected an angle in (0, 90) [°]"),
        ("final_height_ratio = 0.55", "final_height_ratio = 0.0", ":10:1: scene.reference.final_height_ratio = 0: expected a finite number > 0"),
        ("runout_ratio = 0.31", "runout_ratio = -1.0", ":11:1: scene.reference.runout_ratio = -1: expected a finite number ≥ 0"),
        ("overrides = [\"material.spacing_m=0.002\"]", "overrides = []", ":7:1: scene.reference.overrides = []: expected one `key.path=value` or more"),
        ("overrides = [\"material.spacing_m=0.002\"]", "overrides = [\"output.frames=2\"]", ":7:1: scene.reference.overrides = output.frames=2: expected `key.path=value` of a key outside [output]"),
    ];
    for (from, to, want) in cases {
        let (msg, kind, _) = err(&with_reference(&REFERENCE.replace(from, to)), &[]);
        assert_eq!(kind, SceneErrorKind::Invalid, "{msg}");
        assert!(msg.contains(want), "{to}: {msg}");
    }
    let (msg, kind, _) = err(
        &with_reference(&REFERENCE.replace("runout_ratio = 0.31\n", "")),
        &[],
    );
    assert_eq!(kind, SceneErrorKind::Schema);
    assert!(msg.contains("runout_ratio"), "{msg}");
}
