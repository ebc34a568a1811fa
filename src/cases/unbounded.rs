//! The domain of one sphere in an unbounded fluid: a cube of `core` diameters of uniform cells,
//! $h = d/$`cells_per_diameter`, centred on the sphere, and cells growing geometrically from it
//! to faces `far_field` diameters $L$ from the sphere's centre along every axis. The fluid
//! enters through the free-stream faces (upstream and the four lateral ones), which give the
//! far field's velocity, and leaves through the outflow face downstream: for a towed sphere
//! the stream $\mathbf U = U\hat{\mathbf x}$ past it, for a settling one the lab's fluid at rest,
//! the wake's face on the side the sphere leaves behind.
//!
//! Each side of the core gets the fewest cells that reach the far field at ratio
//! $r$ = `max_ratio`, $N = \lceil \ln(1 + \ell (r - 1)/(h r)) / \ln r \rceil$ with
//! $\ell = (L - c/2)\,d$, from $h \sum_{m=1}^{N} r^m = \ell$; `[domain.core]` then fills the
//! side exactly with the ratio that this $N$ needs, at most $r$. At $d/h = 16$, a core of
//! $2d$ and $r = 1.1$: 38 cells a side to 25 d, 45 to 50 d, 53 to 100 d ($108^3$, $122^3$ and
//! $138^3$: 1.26, 1.82 and 2.63 million cells).

use super::{float3, int3, invalid, positive, table, DomainTables};
use crate::config::CaseError;
use crate::config::{DEFAULT_MAX_RATIO, MAX_RATIO_LIMIT};
use toml::Value;

/// Default distance from the sphere's centre to every far-field face [d].
pub const DEFAULT_FAR_FIELD: f64 = 25.0;
/// Default edge of the uniform core [d].
pub const DEFAULT_CORE: f64 = 2.0;

/// The far field and core of an unbounded case, in diameters.
#[derive(Debug, Clone, Copy)]
pub(super) struct Unbounded {
    pub far_field: f64,
    pub core: f64,
    pub max_ratio: f64,
}

impl Unbounded {
    /// Refuses `far_field`, `core` or `max_ratio` (`Some`: given) in a `table_name` that is not
    /// unbounded.
    pub(super) fn refuse_without_it(
        [far_field, core, max_ratio]: [Option<f64>; 3],
        table_name: &str,
        file: &str,
    ) -> Result<(), CaseError> {
        let given = [
            ("far_field", far_field),
            ("core", core),
            ("max_ratio", max_ratio),
        ];
        match given.iter().find(|(_, value)| value.is_some()) {
            Some((name, _)) => Err(invalid(
                &format!("{table_name}.{name}"),
                "be given only with unbounded = true",
                "a value",
                file,
            )),
            None => Ok(()),
        }
    }

    /// Checks the inputs of `table_name` (`None`: the defaults), and that it gives none of a
    /// periodic box's keys (`box_keys`: each name and whether it is given), which the far field
    /// and the core replace.
    pub(super) fn new(
        far_field: Option<f64>,
        core: Option<f64>,
        max_ratio: Option<f64>,
        box_keys: [(&str, bool); 2],
        table_name: &str,
        file: &str,
    ) -> Result<Self, CaseError> {
        let key = |name: &str| format!("{table_name}.{name}");
        if let Some((name, _)) = box_keys.iter().find(|(_, given)| *given) {
            return Err(invalid(
                &key(name),
                "be left out with unbounded = true (far_field and core set the domain)",
                "a value",
                file,
            ));
        }
        let far_field = positive(
            &key("far_field"),
            far_field.unwrap_or(DEFAULT_FAR_FIELD),
            file,
        )?;
        let core = positive(&key("core"), core.unwrap_or(DEFAULT_CORE), file)?;
        let max_ratio = max_ratio.unwrap_or(DEFAULT_MAX_RATIO);
        if !(max_ratio > 1.0 && max_ratio <= MAX_RATIO_LIMIT) {
            return Err(invalid(
                &key("max_ratio"),
                &format!("be above 1 and at most {MAX_RATIO_LIMIT}"),
                max_ratio,
                file,
            ));
        }
        if far_field <= 0.5 * core {
            return Err(invalid(
                &key("far_field"),
                &format!(
                    "exceed half the core, {} d (the far field lies beyond the core)",
                    0.5 * core
                ),
                far_field,
                file,
            ));
        }
        Ok(Unbounded {
            far_field,
            core,
            max_ratio,
        })
    }

