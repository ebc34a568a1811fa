//! Every rule a case must satisfy, checked before anything is allocated. Each failure is one
//! `CaseError` naming the key, the rule and the value.

use super::case::*;
use super::cell_counts::multigrid_friendly;
use super::raw::*;
use super::CaseError;
use crate::fluid::{FluidProperties, SolverSettings};
use crate::grid::{Boundary, Grid, AXIS_NAMES};
use crate::rheology::Rheology;

/// Default advective CFL number.
pub const DEFAULT_CFL: f64 = 0.5;
/// `time.step_limit`: the CFL step (the default), or the scheme's stability limit.
pub const STEP_LIMIT_CFL: &str = "cfl";
pub const STEP_LIMIT_STABILITY: &str = "stability";
/// Default $\max|\nabla\cdot u|\,\Delta t$ after a projection.
pub const DEFAULT_DIVERGENCE_TOLERANCE: f64 = 1e-9;
/// Default relative residual of the viscous solve.
pub const DEFAULT_VISCOUS_TOLERANCE: f64 = 1e-8;
/// Default fraction of its initial residual at which a step's viscous solve stops on a path to
/// a steady state (`time.step_limit = "stability"`; measured in docs/PERFORMANCE.md: at 1e-2 the
/// approach is the exact solves' to 1e-4 of the drag, at 1e-1 it lags behind).
pub const DEFAULT_VISCOUS_REDUCTION: f64 = 1e-2;
/// Default most conjugate-gradient iterations of a coupled viscous solve.
pub const DEFAULT_MAX_ITERATIONS: usize = 200;

pub(super) struct Checker<'a> {
    pub(super) file: &'a str,
}

impl Checker<'_> {
    pub(super) fn invalid(
        &self,
        key: &str,
        rule: &str,
        value: impl std::fmt::Display,
    ) -> CaseError {
        CaseError::Invalid {
            file: self.file.into(),
            key: key.into(),
            rule: rule.into(),
            value: value.to_string(),
        }
    }

    pub(super) fn missing(&self, key: &str, hint: &str) -> CaseError {
        CaseError::Missing {
            file: self.file.into(),
            key: key.into(),
            hint: hint.into(),
        }
    }

    pub(super) fn positive(&self, key: &str, value: f64) -> Result<f64, CaseError> {
        if value.is_finite() && value > 0.0 {
            Ok(value)
        } else {
            Err(self.invalid(key, "be > 0", value))
        }
    }

    pub(super) fn finite3(&self, key: &str, value: [f64; 3]) -> Result<[f64; 3], CaseError> {
        match value.iter().position(|v| !v.is_finite()) {
            None => Ok(value),
            Some(i) => Err(self.invalid(&format!("{key}[{i}]"), "be finite", value[i])),
        }
    }

    pub(super) fn count(&self, key: &str, value: i64, min: i64) -> Result<u64, CaseError> {
        if value >= min {
            Ok(value as u64)
        } else {
            Err(self.invalid(key, &format!("be ≥ {min}"), value))
        }
    }

    pub(super) fn below_one(&self, key: &str, value: f64) -> Result<f64, CaseError> {
        if value.is_finite() && value > 0.0 && value < 1.0 {
            Ok(value)
        } else {
            Err(self.invalid(key, "be in (0, 1)", value))
        }
    }
}

