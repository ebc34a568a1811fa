//! The forcing of the spheres whose velocity is given, consistent with the implicit viscous
//! solve: a Schur complement on the marker forces (Taira & Colonius 2007; Kallemov et al. 2016),
//! solved by conjugate gradients.
//!
//! The viscous solve gives $u^* = H^{-1}(\mathbf b + \mathcal S\mathbf F)$, with
//! $H = \sigma - \nu\nabla_h^2$, $\sigma = \alpha_0/\Delta t = 1/\tau$, $\mathcal S$ the spreading
//! and $\mathbf F$ the carried marker forces. A change $\Delta\mathbf F$ changes the predictor by
//! $H^{-1}\mathcal S\,\Delta\mathbf F$, so the markers move with their sphere,
//! $\mathcal J u = \mathbf U^d$ ($\mathcal J$ the interpolation), when
//!
//! $$\mathcal A\,\mathbf y \equiv \mathcal J\,\sigma H^{-1}\mathcal S\,\mathbf y
//!   = \mathbf U^d - \mathcal J u^*, \qquad \mathbf y = \tau\,\Delta\mathbf F.$$
//!
//! $\mathcal S = \mathcal J^{\mathsf T}\,\Delta V_l/h^3$ and $H$ is symmetric positive definite,
//! so $\mathcal A$ is symmetric positive definite in the inner product weighted by the marker
//! volumes $\Delta V_l$, over the components a marker forces (none in a film). Conjugate gradients
//! solve it from $\mathbf y = 0$ (the carried forces are the initial guess), with $H^{-1}$ one
//! symmetric V-cycle from zero ([`ViscousResponse`]); each iteration adds its response
//! $\alpha_k\,\sigma H^{-1}\mathcal S\,\mathbf p_k$ to the velocity, so the predictor is corrected
//! along with $\mathbf y$. What the V-cycle leaves of $H^{-1}$ the next step's viscous solve,
//! with the updated forces, takes up.
//!
//! As $\nu\Delta t/h^2 \to 0$, $\sigma H^{-1} \to 1$ and this is the multi-direct forcing
//! (`forcing`) solved to convergence. As $\nu\Delta t/h^2$ grows, the local correction
//! $\tau\,\Delta\mathbf F$ overstates what the solve makes of a force ($\sigma H^{-1}$ shrinks a
//! kernel-wide force by $\sim(1 + \nu\Delta t/h^2)^{-1}$): carried from step to step, the local
//! forcing still reaches the steady no-slip state, but over a number of steps that grows like
//! $\nu\Delta t/h^2$. Here a step reaches it.

use super::{Body, ImmersedSpheres};
use crate::fluid::ViscousResponse;
use crate::grid::{fill_velocity_ghosts, Field, Grid, Layout};
use crate::ibm::stencil::Stencil;
use nalgebra::Vector3;
use rayon::prelude::*;

/// Slip left at the markers, as a fraction of the largest fluid or sphere speed.
pub const SLIP_TOLERANCE: f64 = 1e-4;
/// Most conjugate-gradient iterations per step.
pub const MAX_ITERATIONS: usize = 30;

/// The work of one consistent correction.
#[derive(Debug, Clone, Default)]
pub struct Consistent {
    /// $\mathcal S\mathbf p$ and $\sigma H^{-1}\mathcal S\mathbf p$ on the grid.
    spread: Option<[Field; 3]>,
    response: Option<[Field; 3]>,
}

/// What one consistent correction did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ConsistentStats {
    pub iterations: usize,
    /// Largest slip at a forced marker component before and after [m/s].
    pub initial_slip: f64,
    pub final_slip: f64,
}

/// Per marker of one body: search direction, residual, $\mathcal A\mathbf p$, the solution.
#[derive(Debug, Clone, Default)]
struct MarkerVectors {
    direction: Vec<Vector3<f64>>,
    residual: Vec<Vector3<f64>>,
    applied: Vec<Vector3<f64>>,
    solution: Vec<Vector3<f64>>,
}

