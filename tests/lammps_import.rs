//! `talus import lammps` refuses dumps it cannot make a run directory of, saying why (the
//! file and line, the step, the atoms), with exit code 1 and nothing that looks complete.

use std::path::{Path, PathBuf};
use std::process::Command;

const SCENE: &str = "tests/scenes/lammps-cross-a1.toml";

fn snapshot(step: u64, atoms: &[(u64, f64)]) -> String {
    let mut t = format!(
        "ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{}\nITEM: BOX BOUNDS ff ff ff\n-1 1\n-1 1\n0 1\n\
         ITEM: ATOMS id type radius mass x y z vx vy vz omegax omegay omegaz\n",
        atoms.len()
    );
    for (id, z) in atoms {
        t.push_str(&format!("{id} 1 0.0003 3e-7 0 0 {z} 0 0 0 0 0 0\n"));
    }
    t
}

fn import(dir: &Path, dumps: &[&str], out: &Path) -> (i32, String) {
    let paths: Vec<PathBuf> = dumps
        .iter()
        .enumerate()
        .map(|(k, text)| {
            let p = dir.join(format!("dump.{k}.txt"));
            std::fs::write(&p, text).unwrap();
            p
        })
        .collect();
    let o = Command::new(env!("CARGO_BIN_EXE_talus"))
        .args([
            "import",
            "lammps",
            "--scene",
            SCENE,
            "--out",
            out.to_str().unwrap(),
        ])
        .args(&paths)
        .output()
        .unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn bad_dumps_are_refused_with_the_reason() {
    let root = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("lammps_import");
    let _ = std::fs::remove_dir_all(&root);
    std::fs::create_dir_all(&root).unwrap();
    let out = root.join("run");
    let two = [(1, 3e-4), (2, 9e-4)];
    let cases: [(&str, Vec<String>, &str); 4] = [
        (
            "no step 0",
            vec![snapshot(100, &two)],
            "the dumps start at step 100",
        ),
        (
            "lost atom",
            vec![snapshot(0, &two), snapshot(100, &two[..1])],
            "step 100 holds 1 atoms, step 0 2",
        ),
        (
            "disagreeing duplicates",
            vec![snapshot(0, &two), snapshot(0, &[(1, 3e-4), (2, 8e-4)])],
            "both hold step 0 with different atoms or positions",
        ),
        (
            "truncated",
            vec![
                snapshot(0, &two)
                    .lines()
                    .take(10)
                    .collect::<Vec<_>>()
                    .join("\n")
                    + "\n",
            ],
            "dump.0.txt:11: the snapshot of step 0 ends after 1 of 2 atoms",
        ),
    ];
    for (name, dumps, why) in &cases {
        let texts: Vec<&str> = dumps.iter().map(String::as_str).collect();
        let (code, err) = import(&root, &texts, &out);
        assert_eq!(code, 1, "{name}: {err}");
        assert!(err.contains(why), "{name}: `{why}` in {err}");
        assert!(!err.contains("panicked"), "{name}: {err}");
        assert!(!out.join("summary.json").exists(), "{name}: no summary");
    }
    // A directory with files in it is not overwritten without --force.
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("keep.txt"), "x").unwrap();
    let (code, err) = import(&root, &[&snapshot(0, &two)], &out);
    assert_eq!(code, 1);
    assert!(err.contains("not empty"), "{err}");
    assert!(out.join("keep.txt").exists());
    let o = Command::new(env!("CARGO_BIN_EXE_talus"))
        .args(["import", "lammps", "--scene", SCENE, "--force", "--out"])
        .arg(&out)
        .arg(root.join("dump.0.txt"))
        .output()
        .unwrap();
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("not a run directory"));
    assert!(
        out.join("keep.txt").exists(),
        "--force removes only a run directory"
    );
    // Two grains are no deposit: the import fails, and status.json says so.
    std::fs::remove_dir_all(&out).unwrap();
    let (code, err) = import(&root, &[&snapshot(0, &two)], &out);
    assert_eq!(code, 1, "{err}");
    let status = std::fs::read_to_string(out.join("status.json")).unwrap();
    assert!(status.contains("\"failed\""), "{status}");
    assert!(!out.join("summary.json").exists());
}
