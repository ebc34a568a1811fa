//! The discrete element method for the spheres of a run: contact loads from the Hertz–Mindlin
//! law, and the motion they drive, integrated with its own step.
//!
//! Motion is velocity Verlet (kick–drift–kick) under the contact load $\mathbf F_c$, a load
//! $\mathbf F_e$ held fixed over the step (the hydrodynamic force of the fluid step, frozen over
//! its sub-steps, or nothing) and gravity:
//!
//! $$\mathbf U^{k+1/2} = \mathbf U^k + \tfrac{\Delta t}2\,\mathbf a^k,\quad
//!   \mathbf X^{k+1} = \mathbf X^k + \Delta t\,\mathbf U^{k+1/2},\quad
//!   \mathbf U^{k+1} = \mathbf U^{k+1/2} + \tfrac{\Delta t}2\,\mathbf a^{k+1},\qquad
//!   \mathbf a^k = (\mathbf F_c^k + \mathbf F_e)/m + \mathbf g,$$
//!
//! likewise $\boldsymbol\Omega$ with the torques and $J = md^2/10$ (a sphere's orientation is
//! not tracked); $\mathbf F_c^{k+1}$ is evaluated at $\mathbf X^{k+1}$
//! with the half-step velocities (as LIGGGHTS' `fix nve/sphere`). Fixed spheres stay put and
//! prescribed ones move at their velocity; both push on the others.
//!
//! **The step.** $\Delta t_\text{DEM} = t_{c,\min}/N_c$, $t_{c,\min}$ the shortest Hertz contact
//! time (`material`) over the pairs of materials present (each with its smallest sphere) and
//! their walls, at the reference impact speed $v_0$ of the settings, and $N_c$ sub-steps per
//! collision (default 20). $t_c \propto v_0^{-1/5}$, so a generous $v_0$ costs little.
//!
//! **The loops.** A call of [`Dem::steps`] packs the spheres (`packed`), steps the packed
//! copies and writes them back at the end. Sphere pairs come from the Verlet list
//! (`neighbours`); the walls are tried only for the spheres within the reach and the skin of
//! one when the list was built. Contact loads are summed wall by wall and then in the sorted
//! pair order, so a run gives the same result on any number of threads: one thread adds each
//! pair's load as it goes; several compute the pairs' loads in parallel, then each sphere
//! gathers its own in the pairs' order.

use super::hertz_mindlin::{contact_force, normal_energy, Touch};
use super::lubrication::Lubricant;
use super::material::{Material, Mixture, PairConstants};
use super::neighbours::{Domain, NeighbourList};
use super::packed::{Body, Mobility, Sphere, Velocities};
use super::walls::Wall;
use crate::particles::{HydrodynamicLoad, Particle};
use nalgebra::Vector3;
use rayon::prelude::*;

/// Fewest items a parallel task takes (smaller loops run on one thread).
const MIN_CHUNK: usize = 512;

/// Listed pairs per parallel task of the pair loop.
const PAIR_CHUNK: usize = 4096;

/// The place of a listed pair that does not push.
const NO_LOAD: u32 = u32::MAX;

/// Default sub-steps per Hertz contact time.
pub const DEFAULT_STEPS_PER_COLLISION: f64 = 20.0;

/// How the contacts are integrated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DemSettings {
    /// $N_c$, sub-steps per shortest contact time.
    pub steps_per_collision: f64,
    /// $v_0$, the normal impact speed the contact time is taken at [m/s].
    pub impact_velocity: f64,
    /// Verlet-list skin [m].
    pub skin: f64,
}

/// The contact force and torque on one sphere.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct ContactLoad {
    pub force: Vector3<f64>,
    pub torque: Vector3<f64>,
}

/// The deepest overlap of a contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Overlap {
    /// $\delta$ [m].
    pub depth: f64,
    /// $\delta$ over the smaller radius of the two.
    pub fraction: f64,
    pub particle: usize,
    /// The other sphere, or the wall's index.
    pub other: Touching,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Touching {
    Particle(usize),
    Wall(usize),
}

impl std::fmt::Display for Overlap {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let other = match self.other {
            Touching::Particle(j) => format!("particle {j}"),
            Touching::Wall(w) => format!("contact wall {w}"),
        };
        write!(
            f,
            "particle {} overlaps {other} by {:.3e} m ({:.1} % of the smaller radius)",
            self.particle,
            self.depth,
            100.0 * self.fraction
        )
    }
}

