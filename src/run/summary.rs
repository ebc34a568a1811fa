//! Builds a run's `summary.json` from the case, the monitor's terminal state and the run's end
//! (the schema is `observe::Summary`).

use super::terminal::{Terminal, TerminalStatus};
use super::{RunReport, StopReason};
use crate::cases::Kind;
use crate::config::Case;
use crate::observe::{flow_law, Drag, Inputs, Outputs, RunFacts, Summary, SummaryGroups, VERSION};
use crate::rheology::{Rheology, ViscosityLaw};
use nalgebra::Vector3;

/// The summary of a run of `case` that ended as `report`, in `terminal` for a case of a kind,
/// with the yielded envelope `envelope` [m] of its first sphere at the end and, on a grid that
/// follows it, the grid's travel `frame_travel` [m].
pub fn summarise(
    case: &Case,
    report: &RunReport,
    terminal: Option<Terminal>,
    envelope: Option<(f64, f64)>,
    frame_travel: Option<f64>,
) -> Summary {
    // The sphere the groups are of: the largest (the first of them), the only one of a
    // single-sphere case.
    let first = case
        .particles
        .iter()
        .reduce(|a, b| if b.diameter > a.diameter { b } else { a });
    let law = flow_law(&case.fluid.rheology);
    let (regularisation, parameter) = match &case.fluid.rheology {
        Rheology::HerschelBulkley(hb) => (
            Some(hb.regularisation.name()),
            Some(hb.regularisation.parameter()),
        ),
        _ => (None, None),
    };
    let gravity = Vector3::from(case.gravity).norm();
    let periodic = (0..3).all(|a| case.grid.is_periodic(a));
    let volume: f64 = case.size.iter().product();
    let solid: f64 = case.particles.iter().map(|p| p.volume()).sum();
    let inputs = Inputs {
        rheology: Some(case.fluid.rheology.name()),
        regularisation,
        regularisation_parameter: parameter,
        fluid_density: Some(case.fluid.density),
        yield_stress: law.map(|l| l.yield_stress),
        consistency: law.map(|l| l.consistency),
        flow_index: law.map(|l| l.flow_index),
        gravity: Some(gravity),
        diameter: first.map(|p| p.diameter),
        particle_density: first.map(|p| p.density),
        density_ratio: first.map(|p| p.density / case.fluid.density),
        volume_fraction: (periodic && first.is_some()).then_some(solid / volume),
        cells_per_diameter: first.map(|p| p.diameter / case.grid.spacing[0]),
        towing_speed: case
            .stream_velocity()
            .filter(|_| case.kind == Some(Kind::Towed))
            .map(|u| Vector3::from(u).norm()),
    };
    let diameter = first.map_or(f64::NAN, |p| p.diameter);
    let mut groups = SummaryGroups::default();
    let mut outputs = Outputs {
        frame_travel: frame_travel.map(|travel| travel / diameter),
        ..Outputs::default()
    };
    if let (Some(kind), Some(t), Some(p)) = (case.kind, terminal, first) {
        let arrested = t.status == TerminalStatus::Arrested;
        if let Some(law) = law {
            let motion = Drag {
                diameter: p.diameter,
                particle_density: p.density,
                fluid_density: case.fluid.density,
                gravity,
                speed: t.velocity,
                drag: t.drag,
            };
            groups = SummaryGroups::of(&motion, !arrested, kind.is_settling(), &law);
        }
        outputs.velocity = (!arrested).then_some(t.velocity);
        outputs.creep_velocity = arrested.then_some(t.velocity);
        outputs.velocity_stderr = t.stderr.filter(|_| !arrested);
        outputs.drag = Some(t.drag);
        if case.fluid.rheology.yield_stress() > 0.0 && kind != Kind::Suspension {
            let (along, across) = envelope.unwrap_or((0.0, 0.0));
            outputs.envelope_along = Some(along / diameter);
            outputs.envelope_across = Some(across / diameter);
        }
    }
    Summary {
        settle_version: VERSION,
        kind: case.kind.map(|k| k.name()),
        status: match terminal {
            Some(t) => status_name(t.status),
            None => "completed",
        },
        inputs,
        groups,
        outputs,
        run: run_facts(report),
    }
}

fn status_name(status: TerminalStatus) -> &'static str {
    match status {
        TerminalStatus::Steady => "steady",
        TerminalStatus::Arrested => "arrested",
        TerminalStatus::Unsteady => "unsteady",
        TerminalStatus::Peak => "peak",
    }
}

/// The run's end and cost.
pub fn run_facts(report: &RunReport) -> RunFacts {
    RunFacts {
        steps: report.steps,
        time: report.time,
        stop_reason: report.reason.name(),
        wall_time: report.wall_time,
    }
}

impl StopReason {
    pub fn name(&self) -> &'static str {
        match self {
            StopReason::EndTime => "end-time",
            StopReason::Steps => "steps",
            StopReason::Steady => "steady",
            StopReason::Terminal => "terminal",
            StopReason::Paused => "paused",
        }
    }
}
