//! Synthetic datasets for the fitting tests: spheres in Herschel–Bulkley fluids given by their
//! groups (Ga, Y, n, φ at ρ_p/ρ_f = 2, d = 1 cm, g = 9.81 m/s²), settled by a known law, with
//! seeded log-normal noise on U, written in the dataset's CSV layout (data/README.md).

use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;
use settle::fit::{Balance, Fluid, Model, Observation, Prediction, Row, Sphere};
use std::collections::BTreeMap;
use std::f64::consts::PI;

pub const RHO_F: f64 = 1000.0;
pub const RHO_P: f64 = 2000.0;
pub const D: f64 = 0.01;
pub const G: f64 = 9.81;

/// One case's groups.
#[derive(Debug, Clone, Copy)]
pub struct Groups {
    pub ga: f64,
    pub y: f64,
    pub n: f64,
    pub phi: f64,
}

/// Every combination of the given values.
pub fn design(ga: &[f64], y: &[f64], n: &[f64], phi: &[f64]) -> Vec<Groups> {
    let mut out = Vec::new();
    for &ga in ga {
        for &y in y {
            for &n in n {
                for &phi in phi {
                    out.push(Groups { ga, y, n, phi });
                }
            }
        }
    }
    out
}

/// The row of a case (observation to be filled in).
pub fn row(g: Groups) -> Row {
    let delta = RHO_P - RHO_F;
    let u_g = (delta / RHO_F * G * D).sqrt();
    let consistency = RHO_F * u_g.powf(2.0 - g.n) * D.powf(g.n) / g.ga;
    let weight = (1.0 - g.phi) * delta * G * PI * D.powi(3) / 6.0;
    Row {
        line: 0,
        case_id: String::new(),
        sphere: Sphere {
            fluid: Fluid {
                density: RHO_F,
                yield_stress: g.y * delta * G * D,
                consistency,
                flow_index: g.n,
            },
            diameter: D,
            yield_number: g.y,
            volume_fraction: g.phi,
        },
        weight,
        suspension: g.phi > 0.0,
        particle_density: Some(RHO_P),
        gravity: Some(G),
        observation: Observation::Arrested,
        fields: BTreeMap::new(),
    }
}

/// A standard normal deviate (Box–Muller).
fn normal(rng: &mut ChaCha8Rng) -> f64 {
    let uniform = |rng: &mut ChaCha8Rng| (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
    let (a, b) = (uniform(rng).max(1e-300), uniform(rng));
    (-2.0 * a.ln()).sqrt() * (2.0 * PI * b).cos()
}

/// The CSV of `cases` settled by `model` at `theta`, with noise of standard deviation `sigma`
/// in ln U from `seed`; `stderr`: whether rows report `velocity_stderr` (= σ U).
pub fn csv(
    model: &dyn Model,
    theta: &[f64],
    cases: &[Groups],
    sigma: f64,
    seed: u64,
    stderr: bool,
) -> String {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut text = String::from(
        "case_id,status,kind,fluid_density,yield_stress,consistency,flow_index,diameter,particle_density,gravity,volume_fraction,y,drag,velocity,velocity_stderr\n",
    );
    for (i, &g) in cases.iter().enumerate() {
        let r = row(g);
        let kind = if r.suspension {
            "suspension"
        } else {
            "settling-column"
        };
        let (status, velocity) = match model.predict(&r, theta) {
            Prediction::Settling(Balance::Settles { velocity, .. }) => {
                ("steady", Some(velocity * (sigma * normal(&mut rng)).exp()))
            }
            Prediction::Settling(Balance::Arrested { .. }) => ("arrested", None),
            other => panic!("case {i}: {other:?}"),
        };
        let f = r.sphere.fluid;
        text += &format!(
            "{i:016x},{status},{kind},{},{},{},{},{},{},{},{},{},{},{},{}\n",
            f.density,
            f.yield_stress,
            f.consistency,
            f.flow_index,
            D,
            RHO_P,
            G,
            g.phi,
            g.y,
            r.weight,
            velocity.map_or(String::new(), |u| u.to_string()),
            match (stderr, velocity) {
                (true, Some(u)) => (sigma * u).to_string(),
                _ => String::new(),
            }
        );
    }
    text
}