/// Mechanical energy of the spheres [J].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Energy {
    /// Translational and rotational.
    pub kinetic: f64,
    /// In the normal Hertz springs.
    pub elastic: f64,
    /// $-\sum m\,\mathbf g\cdot\mathbf X$.
    pub gravitational: f64,
}

impl Energy {
    pub fn total(&self) -> f64 {
        self.kinetic + self.elastic + self.gravitational
    }
}

/// The contact model of a run and its state between steps.
#[derive(Debug, Clone)]
pub struct Dem {
    pub settings: DemSettings,
    /// The materials a sphere's `material` and a wall's index.
    pub materials: Vec<Material>,
    pub walls: Vec<Wall>,
    pub domain: Domain,
    /// The constants of each pair of materials, `mixtures[a * n + b]`.
    mixtures: Vec<Mixture>,
    neighbours: NeighbourList,
    /// Tangential spring of each listed pair (zero when apart), aligned with its pairs.
    pair_springs: Vec<Vector3<f64>>,
    /// Pairs in contact after the last evaluation.
    touching: usize,
    /// The spheres whose surface was within the reach and the skin of some wall at the last
    /// build of the neighbour list (sorted): no other can touch a wall before the next build.
    near_walls: Vec<u32>,
    /// Tangential spring of each of them on each wall (zero when apart), `walls` per sphere.
    wall_springs: Vec<Vector3<f64>>,
    /// $\mathbf F_c$ at the current positions, once evaluated.
    loads: Option<Vec<ContactLoad>>,
    /// Buffers reused from step to step (no allocation in a step once they have grown).
    work: Workspace,
}

/// The evolving part of [`Dem`], as a checkpoint keeps it.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct ContactState {
    neighbours: NeighbourList,
    pair_springs: Vec<Vector3<f64>>,
    touching: usize,
    near_walls: Vec<u32>,
    wall_springs: Vec<Vector3<f64>>,
    loads: Option<Vec<ContactLoad>>,
}

/// The buffers of one evaluation.
#[derive(Debug, Clone, Default)]
struct Workspace {
    /// The spheres as the last drift (or [`Dem::pack`]) left them.
    spheres: Vec<Sphere>,
    bodies: Vec<Body>,
    /// When several threads compute the pairs: the loads of the pairs that push, chunk by
    /// chunk of [`PAIR_CHUNK`] listed pairs, and each listed pair's place in its chunk's
    /// (or [`NO_LOAD`]).
    pair_loads: Vec<Vec<PairResult>>,
    slots: Vec<u32>,
    /// The spent loads (their storage is reused).
    loads: Vec<ContactLoad>,
    /// The wall loads of the spheres near the walls, in their order.
    wall_loads: Vec<ContactLoad>,
    /// The springs carried over a rebuild of the neighbour list.
    springs: Vec<Vector3<f64>>,
}

/// The packed spheres the contact loops read.
#[derive(Clone, Copy)]
struct Packed<'a> {
    spheres: &'a [Sphere],
    bodies: &'a [Body],
}

/// A touching (or lubricated) pair's load.
#[derive(Debug, Clone, Copy)]
struct PairResult {
    /// In contact (else only lubricated).
    touching: bool,
    force: Vector3<f64>,
    torque_i: Vector3<f64>,
    torque_j: Vector3<f64>,
}

impl Dem {
    /// The contact model of spheres of `materials` in `domain` between `walls`.
    pub fn new(
        settings: DemSettings,
        materials: Vec<Material>,
        walls: Vec<Wall>,
        domain: Domain,
    ) -> Self {
        let n = materials.len();
        let mixtures = (0..n * n)
            .map(|k| Mixture::of(&materials[k / n], &materials[k % n]))
            .collect();
        Dem {
            neighbours: NeighbourList::new(settings.skin),
            settings,
            mixtures,
            materials,
            near_walls: Vec::new(),
            wall_springs: Vec::new(),
            walls,
            domain,
            pair_springs: Vec::new(),
            touching: 0,
            loads: None,
            work: Workspace::default(),
        }
    }

    /// What the contacts carry from step to step (the neighbour list, the tangential springs
    /// and the loads at the current positions), for a checkpoint.
    pub fn save(&self) -> ContactState {
        ContactState {
            neighbours: self.neighbours.clone(),
            pair_springs: self.pair_springs.clone(),
            touching: self.touching,
            near_walls: self.near_walls.clone(),
            wall_springs: self.wall_springs.clone(),
            loads: self.loads.clone(),
        }
    }

