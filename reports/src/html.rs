//! `index.html`: one self-contained page (SVGs inlined, no external resources) with every
//! figure, the fitted numbers beside the paper's, and the runs and settings behind them.

use std::fmt::Write;

use crate::figures::Figure;
use crate::fit::power_law::PowerLawFit;
use crate::report::{MethodReport, Report};

/// Escape text for HTML.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn ci(v: Option<[f64; 2]>, digits: usize) -> String {
    v.map_or("—".into(), |[a, b]| {
        format!("[{a:.digits$}, {b:.digits$}]")
    })
}

fn law_rows(
    out: &mut String,
    label: &str,
    law: Option<&PowerLawFit>,
    why: Option<&str>,
    paper: &Report,
) {
    match law {
        Some(l) => {
            let _ = write!(
                out,
                "<tr><td>{label}: k</td><td>{:.3} {}</td><td>{:.2}</td></tr>\
                 <tr><td>{label}: n</td><td>{:.3} {}</td><td>{:.2}</td></tr>\
                 <tr><td>{label}: R²</td><td>{:.4} ({} points, a ∈ [{:.2}, {:.2}])</td><td>{:.2}</td></tr>",
                l.k, ci(l.k_ci95, 3), paper.paper.k, l.n, ci(l.n_ci95, 3), paper.paper.n,
                l.r_squared, l.points, l.a_range[0], l.a_range[1], paper.paper.r_squared
            );
        }
        None => {
            let _ = write!(
                out,
                "<tr class=\"missing\"><td>{label}: k, n, R²</td><td>missing: {}</td><td>{:.2}, {:.2}, {:.2}</td></tr>",
                escape(why.unwrap_or("not fitted")), paper.paper.k, paper.paper.n, paper.paper.r_squared
            );
        }
    }
}

fn repose_row(out: &mut String, m: &MethodReport) {
    let measured = match (
        m.repose_mean_deg,
        m.repose_half_range_deg,
        m.repose_ci95_deg,
    ) {
        (Some(mean), _, Some([lo, hi])) => {
            format!("{mean:.2}° [{lo:.2}°, {hi:.2}°] (1 run: its fit's 95 % interval)")
        }
        (Some(mean), Some(half), None) => format!(
            "{mean:.2}° ± {half:.2}° ({} runs: mean ± half-range)",
            m.runs
        ),
        _ => format!(
            "missing: {}",
            escape(m.missing.as_deref().unwrap_or("no runs"))
        ),
    };
    let _ = write!(
        out,
        "<tr{}><td>α_r {}, quasi-static</td><td>{measured}</td><td>{:.1}° ± {:.1}°</td></tr>",
        if m.runs == 0 {
            " class=\"missing\""
        } else {
            ""
        },
        m.method.label(),
        m.paper_repose_deg,
        m.paper_repose_tolerance_deg
    );
}

/// The method, and the engine where it is not talus: "DEM (LAMMPS)".
fn method_cell(r: &crate::report::RunReport) -> String {
    match &r.engine {
        Some(e) => format!("{} ({})", r.method.label(), escape(&e.to_uppercase())),
        None => r.method.label().to_string(),
    }
}

