//! `pieces.csv`: the ledger of the processes a run was made in (one, unless it was resumed).
//!
//! `summary.json`'s `wall_seconds` adds up the pieces of a run resumed with `--resume`; the
//! ledger says what each piece ran on, so a cost measured over several machines (a batch
//! system's time limit, a job that ends) can be read piece by piece: steps, seconds, the
//! CPU model, the thread count and the build of talus that ran it.

use std::fmt::Write;

/// One process's share of a run, up to its newest checkpoint (a piece killed after it
/// redoes that stretch in the next piece, which is where it is counted).
#[derive(Debug, Clone, PartialEq)]
pub struct Piece {
    pub from_step: u64,
    pub to_step: u64,
    pub wall_seconds: f64,
    /// 0 where the piece was not recorded (a run begun before the ledger existed).
    pub threads: usize,
    /// `model name` from /proc/cpuinfo, `unknown` elsewhere, `unrecorded` for a gap.
    pub cpu: String,
    /// When the piece started, in seconds since the Unix epoch (0: unrecorded).
    pub started_unix_s: u64,
    /// The build of talus that ran it ([`RunOptions::build`](crate::runner::RunOptions::build):
    /// version and commit); `unrecorded` for a gap or a row of a ledger from before this column.
    pub build: String,
}

const HEADER: &str = "from_step,to_step,wall_seconds,threads,cpu,started_unix_s,build";
/// The ledger's older header, without the `build` column; such ledgers are still read.
const HEADER_V1: &str = "from_step,to_step,wall_seconds,threads,cpu,started_unix_s";

/// pieces.csv text: a header and one row a piece, oldest first.
pub fn pieces_csv(pieces: &[Piece]) -> String {
    let mut s = format!("{HEADER}\n");
    for p in pieces {
        let _ = writeln!(
            s,
            "{},{},{:.3},{},{},{},{}",
            p.from_step,
            p.to_step,
            p.wall_seconds,
            p.threads,
            field(&p.cpu),
            p.started_unix_s,
            field(&p.build)
        );
    }
    s
}

/// A free-text column: no separators or line breaks.
fn field(s: &str) -> String {
    s.replace([',', '\n', '\r'], ";")
}

/// Parse pieces.csv, of either header; `None` for a file that is not one (a resume then
/// records the earlier pieces as one unrecorded gap rather than trust it).
pub fn parse_pieces_csv(text: &str) -> Option<Vec<Piece>> {
    let mut lines = text.lines();
    let columns = match lines.next()? {
        HEADER => 7,
        HEADER_V1 => 6,
        _ => return None,
    };
    lines
        .filter(|l| !l.is_empty())
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            if f.len() != columns {
                return None;
            }
            Some(Piece {
                from_step: f[0].parse().ok()?,
                to_step: f[1].parse().ok()?,
                wall_seconds: f[2].parse().ok()?,
                threads: f[3].parse().ok()?,
                cpu: f[4].to_string(),
                started_unix_s: f[5].parse().ok()?,
                build: f.get(6).unwrap_or(&"unrecorded").to_string(),
            })
        })
        .collect()
}

/// The pieces before a resume from the checkpoint at `step`, whose runner state says
/// `wall_before_s` seconds were spent reaching it: the recorded pieces that end at or before
/// `step`, and, where they account for fewer steps or seconds than that (no ledger, an older
/// checkpoint chosen because the newest was corrupt), one `unrecorded` piece for the rest.
pub fn pieces_before(recorded: Option<Vec<Piece>>, step: u64, wall_before_s: f64) -> Vec<Piece> {
    let mut kept: Vec<Piece> = recorded
        .unwrap_or_default()
        .into_iter()
        .filter(|p| p.to_step <= step)
        .collect();
    let to = kept.last().map_or(0, |p| p.to_step);
    let spent: f64 = kept.iter().map(|p| p.wall_seconds).sum();
    // Rows carry milliseconds; a smaller remainder is their rounding, not a gap.
    if to < step || wall_before_s - spent > 0.01 {
        kept.push(Piece {
            from_step: to,
            to_step: step,
            wall_seconds: (wall_before_s - spent).max(0.0),
            threads: 0,
            cpu: "unrecorded".into(),
            started_unix_s: 0,
            build: "unrecorded".into(),
        });
    }
    kept
}