impl ImmersedSpheres {
    /// Corrects `velocity` so that the markers of every sphere with a given velocity move with
    /// it, through the viscous solve's `response`; the free spheres are left alone.
    pub(super) fn correct_consistently(
        &mut self,
        grid: &Grid,
        velocity: &mut [Field; 3],
        tau: f64,
        response: &mut dyn ViscousResponse,
    ) -> ConsistentStats {
        let layouts: [Layout; 3] = std::array::from_fn(|c| grid.face_layout(c));
        let given = |b: &Body| b.free.is_none();
        let sets = &self.marker_sets;
        let field = &*velocity;
        // r = m ⊙ (U^d − J u*), and the forced components m.
        let mut vectors: Vec<MarkerVectors> = self
            .bodies
            .par_iter_mut()
            .map(|body| {
                if !given(body) {
                    return MarkerVectors::default();
                }
                let offsets = &sets[body.markers].1.offsets;
                let mut forced = std::mem::take(&mut body.forced);
                forced.clear();
                let residual = offsets
                    .iter()
                    .enumerate()
                    .map(|(l, r)| {
                        let mut slip = Vector3::zeros();
                        let mut mask = Vector3::zeros();
                        if !body.film[l] {
                            let point = body.centre + r;
                            let wanted = body.velocity + body.angular_velocity.cross(r);
                            for c in 0..3 {
                                let stencil = Stencil::new(grid, &layouts[c], c, &point);
                                if !stencil.is_empty() {
                                    mask[c] = 1.0;
                                    slip[c] = wanted[c] - stencil.interpolate(&field[c]);
                                }
                            }
                        }
                        forced.push(mask);
                        slip
                    })
                    .collect::<Vec<_>>();
                body.forced = forced;
                let zeros = vec![Vector3::zeros(); residual.len()];
                MarkerVectors {
                    direction: residual.clone(),
                    applied: zeros.clone(),
                    solution: zeros,
                    residual,
                }
            })
            .collect();
        let speed = self
            .bodies
            .iter()
            .filter(|b| given(b))
            .map(|b| b.velocity.norm() + b.angular_velocity.norm() * b.radius)
            .fold(largest(velocity), f64::max);
        let tolerance = SLIP_TOLERANCE * speed;
        let initial_slip = self.largest_slip(&vectors);
        let mut stats = ConsistentStats {
            iterations: 0,
            initial_slip,
            final_slip: initial_slip,
        };
        if initial_slip <= tolerance {
            return stats;
        }
        let zero = || std::array::from_fn(|_| Field::zeros(grid.cells));
        let mut spread = self.consistent.spread.take().unwrap_or_else(zero);
        let mut answer = self.consistent.response.take().unwrap_or_else(zero);
        let mut rho = self.weighted_dot(&vectors, |v| (&v.residual, &v.residual));
        while stats.iterations < MAX_ITERATIONS && stats.final_slip > tolerance {
            // A p = m ⊙ J σ H⁻¹ S p.
            for f in spread.iter_mut() {
                f.fill(0.0);
            }
            self.spread(grid, &mut spread, |k, _, l| {
                vectors[k].direction.get(l).copied().unwrap_or_default()
            });
            response.respond(&spread, &mut answer);
            let sigma = 1.0 / tau;
            for f in answer.iter_mut() {
                f.data.iter_mut().for_each(|v| *v *= sigma);
            }
            let reply = &answer;
            self.bodies
                .par_iter()
                .zip(vectors.par_iter_mut())
                .filter(|(body, _)| given(body))
                .for_each(|(body, v)| {
                    let offsets = &sets[body.markers].1.offsets;
                    for (l, r) in offsets.iter().enumerate() {
                        let point = body.centre + r;
                        v.applied[l] = Vector3::from_fn(|c, _| {
                            if body.forced[l][c] == 0.0 {
                                0.0
                            } else {
                                Stencil::new(grid, &layouts[c], c, &point).interpolate(&reply[c])
                            }
                        });
                    }
                });
            let curvature = self.weighted_dot(&vectors, |v| (&v.direction, &v.applied));
            if curvature <= 0.0 {
                break;
            }
            let alpha = rho / curvature;
            for v in vectors.iter_mut() {
                for l in 0..v.residual.len() {
                    v.solution[l] += alpha * v.direction[l];
                    v.residual[l] -= alpha * v.applied[l];
                }
            }
            for (u, w) in velocity.iter_mut().zip(&answer) {
                for (a, b) in u.data.iter_mut().zip(&w.data) {
                    *a += alpha * b;
                }
            }
            let rho_next = self.weighted_dot(&vectors, |v| (&v.residual, &v.residual));
            let beta = rho_next / rho;
            rho = rho_next;
            for v in vectors.iter_mut() {
                for l in 0..v.residual.len() {
                    v.direction[l] = v.residual[l] + beta * v.direction[l];
                }
            }
            stats.iterations += 1;
            stats.final_slip = self.largest_slip(&vectors);
        }
        fill_velocity_ghosts(grid, velocity);
        for (body, v) in self.bodies.iter_mut().zip(&vectors) {
            for (force, y) in body.forces.iter_mut().zip(&v.solution) {
                *force += y / tau;
            }
        }
        self.consistent.spread = Some(spread);
        self.consistent.response = Some(answer);
        stats
    }

    /// $\sum_l \Delta V_l\,\mathbf a_l\cdot\mathbf b_l$ over all given spheres, in their order.
    fn weighted_dot(
        &self,
        vectors: &[MarkerVectors],
        pick: impl Fn(&MarkerVectors) -> (&Vec<Vector3<f64>>, &Vec<Vector3<f64>>),
    ) -> f64 {
        self.bodies
            .iter()
            .zip(vectors)
            .map(|(body, v)| {
                let (a, b) = pick(v);
                let volume = self.marker_sets[body.markers].1.volume;
                volume * a.iter().zip(b).map(|(x, y)| x.dot(y)).sum::<f64>()
            })
            .sum()
    }

    /// The largest residual component over all markers.
    fn largest_slip(&self, vectors: &[MarkerVectors]) -> f64 {
        vectors
            .iter()
            .flat_map(|v| v.residual.iter())
            .map(|r| r.amax())
            .fold(0.0, f64::max)
    }
}

/// $\max_c\max|u_c|$ over the unknowns and ghosts of `velocity` [m/s].
fn largest(velocity: &[Field; 3]) -> f64 {
    velocity
        .iter()
        .flat_map(|f| f.data.iter())
        .fold(0.0f64, |m, v| m.max(v.abs()))
}