    /// Takes back what [`Self::save`] saved; refused when its springs do not match its lists or
    /// these walls.
    pub fn restore(&mut self, state: ContactState) -> Result<(), String> {
        let walls = self.walls.len();
        if state.pair_springs.len() != state.neighbours.pairs.len()
            || state.wall_springs.len() != state.near_walls.len() * walls
        {
            return Err(format!(
                "the checkpoint's contact springs do not match its neighbour lists and the case's {walls} walls"
            ));
        }
        self.neighbours = state.neighbours;
        self.pair_springs = state.pair_springs;
        self.touching = state.touching;
        self.near_walls = state.near_walls;
        self.wall_springs = state.wall_springs;
        self.loads = state.loads;
        Ok(())
    }

    /// Neighbour-list builds so far.
    pub fn neighbour_builds(&self) -> u64 {
        self.neighbours.builds
    }

    /// Pairs in contact after the last load evaluation.
    pub fn contact_count(&self) -> usize {
        self.touching
    }

    fn mixture(&self, a: usize, b: usize) -> &Mixture {
        &self.mixtures[a * self.materials.len() + b]
    }

    fn pair_constants(&self, a: (&Sphere, &Body), b: (&Sphere, &Body)) -> PairConstants {
        PairConstants::sphere_pair(
            self.mixture(a.1.material as usize, b.1.material as usize),
            (a.0.radius, a.1.mass),
            (b.0.radius, b.1.mass),
        )
    }

    fn wall_constants(&self, sphere: &Sphere, body: &Body, wall: &Wall) -> PairConstants {
        PairConstants::sphere_wall(
            self.mixture(body.material as usize, wall.material),
            (sphere.radius, body.mass),
            wall.curvature(),
        )
    }

    /// The constants of pair `(i, j)` of `particles`.
    fn particle_constants(&self, particles: &[Particle], i: usize, j: usize) -> PairConstants {
        let (a, b) = (&particles[i], &particles[j]);
        self.pair_constants(
            (&Sphere::of(a), &Body::of(a)),
            (&Sphere::of(b), &Body::of(b)),
        )
    }

    /// The constants of `p` against `wall`.
    fn particle_wall_constants(&self, p: &Particle, wall: &Wall) -> PairConstants {
        self.wall_constants(&Sphere::of(p), &Body::of(p), wall)
    }

    /// Packs `particles` as they are now, drifting and damping with their current velocities.
    fn pack(&mut self, particles: &[Particle]) {
        let work = &mut self.work;
        let packed = particles.par_iter().with_min_len(MIN_CHUNK);
        work.spheres.clear();
        work.spheres.par_extend(packed.clone().map(Sphere::of));
        work.bodies.clear();
        work.bodies.par_extend(packed.map(Body::of));
    }

    /// Writes the packed motion back into `particles`.
    fn unpack(&self, particles: &mut [Particle]) {
        let work = &self.work;
        particles
            .par_iter_mut()
            .zip(work.spheres.par_iter().zip(&work.bodies))
            .with_min_len(MIN_CHUNK)
            .for_each(|(p, (sphere, body))| {
                p.position = sphere.centre;
                p.velocity = body.velocities.linear;
                p.angular_velocity = body.velocities.angular;
            });
    }

    /// $\Delta t_\text{DEM}$ for `particles` (see the module doc) [s].
    pub fn time_step(&self, particles: &[Particle]) -> f64 {
        // The smallest sphere of each material present (t_c grows with the size).
        let mut smallest: Vec<Option<usize>> = vec![None; self.materials.len()];
        for (i, p) in particles.iter().enumerate() {
            let slot = &mut smallest[p.material];
            if slot.map_or(true, |k| p.mass() < particles[k].mass()) {
                *slot = Some(i);
            }
        }
        let present: Vec<usize> = smallest.iter().flatten().copied().collect();
        let v0 = self.settings.impact_velocity;
        let mut shortest = f64::INFINITY;
        for (n, &i) in present.iter().enumerate() {
            for &j in &present[n..] {
                shortest = shortest.min(self.particle_constants(particles, i, j).contact_time(v0));
            }
            for wall in &self.walls {
                let pair = self.particle_wall_constants(&particles[i], wall);
                shortest = shortest.min(pair.contact_time(v0));
            }
        }
        shortest / self.settings.steps_per_collision
    }

