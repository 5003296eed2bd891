//! Reader of a LAMMPS `write_data` file with `Atoms # sphere` rows
//! (`id type diameter density x y z [ix iy iz]`, SI units), optionally gzipped.

use super::vec3::V3;
use crate::sim::SetupError;
use std::io::Read;
use std::path::Path;

/// Grains of a LAMMPS data file, sorted by atom id.
#[derive(Debug, Clone)]
pub struct LammpsGrains {
    pub pos: Vec<V3>,
    pub radius: Vec<f64>,
    pub density: f64,
}

pub fn read_data(path: &Path) -> Result<LammpsGrains, SetupError> {
    let err = |m: String| SetupError(format!("{}: {m}", path.display()));
    let raw = std::fs::read(path).map_err(|e| err(format!("cannot read ({e})")))?;
    let text = if raw.starts_with(&[0x1f, 0x8b]) {
        let mut s = String::new();
        flate2::read::GzDecoder::new(&raw[..])
            .read_to_string(&mut s)
            .map_err(|e| err(format!("bad gzip ({e})")))?;
        s
    } else {
        String::from_utf8(raw).map_err(|_| err("not UTF-8 text".into()))?
    };
    parse(&text).map_err(err)
}

pub fn parse(text: &str) -> Result<LammpsGrains, String> {
    let mut lines = text.lines();
    let mut n_atoms = None;
    for l in lines.by_ref() {
        let t = l.trim();
        if t.ends_with("atoms") {
            n_atoms = t
                .split_whitespace()
                .next()
                .and_then(|x| x.parse::<usize>().ok());
        }
        if t.starts_with("Atoms") {
            if !t.contains("sphere") {
                return Err(format!("expected `Atoms # sphere`, found `{t}`"));
            }
            break;
        }
    }
    let n = n_atoms.ok_or("no `N atoms` header line")?;
    let mut rows: Vec<(u64, V3, f64, f64)> = Vec::with_capacity(n);
    for l in lines {
        let t = l.trim();
        if t.is_empty() {
            if rows.is_empty() {
                continue;
            }
            break;
        }
        let v: Vec<&str> = t.split_whitespace().collect();
        if v.len() < 7 {
            return Err(format!(
                "atom line with {} columns (need 7): `{t}`",
                v.len()
            ));
        }
        let f = |k: usize| {
            v[k].parse::<f64>()
                .map_err(|_| format!("bad number `{}`", v[k]))
        };
        let id = v[0]
            .parse::<u64>()
            .map_err(|_| format!("bad id `{}`", v[0]))?;
        let (d, rho) = (f(2)?, f(3)?);
        if !(d > 0.0 && rho > 0.0) {
            return Err(format!("atom {id}: diameter and density must be > 0"));
        }
        rows.push((id, [f(4)?, f(5)?, f(6)?], 0.5 * d, rho));
    }
    if rows.len() != n {
        return Err(format!("header says {n} atoms, found {}", rows.len()));
    }
    rows.sort_by_key(|r| r.0);
    let density = rows[0].3;
    if rows.iter().any(|r| (r.3 - density).abs() > 1e-9 * density) {
        return Err("grains of different densities are not supported".into());
    }
    Ok(LammpsGrains {
        pos: rows.iter().map(|r| r.1).collect(),
        radius: rows.iter().map(|r| r.2).collect(),
        density,
    })
}

/// Whether the grains `g` can start a collapse of scene `s` (`packing.source`): the scene's
/// density (the grains' masses), diameters within `material.diameter_m` (1 ± spread) (the
/// time step, the pair list and the deposit's bins are set by it), and every grain inside the
/// column's cylinder and above the floor, to half a radius of overlap (a packing at rest
/// overlaps its walls by δ = F/k_n ≪ R; more is a column of another radius or frame).
pub fn check_column(s: &super::DemScene, g: &LammpsGrains) -> Result<(), String> {
    let m = &s.material;
    if g.pos.is_empty() {
        return Err("it holds no grains".into());
    }
    if (g.density - m.density_kg_per_m3).abs() > 1e-6 * m.density_kg_per_m3 {
        return Err(format!(
            "its density {} kg/m³ is not material.density_kg_per_m3 = {}",
            g.density, m.density_kg_per_m3
        ));
    }
    let (lo, hi) = (
        m.diameter_m * (1.0 - m.diameter_spread) * (1.0 - 1e-6),
        m.diameter_m * (1.0 + m.diameter_spread) * (1.0 + 1e-6),
    );
    let r_i = s.geometry.r_i_m;
    for (k, (x, &r)) in g.pos.iter().zip(&g.radius).enumerate() {
        let d = 2.0 * r;
        if !(lo..=hi).contains(&d) {
            return Err(format!(
                "grain {} (by id) has diameter {d} m, outside material.diameter_m = {} m \
                 × (1 ± material.diameter_spread = {})",
                k + 1,
                m.diameter_m,
                m.diameter_spread
            ));
        }
        let rho = x[0].hypot(x[1]);
        if rho + r > r_i + 0.5 * r || x[2] - r < -0.5 * r || !x.iter().all(|c| c.is_finite()) {
            return Err(format!(
                "grain {} (by id) at ({}, {}, {}) m is not inside the column (r + R ≤ r_i = {r_i} m, \
                 z ≥ R, to half a radius of overlap; the floor is z = 0, the axis x = y = 0)",
                k + 1,
                x[0],
                x[1],
                x[2]
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    #[test]
    fn parses_sphere_rows_and_rejects_short_files() {
        let t = "LAMMPS data\n\n2 atoms\n1 atom types\n\nAtoms # sphere\n\n2 1 0.002 1000 0 0 3 0 0 0\n1 1 0.001 1000 1 2 3 0 0 0\n\nVelocities\n\n1 0 0 0 0 0 0\n";
        let g = super::parse(t).unwrap();
        assert_eq!(g.pos[0], [1.0, 2.0, 3.0]);
        assert_eq!(g.radius, vec![0.0005, 0.001]);
        assert!(super::parse("3 atoms\nAtoms # sphere\n\n1 1 0.001 1000 1 2 3\n").is_err());
    }
}