/// The runs in two tables (settings; results beside the theory or, for a dynamic run, Lube
/// et al. 2004), each scrolling sideways inside the page rather than running off it.
fn runs_tables(h: &mut String, report: &Report) {
    h.push_str("<div class=\"wide\"><table><tr><th>run</th><th>method</th><th>collapse</th><th>a</th><th>particles</th><th>steps</th><th>dt [s]</th><th>t_f [s]</th><th>wall-clock [s]</th><th>wall</th><th>u_r [m/s]</th><th>I (Eq. 19)</th><th>seed</th><th>threads</th></tr>\n");
    for r in &report.runs {
        let _ = writeln!(h, "<tr><td>{}</td><td>{}</td><td>{}</td><td>{:.2}</td><td>{}</td><td>{}</td><td>{:.3e}</td><td>{:.3}</td><td>{:.1}</td><td>{}</td><td>{:.3e}</td><td>{:.2e}</td><td>{}</td><td>{}</td></tr>",
            escape(&r.name), method_cell(r), if r.dynamic { "<b>dynamic</b> (wall released)" } else { "quasi-static" },
            r.aspect_ratio, r.particles, r.steps, r.dt_seconds, r.simulated_seconds, r.wall_seconds,
            escape(&r.wall_motion), r.wall_speed_m_per_s, r.midi_number, r.seed, r.threads);
    }
    h.push_str("</table></div>\n<div class=\"wide\"><table><tr><th>run</th><th>compared with</th><th>α_r fit [°] (95 %)</th><th>rms residual [r_i]</th><th>α_r summary [°]</th><th>h_f/r_i</th><th>(r_f−r_i)/r_i</th><th>d/V^(1/3)</th><th>ΔE/E_Pi</th></tr>\n");
    for r in &report.runs {
        let t = &r.theory_at_fitted_repose;
        let both = |m: f64, ref_: Option<f64>| match ref_ {
            Some(v) => format!("{m:.3} ({v:.3})"),
            None => format!("{m:.3} (—)"),
        };
        let (against, h_ref, ro_ref, d_ref, de_ref) = match &r.lube {
            Some(l) => (
                "Lube et al. 2004 (dynamic)",
                None,
                Some(l.runout_ratio),
                Some(l.d_over_cbrt_v),
                None,
            ),
            None => (
                "Eqs. 21–26 (quasi-static)",
                Some(t.h_f_over_r_i),
                Some(t.runout_over_r_i),
                Some(t.d_over_cbrt_v),
                Some(t.dissipated_fraction),
            ),
        };
        let _ = writeln!(h, "<tr><td>{}</td><td>{against}</td><td>{:.2} [{:.2}, {:.2}]</td><td>{:.4}</td><td>{:.2}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            escape(&r.name), r.repose.angle_deg, r.repose.angle_ci95_deg[0], r.repose.angle_ci95_deg[1],
            r.repose.rms_residual, r.repose_summary_deg,
            both(r.final_height_ratio, h_ref), both(r.runout_ratio, ro_ref),
            both(r.d_over_cbrt_v, d_ref), both(r.dissipated_energy_ratio, de_ref));
    }
    h.push_str("</table></div>\n<p>In brackets: for a quasi-static run, Eqs. 21–26 at its a and its fitted α_r; for a dynamic (wall-released) run, Lube et al. 2004 at its a (runout 1.24 a for a ≤ 1.7, else 1.6 a^(1/2); d/V^(1/3) = 1.05 a^0.55), which gives no h_f or ΔE. Dynamic runs are left out of the α_r summary and the fitted laws above.</p>\n");
}

/// The runs whose scene states the measured deposit of its column without the scene's
/// shortcuts (`[scene.reference]`), each beside it: a quick figure is never read as the
/// paper's.
fn shortcuts_table(h: &mut String, report: &Report) {
    let with: Vec<_> = report
        .runs
        .iter()
        .filter_map(|r| r.reference.as_ref().map(|c| (r, c)))
        .collect();
    if with.is_empty() {
        return;
    }
    h.push_str("<h3>What the scenes' shortcuts cost</h3>\n<p>Each of these scenes takes shortcuts (a softer soil, a faster wall, …) to run quickly. Its scene states the deposit of the same column without them, measured (<code>[scene.reference]</code>); the difference is this run's value minus that one, with α_r from summary.json in both.</p>\n");
    h.push_str("<div class=\"wide\"><table><tr><th>run</th><th>without the shortcuts (<code>--set</code>)</th><th>α_r [°]: run, reference, Δ</th><th>h_f/r_i: run, reference, Δ</th><th>(r_f−r_i)/r_i: run, reference, Δ</th><th>measured in</th></tr>\n");
    for (r, c) in with {
        let sets: Vec<String> = c.reference.overrides.iter().map(|o| escape(o)).collect();
        let _ = writeln!(
            h,
            "<tr><td>{}</td><td><code>{}</code></td><td>{:.2}, {:.2}, <b>{:+.2}</b></td><td>{:.3}, {:.3}, <b>{:+.3}</b></td><td>{:.3}, {:.3}, <b>{:+.3}</b></td><td>{}</td></tr>",
            escape(&r.name),
            sets.join(" "),
            r.repose_summary_deg,
            c.reference.repose_deg,
            c.repose_diff_deg,
            r.final_height_ratio,
            c.reference.final_height_ratio,
            c.final_height_diff,
            r.runout_ratio,
            c.reference.runout_ratio,
            c.runout_diff,
            escape(&c.reference.measured_in)
        );
    }
    h.push_str("</table></div>\n");
}

