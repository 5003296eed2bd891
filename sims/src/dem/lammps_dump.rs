//! Reader of LAMMPS `dump custom` text files (LAMMPS documentation, `dump`: each snapshot is
//! `ITEM: TIMESTEP`, `ITEM: NUMBER OF ATOMS`, `ITEM: BOX BOUNDS …` and `ITEM: ATOMS` with
//! the column names, then one row per atom). A file may hold one snapshot or several.

use std::path::Path;

/// One snapshot, its atoms sorted by id.
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    pub step: u64,
    pub id: Vec<u64>,
    pub pos: Vec<[f64; 3]>,
    pub vel: Vec<[f64; 3]>,
    pub radius: Vec<f64>,
    /// Per-atom mass [kg] when the dump has a `mass` column.
    pub mass: Option<Vec<f64>>,
    /// ω [rad/s] when the dump has `omegax omegay omegaz`.
    pub omega: Option<Vec<[f64; 3]>>,
}

/// The columns a snapshot must have: id, radius, position and velocity.
pub const REQUIRED: [&str; 8] = ["id", "radius", "x", "y", "z", "vx", "vy", "vz"];

/// One atom's row: id, position, velocity, radius, mass (0 without the column), ω.
type Row = (u64, [f64; 3], [f64; 3], f64, f64, [f64; 3]);

/// Every snapshot of the dump file at `path`, in file order.
pub fn read_dump(path: &Path) -> Result<Vec<Snapshot>, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
    parse(&text).map_err(|(line, why)| format!("{}:{line}: {why}", path.display()))
}

