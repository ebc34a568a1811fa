//! `[domain.core]`: a uniform core inside the domain, and cells that grow geometrically from it
//! to the domain's ends.
//!
//! Along each axis the core spans `[lower, lower + size]` in `cells` cells of width
//! $h = $ `size / cells`. The domain's remaining $n - m$ cells fill the two sides beyond it, $k$
//! below and $n - m - k$ above, each side growing as $h r, h r^2, \dots$ with the ratio $r$ that
//! fills its length exactly (`grid::geometric_ratio`); $k$ is chosen to make the larger of the two
//! ratios as small as it can be. Every ratio must be at most `max_ratio` (default
//! [`DEFAULT_MAX_RATIO`], at most [`MAX_RATIO_LIMIT`]). An axis whose core is the whole axis
//! stays uniform.

use super::raw::RawCore;
use super::validate::Checker;
use super::CaseError;
use crate::grid::{geometric_ratio, AxisCoordinates, AXIS_NAMES};

/// The default largest ratio of neighbouring cell widths.
pub const DEFAULT_MAX_RATIO: f64 = 1.1;
/// The largest ratio a case may allow: beyond it the truncation error of the stretched operators
/// ($\propto r - 1$ per cell) is no longer small.
pub const MAX_RATIO_LIMIT: f64 = 1.3;

/// The coordinates of the three axes of a domain from `origin` of extent `size` in `cells`
/// cells, with the core `core` (uniform axes without one).
pub(super) fn axes(
    ck: &Checker,
    origin: [f64; 3],
    size: [f64; 3],
    cells: [usize; 3],
    periodic: [bool; 3],
    core: Option<&RawCore>,
) -> Result<[AxisCoordinates; 3], CaseError> {
    let Some(core) = core else {
        return Ok(std::array::from_fn(|a| {
            AxisCoordinates::uniform(cells[a], size[a] / cells[a] as f64, origin[a])
        }));
    };
    let lower = core.lower.ok_or_else(|| {
        ck.missing(
            "domain.core.lower",
            "the core's lower corner [x, y, z] in m",
        )
    })?;
    let extent = core
        .size
        .ok_or_else(|| ck.missing("domain.core.size", "the core's extent [Lx, Ly, Lz] in m"))?;
    let core_cells = core
        .cells
        .ok_or_else(|| ck.missing("domain.core.cells", "the core's cell counts [nx, ny, nz]"))?;
    let lower = ck.finite3("domain.core.lower", lower)?;
    let max_ratio = core.max_ratio.unwrap_or(DEFAULT_MAX_RATIO);
    if !(max_ratio > 1.0 && max_ratio <= MAX_RATIO_LIMIT) {
        return Err(ck.invalid(
            "domain.core.max_ratio",
            &format!("be above 1 and at most {MAX_RATIO_LIMIT}"),
            max_ratio,
        ));
    }
    let mut axes = Vec::with_capacity(3);
    for a in 0..3 {
        let key = |name: &str| format!("domain.core.{name}[{a}]");
        ck.positive(&key("size"), extent[a])?;
        let m = core_cells[a];
        if m < 1 || m as usize > cells[a] {
            return Err(ck.invalid(
                &key("cells"),
                &format!("be between 1 and domain.cells[{a}] = {}", cells[a]),
                m,
            ));
        }
        let m = m as usize;
        let h = extent[a] / m as f64;
        let tolerance = 1e-9 * size[a];
        let below = lower[a] - origin[a];
        let above = origin[a] + size[a] - (lower[a] + extent[a]);
        if below < -tolerance || above < -tolerance {
            return Err(ck.invalid(
                &key("lower"),
                &format!(
                    "put the core inside the domain along {} ([{}, {}] m)",
                    AXIS_NAMES[a],
                    origin[a],
                    origin[a] + size[a]
                ),
                format!("core [{}, {}] m", lower[a], lower[a] + extent[a]),
            ));
        }
        let (below, above) = (below.max(0.0), above.max(0.0));
        let stretched = cells[a] - m;
        if below <= tolerance && above <= tolerance {
            if stretched != 0 {
                return Err(ck.invalid(
                    &key("cells"),
                    &format!(
                        "equal domain.cells[{a}] when the core spans the whole {} axis",
                        AXIS_NAMES[a]
                    ),
                    m,
                ));
            }
            axes.push(AxisCoordinates::uniform(m, h, origin[a]));
            continue;
        }
        if periodic[a] && cells[a] % 2 == 1 {
            return Err(ck.invalid(
                &format!("domain.cells[{a}]"),
                "be even on a stretched periodic axis (red-black multigrid)",
                cells[a],
            ));
        }
        let sides = [below, above];
        let needs = |length: f64| length > tolerance;
        let ratio = |length: f64, count: usize| -> Option<f64> {
            if !needs(length) {
                return (count == 0).then_some(1.0);
            }
            geometric_ratio(h, count, length)
        };
        let best = (0..=stretched)
            .filter_map(|k| {
                let r = [ratio(sides[0], k)?, ratio(sides[1], stretched - k)?];
                Some((k, r))
            })
            .min_by(|x, y| x.1[0].max(x.1[1]).total_cmp(&y.1[0].max(y.1[1])));
        let Some((k, r)) = best else {
            return Err(ck.invalid(
                &format!("domain.cells[{a}]"),
                &format!(
                    "leave room beyond the core along {}: {} cells of at least the core's width {h:.4e} m do not fit in {:.4e} m below and {:.4e} m above it",
                    AXIS_NAMES[a], stretched, sides[0], sides[1]
                ),
                cells[a],
            ));
        };
        let worst = r[0].max(r[1]);
        if worst > max_ratio {
            return Err(ck.invalid(
                &format!("domain.cells[{a}]"),
                &format!(
                    "give enough cells beyond the core along {} for a ratio of neighbouring widths ≤ domain.core.max_ratio = {max_ratio} (these cells need {worst:.4})",
                    AXIS_NAMES[a]
                ),
                cells[a],
            ));
        }
        axes.push(AxisCoordinates::stretched(
            origin[a],
            h,
            m,
            [k, stretched - k],
            r,
            periodic[a],
        ));
    }
    Ok(axes.try_into().expect("three axes"))
}
