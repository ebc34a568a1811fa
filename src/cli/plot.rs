//! `settle plot yield RUN_DIR`: the yielded region around a sphere, drawn from a snapshot.

use super::Failure;
use crate::grid::AXIS_NAMES;
use crate::plot::{plot_yield_surface, PlotError, YieldPlotOptions};
use clap::{Args, Subcommand};
use std::path::PathBuf;

#[derive(Debug, Subcommand)]
pub enum PlotCommand {
    /// |τ|/τ_y in the plane through a sphere's axis, with the yield surface and the unyielded
    /// caps, as SVG and PNG.
    #[command(
        after_help = "Examples:\n  settle run sweeps/examples/towed.toml --out runs/towed\n  settle plot yield runs/towed\n  settle plot yield runs/towed --step 400 --window 2 --out docs/towed_yield\n\nWrites RUN_DIR/yield_surface.svg and .png (or OUT.svg and OUT.png) and prints the yielded\nenvelope and the caps as the plane sees them, in diameters."
    )]
    Yield(YieldArgs),
}

#[derive(Debug, Args)]
pub struct YieldArgs {
    /// The run folder (`settle run --out`): its case.toml and fields/ snapshots.
    pub run: PathBuf,
    /// The snapshot's step (default: the last one written).
    #[arg(long)]
    pub step: Option<u64>,
    /// Which sphere, by its index in the case.
    #[arg(long, default_value_t = 0)]
    pub particle: usize,
    /// Half-width of the window, in diameters (default: the envelope and half a diameter).
    #[arg(long)]
    pub window: Option<f64>,
    /// The figure's path without extension.
    #[arg(short, long)]
    pub out: Option<PathBuf>,
}

pub fn run(command: PlotCommand) -> Result<(), Failure> {
    let PlotCommand::Yield(args) = command;
    if let Some(w) = args.window.filter(|w| !(w.is_finite() && *w > 0.0)) {
        return Err(Failure::bad_input(format!(
            "--window must be a positive number of diameters, got {w}"
        )));
    }
    let options = YieldPlotOptions {
        step: args.step,
        particle: args.particle,
        window: args.window,
        stem: args.out,
    };
    let plot = plot_yield_surface(&args.run, &options).map_err(|e| match e {
        PlotError::BadInput(m) => Failure::bad_input(m),
        PlotError::Write(e) => Failure::failed(e.to_string()),
    })?;
    let d = plot.diameter;
    let in_d = |v: Option<f64>| v.map_or("none".to_string(), |v| format!("{:.3} d", v / d));
    let names = plot.axes.map(|a| AXIS_NAMES[a]);
    println!("step {}: plane {}–{}", plot.step, names[0], names[1]);
    match plot.extents.envelope {
        Some((along, across)) => println!(
            "yielded envelope in the plane: {:.3} d along the motion, {:.3} d across",
            along / d,
            across / d
        ),
        None => println!("yielded envelope in the plane: none touches the sphere"),
    }
    println!(
        "unyielded caps beyond the surface: {} ahead, {} behind",
        in_d(plot.extents.front_cap),
        in_d(plot.extents.rear_cap)
    );
    for file in &plot.files {
        println!("wrote {}", file.display());
    }
    Ok(())
}
