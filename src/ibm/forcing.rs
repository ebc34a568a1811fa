//! Direct forcing of rigid spheres (Uhlmann 2005; Breugem 2012), consistent with the implicit
//! viscous solve.
//!
//! Each sphere carries Lagrangian forces $\mathbf F_l$ [m/s²] at its markers
//! $\mathbf X_l = \mathbf X + \mathbf r_l$, whose rigid-body velocity is
//! $\mathbf U_l^d = \mathbf U + \boldsymbol\Omega\times\mathbf r_l$. In a step:
//!
//! 1. `predict`: the forces of the previous step, carried with the sphere, are spread into the
//!    right-hand side, $\mathbf f^\text{est} = \sum_l \mathbf F_l\,\delta_h(\mathbf x - \mathbf X_l)
//!    \,\Delta V_l$, so that a steady state does not depend on $\Delta t$;
//! 2. `correct`, after the viscous solve: the correction $\Delta\mathbf F_l$ that, through the
//!    viscous solve's own response to a force, brings every marker to $\mathbf U_l^d$
//!    (`consistent`): a fixed or prescribed sphere's given velocity, a free sphere's end-of-step
//!    velocity, solved with the load of the correction (`implicit`), so the step is bound
//!    neither by the sphere's relaxation time nor by $\nu\Delta t/h^2$; then the inner momenta
//!    $\mathbf I$, $\mathbf L$ of the forced field.
//!
//! A marker in the film of a wall or another sphere is lifted to the film's edge, or, where it
//! cannot be, not forced and carries no force (`film`). [`ImmersedSpheres::loads`] turns the
//! forces and the change of the inner momenta into the hydrodynamic force and torque of
//! `particles::rigid_body`. Marker work is proportional to the
//! number of markers: each touches its own $3^3$ nodes per component.

mod consistent;

use super::film::{FilmRule, Neighbour};
use super::implicit::RigidBody;
use super::inner::inner_momentum;
use super::markers::SphereMarkers;
use super::moving_pressure::carry_pressure;
use super::stencil::Stencil;
use crate::fluid::{ImmersedForcing, ViscousResponse};
use crate::grid::{Field, Grid};
use crate::particles::{minimum_image, HydrodynamicLoad, Motion, Particle};
use consistent::Consistent;
pub use consistent::ForcingStats;
use nalgebra::Vector3;
use rayon::prelude::*;

/// Settings of the immersed boundary.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IbmSettings {
    /// $r_d$, inward retraction of the markers in grid spacings. The default 0.35 puts Zick &
    /// Homsy's array drag within 0.3 % at d/h = 19.9 with the forcing converged every step
    /// (Breugem's 0.3 was chosen with a forcing left unconverged; it leaves +1.95 % there,
    /// docs/VALIDATION.md).
    pub retraction: f64,
}

impl Default for IbmSettings {
    fn default() -> Self {
        IbmSettings { retraction: 0.35 }
    }
}

/// One sphere as the immersed boundary sees it.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
struct Body {
    /// Index into `ImmersedSpheres::marker_sets`.
    markers: usize,
    radius: f64,
    volume: f64,
    centre: Vector3<f64>,
    velocity: Vector3<f64>,
    angular_velocity: Vector3<f64>,
    /// $\mathbf F_l$ [m/s²].
    forces: Vec<Vector3<f64>>,
    /// Where each marker sits this step, from the centre: its place on the shell, or, in a
    /// film, lifted to the film's edge (`film`).
    #[serde(skip)]
    offsets: Vec<Vector3<f64>>,
    /// Whether each marker is left unforced this step: in a film, and not lifted out of it.
    film: Vec<bool>,
    /// $\mathbf I$, $\mathbf L$ of the last forced field, and of the one before.
    inner: (Vector3<f64>, Vector3<f64>),
    inner_before: (Vector3<f64>, Vector3<f64>),
    /// A free sphere's inertia and start-of-step state (taken from its particle every step).
    #[serde(skip)]
    free: Option<RigidBody>,
    /// How far the markers moved at the start of this step [m].
    #[serde(skip)]
    displacement: Vector3<f64>,
    /// Which components of each marker the forcing forces (1) or not (0): a work array.
    #[serde(skip)]
    forced: Vec<Vector3<f64>>,
    /// The contacts' and lubrication's mean force and torque on the sphere over the last step
    /// [N, N m]: a free sphere's implicit update expects them again in this one.
    #[serde(default)]
    contact: (Vector3<f64>, Vector3<f64>),
}

