//! A figure written as SVG and PNG side by side, both atomically: the SVG drawn to a string and
//! written in one go, the PNG drawn to a temporary file and renamed into place. Text is set in
//! the bundled DejaVu Sans (`assets/fonts`), so that a figure looks the same on every machine.

use super::write_atomic;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::Once;

const FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// A figure that could not be drawn or written, with the file it was for.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("cannot write {path}: {reason}")]
pub struct FigureError {
    pub path: PathBuf,
    pub reason: String,
}

/// What a drawing function returns: a failure is its reason.
pub type DrawResult<T> = Result<T, String>;

/// Makes the bundled font the `sans-serif` family (once per process).
pub fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The bundled font is valid; a failure here would leave text undrawn, not wrong.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// Draws `draw` into `stem.svg` and `draw_png` into `stem.png` (`size` pixels), and returns
/// their paths.
pub fn write_figure(
    stem: &Path,
    size: (u32, u32),
    draw: impl Fn(&DrawingArea<SVGBackend, Shift>) -> DrawResult<()>,
    draw_png: impl Fn(&DrawingArea<BitMapBackend, Shift>) -> DrawResult<()>,
) -> Result<Vec<PathBuf>, FigureError> {
    register_font();
    let svg_path = stem.with_extension("svg");
    let png_path = stem.with_extension("png");
    let error = |path: &Path, reason: String| FigureError {
        path: path.into(),
        reason,
    };
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE)
            .map_err(|e| error(&svg_path, format!("{e:?}")))?;
        draw(&root).map_err(|e| error(&svg_path, e))?;
        root.present()
            .map_err(|e| error(&svg_path, format!("{e:?}")))?;
    }
    write_atomic(&svg_path, svg.as_bytes()).map_err(|e| error(&svg_path, e.to_string()))?;
    let name = png_path
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    let temporary = png_path.with_file_name(format!(".{name}.tmp{}.png", std::process::id()));
    {
        let root = BitMapBackend::new(&temporary, size).into_drawing_area();
        root.fill(&WHITE)
            .map_err(|e| error(&png_path, format!("{e:?}")))?;
        draw_png(&root).map_err(|e| error(&png_path, e))?;
        root.present()
            .map_err(|e| error(&png_path, format!("{e:?}")))?;
    }
    std::fs::rename(&temporary, &png_path).map_err(|e| error(&png_path, e.to_string()))?;
    Ok(vec![svg_path, png_path])
}
