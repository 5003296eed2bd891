//! `packing.source`: a DEM run from a column poured elsewhere (a LAMMPS data file). A file
//! that is missing, not a data file, or not a column of this scene is refused before
//! anything runs: the message names the scene file, the field and the problem, the exit
//! code is 1, and nothing panics.

use std::path::{Path, PathBuf};
use std::process::Command;

const SCENE: &str = "[scene]\nmethod = \"dem\"\n[geometry]\naspect_ratio = 1.0\nr_i_m = 3.0e-3\n\
[material]\ndiameter_m = 0.6e-3\n[packing]\nsource = \"column.data\"\n";

fn dir(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("packing_source")
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `talus check` on `scene.toml` in `d`: (exit code, stderr).
fn check(d: &Path) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_talus"))
        .args(["check", d.join("scene.toml").to_str().unwrap()])
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn data(rows: &str, n: usize) -> String {
    format!("column\n\n{n} atoms\n1 atom types\n\n-1 1 xlo xhi\n-1 1 ylo yhi\n0 1 zlo zhi\n\nAtoms # sphere\n\n{rows}")
}

#[test]
fn a_bad_source_is_refused_naming_file_field_and_problem() {
    let cases = [
        ("missing", None, "cannot read"),
        (
            "not-sphere",
            Some("column\n\n1 atoms\n\nAtoms # atomic\n\n1 1 0 0 0\n".to_string()),
            "expected `Atoms # sphere`",
        ),
        (
            "short",
            Some(data("1 1 0.0006 2650 0 0 0.0003\n", 2)),
            "header says 2 atoms, found 1",
        ),
        (
            "density",
            Some(data("1 1 0.0006 1000 0 0 0.0003\n", 1)),
            "density 1000 kg/m³ is not material.density_kg_per_m3 = 2650",
        ),
        (
            "diameter",
            Some(data("1 1 0.0009 2650 0 0 0.0005\n", 1)),
            "grain 1 (by id) has diameter 0.0009 m",
        ),
        (
            "outside",
            Some(data("1 1 0.0006 2650 0.0031 0 0.0003\n", 1)),
            "grain 1 (by id) at (0.0031, 0, 0.0003) m is not inside the column",
        ),
    ];
    for (name, file, why) in cases {
        let d = dir(name);
        std::fs::write(d.join("scene.toml"), SCENE).unwrap();
        if let Some(text) = file {
            std::fs::write(d.join("column.data"), text).unwrap();
        }
        let (code, err) = check(&d);
        assert_eq!(code, 1, "{name}: {err}");
        let scene = d.join("scene.toml");
        assert!(
            err.contains(&format!("{}:9:", scene.display())),
            "{name}: names the file and line: {err}"
        );
        assert!(
            err.contains("packing.source"),
            "{name}: names the field: {err}"
        );
        assert!(err.contains(why), "{name}: says `{why}`: {err}");
        assert!(!err.contains("panicked"), "{name}: {err}");
    }
}

/// A relative path is the scene file's neighbour, whatever the working directory.
#[test]
fn a_relative_source_is_found_beside_the_scene() {
    let d = dir("good");
    std::fs::write(d.join("scene.toml"), SCENE).unwrap();
    std::fs::write(
        d.join("column.data"),
        data(
            "1 1 0.0006 2650 0 0 0.0003\n2 1 0.0006 2650 0.0006 0 0.0003\n",
            2,
        ),
    )
    .unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_talus"))
        .current_dir(std::env::temp_dir())
        .args(["check", d.join("scene.toml").to_str().unwrap()])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
