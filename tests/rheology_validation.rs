//! Validation of the yield-stress rheology and the coupled viscous solve (issue 3). Each test
//! runs the `settle verify` case of the same name and asserts its criterion; sources are in the
//! case's doc (`../shared/reference/VALIDATION.md` §5.1, §5.2, §5.4).

use settle::rheology::Regularisation;
use settle::verify::{self, HbPoiseuille};

fn check(outcome: verify::Outcome) {
    println!(
        "{}: measured {:.6e}, criterion {} — {}",
        outcome.name, outcome.measured, outcome.criterion, outcome.detail
    );
    assert!(outcome.passed, "{} failed: {:?}", outcome.name, outcome);
}

/// §5.1: profile within 1 % of u_plug for n = 0.5, 1, 1.5 and y0/h = 0.2, 0.5, 32 cells.
#[test]
fn hb_poiseuille_profile() {
    let outcome = verify::hb_poiseuille_profile();
    assert!(outcome.measured <= 0.01);
    check(outcome);
}

/// §5.1: plug half-width from the yielded mask within one cell.
#[test]
fn hb_poiseuille_plug_width() {
    let outcome = verify::hb_poiseuille_plug_width();
    assert!(outcome.measured <= 1.0);
    check(outcome);
}

/// §5.1: flow rate within 1 %.
#[test]
fn hb_poiseuille_flow_rate() {
    let outcome = verify::hb_poiseuille_flow_rate();
    assert!(outcome.measured <= 0.01);
    check(outcome);
}

/// §5.1 with τ_y = 0: power-law Poiseuille converges at second order.
#[test]
fn power_law_poiseuille_order() {
    let outcome = verify::power_law_poiseuille_order();
    assert!(outcome.measured >= 1.8);
    check(outcome);
}

/// §5.2: Bingham Couette flow is linear and yielded everywhere.
#[test]
fn bingham_couette_linear() {
    check(verify::bingham_couette_linear());
}

/// A Bingham fluid below its yield stress stays at the creeping speed, above it flows.
#[test]
fn bingham_arrest_and_startup() {
    check(verify::bingham_arrest_and_startup());
}

/// Viscosity contrast above 10⁶ in 3-D: steady, bounded CG iterations.
#[test]
fn bingham_contrast_1e6() {
    check(verify::bingham_contrast_1e6());
}

/// §5.4: refining the regularisation tenfold cuts the centre-velocity error about tenfold
/// (the error scales as 1/M and μ_p/μ_0), at 128 cells where discretisation is ~3e-5.
#[test]
fn hb_regularisation_error_falls_as_one_over_m() {
    let exact = HbPoiseuille {
        yield_stress: 0.2,
        consistency: 1.0,
        flow_index: 1.0,
    };
    let error = |r| verify::hb_poiseuille(exact, r, 128).centre;
    let papanastasiou =
        [100.0, 1000.0].map(|m| error(Regularisation::Papanastasiou { exponent: m }));
    let bi_viscosity = [100.0, 1000.0].map(|mu0| {
        error(Regularisation::BiViscosity {
            plateau_viscosity: mu0,
        })
    });
    println!("Papanastasiou {papanastasiou:?}, bi-viscosity {bi_viscosity:?}");
    assert!(
        papanastasiou[0] > 0.0 && bi_viscosity[0] > 0.0,
        "the plug moves too fast"
    );
    assert!(papanastasiou[0] / papanastasiou[1] > 8.0);
    assert!(bi_viscosity[0] / bi_viscosity[1] > 8.0);
}

/// §5.4 at 256 cells, every entry of the table within 20 % (about a minute).
#[test]
#[ignore = "long: run with cargo test --release -- --ignored"]
fn hb_regularisation_error() {
    check(verify::hb_regularisation_error());
}

/// The free-slip closure of the coupled solve: a Herschel–Bulkley half channel (wall at y = 0,
/// free-slip symmetry plane at y = h) matches the lower half of the §5.1 profile as closely as the
/// full channel does (n = 0.5, y0/h = 0.2, 16 cells across h).
#[test]
fn hb_half_channel_with_a_free_slip_plane() {
    use settle::grid::Boundary;
    use settle::rheology::{HerschelBulkley, Rheology};
    let exact = HbPoiseuille {
        yield_stress: 0.2,
        consistency: 1.0,
        flow_index: 0.5,
    };
    let law = HerschelBulkley::new(
        0.2,
        1.0,
        0.5,
        Regularisation::Papanastasiou { exponent: 1e4 },
    )
    .unwrap();
    let u_plug = exact.velocity(0.0);
    let run = verify::steady_channel(
        Rheology::HerschelBulkley(law),
        [4, 16, 1],
        1.0,
        Boundary::FreeSlip,
        1.0,
        0.1,
        1e-9 * u_plug,
        20_000,
    );
    let error = (1..=16)
        .map(|j| {
            let eta = run.grid.centre(1, j) - 1.0;
            (run.state.velocity[0].at(1, j, 1) - exact.velocity(eta)).abs() / u_plug
        })
        .fold(0.0, f64::max);
    println!(
        "half channel: max error {error:.3e} after {} steps",
        run.state.step
    );
    let full = verify::hb_poiseuille(exact, Regularisation::Papanastasiou { exponent: 1e4 }, 32);
    assert!(
        error <= 1.05 * full.profile + 1e-6,
        "half {error:.3e}, full {:.3e}",
        full.profile
    );
}

/// §5.1 on channel grids stretched towards the walls (half the cells in the core, growing by
/// 1.049 at 32 cells across): the six Herschel–Bulkley cases within 1 % of u_plug, plug
/// half-width within one cell.
#[test]
fn hb_poiseuille_stretched() {
    check(verify::hb_poiseuille_stretched());
}

/// §5.1 with τ_y = 0 (power law, n = 0.5) on the stretched channels of 16, 32 and 64 cells
/// across (ratios 1.1, 1.049, 1.024): observed order ≥ 1.9 on the finer refinement.
#[test]
fn power_law_poiseuille_stretched_order() {
    check(verify::power_law_poiseuille_stretched_order());
}
