//! Contact walls: planes (the non-periodic faces of the domain, moving in their own plane for a
//! shear cell) and the inside of a cylinder (a pipe).
//!
//! For a sphere of centre $\mathbf x$ and radius $r$, a wall gives the distance $s$ from the
//! centre to its surface and the unit normal $\mathbf n$ from the wall towards the centre:
//!
//! - plane through $\mathbf p$ with inward normal $\hat{\mathbf e}$:
//!   $s = (\mathbf x - \mathbf p)\cdot\hat{\mathbf e}$, $\mathbf n = \hat{\mathbf e}$;
//! - inside of the cylinder of radius $R_c$ about the axis through $\mathbf p$ along
//!   $\hat{\mathbf a}$: with $\boldsymbol\rho = (\mathbf x - \mathbf p) - ((\mathbf x - \mathbf
//!   p)\cdot\hat{\mathbf a})\hat{\mathbf a}$, $s = R_c - |\boldsymbol\rho|$,
//!   $\mathbf n = -\boldsymbol\rho/|\boldsymbol\rho|$.
//!
//! The overlap is $\delta = r - s$ and the contact point lies on the wall surface, $s$ from the
//! centre along $-\mathbf n$.

use nalgebra::Vector3;

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WallShape {
    Plane {
        point: Vector3<f64>,
        /// Unit normal into the domain.
        normal: Vector3<f64>,
    },
    Cylinder {
        point: Vector3<f64>,
        /// Unit axis.
        axis: Vector3<f64>,
        radius: f64,
    },
}

/// One contact wall.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wall {
    pub shape: WallShape,
    /// Velocity of the wall surface [m/s] (in its own plane, or along the pipe axis).
    pub velocity: Vector3<f64>,
    /// Index of the wall's material.
    pub material: usize,
}

/// Where a sphere meets a wall.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallContact {
    /// $s$, centre to wall surface [m].
    pub distance: f64,
    /// $\mathbf n$, from the wall towards the centre.
    pub normal: Vector3<f64>,
}

impl Wall {
    /// $s$ and $\mathbf n$ for a sphere centred at `centre`.
    pub fn locate(&self, centre: &Vector3<f64>) -> WallContact {
        match self.shape {
            WallShape::Plane { point, normal } => WallContact {
                distance: (centre - point).dot(&normal),
                normal,
            },
            WallShape::Cylinder {
                point,
                axis,
                radius,
            } => {
                let offset = centre - point;
                let radial = offset - axis * axis.dot(&offset);
                let rho = radial.norm();
                // On the axis any direction is normal; the sphere then touches only if it is
                // as wide as the pipe, which validation rejects.
                let normal = if rho > 0.0 {
                    -radial / rho
                } else {
                    axis.cross(&Vector3::x())
                        .try_normalize(0.0)
                        .unwrap_or(Vector3::y())
                };
                WallContact {
                    distance: radius - rho,
                    normal,
                }
            }
        }
    }

    /// $1/R_c$ as the sphere sees it: 0 for a plane, positive inside a pipe.
    pub fn curvature(&self) -> f64 {
        match self.shape {
            WallShape::Plane { .. } => 0.0,
            WallShape::Cylinder { radius, .. } => 1.0 / radius,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_plane_measures_the_distance_along_its_inward_normal() {
        let floor = Wall {
            shape: WallShape::Plane {
                point: Vector3::zeros(),
                normal: Vector3::z(),
            },
            velocity: Vector3::zeros(),
            material: 0,
        };
        let c = floor.locate(&Vector3::new(3.0, -2.0, 0.4));
        assert_eq!((c.distance, c.normal), (0.4, Vector3::z()));
    }

    #[test]
    fn a_pipe_pushes_towards_its_axis() {
        let pipe = Wall {
            shape: WallShape::Cylinder {
                point: Vector3::new(1.0, 1.0, 0.0),
                axis: Vector3::z(),
                radius: 1.0,
            },
            velocity: Vector3::zeros(),
            material: 0,
        };
        let c = pipe.locate(&Vector3::new(1.8, 1.0, 5.0));
        assert!((c.distance - 0.2).abs() < 1e-15);
        assert!((c.normal - Vector3::new(-1.0, 0.0, 0.0)).norm() < 1e-15);
        assert_eq!(pipe.curvature(), 1.0);
    }
}
