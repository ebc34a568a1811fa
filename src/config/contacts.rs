//! The `[contacts]` section and its `[[materials]]`: the discrete element method for the spheres
//! (`dem`). Without `[contacts]` spheres do not touch, and a run stops when two come closer than
//! one cell. A case with `[contacts]` and no `[fluid]` is a DEM-only run (`dem_case`), whose
//! gravity is `contacts.gravity` (with a fluid it is `fluid.gravity`).
//!
//! Rules. Each material has a unique `name`; exactly one of `young_modulus` [Pa] > 0 or
//! `collision_time` [s] > 0; `poisson_ratio` in [0, 0.5); `restitution` in (0, 1]; `friction`
//! ≥ 0; `rolling_friction` ≥ 0 (default 0). A `collision_time` becomes the Young's modulus that
//! gives two of the case's smallest spheres that Hertz contact time at `impact_velocity`
//! (written back as `young_modulus`). `[contacts]`: `steps_per_collision` ≥ 10 (default 20);
//! `impact_velocity` > 0 [m/s] (default $\sqrt{2|\mathbf g|H}$, free fall over the domain's
//! height $H$ along gravity; required without gravity); `skin` [m] > 0, the Verlet skin
//! of the neighbour list, which lists every pair within the lubrication's cut-off plus the
//! skin (default a quarter of the smallest diameter, at least the cut-off 2Δx); `wall_material` names the material of the domain's non-periodic
//! faces (default: the only material); an optional `[contacts.pipe]` with `axis` (a periodic
//! axis), `centre` (the two other coordinates, in axis order), `radius` and `material` (default
//! `wall_material`) that fits in the cross-section and holds every sphere. A sphere's
//! `material` names one of the materials (default: the only one).

use super::raw::{RawCase, RawContacts, RawMaterial, RawPipe};
use super::validate::Checker;
use super::CaseError;
use crate::dem::{
    young_modulus_for_collision_time, DemSettings, Domain, Material, Wall, WallShape,
    DEFAULT_STEPS_PER_COLLISION,
};
use crate::grid::{Grid, AXIS_NAMES};
use crate::particles::Particle;
use nalgebra::Vector3;

/// Fewest sub-steps per contact time a case may ask for.
pub const MIN_STEPS_PER_COLLISION: f64 = 10.0;

/// A pipe's inner wall, for contacts (the fluid does not see it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pipe {
    pub axis: usize,
    /// The axis' position along the two other axes, in axis order [m].
    pub centre: [f64; 2],
    pub radius: f64,
    pub material: usize,
}

/// The validated contact model of a case.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactSetup {
    pub settings: DemSettings,
    /// The materials by name, in file order; a sphere's `material` indexes them.
    pub materials: Vec<(String, Material)>,
    /// Material of the non-periodic faces of the domain.
    pub wall_material: usize,
    pub pipe: Option<Pipe>,
}

impl ContactSetup {
    /// The contact walls: each solid face of `grid`'s domain (moving with its wall velocity;
    /// far-field faces are not walls), then the pipe.
    pub fn walls(&self, grid: &Grid) -> Vec<Wall> {
        let mut walls = Vec::new();
        for a in (0..3).filter(|&a| !grid.is_periodic(a)) {
            for side in (0..2).filter(|&side| grid.boundaries[a][side].is_solid()) {
                let mut point = Vector3::from(std::array::from_fn::<f64, 3, _>(|a| grid.lower(a)));
                point[a] += side as f64 * grid.length(a);
                let mut normal = Vector3::zeros();
                normal[a] = if side == 0 { 1.0 } else { -1.0 };
                walls.push(Wall {
                    shape: WallShape::Plane { point, normal },
                    velocity: Vector3::from(grid.boundaries[a][side].velocity()),
                    material: self.wall_material,
                });
            }
        }
        walls.extend(self.pipe.map(|pipe| pipe.wall()));
        walls
    }
}

impl ContactSetup {
    /// The contact model of the spheres in `grid`'s domain.
    pub fn dem(&self, grid: &Grid) -> crate::dem::Dem {
        crate::dem::Dem::new(
            self.settings,
            self.materials.iter().map(|(_, m)| *m).collect(),
            self.walls(grid),
            contact_domain(grid),
        )
    }
}