/// This machine's CPU model, for the ledger.
pub fn cpu_model() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split_once(':'))
                .map(|(_, v)| v.trim().to_string())
        })
        .filter(|s| !s.is_empty())
        .unwrap_or_else(|| "unknown".into())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn piece(from: u64, to: u64, wall: f64) -> Piece {
        Piece {
            from_step: from,
            to_step: to,
            wall_seconds: wall,
            threads: 2,
            cpu: "Some CPU @ 2.60GHz".into(),
            started_unix_s: 1_800_000_000,
            build: "0.1.0 (0123456789ab)".into(),
        }
    }

    #[test]
    fn csv_round_trips() {
        let p = vec![piece(0, 100, 12.5), piece(100, 250, 20.25)];
        assert_eq!(parse_pieces_csv(&pieces_csv(&p)), Some(p));
    }

    #[test]
    fn commas_in_a_cpu_name_or_build_do_not_break_the_columns() {
        let mut p = piece(0, 1, 1.0);
        p.cpu = "A, B".into();
        p.build = "x,\ny".into();
        let back = parse_pieces_csv(&pieces_csv(&[p])).unwrap();
        assert_eq!(
            (back[0].cpu.as_str(), back[0].build.as_str()),
            ("A; B", "x;;y")
        );
    }

    #[test]
    fn a_ledger_from_before_the_build_column_is_read_with_its_builds_unrecorded() {
        // Written by the code of 2026-12-13 to 12-17 (docs/measured/*/pieces.csv).
        let old = "from_step,to_step,wall_seconds,threads,cpu,started_unix_s\n\
                   0,29778,1434.580,2,Intel(R) Xeon(R) Processor @ 2.60GHz,1797545258\n";
        let p = parse_pieces_csv(old).unwrap();
        assert_eq!(p.len(), 1);
        assert_eq!((p[0].from_step, p[0].to_step, p[0].threads), (0, 29778, 2));
        assert_eq!(p[0].wall_seconds, 1434.58);
        assert_eq!(p[0].build, "unrecorded");
        // A resume appends its own piece and rewrites the ledger with the new header.
        let mut all = pieces_before(Some(p), 29778, 1434.58);
        assert_eq!(
            all.len(),
            1,
            "the recorded piece accounts for the checkpoint"
        );
        all.push(piece(29778, 40000, 500.0));
        let text = pieces_csv(&all);
        assert!(text.starts_with(&format!("{HEADER}\n")));
        assert_eq!(parse_pieces_csv(&text), Some(all));
        // Six fields under the new header (or seven under the old) is not a ledger.
        assert_eq!(
            parse_pieces_csv(&format!("{HEADER}\n0,1,1.0,2,c,0\n")),
            None
        );
        assert_eq!(
            parse_pieces_csv(&format!("{HEADER_V1}\n0,1,1.0,2,c,0,b\n")),
            None
        );
    }

    #[test]
    fn a_foreign_file_is_not_a_ledger() {
        assert_eq!(parse_pieces_csv("step,t_s\n1,2\n"), None);
        assert_eq!(
            parse_pieces_csv(&format!("{HEADER}\n1,2,x,2,c,0,b\n")),
            None
        );
    }

    #[test]
    fn a_run_without_a_ledger_gets_one_unrecorded_piece() {
        let p = pieces_before(None, 5000, 600.0);
        assert_eq!(p.len(), 1);
        assert_eq!((p[0].from_step, p[0].to_step), (0, 5000));
        assert_eq!(p[0].wall_seconds, 600.0);
        assert_eq!(p[0].cpu, "unrecorded");
    }

    #[test]
    fn a_complete_ledger_is_kept_as_it_is() {
        let rec = vec![piece(0, 100, 10.0), piece(100, 300, 25.0)];
        assert_eq!(pieces_before(Some(rec.clone()), 300, 35.0), rec);
    }

    #[test]
    fn an_older_checkpoint_drops_the_pieces_past_it_and_fills_the_gap() {
        // The newest checkpoint (step 300) was corrupt; the run resumes from step 200,
        // which its runner state says took 30 s: 10 s of them in the recorded piece 0–100.
        let rec = vec![piece(0, 100, 10.0), piece(100, 300, 25.0)];
        let p = pieces_before(Some(rec), 200, 30.0);
        assert_eq!(p.len(), 2);
        assert_eq!((p[1].from_step, p[1].to_step), (100, 200));
        assert!((p[1].wall_seconds - 20.0).abs() < 1e-12);
        let total: f64 = p.iter().map(|q| q.wall_seconds).sum();
        assert!((total - 30.0).abs() < 1e-12);
    }
}
