//! Figures drawn from a finished (or running) run folder, `settle plot …`. One figure so far:
//! the yielded region around a sphere, $|\tau|/\tau_y$ with the yield surface $|\tau| = \tau_y$
//! and the unyielded caps, in the plane through the sphere's axis of motion (`slice`), drawn by
//! `yield_figure` from one snapshot (`fields/step_N.vtr` with `fields/particles_N.vtp`) and the
//! run's `case.toml`.
//!
//! The axis of motion is the sphere's direction relative to the fluid far away: along gravity
//! for a settling sphere, against the stream for a towed one, else along its own velocity.

mod contour;
mod slice;
mod yield_figure;

pub use contour::{level_line, Segment};
pub use slice::{SliceExtents, YieldSlice};

use crate::config::Case;
use crate::grid::AXIS_NAMES;
use crate::io::{read_vtk_arrays, write_figure, FigureError};
use crate::rheology::ViscosityLaw;
use nalgebra::Vector3;
use std::path::{Path, PathBuf};
use yield_figure::{draw_yield_slice, Frame};

/// Why a figure could not be drawn: bad input (exit 2) or a file that could not be written.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    #[error("{0}")]
    BadInput(String),
    #[error(transparent)]
    Write(#[from] FigureError),
}

/// What to draw.
#[derive(Debug, Clone, PartialEq)]
pub struct YieldPlotOptions {
    /// The snapshot's step (the last one when `None`).
    pub step: Option<u64>,
    /// Which sphere (index into the case's particles).
    pub particle: usize,
    /// Half-width of the window in diameters (around the envelope when `None`).
    pub window: Option<f64>,
    /// The figure's path without extension (`RUN/yield_surface` when `None`).
    pub stem: Option<PathBuf>,
}

/// What was drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct YieldPlot {
    pub step: u64,
    pub files: Vec<PathBuf>,
    /// The envelope and caps in the slice [m].
    pub extents: SliceExtents,
    pub diameter: f64,
    /// The grid axes of the picture, `[across, along]`.
    pub axes: [usize; 2],
}

/// The snapshot steps written into `run/fields` (`step_N.vtr`), in order.
fn snapshot_steps(run: &Path) -> Vec<u64> {
    let mut steps: Vec<u64> = std::fs::read_dir(run.join("fields"))
        .into_iter()
        .flatten()
        .flatten()
        .filter_map(|entry| {
            let name = entry.file_name().to_string_lossy().to_string();
            name.strip_prefix("step_")?
                .strip_suffix(".vtr")?
                .parse()
                .ok()
        })
        .collect();
    steps.sort_unstable();
    steps
}

