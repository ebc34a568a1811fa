//! The sphere held in an unbounded stream (issue 21): the `towed` kind with `unbounded = true`
//! runs through `settle run` with its sphere held in the stream, and the stability step limit
//! runs the same sphere stably at CFL numbers near a hundred; a sphere falling on a grid that
//! follows it (`[frame]`) moves as on a grid at rest.

mod common;

use common::{read_csv, run_case};
use settle::config::{Case, Input};
use settle::simulation::Simulation;
use std::f64::consts::PI;

/// Re `reynolds` at 8 cells per diameter with the far field 4 d away (44³ cells), for
/// `duration` d/U.
fn unbounded(reynolds: f64, duration: f64) -> String {
    format!("kind = \"towed\"\n[towed]\nreynolds = {reynolds}\nunbounded = true\nfar_field = 4\nduration = {duration}\n[output]\nseries_every = 1\n")
}

/// The resolved `case` run for 30 steps (instead of its `end_time` line) at the stability limit.
fn thirty_stability_steps(case: &str, end_time: &str) -> String {
    let resolved = Input::from_toml(case, "case").unwrap().to_toml();
    let text = resolved.replacen(end_time, "steps = 30\n", 1).replacen(
        "step_limit = \"cfl\"",
        "step_limit = \"stability\"",
        1,
    );
    assert!(text.contains("steps = 30\n") && text.contains("step_limit = \"stability\""));
    text
}

/// The column of `name` in a CSV's header.
fn column(header: &[String], name: &str) -> usize {
    header.iter().position(|h| h == name).unwrap()
}