/// Render the page.
pub fn render(report: &Report, figures: &[Figure]) -> String {
    let mut h = String::new();
    h.push_str("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>talus report</title>\n<style>\n");
    h.push_str("body{font-family:sans-serif;max-width:1800px;margin:1em auto;padding:0 1em;color:#222}\n\
                table{border-collapse:collapse;margin:0.5em 0 1.5em}td,th{border:1px solid #bbb;padding:3px 8px;text-align:left;font-size:14px}\n\
                th{background:#eee}tr.missing td{background:#fde8e8}.missing-box{background:#fde8e8;border:1px solid #d33;padding:0.5em 1em}\n\
                figure{margin:1.5em 0;border-top:1px solid #ccc;padding-top:0.5em}figure svg{max-width:100%;height:auto}\n\
                figcaption{font-size:14px;color:#444}.wide{overflow-x:auto;max-width:100%}\n</style></head><body>\n");
    let _ = writeln!(h, "<h1>Quasi-static axisymmetric collapse: talus report</h1>\n<p>talus {} · {} runs · theory curves at α_r = {:.1}° (corrected Eqs. 21–26).</p>",
        escape(&report.talus_version), report.runs.len(), report.theory.repose_angle_deg);
    if !report.missing.is_empty() {
        h.push_str("<div class=\"missing-box\"><b>Incomplete report.</b> Missing parts:<ul>");
        for m in &report.missing {
            let _ = write!(h, "<li>{}</li>", escape(m));
        }
        h.push_str("</ul></div>\n");
    }
    h.push_str("<h2>Fitted numbers and the paper's (quasi-static runs)</h2>\n<table><tr><th>quantity</th><th>this report (95 % interval)</th><th>paper</th></tr>");
    repose_row(&mut h, &report.sph);
    repose_row(&mut h, &report.dem);
    let _ = write!(
        h,
        "<tr><td>a_t (Eq. 23) at α_r = {:.1}°</td><td>{:.3}</td><td>{:.2}</td></tr>",
        report.theory.repose_angle_deg, report.theory.a_t, report.paper.a_t
    );
    law_rows(
        &mut h,
        "d/V^(1/3) theory",
        Some(&report.theory.d_over_cbrt_v_law),
        None,
        report,
    );
    law_rows(
        &mut h,
        "d/V^(1/3) SPH",
        report.sph.d_over_cbrt_v_law.as_ref(),
        report.sph.missing.as_deref(),
        report,
    );
    law_rows(
        &mut h,
        "d/V^(1/3) DEM",
        report.dem.d_over_cbrt_v_law.as_ref(),
        report.dem.missing.as_deref(),
        report,
    );
    let _ = write!(h, "<tr><td>Lube et al. 2004 (dynamic)</td><td colspan=\"2\">d/V^(1/3) = {:.2} a^{:.2}</td></tr></table>", report.paper.lube_k, report.paper.lube_n);

    h.push_str("<h2>Runs</h2>\n");
    if report.runs.is_empty() {
        h.push_str("<p class=\"missing-box\">No simulation runs: only the theory part of the report is drawn.</p>\n");
    } else {
        runs_tables(&mut h, report);
        shortcuts_table(&mut h, report);
        for r in &report.runs {
            if let Some(toml) = &r.scene_toml {
                let _ = writeln!(
                    h,
                    "<details><summary>scene.toml of {}</summary><pre>{}</pre></details>",
                    escape(&r.name),
                    escape(toml)
                );
            }
        }
    }
    h.push_str("<h2>Figures</h2>\n");
    for f in figures {
        let _ = write!(
            h,
            "<figure id=\"{}\"><h3>{}</h3>",
            escape(&f.id),
            escape(&f.title)
        );
        match (&f.svg, &f.missing) {
            (Some(svg), _) => {
                let body = svg.find("<svg").map_or(svg.as_str(), |i| &svg[i..]);
                h.push_str(body);
                let _ = write!(h, "<figcaption>{}</figcaption>", escape(&f.caption));
            }
            (None, why) => {
                let _ = write!(
                    h,
                    "<p class=\"missing-box\">MISSING: {}</p>",
                    escape(why.as_deref().unwrap_or("not drawn"))
                );
            }
        }
        h.push_str("</figure>\n");
    }
    h.push_str("</body></html>\n");
    h
}
