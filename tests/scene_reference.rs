//! docs/scenes.md is what `talus scene --reference` prints: the scene-key reference is
//! generated from the code, and this test fails when the committed file has drifted.

use std::process::Command;

#[test]
fn docs_scenes_md_is_the_generated_reference() {
    let o = Command::new(env!("CARGO_BIN_EXE_talus"))
        .args(["scene", "--reference"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let generated = String::from_utf8(o.stdout).unwrap();
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/scenes.md");
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        generated == committed,
        "{} is out of date: regenerate it with `talus scene --reference > docs/scenes.md` \
         (cargo run --release -- scene --reference > docs/scenes.md)",
        path.display()
    );
}

#[test]
fn scene_without_reference_is_a_usage_error() {
    let o = Command::new(env!("CARGO_BIN_EXE_talus"))
        .arg("scene")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "clap's usage error");
}
