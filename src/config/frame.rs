//! The `[frame]` section: the grid follows one free sphere (`particles::frame`). Rule:
//! `follow` is the index of the case's only sphere, whose motion is free; every face is a free
//! stream or an outflow (the lab's far field: a wall or a periodic image would travel with the
//! grid); no `[stream]`, `[flow]` or `[contacts]`.

use super::raw::{RawCase, RawFrame};
use super::validate::Checker;
use super::CaseError;
use crate::grid::{BoundaryKind, Grid};
use crate::particles::{Motion, Particle};

/// The index of the sphere the grid follows, if the case has a `[frame]`.
pub(super) fn frame(
    ck: &Checker,
    raw_case: &RawCase,
    grid: &Grid,
    particles: &[Particle],
) -> Result<Option<usize>, CaseError> {
    let Some(RawFrame { follow }) = &raw_case.frame else {
        return Ok(None);
    };
    let follow = follow.ok_or_else(|| {
        ck.missing(
            "frame.follow",
            "the index of the sphere the grid follows, 0 for the first [[particles]]",
        )
    })?;
    if particles.len() != 1 || follow != 0 {
        return Err(ck.invalid(
            "frame.follow",
            &format!(
                "be 0, the index of the case's only sphere (a grid follows one sphere; the case has {})",
                particles.len()
            ),
            follow,
        ));
    }
    if particles[0].motion != Motion::Free {
        return Err(ck.invalid(
            "particles[0].motion",
            "be \"free\" for the sphere the grid follows ([frame])",
            particles[0].motion.name(),
        ));
    }
    let far_field = |kind| matches!(kind, BoundaryKind::FreeStream | BoundaryKind::Outflow);
    if let Some(face) = grid
        .boundaries
        .iter()
        .flatten()
        .find(|b| !far_field(b.kind()))
    {
        return Err(ck.invalid(
            "boundary",
            "be free-stream or outflow on every face with a [frame] (the lab's far field; a wall or a periodic image would travel with the grid)",
            face.name(),
        ));
    }
    for (name, given) in [
        ("stream", raw_case.stream.is_some()),
        ("flow", raw_case.flow.is_some()),
        ("contacts", raw_case.contacts.is_some()),
    ] {
        if given {
            return Err(ck.invalid(
                name,
                "be left out with a [frame] (its sphere is alone in the lab's fluid at rest or in its free stream)",
                "a table",
            ));
        }
    }
    Ok(Some(0))
}
