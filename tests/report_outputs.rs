//! What a researcher gets from `talus report`: kept results (summary.json and the CSVs, no
//! status.json, no frames) are reported, a directory given twice counts once, wall-released
//! runs are labelled dynamic and compared with Lube et al. 2004, and the figures that were
//! wrong (Fig. 12's legend and colours, Fig. 17 for a release run, the Lajeunesse curve, the
//! shrunk strips) are drawn as they should be.

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;
use talus_reports::records::{load_runs, Method};
use talus_reports::synthetic::{write_run, SyntheticRun};

fn fresh(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn measured(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("docs/measured")
        .join(name)
}

/// `talus report DIRS... --out OUT`: (success, stderr, report.json, index.html).
fn report(dirs: &[PathBuf], out: &Path) -> (bool, String, Value, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_talus"))
        .arg("report")
        .args(dirs)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr).into_owned();
    if !o.status.success() {
        return (false, stderr, Value::Null, String::new());
    }
    let json =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    (true, stderr, json, html)
}

fn figure<'a>(json: &'a Value, id: &str) -> &'a Value {
    json["figures"]
        .as_array()
        .unwrap()
        .iter()
        .find(|f| f["id"] == id)
        .unwrap_or_else(|| panic!("no figure {id}"))
}

#[test]
fn kept_results_are_reported_from_the_summary_and_the_csvs() {
    let out = fresh("report_kept_results");
    let dirs = [measured("paper-sph-a2"), measured("paper-sph-a0.55")];
    assert!(!dirs[0].join("status.json").exists() && !dirs[0].join("frames.pvd").exists());
    let (ok, stderr, json, _) = report(&dirs, &out);
    assert!(ok, "{stderr}");
    assert_eq!(json["report"]["runs"].as_array().unwrap().len(), 2);
    // Drawn from summary.json, profile.csv, surface.csv and history.csv alone.
    for id in [
        "fig10_nondeformed",
        "fig11_repose_sph",
        "fig14_height_runout",
        "fig15_runout_length",
        "fig16_energy",
        "fig17_heights",
        "series_paper-sph-a2",
    ] {
        assert!(figure(&json, id)["missing"].is_null(), "{id}");
        assert!(out.join(format!("figures/{id}.svg")).is_file(), "{id}");
    }
    // Drawn from frames: missing, with the reason.
    for id in [
        "fig03_sections_sph_a0.55",
        "fig05_sections_sph_a2",
        "fig09_plastic_strain",
        "frame_series_paper-sph-a2",
    ] {
        let why = figure(&json, id)["missing"].as_str().unwrap().to_string();
        assert!(why.contains("has no frames.pvd"), "{id}: {why}");
    }
    assert!(stderr.contains("has no frames.pvd"), "{stderr}");
}

#[test]
fn a_summary_that_is_not_complete_is_still_refused_without_status_json() {
    let base = fresh("report_kept_incomplete");
    let dir = base.join("sph-a2");
    write_run(
        &dir,
        &SyntheticRun {
            status: "failed",
            ..SyntheticRun::new(Method::Sph, 2.0, 25.0, 1)
        },
    )
    .unwrap();
    std::fs::remove_file(dir.join("status.json")).unwrap();
    let (ok, stderr, _, _) = report(&[dir], &base.join("out"));
    assert!(!ok && stderr.contains("\"failed\""), "{stderr}");
}

#[test]
fn a_directory_given_twice_counts_once_and_one_run_shows_its_fit_interval() {
    let base = fresh("report_twice");
    let dir = base.join("sph-a2");
    write_run(&dir, &SyntheticRun::new(Method::Sph, 2.0, 25.0, 1)).unwrap();
    let again = base.join("./sph-a2/../sph-a2");
    let (ok, stderr, json, html) = report(&[dir, again], &base.join("out"));
    assert!(ok, "{stderr}");
    assert_eq!(json["report"]["runs"].as_array().unwrap().len(), 1);
    assert_eq!(json["report"]["sph"]["runs"], 1);
    let run = &json["report"]["runs"][0]["repose"];
    let ci = &json["report"]["sph"]["repose_ci95_deg"];
    assert_eq!(ci, &run["angle_ci95_deg"]);
    let (lo, hi) = (ci[0].as_f64().unwrap(), ci[1].as_f64().unwrap());
    assert!(hi > lo, "a fit's interval has a width: [{lo}, {hi}]");
    assert!(html.contains(&format!(
        "[{lo:.2}°, {hi:.2}°] (1 run: its fit's 95 % interval)"
    )));
    assert!(!html.contains("± 0.00°"));
}

