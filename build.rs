//! `TALUS_BUILD`: the version and git commit this binary is built from ("0.1.0 (1a2b3c4d5e6f)",
//! "+dirty" where tracked files differ from the commit, the version alone outside a git
//! checkout), written into each piece of a run's `pieces.csv`.

use std::path::Path;
use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git")
        .args(args)
        // `git status` would otherwise refresh .git/index, which is watched below.
        .env("GIT_OPTIONAL_LOCKS", "0")
        .output()
        .ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

fn main() {
    let version = env!("CARGO_PKG_VERSION");
    let build = match git(&["rev-parse", "--short=12", "HEAD"]) {
        Some(commit) if !commit.is_empty() => {
            let dirty = git(&["status", "--porcelain", "--untracked-files=no"])
                .is_some_and(|s| !s.is_empty());
            format!("{version} ({commit}{})", if dirty { "+dirty" } else { "" })
        }
        _ => version.to_string(),
    };
    println!("cargo:rustc-env=TALUS_BUILD={build}");
    // Rerun on a commit or checkout and on an edit of the sources; only paths that exist
    // (cargo reruns for ever on a missing one).
    let mut watched = vec!["Cargo.toml".to_string(), "Cargo.lock".to_string()];
    for dir in ["src", "theory", "sims", "reports", "scenes"] {
        watched.push(dir.into());
    }
    if let Some(git_dir) = git(&["rev-parse", "--git-dir"]) {
        for f in ["HEAD", "index", "refs/heads", "packed-refs"] {
            watched.push(format!("{git_dir}/{f}"));
        }
    }
    for p in watched.iter().filter(|p| Path::new(p).exists()) {
        println!("cargo:rerun-if-changed={p}");
    }
}
