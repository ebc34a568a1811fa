//! A DEM-only case: spheres and their contacts without a fluid, for testing the contact model and
//! for generating packings. It is a case file with `[contacts]` and no `[fluid]`.
//!
//! Rules: `[domain]` gives `size` (and `origin`) but no `cells` (there is no grid); the faces are
//! periodic or walls (`"free-slip"` acts as a wall for contacts), walls may move in their plane;
//! gravity is `contacts.gravity` (default none); `[time]` gives `end_time` or `steps`, and
//! optionally a fixed `dt` (default: the contact step of `dem`, $t_{c,\min}/N_c$) and a
//! `steady_tolerance` [m/s²] on $\max|\mathbf U^{n+1} - \mathbf U^n|/\Delta t$ (a packing at
//! rest); `[output]` as for any case; no `[solver]`, `[health]`, `[ibm]` or `[stream]`; at least
//! one sphere, by `[[particles]]` or `[packing]` (placed without overlap, no gap rule), each
//! with a `material`.

use super::case::{raw_boundaries, raw_contacts, raw_materials, raw_particle, OutputControl};
use super::contacts::ContactSetup;
use super::raw::*;
use super::validate::{boundaries, time_control, Checker, STEP_LIMIT_STABILITY};
use super::{CaseError, StepControl, StopControl};
use crate::grid::Grid;
use crate::particles::Particle;

/// A validated DEM-only case.
#[derive(Debug, Clone, PartialEq)]
pub struct DemCase {
    /// Domain extent [m].
    pub size: [f64; 3],
    /// The domain and its faces, as one cell (there is no grid).
    pub grid: Grid,
    /// [m/s²].
    pub gravity: [f64; 3],
    pub stop: StopControl,
    /// A fixed step [s], or `None` for the contact step.
    pub dt: Option<f64>,
    /// Stop once $\max|\mathbf U^{n+1} - \mathbf U^n|/\Delta t$ falls below this [m/s²].
    pub steady_tolerance: Option<f64>,
    pub output: OutputControl,
    pub particles: Vec<Particle>,
    pub contacts: ContactSetup,
}

/// Tables a DEM-only case has no use for.
const FLUID_ONLY: [&str; 7] = [
    "solver", "health", "ibm", "stream", "flow", "kind", "terminal",
];

pub(super) fn validate_dem(raw: &RawCase, file: &str) -> Result<DemCase, CaseError> {
    let ck = Checker { file };
    let present = [
        raw.solver.is_some(),
        raw.health.is_some(),
        raw.ibm.is_some(),
        raw.stream.is_some(),
        raw.flow.is_some(),
        raw.kind.is_some(),
        raw.terminal.is_some(),
    ];
    if let Some(k) = present.iter().position(|&p| p) {
        return Err(ck.invalid(
            FLUID_ONLY[k],
            "be left out of a DEM-only case (it has [contacts] and no [fluid])",
            format!("a `{}` entry", FLUID_ONLY[k]),
        ));
    }
    let domain = raw
        .domain
        .as_ref()
        .ok_or_else(|| ck.missing("domain", "a [domain] table with the size"))?;
    let size = domain
        .size
        .ok_or_else(|| ck.missing("domain.size", "the extent [Lx, Ly, Lz] in m"))?;
    for (a, &l) in size.iter().enumerate() {
        ck.positive(&format!("domain.size[{a}]"), l)?;
    }
    if let Some(cells) = domain.cells {
        return Err(ck.invalid(
            "domain.cells",
            "be left out of a DEM-only case (there is no grid)",
            format!("{cells:?}"),
        ));
    }
    if domain.core.is_some() {
        return Err(ck.invalid(
            "domain.core",
            "be left out of a DEM-only case (there is no grid)",
            "a [domain.core] table",
        ));
    }
    let origin = ck.finite3("domain.origin", domain.origin.unwrap_or([0.0; 3]))?;
    let grid = Grid::uniform(
        [1; 3],
        size,
        origin,
        boundaries(&ck, raw.boundary.as_ref())?,
    );
    let time = time_control(&ck, raw.time.as_ref())?;
    let dt =
        match time.step {
            StepControl::Fixed(dt) => Some(dt),
            StepControl::Cfl { dt_max: None, .. }
                if raw.time.as_ref().and_then(|t| t.cfl).is_none() =>
            {
                None
            }
            StepControl::Stability { .. } => return Err(ck.invalid(
                "time.step_limit",
                "be left out of a DEM-only case (the step is the contact step, or a fixed time.dt)",
                format!("\"{STEP_LIMIT_STABILITY}\""),
            )),
            StepControl::Cfl { .. } => return Err(ck.invalid(
                "time.cfl",
                "be left out of a DEM-only case (the step is the contact step, or a fixed time.dt)",
                "a CFL number or dt_max",
            )),
        };
    let output = super::validate::output_control(&ck, raw.output.as_ref())?;
    let names = super::contacts::material_names(&ck, raw)?;
    let (particles, _) = super::particles::particles(raw, &grid, file, &names, true, false)?;
    if particles.is_empty() {
        return Err(ck.missing("particles", "spheres to move: [[particles]] or a [packing]"));
    }
    let gravity = ck.finite3(
        "contacts.gravity",
        raw.contacts
            .as_ref()
            .and_then(|c| c.gravity)
            .unwrap_or([0.0; 3]),
    )?;
    let contacts = super::contacts::contacts(&ck, raw, &grid, &particles, gravity, names, 0.0)?
        .expect("a DEM-only case has [contacts]");
    Ok(DemCase {
        size,
        grid,
        gravity,
        stop: time.stop,
        dt,
        steady_tolerance: time.steady_tolerance,
        output,
        particles,
        contacts,
    })
}

impl DemCase {
    /// The case as TOML with every default filled in.
    pub fn to_toml(&self) -> String {
        let g = &self.grid;
        let (end_time, steps) = match self.stop {
            StopControl::EndTime(t) => (Some(t), None),
            StopControl::Steps(n) => (None, Some(n as i64)),
        };
        let raw = RawCase {
            domain: Some(RawDomain {
                size: Some(self.size),
                cells: None,
                origin: Some(g.origin),
                core: None,
            }),
            boundary: Some(raw_boundaries(g)),
            time: Some(RawTime {
                end_time,
                steps,
                dt: self.dt,
                steady_tolerance: self.steady_tolerance,
                ..RawTime::default()
            }),
            output: Some(RawOutput {
                series_every: Some(self.output.series_every as i64),
                fields_interval: Some(self.output.fields_interval),
            }),
            particles: Some(
                self.particles
                    .iter()
                    .map(|p| raw_particle(p, Some(&self.contacts)))
                    .collect(),
            ),
            contacts: Some(raw_contacts(&self.contacts, Some(self.gravity))),
            materials: Some(raw_materials(&self.contacts)),
            ..RawCase::default()
        };
        to_toml(&raw)
    }
}