impl Pipe {
    /// The pipe as a contact wall.
    pub fn wall(&self) -> Wall {
        let mut point = Vector3::zeros();
        let mut axis = Vector3::zeros();
        axis[self.axis] = 1.0;
        for (k, a) in cross_axes(self.axis).into_iter().enumerate() {
            point[a] = self.centre[k];
        }
        Wall {
            shape: WallShape::Cylinder {
                point,
                axis,
                radius: self.radius,
            },
            velocity: Vector3::zeros(),
            material: self.material,
        }
    }
}

/// The box of `grid` as the neighbour search sees it.
pub fn contact_domain(grid: &Grid) -> Domain {
    Domain {
        origin: std::array::from_fn(|a| grid.lower(a)),
        length: std::array::from_fn(|a| grid.length(a)),
        periodic: std::array::from_fn(|a| grid.is_periodic(a)),
    }
}

/// The two axes across `axis`, in order.
fn cross_axes(axis: usize) -> [usize; 2] {
    let mut others = (0..3).filter(move |&a| a != axis);
    [others.next().unwrap(), others.next().unwrap()]
}

/// The material names of `raw`, checked unique.
pub(super) fn material_names(ck: &Checker, raw: &RawCase) -> Result<Vec<String>, CaseError> {
    let list = raw.materials.as_deref().unwrap_or_default();
    if !list.is_empty() && raw.contacts.is_none() {
        return Err(ck.missing(
            "contacts",
            "a [contacts] table: [[materials]] are used only by the contact model",
        ));
    }
    let mut names: Vec<String> = Vec::with_capacity(list.len());
    for (i, m) in list.iter().enumerate() {
        let key = format!("materials[{i}].name");
        let name = m
            .name
            .clone()
            .ok_or_else(|| ck.missing(&key, "a name the spheres and walls refer to"))?;
        if name.trim().is_empty() {
            return Err(ck.invalid(&key, "not be empty", "\"\""));
        }
        if let Some(first) = names.iter().position(|n| *n == name) {
            return Err(ck.invalid(
                &key,
                &format!("differ from materials[{first}].name"),
                format!("\"{name}\""),
            ));
        }
        names.push(name);
    }
    Ok(names)
}

/// The index of the material `given` at `key` (default: the only one).
pub(super) fn material_index(
    ck: &Checker,
    names: &[String],
    key: &str,
    given: Option<&str>,
) -> Result<usize, CaseError> {
    match given {
        None if names.len() <= 1 => Ok(0),
        None => Err(ck.missing(
            key,
            &format!(
                "the name of one of the {} [[materials]] ({})",
                names.len(),
                names.join(", ")
            ),
        )),
        Some(name) => names.iter().position(|n| n == name).ok_or_else(|| {
            let rule = if names.is_empty() {
                "name a [[materials]] entry, and there are none (contacts need [contacts] and [[materials]])".to_string()
            } else {
                format!("name one of the [[materials]]: {}", names.join(", "))
            };
            ck.invalid(key, &rule, format!("\"{name}\""))
        }),
    }
}

