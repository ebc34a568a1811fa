//! Named validation cases: each runs the solver on a published or analytic problem and compares
//! one measured figure with the reference value. `settle verify` prints them; the integration
//! tests in `tests/` call the same functions and assert the same criteria.

mod bingham_sphere;
mod cavity;
mod channel;
mod held_sphere;
mod multigrid;
mod settling;
mod taylor_green;
mod unbounded_sphere;
mod wall_rebound;
mod yield_stress;
mod zick_homsy;

pub use bingham_sphere::bingham_unbounded_bound;
pub use cavity::{ghia_re1000_centreline, ghia_re100_centreline, GHIA_RE1000_U, GHIA_RE100_U};
pub use channel::{
    couette_profile, couette_stretched_profile, free_slip_half_channel, poiseuille_profile,
    poiseuille_stretched_order,
};
pub use held_sphere::{
    clift_grace_weber, clift_grace_weber_re100, clift_grace_weber_re20, held_sphere_box_size,
    HeldDrag, HeldSphere,
};
pub use multigrid::{
    multigrid_neumann_64, multigrid_periodic_64, multigrid_stretched_64, projection_divergence,
};
pub use settling::{
    shear_sphere_rotation, shear_spin_ratio, ten_cate, ten_cate_case, ten_cate_case_outcome,
    ten_cate_e1_peak_velocity, ten_cate_e4_peak_velocity, Settling, TenCate, TEN_CATE_E1,
    TEN_CATE_E4,
};
pub use taylor_green::{
    taylor_green_spatial_order, taylor_green_stretched_coupled, taylor_green_stretched_order,
    taylor_green_temporal_order,
};
pub use unbounded_sphere::{
    clift_grace_weber_unbounded, observed_order, oseen_unbounded_re01, unbounded_sphere_resolution,
    UnboundedDrag, UnboundedSphere,
};
pub use wall_rebound::{
    gondret, gondret_case, gondret_rebound, gondret_st_100_rebound, gondret_st_150_rebound,
    gondret_st_25_rebound, gondret_st_50_rebound, gondret_st_5_no_rebound, legendre_restitution,
    Approach, Rebound, GONDRET_ST_100, GONDRET_ST_150, GONDRET_ST_25, GONDRET_ST_5, GONDRET_ST_50,
    NO_REBOUND_RISE, REBOUND_TOLERANCE,
};
pub use yield_stress::{
    bingham_arrest_and_startup, bingham_contrast_1e6, bingham_couette_linear, hb_poiseuille,
    hb_poiseuille_flow_rate, hb_poiseuille_plug_width, hb_poiseuille_profile,
    hb_poiseuille_stretched, hb_regularisation_error, power_law_poiseuille_order,
    power_law_poiseuille_stretched_order, steady_channel, HbErrors, HbPoiseuille,
};

pub use zick_homsy::{
    array_drag, zick_homsy_case, zick_homsy_k_phi_0027, zick_homsy_k_phi_0125,
    zick_homsy_k_phi_0343, zick_homsy_resolution, zick_homsy_viscous_number, ArrayDrag,
    VISCOUS_NUMBER, ZICK_HOMSY,
};

use serde::Serialize;

/// The result of one validation case.
#[derive(Debug, Clone, Serialize)]
pub struct Outcome {
    /// Case name.
    pub name: String,
    /// What was measured, with its unit or normalisation.
    pub quantity: String,
    pub measured: f64,
    /// The published (or analytic, or required) value it is compared with.
    pub reference: f64,
    /// |measured − reference|, in the quantity's units (or relative, when `quantity` says so).
    pub error: f64,
    /// The pass criterion in words.
    pub criterion: String,
    pub passed: bool,
    /// Where the reference comes from.
    pub source: String,
    /// Extra figures (per-resolution errors, iteration counts).
    pub detail: String,
    /// Wall time of the case [s].
    pub seconds: f64,
    /// A measured curve behind the figure (a settling history), written by `--curves`.
    #[serde(skip)]
    pub curve: Option<Curve>,
}

/// A table of measured values: named columns, one row per sample.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    pub columns: Vec<&'static str>,
    pub rows: Vec<Vec<f64>>,
}

impl Curve {
    /// The table as CSV, values in full precision.
    pub fn to_csv(&self) -> String {
        let mut text = self.columns.join(",");
        text.push('\n');
        for row in &self.rows {
            let cells: Vec<String> = row.iter().map(|v| format!("{v:e}")).collect();
            text.push_str(&cells.join(","));
            text.push('\n');
        }
        text
    }
}