impl Body {
    /// The load of the marker forces with the inner momenta `inner` against those of the step
    /// before, over a step `dt`, in a fluid of density `rho` under gravity `g`.
    fn load(
        &self,
        markers: &SphereMarkers,
        inner: (Vector3<f64>, Vector3<f64>),
        rho: f64,
        dt: f64,
        g: Vector3<f64>,
    ) -> HydrodynamicLoad {
        let (mut force, mut torque) = (Vector3::zeros(), Vector3::zeros());
        for (r, f) in self.offsets.iter().zip(&self.forces) {
            force -= f;
            torque -= r.cross(f);
        }
        let (i_now, l_now) = inner;
        let (i_before, l_before) = self.inner_before;
        HydrodynamicLoad {
            force: rho * markers.volume * force + rho * (i_now - i_before) / dt
                - rho * self.volume * g,
            torque: rho * markers.volume * torque + rho * (l_now - l_before) / dt,
        }
    }

    /// The rigid-body state of `p` if it moves freely.
    fn free_state(p: &Particle) -> Option<RigidBody> {
        (p.motion == Motion::Free).then(|| RigidBody {
            mass: p.mass(),
            moment_of_inertia: p.moment_of_inertia(),
            velocity: p.velocity,
            angular_velocity: p.angular_velocity,
        })
    }
}

/// The evolving part of [`ImmersedSpheres`], as a checkpoint keeps it.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct ForcingState(Vec<Body>);

/// The immersed spheres of a run and their marker forces.
#[derive(Debug, Clone)]
pub struct ImmersedSpheres {
    pub settings: IbmSettings,
    fluid_density: f64,
    /// $\mathbf g$ [m/s²], in a free sphere's equation of motion.
    gravity: Vector3<f64>,
    /// Marker sets by diameter (spheres of one diameter share one).
    marker_sets: Vec<(f64, SphereMarkers)>,
    bodies: Vec<Body>,
    film: FilmRule,
    /// Work of the forcing consistent with the viscous solve, and what its last call did.
    consistent: Consistent,
    pub last_consistent: ForcingStats,
}

impl ImmersedSpheres {
    /// The spheres `particles` in the fluid `velocity` (their inner momenta start from it),
    /// under gravity `gravity` [m/s²].
    pub fn new(
        grid: &Grid,
        particles: &[Particle],
        velocity: &[Field; 3],
        fluid_density: f64,
        gravity: Vector3<f64>,
        settings: IbmSettings,
    ) -> Self {
        let h = grid.spacing[0];
        let mut marker_sets: Vec<(f64, SphereMarkers)> = Vec::new();
        let bodies = particles
            .iter()
            .map(|p| {
                let set = match marker_sets.iter().position(|(d, _)| *d == p.diameter) {
                    Some(s) => s,
                    None => {
                        let markers = SphereMarkers::new(p.radius(), h, settings.retraction);
                        marker_sets.push((p.diameter, markers));
                        marker_sets.len() - 1
                    }
                };
                let count = marker_sets[set].1.offsets.len();
                let inner = inner_momentum(grid, velocity, &p.position, p.radius());
                Body {
                    markers: set,
                    radius: p.radius(),
                    volume: p.volume(),
                    centre: p.position,
                    velocity: p.velocity,
                    angular_velocity: p.angular_velocity,
                    forces: vec![Vector3::zeros(); count],
                    offsets: marker_sets[set].1.offsets.clone(),
                    film: vec![false; count],
                    inner,
                    inner_before: inner,
                    free: Body::free_state(p),
                    displacement: Vector3::zeros(),
                    forced: Vec::new(),
                    contact: (Vector3::zeros(), Vector3::zeros()),
                }
            })
            .collect();
        let mut spheres = ImmersedSpheres {
            settings,
            fluid_density,
            gravity,
            marker_sets,
            bodies,
            film: FilmRule::new(grid),
            consistent: Consistent::default(),
            last_consistent: ForcingStats::default(),
        };
        spheres.mark_films();
        spheres
    }

    /// Number of markers over all spheres.
    pub fn marker_count(&self) -> usize {
        self.bodies
            .iter()
            .map(|b| self.marker_sets[b.markers].1.offsets.len())
            .sum()
    }

    /// Takes the spheres' velocities at the start of a step of `dt`, and places their markers
    /// where those velocities take them on the grid by its end, $\mathbf X^n + \Delta t\,
    /// (\mathbf U^n - \mathbf V)$ with $\mathbf V$ the grid's velocity (`Grid::velocity`).
    pub fn follow(&mut self, grid: &Grid, particles: &[Particle], dt: f64) {
        // Positions are the grid's: a translating grid carries the spheres back.
        let grid_velocity = Vector3::from(grid.velocity);
        for (body, p) in self.bodies.iter_mut().zip(particles) {
            let centre = p.position + dt * (p.velocity - grid_velocity);
            body.displacement = minimum_image(grid, centre - body.centre);
            body.centre = centre;
            body.velocity = p.velocity;
            body.angular_velocity = p.angular_velocity;
            body.free = Body::free_state(p);
        }
        self.mark_films();
    }