/// [`read_dump`] on text; errors carry the 1-based line.
pub fn parse(text: &str) -> Result<Vec<Snapshot>, (usize, String)> {
    let lines: Vec<&str> = text.lines().collect();
    let mut out = Vec::new();
    let mut k = 0;
    let expect = |k: usize, item: &str| -> Result<(), (usize, String)> {
        match lines.get(k) {
            Some(l) if l.trim_start().starts_with(item) => Ok(()),
            Some(l) => Err((k + 1, format!("expected `{item}`, found `{}`", l.trim()))),
            None => Err((k + 1, format!("the file ends where `{item}` was expected"))),
        }
    };
    let value = |k: usize| -> Result<&str, (usize, String)> {
        lines
            .get(k)
            .map(|l| l.trim())
            .ok_or((k + 1, "the file ends inside a snapshot header".to_string()))
    };
    while k < lines.len() {
        if lines[k].trim().is_empty() {
            k += 1;
            continue;
        }
        expect(k, "ITEM: TIMESTEP")?;
        let step = value(k + 1)?
            .parse::<u64>()
            .map_err(|_| (k + 2, format!("bad timestep `{}`", lines[k + 1].trim())))?;
        expect(k + 2, "ITEM: NUMBER OF ATOMS")?;
        let n = value(k + 3)?
            .parse::<usize>()
            .map_err(|_| (k + 4, format!("bad atom count `{}`", lines[k + 3].trim())))?;
        expect(k + 4, "ITEM: BOX BOUNDS")?;
        expect(k + 8, "ITEM: ATOMS")?;
        let names: Vec<&str> = lines[k + 8].split_whitespace().skip(2).collect();
        let col = |name: &str| names.iter().position(|c| *c == name);
        for r in REQUIRED {
            if col(r).is_none() {
                return Err((
                    k + 9,
                    format!(
                        "no `{r}` column (a dump needs {}; `talus export lammps` writes them)",
                        REQUIRED.join(" ")
                    ),
                ));
            }
        }
        let c = |name: &str| col(name).unwrap_or(0);
        let omega_cols = ["omegax", "omegay", "omegaz"].map(col);
        let has_omega = omega_cols.iter().all(Option::is_some);
        let mass_col = col("mass");
        let mut rows: Vec<Row> = Vec::with_capacity(n);
        for j in 0..n {
            let at = k + 9 + j;
            let l = lines.get(at).ok_or((
                at + 1,
                format!("the snapshot of step {step} ends after {j} of {n} atoms"),
            ))?;
            let v: Vec<&str> = l.split_whitespace().collect();
            if v.len() != names.len() {
                return Err((
                    at + 1,
                    format!("{} values for {} columns", v.len(), names.len()),
                ));
            }
            let f = |i: usize| -> Result<f64, (usize, String)> {
                v[i].parse::<f64>().ok().filter(|x| x.is_finite()).ok_or((
                    at + 1,
                    format!("bad number `{}` in column `{}`", v[i], names[i]),
                ))
            };
            let id = v[c("id")]
                .parse::<u64>()
                .map_err(|_| (at + 1, format!("bad atom id `{}`", v[c("id")])))?;
            let w = if has_omega {
                let [a, b, cc] = omega_cols.map(|o| o.unwrap_or(0));
                [f(a)?, f(b)?, f(cc)?]
            } else {
                [0.0; 3]
            };
            rows.push((
                id,
                [f(c("x"))?, f(c("y"))?, f(c("z"))?],
                [f(c("vx"))?, f(c("vy"))?, f(c("vz"))?],
                f(c("radius"))?,
                match mass_col {
                    Some(m) => f(m)?,
                    None => 0.0,
                },
                w,
            ));
        }
        rows.sort_by_key(|r| r.0);
        if rows.windows(2).any(|w| w[0].0 == w[1].0) {
            return Err((k + 9, format!("step {step}: an atom id appears twice")));
        }
        out.push(Snapshot {
            step,
            id: rows.iter().map(|r| r.0).collect(),
            pos: rows.iter().map(|r| r.1).collect(),
            vel: rows.iter().map(|r| r.2).collect(),
            radius: rows.iter().map(|r| r.3).collect(),
            mass: mass_col.map(|_| rows.iter().map(|r| r.4).collect()),
            omega: has_omega.then(|| rows.iter().map(|r| r.5).collect()),
        });
        k += 9 + n;
    }
    if out.is_empty() {
        return Err((1, "no snapshot (`ITEM: TIMESTEP`) in the file".into()));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    const TWO: &str = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS ff ff ff\n-1 1\n-1 1\n0 1\n\
ITEM: ATOMS id type radius x y z vx vy vz omegax omegay omegaz\n2 1 0.5 1 2 3 0 0 -1 0 0 0\n1 1 0.25 4 5 6 1 0 0 0 7 0\n\
ITEM: TIMESTEP\n100\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS ff ff ff\n-1 1\n-1 1\n0 1\n\
ITEM: ATOMS id type radius x y z vx vy vz omegax omegay omegaz\n1 1 0.25 4 5 5 1 0 0 0 7 0\n2 1 0.5 1 2 2 0 0 -1 0 0 0\n";

    #[test]
    fn reads_snapshots_sorted_by_id() {
        let s = parse(TWO).unwrap();
        assert_eq!(s.len(), 2);
        assert_eq!((s[0].step, s[1].step), (0, 100));
        assert_eq!(s[0].id, vec![1, 2]);
        assert_eq!(s[0].pos[0], [4.0, 5.0, 6.0]);
        assert_eq!(s[0].radius, vec![0.25, 0.5]);
        assert_eq!(s[1].pos[1], [1.0, 2.0, 2.0]);
        assert_eq!(s[0].omega.as_ref().unwrap()[0], [0.0, 7.0, 0.0]);
        assert!(s[0].mass.is_none());
    }

    #[test]
    fn names_the_line_of_what_is_wrong() {
        let cut = &TWO[..TWO.find("1 1 0.25 4 5 6").unwrap()];
        let (line, why) = parse(cut).unwrap_err();
        assert_eq!(line, 11, "{why}");
        assert!(why.contains("ends after 1 of 2"), "{why}");
        let no_v = TWO.replace("vx vy vz", "fx fy fz");
        let (line, why) = parse(&no_v).unwrap_err();
        assert_eq!(line, 9);
        assert!(why.contains("no `vx` column"), "{why}");
        assert!(parse("").unwrap_err().1.contains("no snapshot"));
    }
}
