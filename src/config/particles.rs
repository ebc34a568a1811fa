//! The spheres of a case: an explicit `[[particles]]` list or a seeded random `[packing]`, and
//! the `[ibm]` settings. Rules: positive diameter and density; at least
//! [`MIN_CELLS_PER_DIAMETER`] cells per diameter on cubic cells; inside the domain (wrapped along
//! periodic axes); no overlaps; a `material` among the `[[materials]]` (see `contacts`); and,
//! without `[contacts]`, a gap of at least one cell to every other sphere and every
//! non-periodic boundary.

use super::raw::{RawCase, RawIbm, RawPacking, RawParticle};
use super::CaseError;
use crate::grid::{Grid, AXIS_NAMES};
use crate::ibm::IbmSettings;
use crate::particles::{
    closest_approach, minimum_image, place_random, Approach, Motion, Particle, Species,
};
use nalgebra::Vector3;

/// Fewest grid cells across a resolved sphere.
pub const MIN_CELLS_PER_DIAMETER: f64 = 8.0;

const MOTIONS: &str = "\"free\", \"fixed\" or \"prescribed\"";

struct Rules<'a> {
    file: &'a str,
    /// The `[[materials]]` names.
    materials: &'a [String],
    /// Whether a grid must resolve the spheres.
    resolved: bool,
}

impl Rules<'_> {
    fn invalid(&self, key: &str, rule: &str, value: impl std::fmt::Display) -> CaseError {
        CaseError::Invalid {
            file: self.file.into(),
            key: key.into(),
            rule: rule.into(),
            value: value.to_string(),
        }
    }

    fn positive(&self, key: &str, value: Option<f64>, hint: &str) -> Result<f64, CaseError> {
        let value = value.ok_or_else(|| CaseError::Missing {
            file: self.file.into(),
            key: key.into(),
            hint: hint.into(),
        })?;
        if value.is_finite() && value > 0.0 {
            Ok(value)
        } else {
            Err(self.invalid(key, "be > 0", value))
        }
    }

    /// The material index named at `key`.
    fn material(&self, key: &str, given: Option<&str>) -> Result<usize, CaseError> {
        let ck = super::validate::Checker { file: self.file };
        super::contacts::material_index(&ck, self.materials, key, given)
    }

    fn vector(&self, key: &str, value: [f64; 3]) -> Result<Vector3<f64>, CaseError> {
        match value.iter().position(|v| !v.is_finite()) {
            None => Ok(Vector3::from(value)),
            Some(i) => Err(self.invalid(&format!("{key}[{i}]"), "be finite", value[i])),
        }
    }

    /// The cells-per-diameter rule for a sphere of `diameter` given at `key`.
    fn resolved(&self, key: &str, diameter: f64, h: f64) -> Result<(), CaseError> {
        if self.resolved && diameter / h < MIN_CELLS_PER_DIAMETER * (1.0 - 1e-9) {
            return Err(self.invalid(
                key,
                &format!(
                    "span at least {MIN_CELLS_PER_DIAMETER} cells (≥ {:e} m with Δx = {h:e} m) to be resolved",
                    MIN_CELLS_PER_DIAMETER * h
                ),
                diameter,
            ));
        }
        Ok(())
    }
}

/// The spheres and IBM settings of `raw` on `grid`; `materials` are the contact materials'
/// names, with `contacts` spheres may come closer than a cell, and `resolved` (a fluid run)
/// the grid must resolve them (a DEM-only run has no grid).
pub fn particles(
    raw: &RawCase,
    grid: &Grid,
    file: &str,
    materials: &[String],
    contacts: bool,
    resolved: bool,
) -> Result<(Vec<Particle>, IbmSettings), CaseError> {
    let rules = Rules {
        file,
        materials,
        resolved,
    };
    let ibm = ibm_settings(&rules, raw.ibm.as_ref())?;
    let list = raw.particles.as_deref().unwrap_or_default();
    if list.is_empty() && raw.packing.is_none() {
        return Ok((Vec::new(), ibm));
    }
    let h = grid.spacing[0];
    if resolved && grid.spacing.iter().any(|&s| (s - h).abs() > 1e-9 * h) {
        return Err(rules.invalid(
            "domain.size",
            "give cubic cells (the same spacing along x, y and z) when there are particles: the delta kernel needs them",
            format!("spacings {:?}", grid.spacing),
        ));
    }
    let particles = match (&raw.packing, list.is_empty()) {
        (Some(_), false) => {
            return Err(rules.invalid(
                "packing",
                "be left out when [[particles]] lists the spheres (give one or the other)",
                "a [packing] table",
            ))
        }
        (Some(packing), true) => packed(&rules, packing, grid)?,
        (None, _) => list
            .iter()
            .enumerate()
            .map(|(i, p)| particle(&rules, i, p, grid))
            .collect::<Result<Vec<_>, _>>()?,
    };
    if let Some(approach) = closest_approach(grid, &particles) {
        check_gap(&rules, &approach, &particles, grid, contacts)?;
    }
    Ok((particles, ibm))
}