    /// Refreshes the neighbour list for the packed spheres and surface forces of reach `reach`,
    /// carrying the springs of the pairs that stay listed over a rebuild (both lists are
    /// sorted), and lists the spheres near the walls with it.
    fn update_neighbours(&mut self, reach: f64) {
        let work = &mut self.work;
        let Some(old) = self.neighbours.update(&self.domain, &work.spheres, reach) else {
            return;
        };
        self.list_near_walls(reach);
        let work = &mut self.work;
        let springs = &mut work.springs;
        springs.clear();
        let mut k = 0;
        for pair in &self.neighbours.pairs {
            while k < old.len() && old[k] < *pair {
                k += 1;
            }
            let carried = k < old.len() && old[k] == *pair;
            springs.push(if carried {
                self.pair_springs[k]
            } else {
                Vector3::zeros()
            });
        }
        std::mem::swap(&mut self.pair_springs, springs);
    }

    /// Lists the spheres within `reach` and the skin of a wall (a wall stays put and a sphere
    /// moves at most half the skin before the next build), carrying the springs of those that
    /// stay listed; a sphere that leaves the list is apart, and its springs go with it.
    fn list_near_walls(&mut self, reach: f64) {
        let walls = self.walls.len();
        let margin = reach + self.settings.skin;
        let this = &*self;
        let near: Vec<u32> = self
            .work
            .spheres
            .par_iter()
            .enumerate()
            .with_min_len(MIN_CHUNK)
            .filter(|(_, s)| {
                this.walls
                    .iter()
                    .any(|w| w.locate(&s.centre).distance - s.radius < margin)
            })
            .map(|(i, _)| i as u32)
            .collect();
        let mut springs = Vec::with_capacity(near.len() * walls);
        let mut k = 0;
        for i in &near {
            while k < self.near_walls.len() && self.near_walls[k] < *i {
                k += 1;
            }
            if k < self.near_walls.len() && self.near_walls[k] == *i {
                springs.extend_from_slice(&self.wall_springs[k * walls..(k + 1) * walls]);
            } else {
                springs.resize(springs.len() + walls, Vector3::zeros());
            }
        }
        self.near_walls = near;
        self.wall_springs = springs;
    }

    /// Evaluates $\mathbf F_c$ at the packed positions, the dampers at the packed damping
    /// velocities, and advances the tangential springs by the displacement over `dt` at the
    /// drift velocities; into `loads` (resized).
    fn evaluate(&mut self, dt: f64, lubricant: Option<&Lubricant>, loads: &mut Vec<ContactLoad>) {
        let reach = lubricant.map_or(0.0, |l| l.settings.cutoff);
        self.update_neighbours(reach);
        let mut work = std::mem::take(&mut self.work);
        let packed = Packed {
            spheres: &work.spheres,
            bodies: &work.bodies,
        };
        self.wall_loads(packed, dt, lubricant, loads, &mut work.wall_loads);
        let mut springs = std::mem::take(&mut self.pair_springs);
        let this = &*self;
        let pairs = &self.neighbours.pairs;
        let mut touching = 0;
        if rayon::current_num_threads() == 1 {
            for (&(i, j), spring) in pairs.iter().zip(springs.iter_mut()) {
                if !this.within(packed, i, j, reach) {
                    if *spring != Vector3::zeros() {
                        *spring = Vector3::zeros();
                    }
                } else if let Some(r) = this.pair(packed, i, j, spring, dt, lubricant) {
                    let (i, j) = (i as usize, j as usize);
                    loads[i].force += r.force;
                    loads[i].torque += r.torque_i;
                    loads[j].force -= r.force;
                    loads[j].torque += r.torque_j;
                    touching += usize::from(r.touching);
                }
            }
        } else {
            // The pairs in chunks, each keeping the loads of its pairs that push (few of the
            // listed ones) and, for every pair, where in its chunk's loads it put them.
            let chunks = pairs.len().div_ceil(PAIR_CHUNK);
            work.pair_loads.resize_with(chunks, Vec::new);
            work.slots.resize(pairs.len(), NO_LOAD);
            pairs
                .par_chunks(PAIR_CHUNK)
                .zip(springs.par_chunks_mut(PAIR_CHUNK))
                .zip(work.slots.par_chunks_mut(PAIR_CHUNK))
                .zip(work.pair_loads.par_iter_mut())
                .for_each(|(((pairs, springs), slots), kept)| {
                    kept.clear();
                    for ((&(i, j), spring), slot) in pairs.iter().zip(springs).zip(slots) {
                        *slot = NO_LOAD;
                        if !this.within(packed, i, j, reach) {
                            if *spring != Vector3::zeros() {
                                *spring = Vector3::zeros();
                            }
                        } else if let Some(r) = this.pair(packed, i, j, spring, dt, lubricant) {
                            *slot = kept.len() as u32;
                            kept.push(r);
                        }
                    }
                });
            // Each sphere gathers its pairs' loads in the pairs' order: the same sums, in the
            // same order, as one thread's.
            let (kept, slots) = (&work.pair_loads, &work.slots);
            let neighbours = &self.neighbours;
            loads
                .par_iter_mut()
                .enumerate()
                .with_min_len(MIN_CHUNK)
                .for_each(|(s, load)| {
                    for &m in neighbours.memberships(s) {
                        let k = m as usize / 2;
                        if slots[k] == NO_LOAD {
                            continue;
                        }
                        let r = &kept[k / PAIR_CHUNK][slots[k] as usize];
                        if m % 2 == 0 {
                            load.force += r.force;
                            load.torque += r.torque_i;
                        } else {
                            load.force -= r.force;
                            load.torque += r.torque_j;
                        }
                    }
                });
            touching = kept[..chunks]
                .iter()
                .map(|chunk| chunk.iter().filter(|r| r.touching).count())
                .sum();
        }
        self.touching = touching;
        self.pair_springs = springs;
        self.work = work;
    }

