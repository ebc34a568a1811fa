//! `summary.json`: one run's inputs, dimensionless groups, result and cost, the row a sweep's
//! dataset is made of. The groups are those of `groups` (VALIDATION.md §0); every column is
//! documented in `data/README.md`.
//!
//! The inputs are computed from the resolved case, however it was given: $\rho_p/\rho_f$,
//! $\mathrm{Ga}$, $Y$, $n$, $\phi$ and $d/\Delta x$ for a settling sphere, and the regularisation
//! with its parameter. The outputs depend on the status: a steady or unsteady run reports its
//! velocity, drag and the groups that depend on them; an arrested sphere reports no settling
//! velocity (its creep through the regularised solid is `creep_velocity`), only the groups of
//! its inputs.

use super::groups::{groups, Drag, FlowLaw};
use serde::Serialize;

/// The version of `settle` that wrote a summary.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    pub settle_version: &'static str,
    /// The case's `kind`, `null` for a case without one.
    pub kind: Option<&'static str>,
    /// `steady`, `arrested`, `unsteady`, `peak` (a kind), or `completed` (no kind).
    pub status: &'static str,
    pub inputs: Inputs,
    pub groups: SummaryGroups,
    pub outputs: Outputs,
    pub run: RunFacts,
}

/// What defines the case.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct Inputs {
    /// Constitutive law (`newtonian`, `power-law`, `bingham`, `herschel-bulkley`, `carreau`).
    pub rheology: Option<&'static str>,
    pub regularisation: Option<&'static str>,
    /// Papanastasiou $m$ [s], bi-viscosity $\mu_0$ [Pa s] or Bercovier–Engelman $\varepsilon$ [1/s].
    pub regularisation_parameter: Option<f64>,
    pub fluid_density: Option<f64>,
    pub yield_stress: Option<f64>,
    pub consistency: Option<f64>,
    pub flow_index: Option<f64>,
    pub gravity: Option<f64>,
    pub diameter: Option<f64>,
    pub particle_density: Option<f64>,
    pub density_ratio: Option<f64>,
    /// Solid volume fraction of the periodic box.
    pub volume_fraction: Option<f64>,
    pub cells_per_diameter: Option<f64>,
    /// The stream speed of a towed sphere [m/s].
    pub towing_speed: Option<f64>,
}

/// The groups of VALIDATION.md §0; those that need the velocity are `null` without one.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct SummaryGroups {
    pub ga: Option<f64>,
    pub y: Option<f64>,
    pub y_g: Option<f64>,
    pub re: Option<f64>,
    pub re_pl: Option<f64>,
    pub re_star: Option<f64>,
    pub bi: Option<f64>,
    pub cd: Option<f64>,
    pub x: Option<f64>,
    pub st: Option<f64>,
}

/// The result.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct Outputs {
    /// Terminal settling velocity (settling), peak velocity (box) or towing speed [m/s].
    pub velocity: Option<f64>,
    /// Standard error of `velocity` [m/s] (`null` for a single sphere's steady value).
    pub velocity_stderr: Option<f64>,
    /// Velocity of an arrested sphere: the regularisation's creep [m/s].
    pub creep_velocity: Option<f64>,
    /// Drag [N]: measured (towed), the buoyant weight it balances (settling).
    pub drag: Option<f64>,
    /// Yielded-envelope extent along and across the motion, in diameters.
    pub envelope_along: Option<f64>,
    pub envelope_across: Option<f64>,
    /// How far the grid travelled through the lab with the sphere it follows, in diameters
    /// (a `[frame]` only; not a dataset column).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub frame_travel: Option<f64>,
}

/// The cost and end of the run.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct RunFacts {
    pub steps: u64,
    /// Simulated time [s].
    pub time: f64,
    /// `end-time`, `steps`, `steady` (the fluid) or `terminal` (the kind's result).
    pub stop_reason: &'static str,
    /// Wall time [s]: the one entry that differs between two runs of the same case.
    pub wall_time: f64,
}

/// The fluid as the groups see it, if it has a power-law form (not Carreau).
pub fn flow_law(rheology: &crate::rheology::Rheology) -> Option<FlowLaw> {
    use crate::rheology::Rheology;
    match *rheology {
        Rheology::Newtonian { viscosity } => Some(FlowLaw::newtonian(viscosity)),
        Rheology::PowerLaw(p) => Some(FlowLaw {
            yield_stress: 0.0,
            consistency: p.consistency,
            flow_index: p.flow_index,
        }),
        Rheology::HerschelBulkley(hb) => Some(FlowLaw {
            yield_stress: hb.yield_stress,
            consistency: hb.consistency,
            flow_index: hb.flow_index,
        }),
        Rheology::Carreau(_) => None,
    }
}

impl SummaryGroups {
    /// The groups of a sphere (`motion`, its speed `None` when it has none) through `law`; Ga,
    /// Y and Y_g only when it settles under gravity.
    pub fn of(motion: &Drag, has_speed: bool, settling: bool, law: &FlowLaw) -> Self {
        let g = groups(motion, law);
        let speed = |v: f64| (has_speed && v.is_finite()).then_some(v);
        let input = |v: f64| (settling && v.is_finite()).then_some(v);
        SummaryGroups {
            ga: input(g.ga),
            y: input(g.y),
            y_g: input(g.y_g),
            re: speed(g.re),
            re_pl: speed(g.re_pl),
            re_star: speed(g.re_star),
            bi: speed(g.bi),
            cd: speed(g.cd),
            x: speed(g.x),
            st: (settling && has_speed && g.st.is_finite()).then_some(g.st),
        }
    }
}
