//! Comparing run directories file by file, for the resume tests of both crates
//! (`sims/tests/runner_resume.rs` through `runner_support`, `tests/cli_resume.rs` through
//! `#[path]`): what a resumed run must reproduce bit for bit.

/// Every file of a run directory (relative path → bytes), checkpoints, status and the
/// pieces ledger left out, and summary.json without `wall_seconds` and `threads` (which may
/// differ).
pub fn dir_files(dir: &std::path::Path) -> std::collections::BTreeMap<String, Vec<u8>> {
    let mut out = std::collections::BTreeMap::new();
    for sub in ["", "frames"] {
        for e in std::fs::read_dir(dir.join(sub)).unwrap() {
            let e = e.unwrap();
            let name = e.file_name().into_string().unwrap();
            if e.path().is_dir()
                || name == "status.json"
                || name == "pieces.csv"
                || name.starts_with('.')
            {
                continue;
            }
            let rel = if sub.is_empty() {
                name.clone()
            } else {
                format!("{sub}/{name}")
            };
            let mut bytes = std::fs::read(e.path()).unwrap();
            if name == "summary.json" {
                let mut v: serde_json::Value = serde_json::from_slice(&bytes).unwrap();
                v["wall_seconds"] = serde_json::Value::Null;
                v["threads"] = serde_json::Value::Null;
                bytes = serde_json::to_vec_pretty(&v).unwrap();
            }
            out.insert(rel, bytes);
        }
    }
    out
}

/// Assert two run directories hold the same files with the same bytes.
pub fn assert_same_files(a: &std::path::Path, b: &std::path::Path) {
    let (fa, fb) = (dir_files(a), dir_files(b));
    assert_eq!(
        fa.keys().collect::<Vec<_>>(),
        fb.keys().collect::<Vec<_>>(),
        "{} vs {}",
        a.display(),
        b.display()
    );
    for (k, v) in &fa {
        assert!(
            v == &fb[k],
            "{k} differs between {} and {}",
            a.display(),
            b.display()
        );
    }
}
