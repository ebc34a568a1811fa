//! The `[terminal]` table: how a run of a kind decides it has reached its terminal state.
//! Rules: only with a `kind`; `tolerance` in (0, 1) (default 10⁻³), `window` > 0 (default 20
//! for settling, 5 for towed, 40 for a suspension), `arrest_ratio` ≥ 1 (default 10); a
//! suspension's `transient` > 0 (default 10) and `batches` ≥ 2 (default 10), for it alone.

use super::case::TerminalControl;
use super::raw::RawTerminal;
use super::validate::Checker;
use super::CaseError;
use crate::cases::Kind;

pub const DEFAULT_TOLERANCE: f64 = 1e-3;
/// Default windows: particle relaxation times (settling), $d/U$ (towed).
pub const DEFAULT_SETTLING_WINDOW: f64 = 20.0;
pub const DEFAULT_TOWED_WINDOW: f64 = 5.0;
pub const DEFAULT_ARREST_RATIO: f64 = 10.0;
/// A suspension's defaults: diameters settled in its window and before it, and its batches.
pub const DEFAULT_SUSPENSION_WINDOW: f64 = 40.0;
pub const DEFAULT_TRANSIENT: f64 = 10.0;
pub const DEFAULT_BATCHES: usize = 10;

pub(super) fn terminal(
    ck: &Checker,
    kind: Option<Kind>,
    raw: Option<&RawTerminal>,
) -> Result<TerminalControl, CaseError> {
    let default_window = match kind {
        Some(Kind::Towed) => DEFAULT_TOWED_WINDOW,
        Some(Kind::Suspension) => DEFAULT_SUSPENSION_WINDOW,
        _ => DEFAULT_SETTLING_WINDOW,
    };
    let defaults = TerminalControl {
        tolerance: DEFAULT_TOLERANCE,
        window: default_window,
        arrest_ratio: DEFAULT_ARREST_RATIO,
        transient: DEFAULT_TRANSIENT,
        batches: DEFAULT_BATCHES,
    };
    let Some(raw) = raw else {
        return Ok(defaults);
    };
    if kind.is_none() {
        return Err(ck.invalid(
            "terminal",
            &format!("come with a kind ({})", Kind::NAMES),
            "no kind",
        ));
    }
    let tolerance = raw.tolerance.unwrap_or(defaults.tolerance);
    if !(tolerance > 0.0 && tolerance < 1.0) {
        return Err(ck.invalid("terminal.tolerance", "be in (0, 1)", tolerance));
    }
    let window = ck.positive("terminal.window", raw.window.unwrap_or(defaults.window))?;
    let arrest_ratio = raw.arrest_ratio.unwrap_or(defaults.arrest_ratio);
    if !(arrest_ratio.is_finite() && arrest_ratio >= 1.0) {
        return Err(ck.invalid("terminal.arrest_ratio", "be ≥ 1", arrest_ratio));
    }
    if kind != Some(Kind::Suspension) {
        let given = [
            ("transient", raw.transient.is_some()),
            ("batches", raw.batches.is_some()),
        ];
        if let Some((name, _)) = given.iter().find(|(_, given)| *given) {
            return Err(ck.invalid(
                &format!("terminal.{name}"),
                "be given only with kind = \"suspension\"",
                "a value",
            ));
        }
    }
    let transient = ck.positive(
        "terminal.transient",
        raw.transient.unwrap_or(defaults.transient),
    )?;
    let batches = ck.count(
        "terminal.batches",
        raw.batches.unwrap_or(defaults.batches as i64),
        2,
    )? as usize;
    Ok(TerminalControl {
        tolerance,
        window,
        arrest_ratio,
        transient,
        batches,
    })
}