    /// Places the markers at the current positions: those in a film lifted to its edge, or,
    /// where they cannot be, left unforced with their carried forces dropped.
    fn mark_films(&mut self) {
        let all: Vec<Neighbour> = self
            .bodies
            .iter()
            .map(|b| Neighbour {
                centre: b.centre,
                radius: b.radius,
            })
            .collect();
        let (rule, sets) = (&self.film, &self.marker_sets);
        self.bodies
            .par_iter_mut()
            .enumerate()
            .for_each(|(k, body)| {
                let neighbours: Vec<Neighbour> = all
                    .iter()
                    .enumerate()
                    .filter(|&(m, b)| m != k && rule.near(&body.centre, body.radius, Some(b)))
                    .map(|(_, b)| *b)
                    .collect();
                let near = !neighbours.is_empty() || rule.near(&body.centre, body.radius, None);
                let shell = &sets[body.markers].1.offsets;
                body.offsets.clone_from(shell);
                if !near {
                    body.film.iter_mut().for_each(|f| *f = false);
                    return;
                }
                for (l, r) in shell.iter().enumerate() {
                    let lifted = rule
                        .lift(&(body.centre + r), &neighbours)
                        .map(|shift| r + shift)
                        .filter(|x| x.norm() < body.radius);
                    body.film[l] = lifted.is_none();
                    match lifted {
                        Some(x) => body.offsets[l] = x,
                        None => body.forces[l] = Vector3::zeros(),
                    }
                }
            });
    }

    /// Markers left unforced in a film now (none could be lifted out of it), over all spheres.
    pub fn film_marker_count(&self) -> usize {
        self.bodies
            .iter()
            .map(|b| b.film.iter().filter(|&&f| f).count())
            .sum()
    }

    /// What the forcing carries from step to step (marker forces, films, inner momenta), for a
    /// checkpoint.
    pub fn save(&self) -> ForcingState {
        ForcingState(self.bodies.clone())
    }

    /// Takes back what [`Self::save`] saved; refused when it holds another number of spheres or
    /// markers than these.
    pub fn restore(&mut self, state: ForcingState) -> Result<(), String> {
        let ForcingState(bodies) = state;
        let fits = bodies.len() == self.bodies.len()
            && bodies.iter().zip(&self.bodies).all(|(saved, body)| {
                saved.markers == body.markers && saved.forces.len() == body.forces.len()
            });
        if !fits {
            return Err(format!(
                "the checkpoint's immersed spheres ({}) do not match the case's ({})",
                bodies.len(),
                self.bodies.len()
            ));
        }
        self.bodies = bodies;
        self.mark_films();
        Ok(())
    }

    /// The hydrodynamic load on every sphere after a step of `dt` (see `particles::rigid_body`),
    /// with gravity `g` [m/s²].
    pub fn loads(&mut self, dt: f64, g: Vector3<f64>) -> Vec<HydrodynamicLoad> {
        let rho = self.fluid_density;
        self.bodies
            .iter_mut()
            .map(|body| {
                let markers = &self.marker_sets[body.markers].1;
                let load = body.load(markers, body.inner, rho, dt, g);
                body.inner_before = body.inner;
                load
            })
            .collect()
    }

    /// Takes the mean load of the contacts and lubrication over a step of `dt`: what changed
    /// the free spheres' momenta from `before` to `after` beyond their hydrodynamic `loads` and
    /// gravity `g`.
    pub fn take_contact_loads(
        &mut self,
        before: &[Particle],
        after: &[Particle],
        loads: &[HydrodynamicLoad],
        g: Vector3<f64>,
        dt: f64,
    ) {
        for (((body, b), a), load) in self.bodies.iter_mut().zip(before).zip(after).zip(loads) {
            body.contact = match a.motion {
                Motion::Free => (
                    a.mass() * ((a.velocity - b.velocity) / dt - g) - load.force,
                    a.moment_of_inertia() * (a.angular_velocity - b.angular_velocity) / dt
                        - load.torque,
                ),
                _ => (Vector3::zeros(), Vector3::zeros()),
            };
        }
    }

    /// Spreads `value(index, body, marker)` (a vector per marker, scaled by $\Delta V_l/h^3$) into
    /// `fields`: the three components in parallel, each marker by marker in a fixed order, so
    /// the sums do not depend on the thread count.
    fn spread(
        &self,
        grid: &Grid,
        fields: &mut [Field; 3],
        value: impl Fn(usize, &Body, usize) -> Vector3<f64> + Sync,
    ) {
        let scale = 1.0 / grid.cell_volume();
        fields.par_iter_mut().enumerate().for_each(|(c, field)| {
            let layout = grid.face_layout(c);
            for (k, body) in self.bodies.iter().enumerate() {
                let volume = self.marker_sets[body.markers].1.volume;
                for (l, r) in body.offsets.iter().enumerate() {
                    let v = value(k, body, l)[c] * volume * scale;
                    Stencil::new(grid, &layout, c, &(body.centre + r)).spread(field, v);
                }
            }
        });
    }
}

