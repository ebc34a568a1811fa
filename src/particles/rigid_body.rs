//! The rigid-body equations of a resolved sphere (Breugem 2012, J. Comput. Phys. 231, 4469;
//! Kempe & Fröhlich 2012, J. Comput. Phys. 231, 3663):
//!
//! $$m\frac{d\mathbf U}{dt} = \mathbf F_h + m\mathbf g, \qquad
//!   J\frac{d\boldsymbol\Omega}{dt} = \mathbf T_h,$$
//!
//! with the hydrodynamic force and torque from the immersed-boundary forces $\mathbf F_l$ at the
//! markers and the rate of change of the fluid momentum inside the sphere,
//!
//! $$\mathbf F_h = -\rho_f\sum_l \mathbf F_l\,\Delta V_l + \rho_f\frac{d}{dt}\int_{V_p}\mathbf u\,dV
//!   \;-\; \rho_f V_p\,\mathbf g, \qquad
//!   \mathbf T_h = -\rho_f\sum_l \mathbf r_l\times\mathbf F_l\,\Delta V_l
//!   \;+\; \rho_f\frac{d}{dt}\int_{V_p}\mathbf r\times\mathbf u\,dV.$$
//!
//! $\mathbf F_h$ is the whole traction of the fluid on the surface, buoyancy included (the
//! solved pressure balances the gravity of the fluid; a `body_force` stands for a mean pressure
//! gradient and acts on the sphere through $\mathbf F_l$). Keeping the inner-fluid term is what
//! keeps density ratios near one stable. Time integration: $\mathbf U^{n+1} = \mathbf U^n +
//! \Delta t\,(\mathbf F_h/m + \mathbf g)$, $\mathbf X^{n+1} = \mathbf X^n +
//! \tfrac12\Delta t(\mathbf U^n + \mathbf U^{n+1})$, likewise $\boldsymbol\Omega$. A sphere's
//! orientation is not tracked: nothing it feels or exerts depends on it.

use super::{Motion, Particle};
use nalgebra::Vector3;

/// The fluid's force [N] and torque about the centre [N m] on one sphere.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct HydrodynamicLoad {
    pub force: Vector3<f64>,
    pub torque: Vector3<f64>,
}

/// Advances `particle` by `dt` under `load` and gravity `g` [m/s²]; fixed and prescribed
/// spheres keep their velocities and only move along them.
pub fn advance(particle: &mut Particle, load: &HydrodynamicLoad, g: Vector3<f64>, dt: f64) {
    let (velocity, angular_velocity) = match particle.motion {
        Motion::Free => (
            particle.velocity + dt * (load.force / particle.mass() + g),
            particle.angular_velocity + dt * load.torque / particle.moment_of_inertia(),
        ),
        Motion::Fixed => (Vector3::zeros(), Vector3::zeros()),
        Motion::Prescribed {
            velocity,
            angular_velocity,
            ..
        } => (velocity, angular_velocity),
    };
    particle.position += 0.5 * dt * (particle.velocity + velocity);
    particle.velocity = velocity;
    particle.angular_velocity = angular_velocity;
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sphere(motion: Motion) -> Particle {
        Particle::new(1e-3, 2500.0, Vector3::zeros(), motion)
    }

    #[test]
    fn a_free_sphere_under_its_weight_alone_falls_at_g() {
        let mut p = sphere(Motion::Free);
        let g = Vector3::new(0.0, 0.0, -9.81);
        for _ in 0..10 {
            advance(&mut p, &HydrodynamicLoad::default(), g, 1e-3);
        }
        assert!((p.velocity.z + 9.81e-2).abs() < 1e-15);
        // The trapezoidal position update is exact for constant acceleration.
        assert!((p.position.z + 0.5 * 9.81 * 1e-4).abs() < 1e-15);
    }

    #[test]
    fn a_constant_torque_spins_a_sphere_up_at_torque_over_inertia() {
        let mut p = sphere(Motion::Free);
        let load = HydrodynamicLoad {
            force: Vector3::zeros(),
            torque: Vector3::new(0.0, 0.0, 1e-9),
        };
        advance(&mut p, &load, Vector3::zeros(), 1e-2);
        let expected = 1e-11 / p.moment_of_inertia();
        assert!((p.angular_velocity.z - expected).abs() < 1e-12 * expected);
    }

    #[test]
    fn a_towed_sphere_is_released_at_its_release_time_and_keeps_its_velocity() {
        let u = Vector3::new(0.0, 0.0, -0.5);
        let mut p = sphere(Motion::Prescribed {
            velocity: u,
            angular_velocity: Vector3::zeros(),
            until: Some(0.2),
        });
        p.release_if_due(0.1);
        assert!(matches!(p.motion, Motion::Prescribed { .. }));
        p.release_if_due(0.2);
        assert_eq!(p.motion, Motion::Free);
        assert_eq!(p.velocity, u);
    }

    #[test]
    fn fixed_and_prescribed_spheres_ignore_the_load() {
        let load = HydrodynamicLoad {
            force: Vector3::new(1.0, 2.0, 3.0),
            torque: Vector3::new(1.0, 0.0, 0.0),
        };
        let mut fixed = sphere(Motion::Fixed);
        advance(&mut fixed, &load, Vector3::new(0.0, 0.0, -9.81), 0.1);
        assert_eq!(fixed.position, Vector3::zeros());
        let u = Vector3::new(0.1, 0.0, 0.0);
        let mut towed = sphere(Motion::Prescribed {
            velocity: u,
            angular_velocity: Vector3::zeros(),
            until: None,
        });
        advance(&mut towed, &load, Vector3::new(0.0, 0.0, -9.81), 0.1);
        assert_eq!(towed.velocity, u);
        assert!((towed.position.x - 0.01).abs() < 1e-15);
    }
}