    /// Whether the surfaces of pair $(i, j)$ are closer than `gap` (they may push).
    #[inline(always)]
    fn within(&self, packed: Packed, i: u32, j: u32, gap: f64) -> bool {
        let (a, b) = (&packed.spheres[i as usize], &packed.spheres[j as usize]);
        let d = self.domain.minimum_image(a.centre - b.centre);
        let reach = a.radius + b.radius + gap;
        d.norm_squared() < reach * reach
    }

    /// The load of pair $(i, j)$, closer than the lubrication's cut-off (or touching, without
    /// lubrication), with tangential spring `spring`: a contact, a lubricated gap, or nothing
    /// (the spring is reset when apart).
    #[inline(always)]
    fn pair(
        &self,
        packed: Packed,
        i: u32,
        j: u32,
        spring: &mut Vector3<f64>,
        dt: f64,
        lubricant: Option<&Lubricant>,
    ) -> Option<PairResult> {
        let (i, j) = (i as usize, j as usize);
        let (a, b) = (&packed.spheres[i], &packed.spheres[j]);
        let d = self.domain.minimum_image(a.centre - b.centre);
        let radii = a.radius + b.radius;
        let (body_a, body_b) = (&packed.bodies[i], &packed.bodies[j]);
        let distance = d.norm();
        let overlap = radii - distance;
        let n = d * (1.0 / distance);
        let (da, db) = (&body_a.damping, &body_b.damping);
        let pair = self.pair_constants((a, body_a), (b, body_b));
        if overlap <= 0.0 {
            *spring = Vector3::zeros();
            let lubricant = lubricant?;
            let gap = -overlap;
            let middle = b.centre + d - n * (a.radius + 0.5 * gap);
            let force = lubricant.settings.force(
                (lubricant.viscosity)(&middle),
                pair.radius,
                gap,
                (da.linear - db.linear).dot(&n),
            );
            return Some(PairResult {
                touching: false,
                force: n * force,
                torque_i: Vector3::zeros(),
                torque_j: Vector3::zeros(),
            });
        }
        // The contact point lies halfway through the overlap, at lever −ρ_i n from i's centre
        // and ρ_j n from j's, so that ω_i × lever_i − ω_j × lever_j = −(ρ_i ω_i + ρ_j ω_j) × n.
        let (rho_i, rho_j) = (a.radius - 0.5 * overlap, b.radius - 0.5 * overlap);
        let surface = |v: &Velocities, w: &Velocities| {
            v.linear - w.linear - (rho_i * v.angular + rho_j * w.angular).cross(&n)
        };
        let touch = Touch {
            overlap,
            normal: n,
            relative_velocity: surface(da, db),
            displacement: dt * surface(&body_a.velocities, &body_b.velocities),
            relative_spin: da.angular - db.angular,
        };
        let f = contact_force(&pair, &touch, spring);
        // The tangential force's moment about each centre: lever × F_t = −ρ n × F_t on i, and
        // ρ_j n × (−F_t) on j.
        let moment = n.cross(&f.tangential);
        Some(PairResult {
            touching: true,
            force: f.force,
            torque_i: -rho_i * moment + f.rolling_torque,
            torque_j: -rho_j * moment - f.rolling_torque,
        })
    }