fn ibm_settings(rules: &Rules, raw: Option<&RawIbm>) -> Result<IbmSettings, CaseError> {
    let defaults = IbmSettings::default();
    let Some(raw) = raw else {
        return Ok(defaults);
    };
    if raw.forcing_iterations.is_some() {
        return Err(CaseError::Withdrawn {
            file: rules.file.into(),
            key: "ibm.forcing_iterations".into(),
            replacement: "the forcing is solved each step to a slip tolerance, consistently with \
                          the viscous solve (issue 20); there is no iteration count to choose"
                .into(),
        });
    }
    let retraction = raw.retraction.unwrap_or(defaults.retraction);
    if !(retraction.is_finite() && (0.0..=0.5).contains(&retraction)) {
        return Err(rules.invalid("ibm.retraction", "be in [0, 0.5] grid cells", retraction));
    }
    Ok(IbmSettings { retraction })
}

fn particle(
    rules: &Rules,
    i: usize,
    raw: &RawParticle,
    grid: &Grid,
) -> Result<Particle, CaseError> {
    let key = |name: &str| format!("particles[{i}].{name}");
    let diameter = rules.positive(&key("diameter"), raw.diameter, "m")?;
    rules.resolved(&key("diameter"), diameter, grid.spacing[0])?;
    let density = rules.positive(&key("density"), raw.density, "kg/m³")?;
    let position = rules.vector(
        &key("position"),
        raw.position.ok_or_else(|| CaseError::Missing {
            file: rules.file.into(),
            key: key("position"),
            hint: "the centre [x, y, z] in m".into(),
        })?,
    )?;
    let velocity = rules.vector(&key("velocity"), raw.velocity.unwrap_or([0.0; 3]))?;
    let angular = rules.vector(
        &key("angular_velocity"),
        raw.angular_velocity.unwrap_or([0.0; 3]),
    )?;
    if let (Some(t), false) = (
        raw.release_time,
        raw.motion.as_deref() == Some("prescribed"),
    ) {
        return Err(rules.invalid(
            &key("release_time"),
            "be given only for a prescribed sphere (motion = \"prescribed\")",
            t,
        ));
    }
    let motion = match raw.motion.as_deref().unwrap_or("free") {
        "free" => Motion::Free,
        "prescribed" => Motion::Prescribed {
            velocity,
            angular_velocity: angular,
            until: raw
                .release_time
                .map(|t| rules.positive(&key("release_time"), Some(t), "s"))
                .transpose()?,
        },
        "fixed" => {
            if velocity != Vector3::zeros() || angular != Vector3::zeros() {
                return Err(rules.invalid(
                    &key("velocity"),
                    "be left out (or zero) for a fixed particle",
                    format!(
                        "{:?}, angular {:?}",
                        velocity.as_slice(),
                        angular.as_slice()
                    ),
                ));
            }
            Motion::Fixed
        }
        other => {
            return Err(rules.invalid(
                &key("motion"),
                &format!("be {MOTIONS}"),
                format!("\"{other}\""),
            ))
        }
    };
    let position = inside(rules, &key("position"), position, diameter, grid)?;
    if rules.resolved {
        in_core(rules, &key("position"), &position, diameter, grid)?;
    }
    let mut p = Particle::new(diameter, density, position, motion);
    p.velocity = velocity;
    p.angular_velocity = angular;
    p.material = rules.material(&key("material"), raw.material.as_deref())?;
    Ok(p)
}

/// The centre wrapped into the periodic axes, or the error of a sphere outside the domain or
/// crossing a boundary.
fn inside(
    rules: &Rules,
    key: &str,
    mut position: Vector3<f64>,
    diameter: f64,
    grid: &Grid,
) -> Result<Vector3<f64>, CaseError> {
    for a in 0..3 {
        let lo = grid.lower(a);
        let length = grid.length(a);
        if grid.is_periodic(a) {
            position[a] = lo + (position[a] - lo).rem_euclid(length);
            continue;
        }
        let (near, far) = (position[a] - 0.5 * diameter, position[a] + 0.5 * diameter);
        if near < lo || far > lo + length {
            let axis = AXIS_NAMES[a];
            return Err(rules.invalid(
                &format!("{key}[{a}]"),
                &format!(
                    "keep the sphere inside the domain along {axis}: its centre in [{:e}, {:e}] m so it does not cross the {axis}_{} boundary",
                    lo + 0.5 * diameter,
                    lo + length - 0.5 * diameter,
                    if near < lo { "min" } else { "max" }
                ),
                position[a],
            ));
        }
    }
    Ok(position)
}

/// The half-width of the delta kernel's support, in cells: a sphere's markers reach this far.
const KERNEL_REACH_CELLS: f64 = 2.0;