pub fn validate(raw: &RawCase, file: &str) -> Result<Case, CaseError> {
    let ck = Checker { file };
    if raw.fluid.is_none() && raw.contacts.is_some() {
        return Err(ck.missing(
            "fluid",
            "a [fluid] table; a case with [contacts] and no [fluid] is a DEM-only run (settle run takes both)",
        ));
    }
    let domain = raw
        .domain
        .as_ref()
        .ok_or_else(|| ck.missing("domain", "a [domain] table with size and cells"))?;
    let size = domain
        .size
        .ok_or_else(|| ck.missing("domain.size", "the extent [Lx, Ly, Lz] in m"))?;
    for (a, &l) in size.iter().enumerate() {
        ck.positive(&format!("domain.size[{a}]"), l)?;
    }
    let origin = ck.finite3("domain.origin", domain.origin.unwrap_or([0.0; 3]))?;
    let cells_raw = domain
        .cells
        .ok_or_else(|| ck.missing("domain.cells", "cell counts [nx, ny, nz]"))?;

    let boundaries = boundaries(&ck, raw.boundary.as_ref())?;
    let mut cells = [0usize; 3];
    for a in 0..3 {
        let key = format!("domain.cells[{a}]");
        let periodic = boundaries[a][0] == Boundary::Periodic;
        let n = cells_raw[a];
        if n < 1 {
            return Err(ck.invalid(&key, "be ≥ 1", n));
        }
        if !periodic && n < 2 {
            return Err(ck.invalid(&key, "be ≥ 2 between walls", n));
        }
        cells[a] = n as usize;
    }
    if cells.iter().all(|&n| n == 1) {
        return Err(ck.invalid(
            "domain.cells",
            "have more than one cell in total",
            "[1, 1, 1]",
        ));
    }
    let periodic = std::array::from_fn(|a| boundaries[a][0] == Boundary::Periodic);
    let axes = super::stretching::axes(&ck, origin, size, cells, periodic, domain.core.as_ref())?;
    // A uniform axis is halved whole by the multigrid; a stretched one is merged pair by pair.
    for a in (0..3).filter(|&a| axes[a].uniform) {
        let n = cells[a];
        multigrid_friendly(n, periodic[a])
            .map_err(|rule| ck.invalid(&format!("domain.cells[{a}]"), &rule, n))?;
    }
    let grid = Grid::from_axes(axes, boundaries);
    let spacing = grid.spacing;
    let active: Vec<f64> = (0..3)
        .filter(|&a| cells[a] > 1)
        .map(|a| spacing[a])
        .collect();
    let (h_min, h_max) = active.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &h| {
        (lo.min(h), hi.max(h))
    });
    if h_max > 2.0 * h_min {
        let key = if domain.core.is_some() {
            "domain.core.size"
        } else {
            "domain.size"
        };
        return Err(ck.invalid(
            key,
            "give near-cubic cells (largest/smallest spacing ≤ 2 over axes with more than one cell)",
            format!("spacings {spacing:?}"),
        ));
    }

    let fluid = raw
        .fluid
        .as_ref()
        .ok_or_else(|| ck.missing("fluid", "a [fluid] table with density and viscosity"))?;
    let density = ck.positive(
        "fluid.density",
        fluid
            .density
            .ok_or_else(|| ck.missing("fluid.density", "kg/m³"))?,
    )?;
    let rheology = match (&fluid.rheology, fluid.viscosity) {
        (Some(_), Some(viscosity)) => {
            return Err(ck.invalid(
                "fluid.viscosity",
                "be left out when a [fluid.rheology] table gives the constitutive law",
                viscosity,
            ))
        }
        (Some(table), None) => super::rheology::rheology(table, file)?,
        (None, Some(viscosity)) => Rheology::Newtonian {
            viscosity: ck.positive("fluid.viscosity", viscosity)?,
        },
        (None, None) => {
            return Err(ck.missing(
                "fluid.viscosity",
                "dynamic viscosity in Pa s, or a [fluid.rheology] table",
            ))
        }
    };
    let gravity = ck.finite3("fluid.gravity", fluid.gravity.unwrap_or([0.0; 3]))?;
    let body_force = ck.finite3("fluid.body_force", fluid.body_force.unwrap_or([0.0; 3]))?;

    let time = time_control(&ck, raw.time.as_ref())?;

    let solver_raw = raw.solver.clone().unwrap_or_default();
    let solver = SolverSettings {
        divergence_tolerance: ck.below_one(
            "solver.divergence_tolerance",
            solver_raw
                .divergence_tolerance
                .unwrap_or(DEFAULT_DIVERGENCE_TOLERANCE),
        )?,
        viscous_tolerance: ck.below_one(
            "solver.viscous_tolerance",
            solver_raw
                .viscous_tolerance
                .unwrap_or(DEFAULT_VISCOUS_TOLERANCE),
        )?,
        viscous_reduction: viscous_reduction(&ck, solver_raw.viscous_reduction, &time.step)?,
        max_cycles: ck.count("solver.max_cycles", solver_raw.max_cycles.unwrap_or(50), 1)? as usize,
        max_iterations: ck.count(
            "solver.max_iterations",
            solver_raw
                .max_iterations
                .unwrap_or(DEFAULT_MAX_ITERATIONS as i64),
            1,
        )? as usize,
    };

    let output = output_control(&ck, raw.output.as_ref())?;

    let health_raw = raw.health.clone().unwrap_or_default();
    let default_max_cfl = match time.step.cfl() {
        Some((cfl, _)) => (2.0 * cfl).max(1.0),
        None => 1.0,
    };
    let max_cfl = ck.positive(
        "health.max_cfl",
        health_raw.max_cfl.unwrap_or(default_max_cfl),
    )?;
    if let Some((cfl, _)) = time.step.cfl() {
        if max_cfl <= cfl {
            return Err(ck.invalid(
                "health.max_cfl",
                &format!("exceed time.cfl = {cfl}"),
                max_cfl,
            ));
        }
    }
    let max_divergence = ck.positive(
        "health.max_divergence",
        health_raw
            .max_divergence
            .unwrap_or((1e4 * solver.divergence_tolerance).min(1e-3)),
    )?;
    if max_divergence < 10.0 * solver.divergence_tolerance {
        return Err(ck.invalid(
            "health.max_divergence",
            &format!(
                "be ≥ 10 × solver.divergence_tolerance = {:e}",
                10.0 * solver.divergence_tolerance
            ),
            max_divergence,
        ));
    }
    let health = HealthControl {
        every: ck.count("health.every", health_raw.every.unwrap_or(10), 1)?,
        max_cfl,
        max_divergence,
    };

    let acceleration: [f64; 3] = std::array::from_fn(|d| gravity[d] + body_force[d]);
    let names = super::contacts::material_names(&ck, raw)?;
    let (particles, ibm) =
        super::particles::particles(raw, &grid, file, &names, raw.contacts.is_some(), true)?;
    let cutoff = 2.0 * grid.spacing[0];
    let contacts = super::contacts::contacts(&ck, raw, &grid, &particles, gravity, names, cutoff)?;
    let stream = super::stream::stream(&ck, raw.stream.as_ref(), &grid, &particles)?;
    let flow = super::mean_flow::mean_flow(&ck, raw.flow.as_ref(), &grid, stream.is_some())?;
    let frame = super::frame::frame(&ck, raw, &grid, &particles)?;
    let moving_wall = grid
        .boundaries
        .iter()
        .flatten()
        .any(|b| b.velocity().iter().any(|&v| v != 0.0));
    if let Some((_, None)) = time.step.cfl() {
        if !moving_wall
            && stream.is_none()
            && flow.is_none()
            && acceleration.iter().all(|&a| a == 0.0)
        {
            return Err(ck.missing(
                "time.dt_max",
                "the fluid starts at rest with no body force, no moving wall and no stream, so the CFL condition does not bound the first step; give time.dt_max or a fixed time.dt",
            ));
        }
    }
    let kind = raw
        .kind
        .as_deref()
        .map(|name| crate::cases::Kind::parse(name).expect("checked by cases::expand"));
    let terminal = super::terminal::terminal(&ck, kind, raw.terminal.as_ref())?;
    let case = Case {
        kind,
        terminal,
        size,
        core: domain.core.clone(),
        grid,
        fluid: FluidProperties {
            density,
            rheology,
            acceleration,
        },
        gravity,
        body_force,
        time,
        solver,
        output,
        health,
        particles,
        ibm,
        stream,
        flow,
        contacts,
        frame,
    };
    if let Some(kind) = kind {
        crate::cases::check(kind, &case, file)?;
    }
    Ok(case)
}