    /// The wall part of $\mathbf F_c$, sphere by sphere, into `loads` (resized; zero for the
    /// spheres far from the walls).
    fn wall_loads(
        &mut self,
        packed: Packed,
        dt: f64,
        lubricant: Option<&Lubricant>,
        loads: &mut Vec<ContactLoad>,
        near_loads: &mut Vec<ContactLoad>,
    ) {
        loads.clear();
        loads.resize(packed.spheres.len(), ContactLoad::default());
        let walls = self.walls.len();
        let mut springs = std::mem::take(&mut self.wall_springs);
        let this = &*self;
        self.near_walls
            .par_iter()
            .zip(springs.par_chunks_mut(walls.max(1)))
            .with_min_len(MIN_CHUNK)
            .map(|(&i, springs)| {
                let (sphere, body) = (&packed.spheres[i as usize], &packed.bodies[i as usize]);
                let mut load = ContactLoad::default();
                for (wall, spring) in this.walls.iter().zip(springs.iter_mut()) {
                    let at = wall.locate(&sphere.centre);
                    let overlap = sphere.radius - at.distance;
                    let damp = &body.damping;
                    if overlap <= 0.0 {
                        if *spring != Vector3::zeros() {
                            *spring = Vector3::zeros();
                        }
                        let gap = -overlap;
                        if let Some(lubricant) = lubricant.filter(|l| gap < l.settings.cutoff) {
                            let middle = sphere.centre - at.normal * (sphere.radius + 0.5 * gap);
                            let radius = this.wall_constants(sphere, body, wall).radius;
                            let rate = (damp.linear - wall.velocity).dot(&at.normal);
                            let force = lubricant.settings.force(
                                (lubricant.viscosity)(&middle),
                                radius,
                                gap,
                                rate,
                            );
                            load.force += at.normal * force;
                        }
                        continue;
                    }
                    let lever = -at.normal * at.distance;
                    let touch = Touch {
                        overlap,
                        normal: at.normal,
                        relative_velocity: damp.at(&lever) - wall.velocity,
                        displacement: dt * (body.velocities.at(&lever) - wall.velocity),
                        relative_spin: damp.angular,
                    };
                    let pair = this.wall_constants(sphere, body, wall);
                    let f = contact_force(&pair, &touch, spring);
                    load.force += f.force;
                    load.torque += lever.cross(&f.tangential) + f.rolling_torque;
                }
                load
            })
            .collect_into_vec(near_loads);
        for (&i, load) in self.near_walls.iter().zip(near_loads.iter()) {
            loads[i as usize] = *load;
        }
        self.wall_springs = springs;
    }

    /// One velocity-Verlet step of `dt` under the contacts (and the `lubricant`'s correction,
    /// if the spheres are in a fluid), the frozen `external` loads (one per sphere, or none)
    /// and gravity `g`.
    pub fn step(
        &mut self,
        particles: &mut [Particle],
        external: &[HydrodynamicLoad],
        g: Vector3<f64>,
        dt: f64,
        lubricant: Option<&Lubricant>,
    ) {
        self.steps(particles, external, g, dt, 1, lubricant);
    }

    /// `count` steps of [`Dem::step`] on the packed spheres: `particles` are read before the
    /// first and written after the last.
    pub fn steps(
        &mut self,
        particles: &mut [Particle],
        external: &[HydrodynamicLoad],
        g: Vector3<f64>,
        dt: f64,
        count: usize,
        lubricant: Option<&Lubricant>,
    ) {
        self.pack(particles);
        let mut loads = match self.loads.take() {
            Some(loads) => loads,
            None => self.packed_loads(),
        };
        for _ in 0..count {
            loads = self.packed_step(loads, external, g, dt, lubricant);
        }
        self.loads = Some(loads);
        self.unpack(particles);
    }

