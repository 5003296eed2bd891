//! The results tables committed in README.md and docs/validation.md are the ones that
//! `talus report docs/measured/* --markdown docs/validation.md --markdown README.md` writes
//! from the runs kept in docs/measured.

use std::path::{Path, PathBuf};

use talus_reports::markdown;

const COMMAND: &str =
    "talus report docs/measured/* --markdown docs/validation.md --markdown README.md";

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn measured_dirs() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(root().join("docs/measured"))
        .expect("docs/measured")
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_dir())
        .collect();
    v.sort();
    v
}

#[test]
fn committed_results_tables_match_the_measured_runs() {
    let rows = markdown::collect(&measured_dirs()).expect("docs/measured reads");
    assert!(!rows.is_empty());
    for doc in ["docs/validation.md", "README.md"] {
        let path = root().join(doc);
        let text = std::fs::read_to_string(&path).expect(doc);
        let fresh = markdown::update_text(&text, &rows).unwrap_or_else(|e| panic!("{doc}: {e}"));
        assert!(
            fresh == text,
            "{doc}'s generated results table is out of date with docs/measured: run `{COMMAND}` \
             (or `cargo run --release -- report docs/measured/* --markdown docs/validation.md \
             --markdown README.md`) and commit the result"
        );
    }
}

#[test]
fn runs_that_are_not_complete_are_marked_in_the_tables() {
    let rows = markdown::collect(&measured_dirs()).expect("docs/measured reads");
    let full = markdown::render(&rows, false);
    // A name may appear in two tables (docs/measured/per-step-factor/ keeps runs of the same
    // presets): every run that is not complete needs a marked row of its own.
    for r in &rows {
        if !matches!(r.state, markdown::State::Complete(_)) {
            let prefix = format!("| {} |", r.name);
            let unfinished = rows
                .iter()
                .filter(|o| o.name == r.name && !matches!(o.state, markdown::State::Complete(_)))
                .count();
            let marked = full
                .lines()
                .filter(|l| l.starts_with(&prefix))
                .filter(|l| l.contains("**not complete**") || l.contains("**no result yet**"))
                .count();
            assert!(
                marked >= unfinished,
                "{}: {unfinished} unfinished runs, {marked} marked rows",
                r.name
            );
        }
    }
}