pub(super) fn output_control(
    ck: &Checker,
    raw: Option<&RawOutput>,
) -> Result<OutputControl, CaseError> {
    let output_raw = raw.cloned().unwrap_or_default();
    let fields_interval = output_raw.fields_interval.unwrap_or(0.0);
    if !(fields_interval.is_finite() && fields_interval >= 0.0) {
        return Err(ck.invalid(
            "output.fields_interval",
            "be ≥ 0 (s; 0 = initial and final only)",
            fields_interval,
        ));
    }
    Ok(OutputControl {
        series_every: ck.count(
            "output.series_every",
            output_raw.series_every.unwrap_or(10),
            1,
        )?,
        fields_interval,
    })
}

pub(super) fn boundaries(
    ck: &Checker,
    raw: Option<&RawBoundaries>,
) -> Result<[[Boundary; 2]; 3], CaseError> {
    let raw = raw.ok_or_else(|| {
        ck.missing(
            "boundary",
            "a [boundary] table with x_min … z_max, each periodic, wall, free-slip, free-stream or outflow",
        )
    })?;
    let faces = raw.faces();
    let mut result = [[Boundary::Periodic; 2]; 3];
    for (f, (name, value)) in faces.iter().enumerate() {
        let key = format!("boundary.{name}");
        let value = value
            .as_ref()
            .ok_or_else(|| ck.missing(&key, "\"periodic\", \"wall\", \"free-slip\", \"outflow\", { type = \"wall\", velocity = [u, v, w] } or { type = \"free-stream\", velocity = [u, v, w] }"))?;
        result[f / 2][f % 2] = boundary(ck, &key, value, f / 2)?;
    }
    for (a, sides) in result.iter().enumerate() {
        let periodic = [
            sides[0] == Boundary::Periodic,
            sides[1] == Boundary::Periodic,
        ];
        if periodic[0] != periodic[1] {
            let axis = AXIS_NAMES[a];
            let (key, other) = if periodic[0] {
                (format!("boundary.{axis}_max"), sides[1].name())
            } else {
                (format!("boundary.{axis}_min"), sides[0].name())
            };
            return Err(ck.invalid(
                &key,
                &format!("be periodic, since its opposite face boundary.{axis}_{} is (periodic faces come in pairs)", if periodic[0] { "min" } else { "max" }),
                other,
            ));
        }
    }
    Ok(result)
}