    /// One step of the packed spheres from the contact `loads` at their positions; returns
    /// those at the new positions.
    fn packed_step(
        &mut self,
        loads: Vec<ContactLoad>,
        external: &[HydrodynamicLoad],
        g: Vector3<f64>,
        dt: f64,
        lubricant: Option<&Lubricant>,
    ) -> Vec<ContactLoad> {
        // Kick and drift in one pass. The dampers see the end-of-step velocities, predicted
        // with the old accelerations (with the half-step ones the dissipation would be only
        // first order in Δt): a second half kick of the same size.
        let domain = self.domain;
        let work = &mut self.work;
        work.spheres
            .par_iter_mut()
            .zip(work.bodies.par_iter_mut())
            .zip(loads.par_iter())
            .enumerate()
            .with_min_len(MIN_CHUNK)
            .for_each(|(i, ((sphere, body), c))| {
                let mut change = Velocities::default();
                if body.mobility == Mobility::Free {
                    change = body.increment(total_load(c, external.get(i)), g, 0.5 * dt);
                    body.velocities.linear += change.linear;
                    body.velocities.angular += change.angular;
                }
                let v = body.velocities;
                if body.mobility != Mobility::Fixed {
                    sphere.centre = domain.wrap(sphere.centre + dt * v.linear);
                }
                body.damping = Velocities {
                    linear: v.linear + change.linear,
                    angular: v.angular + change.angular,
                };
            });
        let mut next = std::mem::replace(&mut self.work.loads, loads);
        self.evaluate(dt, lubricant, &mut next);
        kick(&mut self.work.bodies, &next, external, g, 0.5 * dt);
        next
    }

    /// Advances `particles` over a fluid step `dt` in equal sub-steps no longer than
    /// [`Dem::time_step`] (and the lubrication's stable step), with the `external` loads
    /// frozen; returns the number of sub-steps.
    pub fn advance(
        &mut self,
        particles: &mut [Particle],
        external: &[HydrodynamicLoad],
        g: Vector3<f64>,
        dt: f64,
        lubricant: Option<&Lubricant>,
    ) -> usize {
        let mut longest = self.time_step(particles);
        if let Some(lubricant) = lubricant {
            longest = longest.min(self.lubrication_step(particles, lubricant));
        }
        let count = (dt / longest).ceil().max(1.0) as usize;
        self.steps(particles, external, g, dt / count as f64, count, lubricant);
        count
    }

    /// The lubrication's stable step over the gaps that may close below its cut-off within
    /// the skin, each at the apparent viscosity in its middle now [s].
    fn lubrication_step(&mut self, particles: &[Particle], lubricant: &Lubricant) -> f64 {
        self.pack(particles);
        self.update_neighbours(lubricant.settings.cutoff);
        let reach = lubricant.settings.cutoff + self.settings.skin;
        let this = &*self;
        let (spheres, bodies) = (&self.work.spheres, &self.work.bodies);
        let pairs = self
            .neighbours
            .pairs
            .par_iter()
            .filter_map(|&(i, j)| {
                let (i, j) = (i as usize, j as usize);
                let (a, b) = (&spheres[i], &spheres[j]);
                let d = this.domain.minimum_image(a.centre - b.centre);
                let gap = d.norm() - a.radius - b.radius;
                (gap < reach).then(|| {
                    let middle = b.centre + d * (1.0 - (a.radius + 0.5 * gap) / d.norm());
                    let pair = this.pair_constants((a, &bodies[i]), (b, &bodies[j]));
                    let mu = (lubricant.viscosity)(&middle);
                    lubricant.settings.stable_step(mu, pair.radius, pair.mass)
                })
            })
            .reduce(|| f64::INFINITY, f64::min);
        let walls = spheres
            .par_iter()
            .zip(bodies)
            .map(|(sphere, body)| {
                let mut shortest = f64::INFINITY;
                for wall in &this.walls {
                    let at = wall.locate(&sphere.centre);
                    let gap = at.distance - sphere.radius;
                    if gap < reach {
                        let middle = sphere.centre - at.normal * (sphere.radius + 0.5 * gap);
                        let pair = this.wall_constants(sphere, body, wall);
                        let mu = (lubricant.viscosity)(&middle);
                        shortest = shortest.min(lubricant.settings.stable_step(
                            mu,
                            pair.radius,
                            pair.mass,
                        ));
                    }
                }
                shortest
            })
            .reduce(|| f64::INFINITY, f64::min);
        pairs.min(walls)
    }

