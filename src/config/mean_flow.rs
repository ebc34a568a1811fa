//! The `[flow]` section: a mean flow through a triply periodic box, held by the mean pressure
//! gradient (`fluid::MeanFlow`). Rules: `mean_velocity` finite with exactly one non-zero
//! component; every face periodic; not together with a `[stream]`.

use super::raw::RawFlow;
use super::validate::Checker;
use super::CaseError;
use crate::fluid::MeanFlow;
use crate::grid::Grid;

pub(super) fn mean_flow(
    ck: &Checker,
    raw: Option<&RawFlow>,
    grid: &Grid,
    has_stream: bool,
) -> Result<Option<MeanFlow>, CaseError> {
    let Some(raw) = raw else {
        return Ok(None);
    };
    let velocity = ck.finite3(
        "flow.mean_velocity",
        raw.mean_velocity.ok_or_else(|| {
            ck.missing(
                "flow.mean_velocity",
                "the mean velocity of the fluid outside the spheres [m/s], e.g. [0.1, 0.0, 0.0]",
            )
        })?,
    )?;
    let along: Vec<usize> = (0..3).filter(|&a| velocity[a] != 0.0).collect();
    let &[axis] = along.as_slice() else {
        return Err(ck.invalid(
            "flow.mean_velocity",
            "have exactly one non-zero component (the flow axis)",
            format!("{velocity:?}"),
        ));
    };
    if !(0..3).all(|a| grid.is_periodic(a)) {
        return Err(ck.invalid(
            "flow",
            "come with a periodic boundary on every face",
            "a bounded axis",
        ));
    }
    if has_stream {
        return Err(ck.invalid(
            "flow",
            "be left out with a [stream] (one way to drive the fluid)",
            "both",
        ));
    }
    Ok(Some(MeanFlow { velocity, axis }))
}
