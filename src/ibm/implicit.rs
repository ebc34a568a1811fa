//! The implicit coupling of a free sphere to the forcing that holds the fluid to it.
//!
//! A forcing iteration drives the velocity $\tilde{\mathbf U}_l$ interpolated at each marker to
//! the sphere's end-of-step rigid-body velocity $\mathbf U^{n+1} + \boldsymbol\Omega^{n+1}\times
//! \mathbf r_l$, not to its start-of-step one, and solves for that velocity together with the
//! load the iteration produces. With $\mathbf e_l = \mathbf U^{n+1} + \boldsymbol\Omega^{n+1}
//! \times\mathbf r_l - \tilde{\mathbf U}_l$ (components whose kernel holds no fluid node left
//! out) the iteration adds $\Delta\mathbf F_l = \mathbf e_l/\tau$ to the marker forces and
//! $\sum_l \mathbf e_l\,\delta_h\,\Delta V_l$ to the field, so the load of
//! `particles::rigid_body` after it is affine in $(\mathbf U^{n+1}, \boldsymbol\Omega^{n+1})$:
//!
//! $$\mathbf F_h = \mathbf F_h^0 + \rho_f\Delta V\sum_l\Big(\frac{\mathbf w_l}{\Delta t} -
//!   \frac{\boldsymbol\chi_l}{\tau}\Big)\odot\mathbf e_l, \qquad
//!   \mathbf T_h = \mathbf T_h^0 + \rho_f\Delta V\sum_l\sum_c e_{l,c}\Big(
//!   \frac{\boldsymbol\mu_{l,c}}{\Delta t} - \frac{\chi_{l,c}\,\mathbf r_l}{\tau}\Big)\times
//!   \hat{\mathbf e}_c,$$
//!
//! where $\mathbf F_h^0$, $\mathbf T_h^0$ are the load before the iteration, $\chi_{l,c}\in\{0,1\}$
//! says whether component $c$ of marker $l$ is forced, and the inner weights
//!
//! $$w_{l,c} = \sum_{\mathbf x}\alpha(\mathbf x)\,\delta_h(\mathbf x - \mathbf X_l)\,h^3, \qquad
//!   \boldsymbol\mu_{l,c} = \sum_{\mathbf x}\alpha(\mathbf x)\,\delta_h(\mathbf x - \mathbf X_l)
//!   \,h^3\,(\mathbf x - \mathbf X)$$
//!
//! (over the nodes of component $c$, $\alpha$ the solid fraction of `inner`) say how much of
//! what the marker spreads lands inside the sphere and so changes its inner momenta. The
//! rigid-body equations $m(\mathbf U^{n+1} - \mathbf U^n)/\Delta t = \mathbf F_h + m\mathbf g +
//! \mathbf F_c$, $J(\boldsymbol\Omega^{n+1} - \boldsymbol\Omega^n)/\Delta t = \mathbf T_h +
//! \mathbf T_c$ are then a 6 × 6 linear system per sphere, solved exactly; without contacts the
//! explicit update of `rigid_body` with the load that results gives back the same
//! $\mathbf U^{n+1}$, $\boldsymbol\Omega^{n+1}$. With contacts, $\mathbf F_c$, $\mathbf T_c$ are
//! the mean load of the contacts and lubrication over the last step, expected again (the DEM
//! sub-steps the sphere with the true ones): the fluid is driven to the velocity the sphere
//! will have, not to the one it would have in free flight, so that a sphere braked by its
//! lubrication film does not also drag the fluid towards the wall at its free-flight speed.
//!
//! Why this removes the relaxation-time bound. The viscous drag reaches the sphere only through
//! $\tilde{\mathbf U}_l$, read after the implicit viscous solve, and the sphere's own velocity
//! enters the load implicitly: the translational matrix is
//! $\big(m + \rho_f\Delta V\sum_l(\alpha_0\chi_l - \mathbf w_l)\big)/\Delta t$, the sphere's mass
//! plus the fluid its kernels reach outside it ($\alpha_0 \ge 1 \ge w$), never small and never
//! negative whatever $\Delta t/\tau_p$ or $\rho_p/\rho_f$ (a massless sphere included; Tschisgale,
//! Kempe & Fröhlich 2017 reach the same bound with a shell mass). An explicit update, with the
//! markers driven to $\mathbf U^n$, instead feeds the load of one step into the next velocity
//! whole. At a steady state $\mathbf U^{n+1} = \mathbf U^n$ and the two schemes force the same
//! field: the terminal velocity does not depend on the coupling, only on how it is approached.

use super::inner::solid_fraction;
use super::stencil::Stencil;
use crate::grid::{Grid, Layout};
use crate::particles::minimum_image;
use nalgebra::{Matrix3x6, Matrix6, Matrix6x3, Vector3, Vector6};

/// How the field a marker spreads changes its sphere's inner momenta, per component
/// ($w_{l,c}$ and $\boldsymbol\mu_{l,c}$ of the module doc).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct InnerWeights {
    /// $w_{l,c}$ [–].
    pub momentum: Vector3<f64>,
    /// $\boldsymbol\mu_{l,c}$ [m], one vector per component.
    pub moment: [Vector3<f64>; 3],
}