fn boundary(
    ck: &Checker,
    key: &str,
    value: &toml::Value,
    axis: usize,
) -> Result<Boundary, CaseError> {
    let kinds = "one of \"periodic\", \"wall\", \"free-slip\", \"free-stream\", \"outflow\"";
    let (kind, velocity) = match value {
        toml::Value::String(s) => (s.as_str(), None),
        toml::Value::Table(t) => {
            if let Some(extra) = t.keys().find(|k| *k != "type" && *k != "velocity") {
                return Err(CaseError::UnknownKey {
                    file: ck.file.into(),
                    key: format!("{key}.{extra}"),
                    allowed: "type, velocity".into(),
                });
            }
            let kind = match t.get("type") {
                Some(toml::Value::String(s)) => s.as_str(),
                Some(other) => {
                    return Err(ck.invalid(&format!("{key}.type"), &format!("be {kinds}"), other))
                }
                None => return Err(ck.missing(&format!("{key}.type"), kinds)),
            };
            (kind, t.get("velocity"))
        }
        other => return Err(ck.invalid(key, &format!("be {kinds} or a table"), other)),
    };
    let parsed = match kind {
        "periodic" => Boundary::Periodic,
        "free-slip" => Boundary::FreeSlip,
        "wall" => Boundary::Wall { velocity: [0.0; 3] },
        "free-stream" => Boundary::FreeStream { velocity: [0.0; 3] },
        "outflow" => Boundary::Outflow,
        other => {
            return Err(ck.invalid(
                &format!("{key}.type"),
                &format!("be {kinds}"),
                format!("\"{other}\""),
            ))
        }
    };
    let vkey = format!("{key}.velocity");
    let Some(velocity) = velocity else {
        if matches!(parsed, Boundary::FreeStream { .. }) {
            return Err(ck.missing(&vkey, "the free stream's velocity [u, v, w] in m/s"));
        }
        return Ok(parsed);
    };
    if !matches!(parsed, Boundary::Wall { .. } | Boundary::FreeStream { .. }) {
        return Err(ck.invalid(&vkey, "be given only for a wall or a free stream", velocity));
    }
    let values: Vec<f64> = match velocity {
        toml::Value::Array(items) => items
            .iter()
            .map(|v| match v {
                toml::Value::Float(x) => Some(*x),
                toml::Value::Integer(i) => Some(*i as f64),
                _ => None,
            })
            .collect::<Option<Vec<f64>>>()
            .filter(|v| v.len() == 3)
            .ok_or_else(|| ck.invalid(&vkey, "be three numbers [u, v, w] in m/s", velocity))?,
        other => return Err(ck.invalid(&vkey, "be three numbers [u, v, w] in m/s", other)),
    };
    let velocity = ck.finite3(&vkey, [values[0], values[1], values[2]])?;
    if matches!(parsed, Boundary::FreeStream { .. }) {
        return Ok(Boundary::FreeStream { velocity });
    }
    if velocity[axis] != 0.0 {
        return Err(ck.invalid(
            &format!("{vkey}[{axis}]"),
            "be 0 (a wall moves only within its own plane)",
            velocity[axis],
        ));
    }
    Ok(Boundary::Wall { velocity })
}