#[test]
fn release_runs_are_dynamic_and_compared_with_lube() {
    let base = fresh("report_release");
    let (qs, rel) = (base.join("sph-a1"), base.join("sph-release-a1"));
    write_run(&qs, &SyntheticRun::new(Method::Sph, 1.0, 25.0, 1)).unwrap();
    write_run(
        &rel,
        &SyntheticRun {
            wall_motion: "release",
            ..SyntheticRun::new(Method::Sph, 1.0, 25.0, 2)
        },
    )
    .unwrap();
    let (ok, stderr, json, html) = report(&[qs.clone(), rel.clone()], &base.join("out"));
    assert!(ok, "{stderr}");
    let runs = json["report"]["runs"].as_array().unwrap();
    assert_eq!(runs[0]["dynamic"], false);
    assert!(runs[0]["lube"].is_null());
    assert_eq!(runs[1]["dynamic"], true);
    // Lube et al. 2004 at a = 1: (r_∞ − r_i)/r_i = 1.24 a, d/V^(1/3) = 1.05 a^0.55.
    let lube = &runs[1]["lube"];
    assert!((lube["runout_ratio"].as_f64().unwrap() - 1.24).abs() < 1e-12);
    assert!((lube["d_over_cbrt_v"].as_f64().unwrap() - 1.05).abs() < 1e-12);
    let measured = runs[1]["runout_ratio"].as_f64().unwrap();
    assert!((lube["runout_vs_lube"].as_f64().unwrap() - (measured / 1.24 - 1.0)).abs() < 1e-12);
    // The quasi-static summary holds the quasi-static run only.
    assert_eq!(json["report"]["sph"]["runs"], 1);
    assert_eq!(json["report"]["sph"]["dynamic_runs"], 1);
    assert!(html.contains("<b>dynamic</b> (wall released)"));
    assert!(html.contains("Lube et al. 2004 (dynamic)</td>"));
    let fig17 = figure(&json, "fig17_heights");
    assert!(fig17["caption"].as_str().unwrap().contains("SPH a = 1.00"));
    let svg = std::fs::read_to_string(base.join("out/figures/fig14_height_runout.svg")).unwrap();
    assert!(svg.contains("SPH wall released (dynamic)"));

    // A release run alone: Fig. 17 is left out, with the reason.
    let (ok, stderr, json, _) = report(&[rel], &base.join("out-release"));
    assert!(ok, "{stderr}");
    let why = figure(&json, "fig17_heights")["missing"]
        .as_str()
        .unwrap()
        .to_string();
    assert!(
        why.contains("wall-released run has no wall radius"),
        "{why}"
    );
}

#[test]
fn figures_that_were_wrong() {
    let base = fresh("report_wrong_figures");
    let (sph, dem) = (base.join("sph-a2"), base.join("dem-a2"));
    write_run(&sph, &SyntheticRun::new(Method::Sph, 2.0, 25.0, 1)).unwrap();
    write_run(&dem, &SyntheticRun::new(Method::Dem, 2.0, 24.5, 2)).unwrap();
    // Each fits the surface of its surface.csv (SPH: volume-equivalent height; DEM: half-bulk
    // solid fraction); the synthetic runs write none, so their profile stands in for it.
    for d in [&sph, &dem] {
        std::fs::copy(d.join("profile.csv"), d.join("surface.csv")).unwrap();
    }
    let runs = load_runs(&[sph.clone(), dem.clone()]).unwrap();
    let (_, figs) = talus_reports::output::assemble(&runs, &[]).unwrap();
    let svg = |id: &str| {
        figs.iter()
            .find(|f| f.id == id)
            .and_then(|f| f.svg.clone())
            .unwrap_or_else(|| panic!("{id} not drawn"))
    };
    let fig12 = svg("fig12_repose_dem");
    assert!(fig12.contains("half-bulk solid-fraction surface (fitted)"));
    assert!(!fig12.contains("volume-equivalent"));
    // The surface is in the DEM colour, the repose line in another.
    assert!(fig12.contains("stroke=\"#D62728\"") && fig12.contains("stroke=\"#000000\""));
    assert!(svg("fig11_repose_sph").contains("volume-equivalent surface (fitted)"));
    assert!(!svg("fig14_height_runout").contains("Lajeunesse"));
    // The strips of Figs. 5 and 6 are at most 1100 px wide: shown at their size, not shrunk.
    for id in ["fig05_sections_sph_a2", "fig06_sections_dem_a2"] {
        let s = svg(id);
        let w: u32 = s
            .split("width=\"")
            .nth(1)
            .and_then(|v| v.split('"').next())
            .and_then(|v| v.parse().ok())
            .unwrap();
        assert!(w <= 1100, "{id}: {w} px");
    }
}

