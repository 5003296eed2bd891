//! `index.html` of the study: the figure, the cheapest setting within tolerance, the
//! wall-speed finding, and one table row per knob point.

use std::fmt::Write;

use super::analysis::{Errors, Study};
use crate::html::escape;

fn opt(v: Option<f64>, f: impl Fn(f64) -> String) -> String {
    v.map_or("—".into(), f)
}

fn errs(e: Option<&Errors>) -> String {
    e.map_or(
        "<td>—</td><td>—</td><td>—</td><td>—</td>".into(),
        |e| {
            format!(
                "<td>{:.2} %</td><td>{:.2} %</td><td>{:.2}°</td><td>{:.4}</td>",
                100.0 * e.h_f_rel,
                100.0 * e.r_f_rel,
                e.alpha_r_deg,
                e.energy_abs
            )
        },
    )
}

pub fn render(study: &Study, svg: &str) -> String {
    let mut h = String::new();
    h.push_str("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>talus accuracy–cost study</title>\n<style>body{font-family:sans-serif;max-width:1500px;margin:1em auto;padding:0 1em;color:#222}table{border-collapse:collapse;margin:0.5em 0 1.5em}td,th{border:1px solid #bbb;padding:3px 8px;font-size:14px}th{background:#eee}tr.front td{font-weight:bold}tr.failed td{background:#fde8e8}svg{max-width:100%;height:auto}</style></head><body>\n");
    let t = &study.tolerance;
    let _ = writeln!(
        h,
        "<h1>Accuracy–cost study of {}</h1>\n<p>Method {}; one knob at a time around the scene's own point (<code>base</code>). Errors are against the most accurate completed point of each knob (finest resolution, slowest wall, stiffest, smallest time step) and, where the three most accurate points converge, against the Richardson extrapolate. Tolerance: {:.1} % in h_f, {:.1} % in r_f, {:.2}° in α_r.</p>",
        escape(&study.scene),
        study.method.label(),
        100.0 * t.h_f_rel,
        100.0 * t.r_f_rel,
        t.alpha_r_deg
    );
    let cheapest = match &study.cheapest_within_tolerance {
        Some(name) => {
            let p = study.points.iter().find(|p| &p.name == name);
            let sets = p.map_or(String::new(), |p| {
                if p.sets.is_empty() {
                    "the scene as given".into()
                } else {
                    p.sets.join(" ")
                }
            });
            format!(
                "<b>Cheapest setting within tolerance:</b> <code>{}</code> ({}), {} s.",
                escape(name),
                escape(&sets),
                opt(p.and_then(|p| p.wall_seconds), |s| format!("{s:.2}"))
            )
        }
        None => {
            "<b>No completed point is within tolerance</b> of every reference it was compared with."
                .into()
        }
    };
    let _ = writeln!(
        h,
        "<p>{cheapest}</p>\n<p><b>Wall speed (paper: no dependence for I &lt; 1e-3):</b> {}</p>",
        escape(&study.wall_speed_claim.sentence)
    );
    for n in &study.notes {
        let _ = writeln!(h, "<p>Note: {}</p>", escape(n));
    }
    let _ = writeln!(h, "<figure>{svg}<figcaption>Error over tolerance (the largest of the three) against wall-clock seconds, log–log. Points with zero error (a knob's own reference) cannot be drawn on a log axis and are only in the table.</figcaption></figure>");
    h.push_str("<h2>Points</h2>\n<table><tr><th>knob</th><th>value</th><th>point</th><th>wall [s]</th><th>steps</th><th>particles</th><th>particle-steps</th><th>h_f/r_i</th><th>(r_f−r_i)/r_i</th><th>α_r [°]</th><th>ΔE/E_Pi</th><th colspan=\"4\">error vs most accurate: h_f, r_f, α_r, ΔE/E_Pi</th><th colspan=\"4\">error vs Richardson extrapolate</th><th>error/tol</th><th>Pareto</th></tr>\n");
    for k in &study.knobs {
        for e in &k.entries {
            let Some(p) = study.points.iter().find(|p| p.name == e.point) else {
                continue;
            };
            let class = if p.failed.is_some() {
                " class=\"failed\""
            } else if p.on_pareto_front {
                " class=\"front\""
            } else {
                ""
            };
            let d = p.deposit;
            let _ = writeln!(
                h,
                "<tr{class}><td>{}</td><td>{:e}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>{}{}<td>{}</td><td>{}</td></tr>",
                k.knob.name(),
                e.value,
                escape(&e.point),
                opt(p.wall_seconds, |s| format!("{s:.2}")),
                p.steps.map_or("—".into(), |s| s.to_string()),
                p.particles.map_or("—".into(), |s| s.to_string()),
                opt(p.particle_steps, |s| format!("{s:.3e}")),
                opt(d.map(|d| d.h_f_over_r_i), |v| format!("{v:.4}")),
                opt(d.map(|d| d.runout_ratio), |v| format!("{v:.4}")),
                opt(d.map(|d| d.repose_angle_deg), |v| format!("{v:.2}")),
                opt(d.map(|d| d.dissipated_energy_ratio), |v| format!("{v:.4}")),
                errs(e.errors_vs_reference.as_ref()),
                errs(e.errors_vs_extrapolate.as_ref()),
                opt(e.errors_vs_reference.map(|e| e.score), |v| format!("{v:.3}")),
                if p.failed.is_some() { format!("failed: {}", escape(p.failed.as_deref().unwrap_or(""))) } else if p.on_pareto_front { "front".into() } else { String::new() },
            );
        }
    }
    h.push_str("</table>\n<h2>Convergence per knob</h2>\n<ul>");
    for k in &study.knobs {
        let _ = write!(
            h,
            "<li><b>{}</b> ({}; reference {}): {}</li>",
            k.knob.name(),
            escape(k.unit),
            escape(k.reference.as_deref().unwrap_or("none")),
            escape(&k.convergence)
        );
    }
    h.push_str("</ul>\n<p>One knob at a time: interactions between knobs are not measured. The full numbers are in study.json.</p>\n</body></html>\n");
    h
}