/// `solver.viscous_reduction`: an inexact viscous solve belongs to a path to a steady state
/// alone, where only the fixed point counts; a time-accurate step is solved to
/// `solver.viscous_tolerance`.
fn viscous_reduction(
    ck: &Checker,
    given: Option<f64>,
    step: &StepControl,
) -> Result<Option<f64>, CaseError> {
    let stability = matches!(step, StepControl::Stability { .. });
    match given {
        Some(value) if !stability => Err(ck.invalid(
            "solver.viscous_reduction",
            &format!(
                "be given only with time.step_limit = \"{STEP_LIMIT_STABILITY}\" (a path to a \
                 steady state; a time-accurate step is solved to solver.viscous_tolerance)"
            ),
            value,
        )),
        Some(value) => Ok(Some(ck.below_one("solver.viscous_reduction", value)?)),
        None => Ok(stability.then_some(DEFAULT_VISCOUS_REDUCTION)),
    }
}

pub(super) fn time_control(ck: &Checker, raw: Option<&RawTime>) -> Result<TimeControl, CaseError> {
    let raw = raw.ok_or_else(|| ck.missing("time", "a [time] table with end_time or steps"))?;
    let stop = match (raw.end_time, raw.steps) {
        (Some(_), Some(_)) => {
            return Err(ck.invalid(
                "time.steps",
                "not be given together with time.end_time",
                raw.steps.unwrap(),
            ))
        }
        (Some(t), None) => StopControl::EndTime(ck.positive("time.end_time", t)?),
        (None, Some(n)) => StopControl::Steps(ck.count("time.steps", n, 1)?),
        (None, None) => {
            return Err(ck.missing("time.end_time", "give time.end_time [s] or time.steps"))
        }
    };
    let step = match (raw.dt, raw.cfl) {
        (Some(_), Some(cfl)) => {
            return Err(ck.invalid(
                "time.cfl",
                "not be given together with a fixed time.dt",
                cfl,
            ))
        }
        (Some(dt), None) => {
            if let Some(limit) = &raw.step_limit {
                return Err(ck.invalid(
                    "time.step_limit",
                    "be given only without a fixed time.dt",
                    limit,
                ));
            }
            if let Some(dt_max) = raw.dt_max {
                return Err(ck.invalid(
                    "time.dt_max",
                    "be given only with time.cfl (a fixed time.dt is set)",
                    dt_max,
                ));
            }
            StepControl::Fixed(ck.positive("time.dt", dt)?)
        }
        (None, cfl) => {
            let cfl = cfl.unwrap_or(DEFAULT_CFL);
            if !(cfl.is_finite() && cfl > 0.0 && cfl <= 1.0) {
                return Err(ck.invalid("time.cfl", "be in (0, 1]", cfl));
            }
            let dt_max = raw
                .dt_max
                .map(|d| ck.positive("time.dt_max", d))
                .transpose()?;
            match raw.step_limit.as_deref().unwrap_or(STEP_LIMIT_CFL) {
                STEP_LIMIT_CFL => StepControl::Cfl { cfl, dt_max },
                STEP_LIMIT_STABILITY => StepControl::Stability { cfl, dt_max },
                other => {
                    return Err(ck.invalid(
                        "time.step_limit",
                        &format!("be \"{STEP_LIMIT_CFL}\" or \"{STEP_LIMIT_STABILITY}\""),
                        format!("\"{other}\""),
                    ))
                }
            }
        }
    };
    let steady_tolerance = raw
        .steady_tolerance
        .map(|s| ck.positive("time.steady_tolerance", s))
        .transpose()?;
    Ok(TimeControl {
        stop,
        step,
        steady_tolerance,
    })
}