/// The error of a resolved sphere whose kernels would reach beyond the uniform core of a
/// stretched grid (the kernels need the core's lattice).
fn in_core(
    rules: &Rules,
    key: &str,
    position: &Vector3<f64>,
    diameter: f64,
    grid: &Grid,
) -> Result<(), CaseError> {
    for a in (0..3).filter(|&a| !grid.axes[a].uniform) {
        let reach = 0.5 * diameter + KERNEL_REACH_CELLS * grid.spacing[a];
        let (lo, hi) = grid.core_bounds(a);
        if position[a] - reach < lo || position[a] + reach > hi {
            let axis = AXIS_NAMES[a];
            return Err(rules.invalid(
                &format!("{key}[{a}]"),
                &format!(
                    "keep the sphere and its kernels (radius + {KERNEL_REACH_CELLS} cells) inside the uniform core along {axis}, [{lo:e}, {hi:e}] m: its centre in [{:e}, {:e}] m",
                    lo + reach,
                    hi - reach
                ),
                position[a],
            ));
        }
    }
    Ok(())
}

fn packed(rules: &Rules, raw: &RawPacking, grid: &Grid) -> Result<Vec<Particle>, CaseError> {
    if !grid.is_uniform() {
        return Err(rules.invalid(
            "packing",
            "be left out on a stretched grid (give the spheres in [[particles]], inside the core)",
            "a [packing] table",
        ));
    }
    let phi = raw.volume_fraction.ok_or_else(|| CaseError::Missing {
        file: rules.file.into(),
        key: "packing.volume_fraction".into(),
        hint: "the solid volume fraction φ".into(),
    })?;
    if !(phi.is_finite() && phi > 0.0 && phi < 0.5) {
        return Err(rules.invalid("packing.volume_fraction", "be in (0, 0.5)", phi));
    }
    let seed = raw.seed.unwrap_or(0);
    if seed < 0 {
        return Err(rules.invalid("packing.seed", "be ≥ 0", seed));
    }
    let list = raw.species.as_deref().unwrap_or_default();
    if list.is_empty() {
        return Err(CaseError::Missing {
            file: rules.file.into(),
            key: "packing.species".into(),
            hint: "one [[packing.species]] table per population, with diameter, density and share"
                .into(),
        });
    }
    let mut species = Vec::with_capacity(list.len());
    for (i, s) in list.iter().enumerate() {
        let key = |name: &str| format!("packing.species[{i}].{name}");
        let diameter = rules.positive(&key("diameter"), s.diameter, "m")?;
        rules.resolved(&key("diameter"), diameter, grid.spacing[0])?;
        let density = rules.positive(&key("density"), s.density, "kg/m³")?;
        let default_share = (list.len() == 1).then_some(1.0);
        let share = rules.positive(
            &key("share"),
            s.share.or(default_share),
            "its share of the solid volume",
        )?;
        species.push(Species {
            diameter,
            density,
            share,
            material: rules.material(&key("material"), s.material.as_deref())?,
        });
    }
    let total: f64 = species.iter().map(|s| s.share).sum();
    if (total - 1.0).abs() > 1e-6 {
        return Err(rules.invalid("packing.species", "have shares that sum to 1", total));
    }
    let gap = if rules.resolved { grid.spacing[0] } else { 0.0 };
    place_random(grid, &species, phi, gap, seed as u64).map_err(|e| {
        rules.invalid(
            "packing.volume_fraction",
            &format!("be reachable: {e}"),
            phi,
        )
    })
}

fn check_gap(
    rules: &Rules,
    approach: &Approach,
    particles: &[Particle],
    grid: &Grid,
    contacts: bool,
) -> Result<(), CaseError> {
    use crate::particles::Between;
    let h = grid.spacing[0];
    let least = if contacts { 0.0 } else { h * (1.0 - 1e-9) };
    if approach.gap >= least {
        return Ok(());
    }
    let (key, what) = match approach.between {
        Between::Pair(i, j) => {
            let d = minimum_image(grid, particles[j].position - particles[i].position).norm();
            let what = if approach.gap < 0.0 {
                format!("not overlap particles[{i}] (centres {d:e} m apart, radii sum {:e} m)", particles[i].radius() + particles[j].radius())
            } else {
                format!("keep at least one cell (Δx = {h:e} m) from particles[{i}] (without a [contacts] table spheres do not touch)")
            };
            (format!("particles[{j}].position"), what)
        }
        Between::Boundary {
            particle,
            axis,
            side,
        } => (
            format!("particles[{particle}].position[{axis}]"),
            format!(
                "keep the sphere at least one cell (Δx = {h:e} m) from the {}_{} boundary (without a [contacts] table spheres do not touch)",
                AXIS_NAMES[axis],
                ["min", "max"][side]
            ),
        ),
    };
    Err(rules.invalid(&key, &what, format!("a gap of {:e} m", approach.gap)))
}