/// The reports read what the simulator writes, binary (the default) and ASCII alike, to the bit.
#[test]
fn the_reports_read_binary_and_ascii_frames_alike() {
    use talus_sims::observables::synthetic::Particles;
    use talus_sims::output::vtu::vtu_text;
    use talus_sims::scene::VtuFormat;
    let p = Particles::sph(0.01, vec![[0.1, 0.2, 0.3], [-1.0, 1e-9, 2.0 / 3.0]]);
    let (lh, lv) = ([0, 7], [-2, 3]);
    let strain = [0.0, 0.125];
    let mut view = p.view();
    view.layer_h = Some(&lh);
    view.layer_v = Some(&lv);
    view.plastic_strain = Some(&strain);
    let base = fresh("report_reads_binary");
    std::fs::create_dir_all(&base).unwrap();
    for format in [VtuFormat::Binary, VtuFormat::Ascii] {
        let path = base.join(format!("{format:?}.vtu"));
        std::fs::write(&path, vtu_text(&view, 0.5, 0.25, format)).unwrap();
        let f = talus_reports::records::vtu::read_frame(&path).unwrap();
        assert_eq!(f.x, [0.1, -1.0]);
        assert_eq!(f.y, [0.2, 1e-9]);
        assert_eq!(f.z, [0.3, 2.0 / 3.0]);
        assert_eq!((f.layer_h, f.layer_v), (lh.to_vec(), lv.to_vec()));
        assert_eq!(f.plastic_strain.unwrap(), strain);
    }
}

/// `--help` of `run`, `report` and `cache` shows one example and the units of what each prints.
#[test]
fn help_shows_an_example_and_the_units() {
    for (cmd, example, units) in [
        ("run", "talus run scenes/", "t_f [s]"),
        ("report", "talus report docs/measured/", "angles in degrees"),
        ("cache", "talus cache list", "MiB"),
        ("check", "talus check scenes/", "dt [s]"),
    ] {
        let o = Command::new(env!("CARGO_BIN_EXE_talus"))
            .args([cmd, "--help"])
            .output()
            .unwrap();
        let help = String::from_utf8_lossy(&o.stdout);
        assert!(o.status.success(), "{cmd}");
        assert!(
            help.contains("Example:") && help.contains(example),
            "{cmd}: {help}"
        );
        assert!(help.contains(units), "{cmd}: {help}");
    }
}

