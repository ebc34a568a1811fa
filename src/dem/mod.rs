//! Contacts between resolved spheres and with walls: the discrete element method.
//!
//! A contact of overlap $\delta$ pushes with the Hertz–Mindlin law (`hertz_mindlin`), whose
//! constants come from the two materials (`material`); candidate pairs come from a Verlet list
//! built on a cell list (`neighbours`); walls are planes and the inside of a pipe (`walls`); the
//! spheres move by velocity Verlet with a step set by the Hertz contact time (`system`); in a
//! fluid, a lubrication correction adds the squeeze force the grid cannot resolve in narrow
//! gaps (`lubrication`).

mod hertz_mindlin;
mod lubrication;
mod material;
mod neighbours;
mod packed;
mod system;
mod walls;

pub use hertz_mindlin::{contact_force, normal_energy, rotate_into_plane, ContactForce, Touch};
pub use lubrication::{Lubricant, Lubrication, DEFAULT_ROUGHNESS};
pub use material::{
    damping_ratio, young_modulus_for_collision_time, Material, PairConstants, HERTZ_CONTACT_TIME,
};
pub use neighbours::{Domain, NeighbourList};
pub use system::{
    ContactLoad, ContactState, Dem, DemSettings, Energy, Overlap, Touching,
    DEFAULT_STEPS_PER_COLLISION,
};
pub use walls::{Wall, WallContact, WallShape};
