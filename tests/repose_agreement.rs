//! The run's repose angle (talus_sims::observables) and the report's (talus_reports::fit) are
//! one line fit (talus_fit::huber_line) over points each side finds for itself: the run from
//! its particles, in metres; the report from the run's files, in units of r_i, keeping the
//! bins of the window the run's summary names. The report must find the run's bins and
//! then give the run's angle.

use talus_reports::fit::repose::fit_repose_in;
use talus_sims::observables::synthetic::cone_lattice;
use talus_sims::observables::{deposit_profile, Deposit};

#[test]
fn run_and_report_fit_the_same_repose_angle() {
    // A lattice cone (Δx = 5 mm, tip 0.1 m, 25°) with the top particle of every column in
    // 0.10 m ≤ r < 0.105 m removed: a surface dip, where the fits' robustness matters.
    let (dx, r_i) = (0.005, 0.05);
    let t = 25f64.to_radians().tan();
    let mut p = cone_lattice(dx, 0.1, t, 0.1, 0.0, 1);
    let keep: Vec<bool> = p
        .position
        .iter()
        .map(|x| {
            let r = x[0].hypot(x[1]);
            !((0.1..0.105).contains(&r) && x[2] + 1.5 * dx > 0.1 - r * t)
        })
        .collect();
    let mut k = keep.iter();
    p.position.retain(|_| *k.next().unwrap());
    p.velocity.truncate(p.position.len());
    p.mass.truncate(p.position.len());
    let profile = deposit_profile(&p.view(), r_i, dx);
    let run = Deposit::from_profile(&profile).unwrap();
    let r: Vec<f64> = (0..profile.len())
        .map(|k| profile.r_centre(k) / r_i)
        .collect();
    let h: Vec<f64> = profile.h_m.iter().map(|v| v / r_i).collect();
    assert_agree(&r, &h, &run, r_i, "cone", 25.0);
}

/// The report's fit over (r, h) [r_i] in the run's window uses the run's bins and gives its
/// angle within 1e-9° (the same line, but through points scaled by 1/r_i, which rounds), and
/// both are the lattice's `alpha` within 1.5°.
fn assert_agree(r: &[f64], h: &[f64], run: &Deposit, r_i: f64, what: &str, alpha: f64) {
    let window = (run.window.0 / r_i, run.window.1 / r_i);
    let report = fit_repose_in(r, h, Some(window), what).unwrap();
    assert_eq!(report.points, run.fit_bins);
    assert_eq!(report.r_window, [window.0, window.1]);
    assert!(
        (report.angle_deg - run.repose_angle_deg).abs() < 1e-9,
        "report {} vs run {}",
        report.angle_deg,
        run.repose_angle_deg
    );
    assert!(
        (run.repose_angle_deg - alpha).abs() < 1.5,
        "{}",
        run.repose_angle_deg
    );
}

/// The same for an SPH deposit, whose α_r is fitted to the volume-equivalent surface: the
/// report fits `surface.csv`'s samples (r/r_i, h/r_i as written) over the run's window.
#[test]
fn run_and_report_fit_the_same_volume_surface() {
    use talus_sims::observables::volume_surface::volume_surface;
    use talus_sims::observables::ReposeSurface;
    // A coarse truncated cone: six rows (Δx = 5 mm, flat top 0.03 m), 25°.
    let (dx, r_i) = (0.005, 0.05);
    let t = 25f64.to_radians().tan();
    let p = cone_lattice(dx, 0.03, t, 0.03 + 0.04 * t, 0.1, 3);
    let view = p.view();
    let profile = deposit_profile(&view, r_i, dx);
    let run = Deposit::from_view(&view, &profile).unwrap();
    assert_eq!(run.repose_surface, ReposeSurface::Volume);
    let s = volume_surface(&view).unwrap();
    let r: Vec<f64> = s.r_m.iter().map(|v| v / r_i).collect();
    let h: Vec<f64> = s.h_m.iter().map(|v| v / r_i).collect();
    assert_agree(&r, &h, &run, r_i, "coarse cone", 25.0);
}

/// The same for a DEM deposit, whose α_r is fitted to the half-bulk solid-fraction surface
/// (written to `surface.csv` as for SPH): spheres of d = 5 mm on a face-centred cubic
/// lattice cut to a six-diameter truncated cone at 30°.
#[test]
fn run_and_report_fit_the_same_solid_fraction_surface() {
    use talus_sims::observables::{repose_surface, ReposeSurface};
    let (d, r_i) = (0.005, 0.05);
    let t = 30f64.to_radians().tan();
    let (h, r_toe) = (6.0 * d, 0.03 + 6.0 * d / t);
    let a = d * 2f64.sqrt();
    let mut position = Vec::new();
    let n = (r_toe / a).ceil() as i64 + 2;
    for k in 0..(h / a).ceil() as i64 + 2 {
        for j in -n..n {
            for i in -n..n {
                for b in [
                    [0.0, 0.0, 0.0],
                    [0.5, 0.5, 0.0],
                    [0.5, 0.0, 0.5],
                    [0.0, 0.5, 0.5],
                ] {
                    let x = (i as f64 + b[0] + 0.3) * a;
                    let y = (j as f64 + b[1] + 0.1) * a;
                    let z = (k as f64 + b[2]) * a + 0.5 * d;
                    if z + 0.5 * d <= h.min((r_toe - x.hypot(y)) * t) + 1e-12 {
                        position.push([x, y, z]);
                    }
                }
            }
        }
    }
    let mut p = talus_sims::observables::synthetic::Particles::sph(d, position);
    p.radius = Some(vec![0.5 * d; p.position.len()]);
    let view = p.view();
    let profile = deposit_profile(&view, r_i, d);
    let run = Deposit::from_view(&view, &profile).unwrap();
    assert_eq!(run.repose_surface, ReposeSurface::SolidFraction);
    assert!(
        (run.repose_angle_deg - 30.0).abs() < 1.5,
        "{}",
        run.repose_angle_deg
    );
    let (s, _) = repose_surface(&view, &profile).unwrap();
    let r: Vec<f64> = s.r_m.iter().map(|v| v / r_i).collect();
    let h: Vec<f64> = s.h_m.iter().map(|v| v / r_i).collect();
    assert_agree(&r, &h, &run, r_i, "FCC cone", 30.0);
}

/// `talus::remeasure::remeasure` reads a run's last frame and scene and, with the rules
/// unchanged since the run, gives the summary's h_f, r_f and α_r within 1e-9 relative (the
/// frame's positions are printed with round-trip digits).
#[test]
fn remeasuring_a_run_gives_its_summary() {
    let dir = std::env::temp_dir().join(format!("talus-remeasure-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let scene = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenes/quick-sph-release-a2.toml"
    );
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_talus"))
        .args(["run", scene, "--out", dir.to_str().unwrap(), "--quiet"])
        // The quasi-static quick presets' soft soil and half step: a quarter of the steps.
        .args(["--set", "material.bulk_modulus_pa=1e5"])
        .args(["--set", "numerics.time_step_factor=0.5"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    let (d, _) = talus::remeasure::remeasure(&dir).unwrap();
    let close = |a: f64, key: &str| {
        let b = s[key].as_f64().unwrap();
        assert!(
            (a - b).abs() <= 1e-9 * b.abs().max(1.0),
            "{key}: {a} vs {b}"
        );
    };
    close(d.h_f_m, "h_f_m");
    close(d.r_f_m, "r_f_m");
    close(d.repose_angle_deg, "repose_angle_deg");
    assert_eq!(s["repose_surface"], "volume");
    let _ = std::fs::remove_dir_all(&dir);
}