/// The contact model of `raw`, if it has a `[contacts]` table.
/// `cutoff` is the lubrication's (2Δx in a fluid, 0 without one).
pub(super) fn contacts(
    ck: &Checker,
    raw: &RawCase,
    grid: &Grid,
    particles: &[Particle],
    gravity: [f64; 3],
    names: Vec<String>,
    cutoff: f64,
) -> Result<Option<ContactSetup>, CaseError> {
    let Some(table) = raw.contacts.as_ref() else {
        return Ok(None);
    };
    if let (Some(g), true) = (table.gravity, cutoff > 0.0) {
        return Err(ck.invalid(
            "contacts.gravity",
            "be left out when there is a fluid (give fluid.gravity)",
            format!("{g:?}"),
        ));
    }
    let list = raw.materials.as_deref().unwrap_or_default();
    if list.is_empty() {
        return Err(ck.missing(
            "materials",
            "at least one [[materials]] table (name, young_modulus or collision_time, poisson_ratio, restitution, friction)",
        ));
    }
    let settings = settings(ck, table, particles, gravity, grid, cutoff)?;
    let smallest = particles
        .iter()
        .min_by(|a, b| a.diameter.total_cmp(&b.diameter));
    let mut materials = Vec::with_capacity(list.len());
    for (i, (m, name)) in list.iter().zip(names.iter()).enumerate() {
        materials.push((
            name.clone(),
            material(ck, i, m, smallest, settings.impact_velocity)?,
        ));
    }
    let has_faces = grid.boundaries.iter().flatten().any(|b| b.is_solid());
    let wall_material = if has_faces || table.pipe.is_some() {
        material_index(
            ck,
            &names,
            "contacts.wall_material",
            table.wall_material.as_deref(),
        )?
    } else {
        0
    };
    let pipe = table
        .pipe
        .as_ref()
        .map(|p| pipe(ck, p, grid, particles, &names, wall_material))
        .transpose()?;
    Ok(Some(ContactSetup {
        settings,
        materials,
        wall_material,
        pipe,
    }))
}

fn settings(
    ck: &Checker,
    table: &RawContacts,
    particles: &[Particle],
    gravity: [f64; 3],
    grid: &Grid,
    cutoff: f64,
) -> Result<DemSettings, CaseError> {
    let steps = table
        .steps_per_collision
        .unwrap_or(DEFAULT_STEPS_PER_COLLISION);
    if !(steps.is_finite() && steps >= MIN_STEPS_PER_COLLISION) {
        return Err(ck.invalid(
            "contacts.steps_per_collision",
            &format!("be ≥ {MIN_STEPS_PER_COLLISION} (sub-steps per Hertz contact time)"),
            steps,
        ));
    }
    let g = Vector3::from(gravity).norm();
    let impact_velocity = match table.impact_velocity {
        Some(v) => ck.positive("contacts.impact_velocity", v)?,
        None if g > 0.0 => {
            let down = (0..3)
                .max_by(|&a, &b| gravity[a].abs().total_cmp(&gravity[b].abs()))
                .expect("three axes");
            (2.0 * g * grid.length(down)).sqrt()
        }
        None => {
            return Err(ck.missing(
                "contacts.impact_velocity",
                "the normal impact speed [m/s] the contact time is taken at (there is no gravity to estimate it from)",
            ))
        }
    };
    let d_min = particles
        .iter()
        .map(|p| p.diameter)
        .fold(f64::INFINITY, f64::min);
    let skin = match table.skin {
        Some(s) => ck.positive("contacts.skin", s)?,
        None if d_min.is_finite() => (0.25 * d_min).max(cutoff),
        None => cutoff.max(1e-3 * grid.spacing.iter().cloned().fold(0.0, f64::max)),
    };
    Ok(DemSettings {
        steps_per_collision: steps,
        impact_velocity,
        skin,
    })
}

