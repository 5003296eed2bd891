//! The frames read back with an independent VTK XML reader (vtkio) and checked against the
//! run's own state: the toy run's particles at t = 0 and at the stop, bit for bit, in binary
//! (the default) and ASCII frames; frames.pvd's timesteps in seconds, equal to each frame's
//! `TimeValue`; and the walls series (floor polygon, cylinder quads at the wall's radius).

use crate::runner_support;

use std::path::Path;

use runner_support::{temp_dir, toy_scene, ToySim};
use talus_sims::runner::{run_scene, RunOptions};
use talus_sims::scene::VtuFormat;
use talus_sims::sim::Simulation;
use vtkio::model::{Attribute, CellType, DataSet, Piece, UnstructuredGridPiece, VertexNumbers};

/// (timestep [s], file) of every `<DataSet>` of a .pvd.
fn collection(path: &Path) -> Vec<(f64, String)> {
    let text = std::fs::read_to_string(path).unwrap();
    text.split("<DataSet ")
        .skip(1)
        .map(|d| {
            let attr = |k: &str| {
                d.split(&format!("{k}=\""))
                    .nth(1)
                    .unwrap()
                    .split('"')
                    .next()
                    .unwrap()
                    .to_string()
            };
            (attr("timestep").parse().unwrap(), attr("file"))
        })
        .collect()
}

fn piece(path: &Path) -> UnstructuredGridPiece {
    let vtk = vtkio::Vtk::import(path).unwrap_or_else(|e| panic!("{}: {e:?}", path.display()));
    match vtk.data {
        DataSet::UnstructuredGrid { mut pieces, .. } => match pieces.remove(0) {
            Piece::Inline(p) => *p,
            _ => panic!("an inline piece"),
        },
        _ => panic!("{}: not an UnstructuredGrid", path.display()),
    }
}

fn point_array(p: &UnstructuredGridPiece, name: &str) -> Vec<f64> {
    p.data
        .point
        .iter()
        .find_map(|a| match a {
            Attribute::DataArray(d) if d.name == name => d.data.clone().cast_into::<f64>(),
            _ => None,
        })
        .unwrap_or_else(|| panic!("no point array {name}"))
}

/// The toy's own state after `steps` steps (the toy is deterministic).
fn state_after(steps: u64) -> (Vec<f64>, Vec<f64>) {
    let mut sim = ToySim::new(&toy_scene()).unwrap();
    for _ in 0..steps {
        sim.step().unwrap();
    }
    let v = sim.view();
    (
        v.position.as_flattened().to_vec(),
        v.velocity.as_flattened().to_vec(),
    )
}

fn check_run(format: VtuFormat) {
    let dir = temp_dir(&format!("frames-readback-{format:?}"));
    let mut scene = toy_scene();
    scene.output.vtu_format = format;
    let opts = RunOptions {
        threads: 1,
        quiet: true,
        scene_name: "toy".into(),
        ..Default::default()
    };
    let summary = run_scene(&scene, ToySim::new, &dir, &opts).unwrap();
    let frames = collection(&dir.join("frames.pvd"));
    let walls = collection(&dir.join("walls.pvd"));
    assert!(frames.len() >= 3 && walls.len() == frames.len());
    // Timesteps in seconds, the last at the stop.
    assert_eq!(frames[0].0, 0.0);
    assert_eq!(frames.last().unwrap().0, summary.simulated_seconds);
    for (t, file) in &frames {
        let text = std::fs::read_to_string(dir.join(file)).unwrap();
        let time_value = text.split("Name=\"TimeValue\"").nth(1).unwrap();
        let time_value: f64 = time_value
            [time_value.find('>').unwrap() + 1..time_value.find('<').unwrap()]
            .parse()
            .unwrap();
        assert_eq!(time_value, *t, "{file}");
        let binary = text.contains("format=\"binary\"");
        assert_eq!(binary, format == VtuFormat::Binary, "{file}");
    }
    // The particles at t = 0 and at the stop are the run's own, bit for bit.
    for (k, steps) in [(0, 0), (frames.len() - 1, summary.steps)] {
        let p = piece(&dir.join(&frames[k].1));
        let (position, velocity) = state_after(steps);
        assert_eq!(
            p.points.clone().cast_into::<f64>().unwrap(),
            position,
            "frame {k}"
        );
        assert_eq!(point_array(&p, "velocity"), velocity, "frame {k}");
        let n = position.len() / 3;
        assert_eq!(p.cells.types, vec![CellType::Vertex; n]);
        assert_eq!(point_array(&p, "density").len(), n);
    }
    // The walls: the floor at z = 0, the cylinder at the wall's radius r_i + u_r t.
    let (r_i, u_r) = (scene.geometry.r_i_m, scene.wall.u_r_m_per_s.unwrap());
    for (t, file) in &walls {
        let p = piece(&dir.join(file));
        let xyz = p.points.clone().cast_into::<f64>().unwrap();
        let k = talus_sims::output::vtu::WALL_SEGMENTS;
        assert_eq!(p.cells.types[0], CellType::Polygon);
        assert!(p.cells.types[1..].iter().all(|c| *c == CellType::Quad));
        assert_eq!(p.cells.types.len(), k + 1);
        let VertexNumbers::XML { offsets, .. } = &p.cells.cell_verts else {
            panic!("XML cells")
        };
        assert_eq!(offsets[0], k as u64);
        for c in xyz.chunks(3).take(k) {
            assert_eq!(c[2], 0.0, "floor");
        }
        let wall = r_i + u_r * t;
        for c in xyz.chunks(3).skip(k) {
            assert!(
                (c[0].hypot(c[1]) - wall).abs() < 1e-12 * wall,
                "{file}: cylinder at {wall}"
            );
        }
    }
}

#[test]
fn binary_frames_read_back_as_the_runs_state() {
    check_run(VtuFormat::Binary);
}

#[test]
fn ascii_frames_read_back_as_the_runs_state() {
    check_run(VtuFormat::Ascii);
}