impl InnerWeights {
    /// The weights of the marker at `point` of the sphere at `centre` of `radius`.
    pub fn new(
        grid: &Grid,
        layouts: &[Layout; 3],
        point: &Vector3<f64>,
        centre: &Vector3<f64>,
        radius: f64,
    ) -> Self {
        let h = grid.spacing[0];
        let mut weights = InnerWeights::default();
        for (c, layout) in layouts.iter().enumerate() {
            let stencil = Stencil::new(grid, layout, c, point);
            stencil.for_each_node(|node, weight| {
                let x = Vector3::from_fn(|a, _| {
                    let stagger = if a == c { 0.0 } else { 0.5 };
                    grid.origin[a] + (node[a] as f64 - stagger) * grid.spacing[a]
                });
                let r = minimum_image(grid, x - centre);
                let alpha = solid_fraction(&r, radius, h);
                weights.momentum[c] += alpha * weight;
                weights.moment[c] += alpha * weight * r;
            });
        }
        weights
    }
}

/// The sphere's inertia and state at the start of the step, as the implicit update needs them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidBody {
    /// $m$ [kg].
    pub mass: f64,
    /// $J$ [kg m²].
    pub moment_of_inertia: f64,
    /// $\mathbf U^n$ [m/s].
    pub velocity: Vector3<f64>,
    /// $\boldsymbol\Omega^n$ [1/s].
    pub angular_velocity: Vector3<f64>,
}

/// The 6 × 6 system of one sphere's implicit update, assembled marker by marker.
#[derive(Debug, Clone, Copy)]
pub struct ImplicitUpdate {
    matrix: Matrix6<f64>,
    rhs: Vector6<f64>,
    /// $\rho_f\Delta V$ [kg].
    marker_mass: f64,
    /// $1/\Delta t$ and $1/\tau$ [1/s].
    inverse_dt: f64,
    inverse_tau: f64,
}

impl ImplicitUpdate {
    /// The system before any marker: the rigid-body equations with the load `force`, `torque`
    /// of the field before the iteration ($\mathbf F_h^0$, $\mathbf T_h^0$), gravity `g`, over a
    /// step `dt` whose forcing scale is `tau` = Δt/α₀; `marker_mass` = $\rho_f\Delta V$.
    pub fn new(
        body: &RigidBody,
        force: Vector3<f64>,
        torque: Vector3<f64>,
        g: Vector3<f64>,
        dt: f64,
        tau: f64,
        marker_mass: f64,
    ) -> Self {
        let (m, j) = (body.mass / dt, body.moment_of_inertia / dt);
        let matrix = Matrix6::from_diagonal(&Vector6::new(m, m, m, j, j, j));
        let linear = m * body.velocity + body.mass * g + force;
        let angular = j * body.angular_velocity + torque;
        ImplicitUpdate {
            matrix,
            rhs: Vector6::new(
                linear.x, linear.y, linear.z, angular.x, angular.y, angular.z,
            ),
            marker_mass,
            inverse_dt: 1.0 / dt,
            inverse_tau: 1.0 / tau,
        }
    }

    /// Adds the marker at `offset` $\mathbf r_l$ from the centre, with the interpolated velocity
    /// `interpolated` $\tilde{\mathbf U}_l$, the forced components `forced` ($\chi_l$) and its
    /// inner weights.
    pub fn add_marker(
        &mut self,
        offset: &Vector3<f64>,
        interpolated: &Vector3<f64>,
        forced: &Vector3<f64>,
        weights: &InnerWeights,
    ) {
        // Load per unit e_{l,c}: the force (column c of a diagonal) and the torque.
        let mut load = Matrix6x3::zeros();
        for c in 0..3 {
            let e = Vector3::from_fn(|a, _| if a == c { 1.0 } else { 0.0 });
            let force = weights.momentum[c] * self.inverse_dt - forced[c] * self.inverse_tau;
            let torque = (weights.moment[c] * self.inverse_dt
                - forced[c] * self.inverse_tau * offset)
                .cross(&e);
            load[(c, c)] = self.marker_mass * force;
            for a in 0..3 {
                load[(3 + a, c)] = self.marker_mass * torque[a];
            }
        }
        // e_l = E_l (U, Ω) − Ũ_l with E_l = [I | −[r_l]×], masked by χ_l.
        let mut map = Matrix3x6::zeros();
        let cross = -offset.cross_matrix();
        for c in 0..3 {
            if forced[c] == 0.0 {
                continue;
            }
            map[(c, c)] = 1.0;
            for a in 0..3 {
                map[(c, 3 + a)] = cross[(c, a)];
            }
        }
        let shortfall = interpolated.component_mul(forced);
        self.matrix -= load * map;
        self.rhs -= load * shortfall;
    }

    /// $(\mathbf U^{n+1}, \boldsymbol\Omega^{n+1})$, or `None` for a singular system.
    pub fn solve(&self) -> Option<(Vector3<f64>, Vector3<f64>)> {
        let x = self.matrix.lu().solve(&self.rhs)?;
        Some((
            Vector3::new(x[0], x[1], x[2]),
            Vector3::new(x[3], x[4], x[5]),
        ))
    }
}
