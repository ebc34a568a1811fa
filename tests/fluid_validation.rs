//! Validation of the fluid solver against analytic and published solutions (issue 2). Each test
//! runs the `settle verify` case of the same name and asserts its published criterion.

use settle::verify;

fn check(outcome: verify::Outcome) {
    println!(
        "{}: measured {:.6e}, reference {:.6e}, criterion {} — {}",
        outcome.name, outcome.measured, outcome.reference, outcome.criterion, outcome.detail
    );
    assert!(outcome.passed, "{} failed: {:?}", outcome.name, outcome);
}

/// Taylor–Green vortex (VALIDATION.md §5.3): observed spatial order ≥ 1.9.
#[test]
fn taylor_green_spatial_order() {
    let outcome = verify::taylor_green_spatial_order();
    assert!(outcome.measured >= 1.9);
    check(outcome);
}

/// Taylor–Green vortex (VALIDATION.md §5.3) on grids stretched along x and y (ratio 1.1 on
/// 16², refined as a smooth mapping): observed spatial order ≥ 1.9 from 32² to 64².
#[test]
fn taylor_green_stretched_order() {
    let outcome = verify::taylor_green_stretched_order();
    assert!(outcome.measured >= 1.9);
    check(outcome);
}

/// Taylor–Green vortex (VALIDATION.md §5.3): observed temporal order ≥ 1.8.
#[test]
fn taylor_green_temporal_order() {
    let outcome = verify::taylor_green_temporal_order();
    assert!(outcome.measured >= 1.8);
    check(outcome);
}

/// Plane Poiseuille flow (VALIDATION.md §5.1, τ_y = 0, n = 1): within 0.1 % at 16 cells across.
#[test]
fn poiseuille_profile() {
    let outcome = verify::poiseuille_profile();
    assert!(outcome.measured <= 1e-3);
    check(outcome);
}

/// Plane Couette flow (moving no-slip wall): linear profile within 0.1 % at 16 cells across.
#[test]
fn couette_profile() {
    let outcome = verify::couette_profile();
    assert!(outcome.measured <= 1e-3);
    check(outcome);
}

/// Plane Poiseuille flow (VALIDATION.md §5.1, Newtonian) on channel grids stretched towards
/// the walls (ratio 1.1 at 16 cells across, refined as a smooth mapping): observed order ≥ 1.9
/// over 16, 32 and 64 cells.
#[test]
fn poiseuille_stretched_order() {
    let outcome = verify::poiseuille_stretched_order();
    assert!(outcome.measured >= 1.9);
    check(outcome);
}

/// Plane Couette flow on the same stretched grids: the linear profile to round-off (1e-10).
#[test]
fn couette_stretched_profile() {
    let outcome = verify::couette_stretched_profile();
    assert!(outcome.measured <= 1e-10);
    check(outcome);
}

/// Half channel with a free-slip plane: parabola within 0.1 % at 16 cells across.
#[test]
fn free_slip_half_channel() {
    let outcome = verify::free_slip_half_channel();
    assert!(outcome.measured <= 1e-3);
    check(outcome);
}

/// Multigrid on a 64³ periodic Poisson problem, random rhs: reduction ≤ 0.15 per V-cycle.
#[test]
fn multigrid_periodic_64() {
    let outcome = verify::multigrid_periodic_64();
    assert!(outcome.measured <= 0.15);
    check(outcome);
}

/// Multigrid on a 64³ all-Neumann Poisson problem, random rhs: reduction ≤ 0.15 per V-cycle.
#[test]
fn multigrid_neumann_64() {
    let outcome = verify::multigrid_neumann_64();
    assert!(outcome.measured <= 0.15);
    check(outcome);
}

/// Multigrid on a 64³ all-Neumann Poisson problem stretched by 1.1 along every axis (cells up
/// to 6.7 times the core's width), random rhs: reduction ≤ 0.15 per V-cycle.
#[test]
fn multigrid_stretched_64() {
    let outcome = verify::multigrid_stretched_64();
    assert!(outcome.measured <= 0.15);
    check(outcome);
}

/// After a projection, max|∇·u| Δt ≤ 1e-10 (unit velocity scale).
#[test]
fn projection_divergence() {
    let outcome = verify::projection_divergence();
    assert!(outcome.measured <= 1e-10);
    check(outcome);
}

/// Lid-driven cavity, Re = 100, 128², against Ghia, Ghia & Shin 1982 Table I: max deviation of
/// u on the vertical centreline below 0.02.
#[test]
fn ghia_re100_centreline() {
    let outcome = verify::ghia_re100_centreline();
    assert!(outcome.measured < 0.02);
    check(outcome);
}

/// Lid-driven cavity, Re = 1000, 128², against Ghia, Ghia & Shin 1982 Table I (long: run with
/// `cargo test --release -- --ignored` or `settle verify ghia_re1000_centreline`).
#[test]
#[ignore = "long: several minutes"]
fn ghia_re1000_centreline() {
    let outcome = verify::ghia_re1000_centreline();
    assert!(outcome.measured < 0.02);
    check(outcome);
}

/// Taylor–Green vortex (VALIDATION.md §5.3) on the stretched grids through the coupled
/// variable-viscosity solve (a power law of index 1): order ≥ 1.9 on 32² → 64², and within 1 %
/// of the constant-viscosity solve's errors on the same grids.
#[test]
fn taylor_green_stretched_coupled() {
    let outcome = verify::taylor_green_stretched_coupled();
    check(outcome);
}
