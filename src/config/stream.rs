//! The `[stream]` section: a uniform stream through a periodic box, kept by a fringe region
//! (`fluid::UniformStream`). Rules: `velocity` finite with exactly one non-zero component, along
//! a periodic axis; `fringe = [start, end]` inside the domain along that axis, at least four
//! cells long; `rate` (default $10\,|U_\infty|/(x_b - x_a)$) > 0; no sphere reaches into the
//! fringe.

use super::raw::RawStream;
use super::validate::Checker;
use super::CaseError;
use crate::fluid::UniformStream;
use crate::grid::{Grid, AXIS_NAMES};
use crate::particles::Particle;

/// Fewest cells along the stream in the fringe.
const MIN_FRINGE_CELLS: f64 = 4.0;

/// The stream of `raw`, if the case has one.
pub(super) fn stream(
    ck: &Checker,
    raw: Option<&RawStream>,
    grid: &Grid,
    particles: &[Particle],
) -> Result<Option<UniformStream>, CaseError> {
    let Some(raw) = raw else {
        return Ok(None);
    };
    let velocity = ck.finite3(
        "stream.velocity",
        raw.velocity.ok_or_else(|| {
            ck.missing(
                "stream.velocity",
                "the free-stream velocity [m/s], e.g. [0.1, 0.0, 0.0]",
            )
        })?,
    )?;
    let along: Vec<usize> = (0..3).filter(|&a| velocity[a] != 0.0).collect();
    let &[axis] = along.as_slice() else {
        return Err(ck.invalid(
            "stream.velocity",
            "have exactly one non-zero component (the stream axis)",
            format!("{velocity:?}"),
        ));
    };
    if !grid.is_periodic(axis) {
        return Err(ck.invalid(
            "stream.velocity",
            &format!(
                "point along a periodic axis (boundary {0}_min and {0}_max periodic)",
                AXIS_NAMES[axis]
            ),
            format!("{velocity:?}"),
        ));
    }
    let fringe = raw.fringe.ok_or_else(|| {
        ck.missing(
            "stream.fringe",
            "[start, end] of the fringe along the stream [m], downstream of the bodies",
        )
    })?;
    let low = grid.lower(axis);
    let high = low + grid.length(axis);
    let min_length = MIN_FRINGE_CELLS * grid.spacing[axis];
    let [start, end] = fringe;
    if !(start >= low && end <= high && end - start >= min_length) {
        return Err(ck.invalid(
            "stream.fringe",
            &format!(
                "lie within [{low}, {high}] along {} with end − start ≥ {min_length:e} m ({MIN_FRINGE_CELLS} cells)",
                AXIS_NAMES[axis]
            ),
            format!("{fringe:?}"),
        ));
    }
    let rate = match raw.rate {
        Some(rate) => ck.positive("stream.rate", rate)?,
        None => UniformStream::default_rate(velocity[axis].abs(), fringe),
    };
    if let Some(i) = particles.iter().position(|p| {
        let x = p.position[axis];
        x + p.radius() > start && x - p.radius() < end
    }) {
        return Err(ck.invalid(
            &format!("particles[{i}].position"),
            &format!("keep the sphere out of the stream's fringe [{start}, {end}]"),
            format!("{:?}", particles[i].position.as_slice()),
        ));
    }
    Ok(Some(UniformStream {
        velocity,
        axis,
        fringe,
        rate,
    }))
}