/// A registered case.
pub struct Case {
    pub name: &'static str,
    /// Quick cases together run in well under a minute.
    pub quick: bool,
    pub summary: &'static str,
    pub run: fn() -> Outcome,
}

/// Every validation case, in the order `settle verify` runs them.
pub fn registry() -> Vec<Case> {
    vec![
        Case {
            name: "multigrid_periodic_64",
            quick: true,
            summary: "V-cycle residual reduction, 64³ periodic Poisson, random rhs (≤ 0.15)",
            run: multigrid_periodic_64,
        },
        Case {
            name: "multigrid_neumann_64",
            quick: true,
            summary: "V-cycle residual reduction, 64³ all-Neumann Poisson, random rhs (≤ 0.15)",
            run: multigrid_neumann_64,
        },
        Case {
            name: "multigrid_stretched_64",
            quick: true,
            summary: "V-cycle residual reduction, 64³ all-Neumann Poisson stretched by 1.1 along every axis (≤ 0.15)",
            run: multigrid_stretched_64,
        },
        Case {
            name: "projection_divergence",
            quick: true,
            summary: "max|∇·u|Δt after projecting a random 64³ field between walls (≤ 1e-10)",
            run: projection_divergence,
        },
        Case {
            name: "taylor_green_spatial_order",
            quick: true,
            summary: "Taylor–Green vortex, observed spatial order on 16², 32², 64² (≥ 1.9)",
            run: taylor_green_spatial_order,
        },
        Case {
            name: "taylor_green_stretched_order",
            quick: true,
            summary: "Taylor–Green vortex on grids stretched by 1.1 (16²), observed spatial order 32² → 64² (≥ 1.9)",
            run: taylor_green_stretched_order,
        },
        Case {
            name: "taylor_green_stretched_coupled",
            quick: true,
            summary: "Taylor–Green vortex on the stretched grids through the coupled variable-viscosity solve: order 32² → 64² (≥ 1.9), within 1 % of the constant-viscosity solve",
            run: taylor_green_stretched_coupled,
        },
        Case {
            name: "taylor_green_temporal_order",
            quick: true,
            summary: "Taylor–Green vortex, observed temporal order, Δt halved 3 times (≥ 1.8)",
            run: taylor_green_temporal_order,
        },
        Case {
            name: "poiseuille_profile",
            quick: true,
            summary: "plane Poiseuille flow, 16 cells across, max error vs parabola (≤ 0.1 %)",
            run: poiseuille_profile,
        },
        Case {
            name: "couette_profile",
            quick: true,
            summary: "plane Couette flow, 16 cells across, max error vs linear profile (≤ 0.1 %)",
            run: couette_profile,
        },
        Case {
            name: "poiseuille_stretched_order",
            quick: true,
            summary: "plane Poiseuille flow stretched by 1.1 towards the walls (16 cells), observed order over 16, 32, 64 (≥ 1.9)",
            run: poiseuille_stretched_order,
        },
        Case {
            name: "couette_stretched_profile",
            quick: true,
            summary: "plane Couette flow on the same stretched grids, linear profile to round-off (≤ 1e-10)",
            run: couette_stretched_profile,
        },
        Case {
            name: "free_slip_half_channel",
            quick: true,
            summary: "half channel with a free-slip plane, max error vs parabola (≤ 0.1 %)",
            run: free_slip_half_channel,
        },
        Case {
            name: "hb_poiseuille_profile",
            quick: true,
            summary: "HB plane Poiseuille, n = 0.5, 1, 1.5, plug 0.2, 0.5, 32 cells (≤ 1 %)",
            run: hb_poiseuille_profile,
        },
        Case {
            name: "hb_poiseuille_plug_width",
            quick: true,
            summary: "HB plane Poiseuille, plug half-width from |τ| > τ_y (within one cell)",
            run: hb_poiseuille_plug_width,
        },
        Case {
            name: "hb_poiseuille_flow_rate",
            quick: true,
            summary: "HB plane Poiseuille, flow rate of the six cases (≤ 1 %)",
            run: hb_poiseuille_flow_rate,
        },
        Case {
            name: "power_law_poiseuille_order",
            quick: true,
            summary: "power-law (n = 0.5) Poiseuille, observed order 32 → 128 cells (≥ 1.8)",
            run: power_law_poiseuille_order,
        },
        Case {
            name: "hb_poiseuille_stretched",
            quick: true,
            summary: "HB plane Poiseuille, the six cases on channels stretched towards the walls, 32 cells across (≤ 1 %, plug within one cell)",
            run: hb_poiseuille_stretched,
        },
        Case {
            name: "power_law_poiseuille_stretched_order",
            quick: true,
            summary: "power-law (n = 0.5) Poiseuille on channels stretched towards the walls, observed order 32 → 64 cells (≥ 1.9)",
            run: power_law_poiseuille_stretched_order,
        },
        Case {
            name: "bingham_couette_linear",
            quick: true,
            summary: "Bingham plane Couette flow: linear profile, every cell yielded",
            run: bingham_couette_linear,
        },
        Case {
            name: "bingham_arrest_and_startup",
            quick: true,
            summary: "Bingham channel at rest: unyielded and creeping below τ_y, flows above it",
            run: bingham_arrest_and_startup,
        },
        Case {
            name: "bingham_contrast_1e6",
            quick: false,
            summary: "3-D Bingham channel, viscosity contrast > 1e6: steady, ≤ 100 CG per step",
            run: bingham_contrast_1e6,
        },
        Case {
            name: "hb_regularisation_error",
            quick: false,
            summary: "Bingham Poiseuille regularisation error vs §5.4 table (within 20 %)",
            run: hb_regularisation_error,
        },
        Case {
            name: "ghia_re100_centreline",
            quick: false,
            summary: "lid-driven cavity Re 100, 128², u on x = 0.5 vs Ghia et al. 1982 (≤ 0.02)",
            run: ghia_re100_centreline,
        },
        Case {
            name: "ghia_re1000_centreline",
            quick: false,
            summary: "lid-driven cavity Re 1000, 128², u on x = 0.5 vs Ghia et al. 1982 (≤ 0.02)",
            run: ghia_re1000_centreline,
        },
        Case {
            name: "zick_homsy_k_phi_0027",
            quick: false,
            summary: "Stokes drag of a simple-cubic array, φ = 0.027, 64³ (K within 2 %)",
            run: zick_homsy_k_phi_0027,
        },
        Case {
            name: "zick_homsy_k_phi_0125",
            quick: false,
            summary: "Stokes drag of a simple-cubic array, φ = 0.125, 32³ (K within 2 %)",
            run: zick_homsy_k_phi_0125,
        },
        Case {
            name: "zick_homsy_k_phi_0343",
            quick: false,
            summary: "Stokes drag of a simple-cubic array, φ = 0.343, 32³ (K within 5 %)",
            run: zick_homsy_k_phi_0343,
        },
        Case {
            name: "zick_homsy_resolution",
            quick: false,
            summary: "array drag error falls with d/h, φ = 0.125, 16³ and 32³",
            run: zick_homsy_resolution,
        },
        Case {
            name: "zick_homsy_viscous_number",
            quick: false,
            summary: "array drag at νΔt/h² = 1, 10, 100 against 2, φ = 0.125, 16³ (within 0.3 %)",
            run: zick_homsy_viscous_number,
        },
        Case {
            name: "ten_cate_e1_peak_velocity",
            quick: false,
            summary: "sphere settling in a box, ten Cate E1 (Re 1.5), d/h = 24 (u_max within 3 %)",
            run: ten_cate_e1_peak_velocity,
        },
        Case {
            name: "ten_cate_e4_peak_velocity",
            quick: false,
            summary: "sphere settling in a box, ten Cate E4 (Re 32), d/h = 24 (u_max within 3 %)",
            run: ten_cate_e4_peak_velocity,
        },
        Case {
            name: "gondret_st_25_rebound",
            quick: false,
            summary: "steel sphere onto a wall in oil, St 25, d/h = 8, Δt 25 µs (e_wet within 0.1 of 0.97 exp(−35/St))",
            run: gondret_st_25_rebound,
        },
        Case {
            name: "gondret_st_50_rebound",
            quick: false,
            summary: "steel sphere onto a wall in oil, St 50, d/h = 8, Δt 25 µs (e_wet within 0.1 of 0.97 exp(−35/St))",
            run: gondret_st_50_rebound,
        },
        Case {
            name: "gondret_st_100_rebound",
            quick: false,
            summary: "steel sphere onto a wall in oil, St 100, d/h = 8, Δt 25 µs (e_wet within 0.1 of 0.97 exp(−35/St))",
            run: gondret_st_100_rebound,
        },
        Case {
            name: "gondret_st_150_rebound",
            quick: false,
            summary: "steel sphere onto a wall in oil, St 150, d/h = 8, Δt 25 µs (e_wet within 0.1 of 0.97 exp(−35/St))",
            run: gondret_st_150_rebound,
        },
        Case {
            name: "gondret_st_5_no_rebound",
            quick: false,
            summary: "steel sphere onto a wall in oil, St 5.2, d/h = 8 (no rebound)",
            run: gondret_st_5_no_rebound,
        },
        Case {
            name: "clift_grace_weber_re20",
            quick: false,
            summary: "sphere held in a stream, Re 20, d/h = 16, 16d × 16d × 16d (C_d within 3 %)",
            run: clift_grace_weber_re20,
        },
        Case {
            name: "clift_grace_weber_re100",
            quick: false,
            summary: "sphere held in a stream, Re 100, d/h = 16, 16d × 8d × 8d (C_d within 3 %)",
            run: clift_grace_weber_re100,
        },
        Case {
            name: "held_sphere_box_size",
            quick: false,
            summary: "held sphere, Re 20 and 100, d/h = 8: C_d against the box width, length, inflow (≤ 1 %)",
            run: held_sphere_box_size,
        },
        Case {
            name: "oseen_unbounded_re01",
            quick: false,
            summary: "creeping sphere towed at Re 0.1 in an unbounded stream at the stability step limit (d/h 16, far field 25, 50, 100 d): X = F/(3πμdU) at 100 d within 1 % of Oseen's 1 + 3Re/16",
            run: oseen_unbounded_re01,
        },
        Case {
            name: "clift_grace_weber_unbounded",
            quick: false,
            summary: "C_d of a sphere held in an unbounded stream at Re 1, 10, 20, 100 (d/h 16, far field 25 d, stability step limit) within 1.5 % of Clift–Grace–Weber",
            run: clift_grace_weber_unbounded,
        },
        Case {
            name: "bingham_unbounded_bound",
            quick: false,
            summary: "creeping sphere towed through a Bingham fluid in an unbounded stream at Bi 1, 10, 100, 1000 (Re 0.01, d/h 8, stability step limit): X above Beris' rigorous bound 0.98 (1 + 1.1655 Bi), plastic drag extrapolated within 5 % of 13.99",
            run: bingham_sphere::bingham_unbounded_bound_dh8,
        },
        Case {
            name: "bingham_plastic_drag_resolution",
            quick: false,
            summary: "the Bingham sphere's plastic drag extrapolated from Bi 10, 100, 1000 (Re 0.01, stability step limit) at d/h 8, 16, 32, its observed order, and its limit h → 0 within 5 % of Beris' 13.99",
            run: bingham_sphere::bingham_plastic_drag_resolution,
        },
        Case {
            name: "unbounded_sphere_resolution",
            quick: false,
            summary: "C_d of the unbounded sphere at Re 10 on d/h = 12, 16, 24 (stability step limit): observed order (≥ 1)",
            run: unbounded_sphere_resolution,
        },
        Case {
            name: "shear_sphere_rotation",
            quick: false,
            summary: "free neutrally buoyant sphere in Stokes shear turns at γ̇/2 (within 2 %)",
            run: shear_sphere_rotation,
        },
    ]
}

/// The `[domain]` and `[boundary]` tables of a box of `size` [m] in `cells`, walls all round.
pub(crate) fn closed_box(size: [f64; 3], cells: [usize; 3]) -> String {
    let mut text = format!(
        "[domain]\nsize = [{}, {}, {}]\ncells = [{}, {}, {}]\n[boundary]\n",
        size[0], size[1], size[2], cells[0], cells[1], cells[2]
    );
    for axis in ["x", "y", "z"] {
        text.push_str(&format!("{axis}_min = \"wall\"\n{axis}_max = \"wall\"\n"));
    }
    text
}

/// A random number in $[-\tfrac12, \tfrac12)$ from a seeded, platform-independent generator.
pub(crate) fn uniform(rng: &mut rand_chacha::ChaCha8Rng) -> f64 {
    use rand_chacha::rand_core::RngCore;
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64) - 0.5
}