/// `v` to four significant digits, without trailing zeros.
fn significant(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let digits = (3 - v.abs().log10().floor() as i32).max(0) as usize;
    let text = format!("{v:.digits$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

/// The title's groups, from `summary.json` when the run has written one.
fn groups_text(run: &Path) -> String {
    let Ok(text) = std::fs::read_to_string(run.join("summary.json")) else {
        return String::new();
    };
    let Ok(summary) = serde_json::from_str::<serde_json::Value>(&text) else {
        return String::new();
    };
    let value = |section: &str, key: &str| summary[section][key].as_f64();
    [
        ("Bi", value("groups", "bi")),
        ("n", value("inputs", "flow_index")),
        ("Re*", value("groups", "re_star")),
    ]
    .iter()
    .filter_map(|(name, v)| v.map(|v| format!("{name} {}", significant(v))))
    .collect::<Vec<_>>()
    .join(", ")
}

/// The error of a snapshot at `path` that cannot be read as `settle` writes it.
fn unreadable(path: &Path) -> impl Fn(String) -> PlotError + '_ {
    move |e| PlotError::BadInput(format!("{}: {e}", path.display()))
}

/// Draws `run`'s yielded region as `yield_surface.svg` and `.png` (or at `options.stem`).
pub fn plot_yield_surface(run: &Path, options: &YieldPlotOptions) -> Result<YieldPlot, PlotError> {
    let bad = |m: String| PlotError::BadInput(m);
    let case_path = run.join("case.toml");
    let case = Case::load(&case_path).map_err(|e| bad(e.to_string()))?;
    let yield_stress = case.fluid.rheology.yield_stress();
    if yield_stress <= 0.0 {
        return Err(bad(format!(
            "{}: the fluid has no yield stress, so |τ|/τ_y is undefined (fluid.yield_stress must be > 0)",
            case_path.display()
        )));
    }
    let steps = snapshot_steps(run);
    let step = match (options.step, steps.last()) {
        (_, None) => {
            return Err(bad(format!(
                "{}: no snapshot (fields/step_N.vtr) to draw",
                run.display()
            )))
        }
        (None, Some(&last)) => last,
        (Some(step), Some(_)) if steps.contains(&step) => step,
        (Some(step), Some(_)) => {
            let listed: Vec<String> = steps.iter().map(|s| s.to_string()).collect();
            return Err(bad(format!(
                "--step {step}: {} has no snapshot at that step (it has {})",
                run.display(),
                listed.join(", ")
            )));
        }
    };
    let fields_path = run.join(format!("fields/step_{step:08}.vtr"));
    let particles_path = run.join(format!("fields/particles_{step:08}.vtp"));
    let fields = read_vtk_arrays(&fields_path).map_err(unreadable(&fields_path))?;
    let stress = fields
        .get("CellData", "stress_invariant")
        .map_err(unreadable(&fields_path))?;
    let grid = &case.grid;
    for (a, name) in AXIS_NAMES.iter().enumerate() {
        let written = &fields
            .get("Coordinates", name)
            .map_err(unreadable(&fields_path))?
            .values;
        let expected = grid.vertex_coordinates(a);
        let scale = grid.length(a);
        let same = written.len() == expected.len()
            && written
                .iter()
                .zip(&expected)
                .all(|(w, x)| (w - x).abs() <= 1e-9 * scale);
        if !same {
            return Err(bad(format!(
                "{}: its {name} coordinates are not those of {} (a snapshot of another case?)",
                fields_path.display(),
                case_path.display()
            )));
        }
    }
    let spheres = read_vtk_arrays(&particles_path).map_err(unreadable(&particles_path))?;
    let points = &spheres
        .get("Points", "")
        .map_err(unreadable(&particles_path))?
        .values;
    let count = points.len() / 3;
    if options.particle >= count {
        return Err(bad(format!(
            "--particle {}: the snapshot at step {step} has {count} sphere(s)",
            options.particle
        )));
    }
    let p = options.particle;
    let array = |name: &str| {
        spheres
            .get("PointData", name)
            .map(|a| a.values.clone())
            .map_err(unreadable(&particles_path))
    };
    let diameter = array("diameter")?[p];
    let velocity = array("velocity")?;
    let centre = Vector3::new(points[3 * p], points[3 * p + 1], points[3 * p + 2]);
    let velocity = Vector3::new(velocity[3 * p], velocity[3 * p + 1], velocity[3 * p + 2]);
    let stream = Vector3::from(case.stream_velocity().unwrap_or([0.0; 3]));
    let gravity = Vector3::from(case.gravity);
    let direction = [gravity, velocity - stream, Vector3::x()]
        .into_iter()
        .find(|v| v.norm() > 0.0)
        .expect("x is not zero")
        .normalize();
    let slice = YieldSlice::through(
        grid,
        &stress.values,
        centre,
        diameter / 2.0,
        direction,
        yield_stress,
    );
    let extents = slice.extents();
    let room = |p: usize| {
        let edges = &slice.edges[p];
        edges[0].abs().min(edges[edges.len() - 1].abs())
    };
    let half_width = match options.window {
        Some(w) => [w * diameter; 2],
        None => {
            let (along, across) = extents.envelope.unwrap_or((diameter, diameter));
            let w = along.max(across) + 0.5 * diameter;
            [w.min(room(0)), w.min(room(1))]
        }
    };
    let groups = groups_text(run);
    let frame = Frame {
        half_width,
        diameter,
        title: format!(
            "|τ|/τ_y through the sphere's axis, step {step}{}{groups}",
            if groups.is_empty() { "" } else { ": " }
        ),
        axis_names: slice.axes.map(|a| AXIS_NAMES[a]),
    };
    // A plotting area 720 pixels tall at equal scales, with room for the labels, the title
    // and the colour bar (`yield_figure`'s layout).
    let plot_height = 720.0;
    let plot_width = (plot_height * half_width[0] / half_width[1]).clamp(360.0, 1600.0);
    let size = (
        (plot_width + 84.0 + 120.0).round() as u32,
        (plot_height + 69.0 + 30.0) as u32,
    );
    let stem = options
        .stem
        .clone()
        .unwrap_or_else(|| run.join("yield_surface"));
    let files = write_figure(
        &stem,
        size,
        |area| draw_yield_slice(area, &slice, &frame),
        |area| draw_yield_slice(area, &slice, &frame),
    )?;
    Ok(YieldPlot {
        step,
        files,
        extents,
        diameter,
        axes: slice.axes,
    })
}