/// At Re 1 after 2 d/U from an impulsive start: the sphere stays where it is held, the stream
/// pushes it along x with more than the Stokes drag 3πμdU (inertia, the start and the far field
/// 4 d away all add to it), and nothing across it beyond the markers' asymmetry.
#[test]
fn an_unbounded_towed_sphere_is_held_in_the_stream_and_dragged_along_it() {
    let dir = tempfile::tempdir().unwrap();
    run_case(dir.path(), "held", &unbounded(1.0, 2.0));
    let (header, rows) = read_csv(&dir.path().join("held/particles.csv"));
    let last = rows.last().unwrap();
    let x = column(&header, "x");
    assert_eq!(&last[x..x + 3], &[0.04, 0.04, 0.04], "held at the centre");
    let fx = column(&header, "fx");
    let (d, u, mu) = (0.01, 0.1, 1000.0 * 0.1 * 0.01);
    let stokes = 3.0 * PI * mu * d * u;
    assert!(last[fx] > stokes, "F = {} N, Stokes {stokes} N", last[fx]);
    assert!(
        last[fx + 1].abs() < 1e-2 * last[fx] && last[fx + 2].abs() < 1e-2 * last[fx],
        "lateral forces {} and {} N against {} N",
        last[fx + 1],
        last[fx + 2],
        last[fx]
    );
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("held/summary.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(summary["inputs"]["towing_speed"], 0.1);
}

/// Re 0.1: at the stability step limit, Δt = ν/|U|², the CFL number of each step is about
/// ν/(Uh) = 80 (above 50 here, where the CFL step's is 0.5),
/// and over 30 such steps the flow stays the disturbed stream of its first step: its kinetic
/// energy within 1 % of that step's (an unstable mode would grow without bound; the wake's
/// adjustment changes it by 0.15 % in a 12 d box).
#[test]
fn the_stability_step_limit_holds_a_sphere_in_a_creeping_stream_at_cfl_numbers_near_a_hundred() {
    let dir = tempfile::tempdir().unwrap();
    let text = thirty_stability_steps(&unbounded(0.1, 40.0), "end_time = 4.0\n");
    run_case(dir.path(), "creeping", &text);
    let (header, rows) = read_csv(&dir.path().join("creeping/timeseries.csv"));
    let (cfl, energy) = (column(&header, "cfl"), column(&header, "kinetic_energy"));
    assert_eq!(rows.len(), 30);
    let first = rows[0][energy];
    for row in &rows {
        assert!(row[cfl] > 50.0, "CFL number {}", row[cfl]);
        assert!(
            (row[energy] / first - 1.0).abs() < 0.01,
            "kinetic energy {} J against the first step's {first} J",
            row[energy]
        );
    }
}

/// A Bingham sphere (Bi 10, Re 0.1) started in an unbounded stream (issue 21): the first step's
/// viscosity, lagged from the uniform stream alone, is the plateau's everywhere, and the next
/// step's, a thousand times lower at the sphere, used to meet that step's pressure and forces
/// and blow the flow up to 40 U within two steps. Iterated on its own midpoint, the first step
/// starts the flow it should: for 0.5 d/U in CFL steps the kinetic energy stays within 2 % of
/// the stream's and the steps do not collapse, every viscous solve converged.
#[test]
fn a_yield_stress_sphere_started_in_an_unbounded_stream_stays_bounded() {
    let dir = tempfile::tempdir().unwrap();
    let text = unbounded(0.1, 0.5).replacen(
        "unbounded = true",
        "unbounded = true\nbingham = 10.0\nstep_limit = \"cfl\"",
        1,
    );
    run_case(dir.path(), "bingham", &text);
    let (header, rows) = read_csv(&dir.path().join("bingham/timeseries.csv"));
    let (energy, dt, converged) = (
        column(&header, "kinetic_energy"),
        column(&header, "dt"),
        column(&header, "viscous_converged"),
    );
    let first = &rows[0];
    for row in &rows {
        assert!(
            (row[energy] / first[energy] - 1.0).abs() < 0.02,
            "kinetic energy {} J at step {} against {} J at the first",
            row[energy],
            row[0],
            first[energy]
        );
        assert_eq!(row[converged], 1.0, "step {}", row[0]);
    }
    // The last step is cut to the end time; the one before is the flow's.
    let before_last = &rows[rows.len() - 2];
    assert!(
        before_last[dt] > 0.5 * first[dt],
        "the step fell from {} s to {} s",
        first[dt],
        before_last[dt]
    );
}

/// At the stability limit a Herschel–Bulkley sphere's drag rises to its steady value step by
/// step. It alternated (±5 % between successive steps at step 20, then a cycle of ±0.4 % that
/// never decayed) while the immersed forcing took the diagonal blocks' V-cycle as its response
/// unscaled (`fluid::coupled_viscous::RESPONSE_SCALE`).
#[test]
fn a_yield_stress_sphere_held_at_the_stability_limit_approaches_its_drag_without_alternating() {
    let dir = tempfile::tempdir().unwrap();
    let case = unbounded(0.1, 1000.0).replacen(
        "unbounded = true",
        "unbounded = true\nbingham = 10.0\nflow_index = 0.6",
        1,
    );
    let text = thirty_stability_steps(&case, "end_time = 100.0\n");
    run_case(dir.path(), "hb", &text);
    let (header, rows) = read_csv(&dir.path().join("hb/particles.csv"));
    let fx = column(&header, "fx");
    let drag: Vec<f64> = rows.iter().map(|row| row[fx]).collect();
    assert_eq!(drag.len(), 30);
    let changes: Vec<f64> = drag.windows(2).map(|w| w[1] - w[0]).collect();
    // From step 5 on (the first four adjust the stream to the sphere: 1.70, 1.99, 1.44,
    // 1.43 N), no alternation larger than 1e-3 of the drag; the approach may wiggle by less.
    for (k, pair) in changes.windows(2).enumerate().skip(4) {
        let least = pair[0].abs().min(pair[1].abs());
        assert!(
            pair[0] * pair[1] >= 0.0 || least < 1e-3 * drag[k + 1],
            "the drag went {} → {} → {} N at steps {}–{}",
            drag[k],
            drag[k + 1],
            drag[k + 2],
            k + 1,
            k + 3
        );
    }
}

/// A sphere of density ratio 2 released from rest at Ga 100 with its far field 3 d away
/// (36³ cells at 8 cells per diameter): the resolved case on a grid that follows it, and the
/// same case on a grid at rest.
fn released_in_and_out_of_its_frame() -> (Case, Case) {
    let text = "kind = \"settling-column\"\n[settling]\ndensity_ratio = 2.0\ngalileo = 100.0\nunbounded = true\nfar_field = 3\n";
    let Input::Coupled(frame) = Input::from_toml(text, "frame").unwrap() else {
        panic!("a coupled case");
    };
    let lab_text = frame
        .to_toml()
        .split("\n[terminal]")
        .next()
        .unwrap()
        .replacen("kind = \"settling-column\"\n", "", 1)
        .replacen("[frame]\nfollow = 0\n", "", 1);
    assert!(!lab_text.contains("[frame]") && !lab_text.contains("kind ="));
    let Input::Coupled(lab) = Input::from_toml(&lab_text, "lab").unwrap() else {
        panic!("a coupled case");
    };
    (*frame, *lab)
}

/// The sphere's frame is the lab seen from the sphere: released from rest, a sphere on a grid
/// that follows it accelerates as the same sphere on a grid at rest. Over 80 steps of 1 ms
/// (to 0.15 m/s, Re ≈ 50) the lab's sphere crosses about 6 cells and the frame's stays where
/// it started on its grid (within 0.01 h: the half step's velocity change). Their velocities
/// agree within 1 %: the two differ as a moving and a fixed immersed boundary do (the moving
/// one's time-step error is 0.3–0.7 % at τ/20, docs/VALIDATION.md; here 0.35 % at step 60).
/// With the advection not taken relative to the grid the frame's sphere is 1.2 % slow by step
/// 60 and the test fails at step 57 (checked).
#[test]
fn a_sphere_falling_on_a_grid_that_follows_it_accelerates_as_on_a_grid_at_rest() {
    let (frame_case, lab_case) = released_in_and_out_of_its_frame();
    let (mut frame, mut lab) = (Simulation::new(&frame_case), Simulation::new(&lab_case));
    let (h, home) = (frame_case.grid.spacing[0], frame_case.particles[0].position);
    let dt = 1e-3;
    for step in 1..=80 {
        frame.step(dt);
        lab.step(dt);
        let (falling, at_rest) = (&frame.particles[0], &lab.particles[0]);
        let ratio = falling.velocity.z / at_rest.velocity.z;
        assert!(
            (ratio - 1.0).abs() < 0.01,
            "step {step}: {} m/s in the frame, {} m/s in the lab",
            falling.velocity.z,
            at_rest.velocity.z
        );
        let off_home = (falling.position - home).norm() / h;
        assert!(off_home < 0.01, "step {step}: {off_home} h from home");
    }
    let travel = frame.frame().unwrap().travel.z / h;
    let lab_travel = (lab.particles[0].position.z - home.z) / h;
    assert!(lab_travel < -5.0, "the lab's sphere fell {lab_travel} h");
    assert!(
        (travel / lab_travel - 1.0).abs() < 0.01,
        "the grid travelled {travel} h, the lab's sphere {lab_travel} h"
    );
}

/// The summary of the run `name` in `dir`.
fn summary(dir: &std::path::Path, name: &str) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join(name).join("summary.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

/// A Newtonian sphere of density ratio 2 settles at Galileo number `galileo` through unbounded
/// fluid on a grid that follows it (far field 10 d, 8 cells per diameter, `window` relaxation
/// times of steady velocity); then the same sphere is held in a stream at the Re it settled at,
/// on the same grid. Returns Re and both C_d (settling, towed).
fn settling_and_towed_in_the_same_far_field(galileo: f64, window: f64) -> (f64, f64, f64) {
    let dir = tempfile::tempdir().unwrap();
    let falling = format!("kind = \"settling-column\"\n[settling]\ndensity_ratio = 2.0\ngalileo = {galileo}\nunbounded = true\nfar_field = 10\nduration = 600\n[terminal]\nwindow = {window}\n[output]\nseries_every = 10\n");
    run_case(dir.path(), "falling", &falling);
    let settled = summary(dir.path(), "falling");
    assert_eq!(settled["status"], "steady", "{settled}");
    let re = settled["groups"]["re"].as_f64().unwrap();
    let towed = format!("kind = \"towed\"\n[towed]\nreynolds = {re}\nunbounded = true\nfar_field = 10\nduration = 200\n[output]\nseries_every = 10\n");
    run_case(dir.path(), "towed", &towed);
    let held = summary(dir.path(), "towed");
    assert_eq!(held["status"], "steady", "{held}");
    let cd = |s: &serde_json::Value| s["groups"]["cd"].as_f64().unwrap();
    eprintln!(
        "Ga {galileo}: Re {re}, C_d settling {}, towed {}",
        cd(&settled),
        cd(&held)
    );
    (re, cd(&settled), cd(&held))
}

/// Issue 21's validation of the sphere's frame: a sphere settling in its frame has the drag of
/// the sphere towed at its Reynolds number, within 1 %, at Ga 10 (Re ≈ 2) and Ga 100
/// (Re ≈ 90, a steady axisymmetric wake): the same flow seen from the sphere (Galilean
/// invariance), on the same grid and far field. Long (tens of minutes on two cores; measured
/// figures in docs/VALIDATION.md): `cargo test --release --test unbounded_sphere -- --ignored
/// settling_in_its_frame`.
#[test]
#[ignore]
fn a_sphere_settling_in_its_frame_has_the_drag_of_the_sphere_towed_at_its_re() {
    for (galileo, window) in [(10.0, 20.0), (100.0, 5.0)] {
        let (re, settling, towed) = settling_and_towed_in_the_same_far_field(galileo, window);
        assert!(
            (settling / towed - 1.0).abs() < 0.01,
            "Ga {galileo}, Re {re}: C_d {settling} settling against {towed} towed"
        );
    }
}