    /// The contact loads at the packed positions, without stepping.
    fn packed_loads(&mut self) -> Vec<ContactLoad> {
        let mut loads = Vec::new();
        self.evaluate(0.0, None, &mut loads);
        loads
    }

    fn evaluate_now(&mut self, particles: &[Particle]) -> Vec<ContactLoad> {
        self.pack(particles);
        self.packed_loads()
    }

    /// The current contact loads (evaluated now if no step has been taken).
    pub fn contact_loads(&mut self, particles: &[Particle]) -> &[ContactLoad] {
        if self.loads.is_none() {
            self.loads = Some(self.evaluate_now(particles));
        }
        self.loads.as_deref().expect("just evaluated")
    }

    /// The contact whose overlap is the largest fraction of the smaller radius, if any
    /// sphere touches (over the listed pairs, so after at least one step).
    pub fn deepest_overlap(&self, particles: &[Particle]) -> Option<Overlap> {
        let mut deepest: Option<Overlap> = None;
        let mut consider = |o: Overlap| {
            if o.depth > 0.0 && deepest.map_or(true, |d| o.fraction > d.fraction) {
                deepest = Some(o);
            }
        };
        for &(i, j) in &self.neighbours.pairs {
            let (a, b) = (&particles[i as usize], &particles[j as usize]);
            let depth =
                a.radius() + b.radius() - self.domain.minimum_image(a.position - b.position).norm();
            consider(Overlap {
                depth,
                fraction: depth / a.radius().min(b.radius()),
                particle: i as usize,
                other: Touching::Particle(j as usize),
            });
        }
        for (i, p) in particles.iter().enumerate() {
            for (w, wall) in self.walls.iter().enumerate() {
                let depth = p.radius() - wall.locate(&p.position).distance;
                consider(Overlap {
                    depth,
                    fraction: depth / p.radius(),
                    particle: i,
                    other: Touching::Wall(w),
                });
            }
        }
        deepest
    }

    /// Kinetic, elastic and gravitational energy of `particles` under gravity `g`.
    pub fn energy(&self, particles: &[Particle], g: Vector3<f64>) -> Energy {
        let mut energy = Energy::default();
        for p in particles {
            let (m, j) = (p.mass(), p.moment_of_inertia());
            energy.kinetic +=
                0.5 * m * p.velocity.norm_squared() + 0.5 * j * p.angular_velocity.norm_squared();
            energy.gravitational -= m * g.dot(&p.position);
        }
        for &(i, j) in &self.neighbours.pairs {
            let (a, b) = (&particles[i as usize], &particles[j as usize]);
            let overlap =
                a.radius() + b.radius() - self.domain.minimum_image(a.position - b.position).norm();
            if overlap > 0.0 {
                let pair = self.particle_constants(particles, i as usize, j as usize);
                energy.elastic += normal_energy(&pair, overlap);
            }
        }
        for p in particles {
            for wall in &self.walls {
                let overlap = p.radius() - wall.locate(&p.position).distance;
                if overlap > 0.0 {
                    energy.elastic +=
                        normal_energy(&self.particle_wall_constants(p, wall), overlap);
                }
            }
        }
        energy
    }
}

/// The contact load `c` plus the `external` one, as (force, torque).
#[inline(always)]
fn total_load(
    c: &ContactLoad,
    external: Option<&HydrodynamicLoad>,
) -> (Vector3<f64>, Vector3<f64>) {
    external.map_or((c.force, c.torque), |e| {
        (c.force + e.force, c.torque + e.torque)
    })
}

/// $\mathbf U \mathrel{+}= \tau(\mathbf F/m + \mathbf g)$, $\boldsymbol\Omega \mathrel{+}=
/// \tau\mathbf T/J$ for the free spheres.
fn kick(
    bodies: &mut [Body],
    contact: &[ContactLoad],
    external: &[HydrodynamicLoad],
    g: Vector3<f64>,
    tau: f64,
) {
    bodies
        .par_iter_mut()
        .zip(contact)
        .enumerate()
        .with_min_len(MIN_CHUNK)
        .for_each(|(i, (body, c))| {
            if body.mobility == Mobility::Free {
                let change = body.increment(total_load(c, external.get(i)), g, tau);
                body.velocities.linear += change.linear;
                body.velocities.angular += change.angular;
            }
        });
}
