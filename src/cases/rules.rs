//! The rules of each kind, checked on the validated case however it was given.

use super::{mixture_body_force, Kind};
use crate::config::{Case, CaseError};
use crate::grid::Boundary;
use crate::particles::Motion;

/// Relative tolerance of the mixture-weight balance of a hand-written settling column.
const BALANCE_TOLERANCE: f64 = 1e-9;

/// Checks that `case` is a case of `kind`.
pub fn check(kind: Kind, case: &Case, file: &str) -> Result<(), CaseError> {
    let fail = |key: &str, rule: String, value: String| CaseError::Invalid {
        file: file.into(),
        key: key.into(),
        rule,
        value,
    };
    let kind_rule = |rule: &str| format!("{rule} for kind = \"{}\"", kind.name());
    let wanted = match kind {
        Kind::Towed => Motion::Fixed,
        _ => Motion::Free,
    };
    let (count_rule, count_fits) = match kind {
        Kind::Suspension => ("be two or more spheres, all", case.particles.len() >= 2),
        _ => ("be one sphere", case.particles.len() == 1),
    };
    if !count_fits || case.particles.iter().any(|p| p.motion != wanted) {
        return Err(fail(
            "particles",
            kind_rule(&format!("{count_rule} with motion = \"{}\"", wanted.name())),
            format!(
                "{} sphere(s){}",
                case.particles.len(),
                case.particles
                    .iter()
                    .find(|p| p.motion != wanted)
                    .map_or(String::new(), |p| format!(", one {}", p.motion.name()))
            ),
        ));
    }
    if kind == Kind::Suspension && case.contacts.is_none() {
        return Err(fail(
            "contacts",
            kind_rule("be given (the spheres of a suspension collide)"),
            "none".into(),
        ));
    }
    let g = case.gravity;
    let has_gravity = g.iter().any(|&x| x != 0.0);
    let faces = case.grid.boundaries.iter().flatten();
    match kind {
        Kind::Towed => {
            if case.stream_velocity().is_none() {
                return Err(fail(
                    "flow",
                    kind_rule("be given (the mean flow past the held sphere), or free-stream faces of one velocity"),
                    "none".into(),
                ));
            }
            if has_gravity {
                return Err(fail(
                    "fluid.gravity",
                    kind_rule("be zero (the drag is the stream's force alone)"),
                    format!("{g:?}"),
                ));
            }
        }
        Kind::SettlingBox | Kind::SettlingColumn | Kind::Suspension if !has_gravity => {
            return Err(fail(
                "fluid.gravity",
                kind_rule("be non-zero"),
                format!("{g:?}"),
            ));
        }
        Kind::SettlingBox => {
            if !faces.clone().all(|b| matches!(b, Boundary::Wall { .. })) {
                return Err(fail(
                    "boundary",
                    kind_rule("have a wall on every face"),
                    "another boundary".into(),
                ));
            }
        }
        Kind::SettlingColumn if case.frame.is_some() => {
            if case.body_force.iter().any(|&b| b != 0.0) {
                return Err(fail(
                    "fluid.body_force",
                    kind_rule("be zero with a [frame] (the lab's fluid is at rest far away; its weight is the hydrostatic pressure's)"),
                    format!("{:?}", case.body_force),
                ));
            }
        }
        Kind::SettlingColumn | Kind::Suspension => {
            if !(0..3).all(|a| case.grid.is_periodic(a)) {
                return Err(fail(
                    "boundary",
                    kind_rule("be periodic on every face"),
                    "another boundary".into(),
                ));
            }
            let excess_mass: f64 = case
                .particles
                .iter()
                .map(|p| p.volume() * (p.density - case.fluid.density))
                .sum();
            let expected = mixture_body_force(
                g,
                case.fluid.density,
                excess_mass,
                case.size.iter().product(),
            );
            let scale = g.iter().map(|x| x.abs()).fold(0.0, f64::max);
            let off = (0..3)
                .any(|a| (case.body_force[a] - expected[a]).abs() > BALANCE_TOLERANCE * scale);
            if off {
                return Err(fail(
                    "fluid.body_force",
                    kind_rule(&format!(
                        "balance the mixture weight, −g ρ_m/ρ_f = {expected:?}"
                    )),
                    format!("{:?}", case.body_force),
                ));
            }
        }
    }
    Ok(())
}