impl ImmersedForcing for ImmersedSpheres {
    fn move_pressure(&self, grid: &Grid, pressure: &Field, moved: &mut Field) {
        for body in &self.bodies {
            carry_pressure(
                grid,
                pressure,
                moved,
                &body.centre,
                body.radius,
                &body.displacement,
            );
        }
    }

    fn predict(&mut self, grid: &Grid, rhs: &mut [Field; 3]) {
        self.spread(grid, rhs, |_, body, l| body.forces[l]);
    }

    fn correct(
        &mut self,
        grid: &Grid,
        velocity: &mut [Field; 3],
        dt: f64,
        tau: f64,
        response: &mut dyn ViscousResponse,
    ) {
        self.last_consistent = self.correct_consistently(grid, velocity, dt, tau, response);
        let field = &*velocity;
        self.bodies.par_iter_mut().for_each(|body| {
            body.inner = inner_momentum(grid, field, &body.centre, body.radius);
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Boundary;
    use crate::particles::Motion;

    /// The viscous response of an inviscid fluid, $\Delta u = \tau\,\mathbf f$.
    struct Inviscid(f64);

    impl ViscousResponse for Inviscid {
        fn respond(&mut self, force: &[Field; 3], response: &mut [Field; 3]) {
            for (f, out) in force.iter().zip(response.iter_mut()) {
                for (f, out) in f.data.iter().zip(out.data.iter_mut()) {
                    *out = self.0 * f;
                }
            }
        }
    }

    #[test]
    fn markers_in_a_film_are_lifted_to_its_edge_inside_their_sphere_and_forced() {
        // d/h = 8 with h = 1: a sphere falling 0.2 h above the floor, a second at rest 0.3 h
        // above it; their films are 1.5 h thick.
        let grid = Grid::uniform(
            [32, 32, 24],
            [1.0; 3],
            [0.0; 3],
            [
                [Boundary::Periodic; 2],
                [Boundary::Periodic; 2],
                [Boundary::Wall { velocity: [0.0; 3] }; 2],
            ],
        );
        let mut falling = Particle::new(8.0, 2.0, Vector3::new(8.0, 16.0, 4.2), Motion::Free);
        falling.velocity = Vector3::new(0.0, 0.0, -1.0);
        let above = Particle::new(8.0, 2.0, Vector3::new(8.0, 16.0, 12.5), Motion::Free);
        let mut velocity: [Field; 3] = std::array::from_fn(|_| Field::zeros(grid.cells));
        let mut spheres = ImmersedSpheres::new(
            &grid,
            &[falling.clone(), above.clone()],
            &velocity,
            1000.0,
            Vector3::zeros(),
            IbmSettings::default(),
        );
        let shell = spheres.marker_sets[0].1.offsets.clone();
        let mut lifted = [0, 0];
        for (k, (own, other)) in [(&falling, &above), (&above, &falling)].iter().enumerate() {
            let body = &spheres.bodies[k];
            for (r, placed) in shell.iter().zip(&body.offsets) {
                let (x, moved) = (own.position + r, own.position + placed);
                let from_other = |x: &Vector3<f64>| (x - other.position).norm() - 4.0;
                if x.z < 1.5 {
                    // Straight up onto the floor film's edge.
                    assert!(
                        (moved.z - 1.5).abs() < 1e-6 && moved.xy() == x.xy(),
                        "{moved}"
                    );
                } else if from_other(&x) < 1.5 {
                    // Away from the other sphere's centre onto the edge of its film.
                    assert!((from_other(&moved) - 1.5).abs() < 1e-6, "{moved}");
                    assert!((moved - x).cross(&(x - other.position)).norm() < 1e-9);
                } else {
                    assert_eq!(placed, r, "a marker out of every film stays on the shell");
                    continue;
                }
                assert!(placed.norm() < 4.0, "lifted outside its sphere: {placed}");
                lifted[k] += 1;
            }
        }
        assert!(lifted[0] > lifted[1] && lifted[1] > 0, "{lifted:?}");
        assert_eq!(
            spheres.film_marker_count(),
            0,
            "every marker here can be lifted"
        );
        // The falling sphere forces the resting fluid at every marker, lifted or not.
        spheres.correct(&grid, &mut velocity, 0.01, 0.01, &mut Inviscid(0.01));
        assert!(spheres.bodies[0]
            .forces
            .iter()
            .all(|f| *f != Vector3::zeros()));
    }
}
