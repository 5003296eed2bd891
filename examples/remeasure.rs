//! Re-measure finished runs (SPH or DEM) with the current deposit rules ([`talus::remeasure`]).
//!
//! `cargo run --release --example remeasure -- RUN_DIR...` prints one JSON line per run
//! with h_f/r_i, (r_f − r_i)/r_i, α_r, the surface it was fitted to and the window.

use std::path::Path;

use talus::remeasure::remeasure;

fn main() {
    let mut failed = false;
    for dir in std::env::args().skip(1) {
        match remeasure(Path::new(&dir)) {
            Ok((d, r_i)) => println!(
                "{{\"run\":{:?},\"final_height_ratio\":{},\"runout_ratio\":{},\"repose_angle_deg\":{},\"repose_surface\":\"{}\",\"repose_window_m\":[{},{}],\"fit_samples\":{}}}",
                dir,
                d.h_f_m / r_i,
                (d.r_f_m - r_i) / r_i,
                d.repose_angle_deg,
                d.repose_surface.as_str(),
                d.window.0,
                d.window.1,
                d.fit_bins
            ),
            Err(e) => {
                eprintln!("error: {dir}: {e}");
                failed = true;
            }
        }
    }
    if failed {
        std::process::exit(1);
    }
}