fn material(
    ck: &Checker,
    i: usize,
    raw: &RawMaterial,
    smallest: Option<&Particle>,
    impact_velocity: f64,
) -> Result<Material, CaseError> {
    let key = |name: &str| format!("materials[{i}].{name}");
    let required = |name: &str, value: Option<f64>, hint: &str| {
        value.ok_or_else(|| ck.missing(&key(name), hint))
    };
    let poisson_ratio = required("poisson_ratio", raw.poisson_ratio, "ν, in [0, 0.5)")?;
    if !(poisson_ratio.is_finite() && (0.0..0.5).contains(&poisson_ratio)) {
        return Err(ck.invalid(&key("poisson_ratio"), "be in [0, 0.5)", poisson_ratio));
    }
    let restitution = required(
        "restitution",
        raw.restitution,
        "the normal coefficient of restitution, in (0, 1]",
    )?;
    if !(restitution.is_finite() && restitution > 0.0 && restitution <= 1.0) {
        return Err(ck.invalid(&key("restitution"), "be in (0, 1]", restitution));
    }
    let friction = required(
        "friction",
        raw.friction,
        "the Coulomb sliding friction μ_f ≥ 0",
    )?;
    let rolling_friction = raw.rolling_friction.unwrap_or(0.0);
    for (name, value) in [
        ("friction", friction),
        ("rolling_friction", rolling_friction),
    ] {
        if !(value.is_finite() && value >= 0.0) {
            return Err(ck.invalid(&key(name), "be ≥ 0", value));
        }
    }
    let young_modulus = match (raw.young_modulus, raw.collision_time) {
        (Some(_), Some(t)) => {
            return Err(ck.invalid(
                &key("collision_time"),
                "not be given together with young_modulus (give one stiffness)",
                t,
            ))
        }
        (Some(e), None) => ck.positive(&key("young_modulus"), e)?,
        (None, Some(t)) => {
            let t = ck.positive(&key("collision_time"), t)?;
            let p = smallest.ok_or_else(|| {
                ck.invalid(
                    &key("collision_time"),
                    "have spheres to take the stiffness from (give young_modulus instead)",
                    t,
                )
            })?;
            young_modulus_for_collision_time(
                t,
                p.radius(),
                p.mass(),
                poisson_ratio,
                impact_velocity,
            )
        }
        (None, None) => {
            return Err(ck.missing(
                &key("young_modulus"),
                "the Young's modulus E [Pa], or a collision_time [s] to derive it from",
            ))
        }
    };
    Ok(Material {
        young_modulus,
        poisson_ratio,
        restitution,
        friction,
        rolling_friction,
    })
}

fn pipe(
    ck: &Checker,
    raw: &RawPipe,
    grid: &Grid,
    particles: &[Particle],
    names: &[String],
    wall_material: usize,
) -> Result<Pipe, CaseError> {
    let axis_name = raw
        .axis
        .as_deref()
        .ok_or_else(|| ck.missing("contacts.pipe.axis", "\"x\", \"y\" or \"z\""))?;
    let axis = AXIS_NAMES
        .iter()
        .position(|n| *n == axis_name)
        .ok_or_else(|| {
            ck.invalid(
                "contacts.pipe.axis",
                "be \"x\", \"y\" or \"z\"",
                format!("\"{axis_name}\""),
            )
        })?;
    if !grid.is_periodic(axis) {
        return Err(ck.invalid(
            "contacts.pipe.axis",
            "be a periodic axis of the domain (the pipe runs through it)",
            format!("\"{axis_name}\""),
        ));
    }
    let centre = raw.centre.ok_or_else(|| {
        ck.missing(
            "contacts.pipe.centre",
            "the axis' position along the two other axes [m]",
        )
    })?;
    let radius = ck.positive(
        "contacts.pipe.radius",
        raw.radius
            .ok_or_else(|| ck.missing("contacts.pipe.radius", "the inner radius [m]"))?,
    )?;
    for (k, a) in cross_axes(axis).into_iter().enumerate() {
        let lo = grid.lower(a);
        let hi = lo + grid.length(a);
        let c = centre[k];
        if !(c.is_finite()
            && c - radius >= lo - 1e-12 * radius
            && c + radius <= hi + 1e-12 * radius)
        {
            return Err(ck.invalid(
                &format!("contacts.pipe.centre[{k}]"),
                &format!(
                    "keep the pipe inside the domain along {}: in [{:e}, {:e}] m for radius {radius:e} m",
                    AXIS_NAMES[a],
                    lo + radius,
                    hi - radius
                ),
                c,
            ));
        }
    }
    let material = match raw.material.as_deref() {
        None => wall_material,
        given => material_index(ck, names, "contacts.pipe.material", given)?,
    };
    let pipe = Pipe {
        axis,
        centre,
        radius,
        material,
    };
    let wall = pipe.wall();
    for (i, p) in particles.iter().enumerate() {
        let distance = wall.locate(&p.position).distance;
        if distance < p.radius() {
            return Err(ck.invalid(
                &format!("particles[{i}].position"),
                &format!(
                    "keep the sphere inside the pipe (radius {radius:e} m) without touching it"
                ),
                format!("{:e} m from the pipe wall", distance - p.radius()),
            ));
        }
    }
    Ok(pipe)
}