/// A run without frames whose history.csv has `front_m` and the density range (as this
/// version writes them) gets its front and density series drawn from history.csv, one point
/// per row, with the density panel.
#[test]
fn the_front_and_density_series_come_from_history_csv_when_it_has_them() {
    let base = fresh("report_front_from_history");
    let dir = base.join("sph-a2");
    let run = SyntheticRun::new(Method::Sph, 2.0, 25.0, 1);
    write_run(&dir, &run).unwrap();
    std::fs::remove_file(dir.join("frames.pvd")).unwrap();
    std::fs::remove_dir_all(dir.join("frames")).unwrap();
    let h = std::fs::read_to_string(dir.join("history.csv")).unwrap();
    let mut lines = h.lines();
    let mut text = format!(
        "{},front_m,density_min_kg_per_m3,density_mean_kg_per_m3,density_max_kg_per_m3\n",
        lines.next().unwrap()
    );
    let rows: Vec<&str> = lines.filter(|l| !l.is_empty()).collect();
    for (k, l) in rows.iter().enumerate() {
        // The front grows from 1.0 to 1.5 r_i; ρ from 1400 to 1600 about 1500 kg/m³.
        let f = k as f64 / (rows.len() - 1) as f64;
        let r_i = run.r_i_m;
        text.push_str(&format!(
            "{l},{},{},1500,{}\n",
            r_i * (1.0 + 0.5 * f),
            1500.0 - 100.0 * f,
            1500.0 + 100.0 * f
        ));
    }
    std::fs::write(dir.join("history.csv"), text).unwrap();
    let out = base.join("report");
    let (ok, stderr, json, _) = report(&[dir], &out);
    assert!(ok, "{stderr}");
    let f = figure(&json, "frame_series_sph-a2");
    assert!(f["missing"].is_null(), "{f}");
    let caption = f["caption"].as_str().unwrap();
    assert!(
        caption.contains(&format!("history.csv ({} rows)", rows.len())),
        "{caption}"
    );
    let svg = std::fs::read_to_string(out.join("figures/frame_series_sph-a2.svg")).unwrap();
    assert!(svg.contains("density"), "no density panel");
}

/// A scene that states its column's deposit without its shortcuts (`[scene.reference]`)
/// gets each result beside it, in report.json and index.html; a malformed one is refused
/// with the file named.
#[test]
fn a_scene_reference_is_reported_beside_the_run() {
    let base = fresh("report_reference");
    let (quick, plain) = (base.join("quick-sph-a1"), base.join("sph-a2"));
    write_run(&quick, &SyntheticRun::new(Method::Sph, 1.0, 27.0, 1)).unwrap();
    write_run(&plain, &SyntheticRun::new(Method::Sph, 2.0, 25.0, 2)).unwrap();
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(quick.join("summary.json")).unwrap())
            .unwrap();
    let scene = std::fs::read_to_string(quick.join("scene.toml")).unwrap();
    let table = "\n[scene.reference]\noverrides = [\"material.bulk_modulus_pa=5e6\", \"wall.midi_number=1e-3\"]\n\
                 measured_in = \"docs/measured/quick-shortcuts/x\"\nrepose_deg = 25.5\n\
                 final_height_ratio = 0.75\nruns_out = 0\nrunout_ratio = 0.6\n";
    // An unknown key is refused, naming the file.
    std::fs::write(quick.join("scene.toml"), format!("{scene}{table}")).unwrap();
    let (ok, stderr, _, _) = report(&[quick.clone(), plain.clone()], &base.join("bad"));
    assert!(!ok);
    assert!(
        stderr.contains("quick-sph-a1/scene.toml: [scene.reference]")
            && stderr.contains("runs_out"),
        "{stderr}"
    );
    std::fs::write(
        quick.join("scene.toml"),
        format!("{scene}{}", table.replace("runs_out = 0\n", "")),
    )
    .unwrap();
    let (ok, stderr, json, html) = report(&[quick, plain], &base.join("out"));
    assert!(ok, "{stderr}");
    let runs = json["report"]["runs"].as_array().unwrap();
    let r = &runs[0]["reference"];
    let diff = |k: &str, reference: f64| summary[k].as_f64().unwrap() - reference;
    assert_eq!(
        r["repose_diff_deg"].as_f64(),
        Some(diff("repose_angle_deg", 25.5))
    );
    assert_eq!(
        r["final_height_diff"].as_f64(),
        Some(diff("final_height_ratio", 0.75))
    );
    assert_eq!(r["runout_diff"].as_f64(), Some(diff("runout_ratio", 0.6)));
    assert_eq!(r["measured_in"], "docs/measured/quick-shortcuts/x");
    assert!(
        runs[1]["reference"].is_null(),
        "a scene without one has none"
    );
    assert!(html.contains("What the scenes' shortcuts cost"));
    let row = format!(
        "<td>{:.2}, 25.50, <b>{:+.2}</b></td>",
        summary["repose_angle_deg"].as_f64().unwrap(),
        diff("repose_angle_deg", 25.5)
    );
    assert!(html.contains(&row), "{row} not in the page");
    assert!(html.contains("<code>material.bulk_modulus_pa=5e6 wall.midi_number=1e-3</code>"));
}
