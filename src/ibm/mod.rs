//! The immersed boundary: rigid spheres represented by Lagrangian markers that force the
//! Eulerian fluid through the regularised delta kernel (direct forcing, Uhlmann 2005, with the
//! multi-direct iterations and inward marker retraction of Breugem 2012).
//!
//! One file per piece: `kernel` (the delta kernel), `markers` (the points on a sphere),
//! `stencil` (interpolation and spreading on one staggered component), `inner` (the fluid
//! momentum inside a sphere), `forcing` (the forcing iterations and the hydrodynamic load).

mod forcing;
mod inner;
mod kernel;
mod markers;
mod stencil;

pub use forcing::{IbmSettings, ImmersedSpheres};
pub use inner::{inner_momentum, solid_fraction};
pub use kernel::{roma, weights};
pub use markers::SphereMarkers;
pub use stencil::Stencil;