    /// The cells on each side of the core for `per_d` cells per diameter.
    fn side_cells(&self, per_d: f64) -> usize {
        let (h, r) = (1.0 / per_d, self.max_ratio);
        let length = self.far_field - 0.5 * self.core;
        ((1.0 + length * (r - 1.0) / (h * r)).ln() / r.ln()).ceil() as usize
    }

    /// The `[domain]` (with its core) and `[boundary]` tables for a sphere of diameter `d` [m]
    /// at `per_d` cells per diameter, the far field moving at `stream` [m/s] and the outflow
    /// face `outflow` (`"x_max"`, …), and the sphere's centre [m].
    #[allow(clippy::too_many_arguments)]
    pub(super) fn domain(
        &self,
        d: f64,
        per_d: f64,
        stream: [f64; 3],
        outflow: &str,
        per_d_key: &str,
        core_key: &str,
        file: &str,
    ) -> Result<(DomainTables, [f64; 3]), CaseError> {
        let core_cells = self.core * per_d;
        let m = core_cells.round() as usize;
        if (core_cells - m as f64).abs() > 1e-9 {
            return Err(invalid(
                &format!("{core_key} × {per_d_key}"),
                "be a whole number (the core's cells along each axis)",
                format!("{} × {per_d} = {core_cells}", self.core),
                file,
            ));
        }
        let least = 1.0 + 4.0 / per_d;
        if self.core < least {
            return Err(invalid(
                core_key,
                &format!("be at least {least} d at {per_d} cells per diameter (the sphere and its kernels, radius + 2 cells, inside the core)"),
                self.core,
                file,
            ));
        }
        let n = m + 2 * self.side_cells(per_d);
        let length = 2.0 * self.far_field * d;
        let lower = (self.far_field - 0.5 * self.core) * d;
        let core = table([
            ("lower", float3([lower; 3])),
            ("size", float3([self.core * d; 3])),
            ("cells", int3([m; 3])),
            ("max_ratio", Value::Float(self.max_ratio)),
        ]);
        let domain = table([
            ("size", float3([length; 3])),
            ("cells", int3([n; 3])),
            ("core", Value::Table(core)),
        ]);
        let face = |name: &str| {
            if name == outflow {
                Value::String("outflow".into())
            } else {
                Value::Table(table([
                    ("type", Value::String("free-stream".into())),
                    ("velocity", float3(stream)),
                ]))
            }
        };
        let boundary = table(
            ["x_min", "x_max", "y_min", "y_max", "z_min", "z_max"].map(|name| (name, face(name))),
        );
        let tables = [
            ("domain", Value::Table(domain)),
            ("boundary", Value::Table(boundary)),
        ];
        Ok((tables, [0.5 * length; 3]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::geometric_ratio;

    #[test]
    fn each_side_gets_the_fewest_cells_that_reach_the_far_field_within_the_ratio() {
        for far_field in [25.0, 50.0, 100.0] {
            let unbounded = Unbounded {
                far_field,
                core: 2.0,
                max_ratio: 1.1,
            };
            let per_d = 16.0;
            let n = unbounded.side_cells(per_d);
            let side = far_field - 1.0;
            let needed = |count| geometric_ratio(1.0 / per_d, count, side).unwrap();
            assert!(needed(n) <= 1.1, "{n} cells need {}", needed(n));
            assert!(needed(n - 1) > 1.1, "{} cells would do", n - 1);
        }
    }
}
