//! Runs with resolved spheres (issue 4): the per-particle series, the resolved case with its
//! spheres, the clean stop before a contact, a sphere settling in a Bingham fluid with its
//! yielded envelope in the time series, a sphere held in a uniform stream, and the fluid inside
//! a sphere leaving a wall.

mod common;
use common::{read_csv, settle, CONTACTS, SMALL_SETTLING, SMALL_STREAM};
use settle::config::Case;
use settle::simulation::Simulation;

#[test]
fn a_settling_run_writes_the_particle_series_and_its_spheres_in_the_resolved_case() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("settling.toml"), SMALL_SETTLING).unwrap();
    let out = settle(&["run", "settling.toml", "--out", "run"], dir.path());
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (header, rows) = read_csv(&dir.path().join("run/particles.csv"));
    assert_eq!(
        header,
        [
            "step", "time", "particle", "x", "y", "z", "u", "v", "w", "omega_x", "omega_y",
            "omega_z", "fx", "fy", "fz", "tx", "ty", "tz"
        ]
    );
    assert_eq!(rows.len(), 3, "one row per sphere every 2 of 6 steps");
    let last = rows.last().unwrap();
    // Heavier than the fluid: it falls, and the fluid pushes back (buoyancy and drag) with
    // less than its weight while it accelerates.
    let weight = 1500.0 * std::f64::consts::PI * 0.008f64.powi(3) / 6.0 * 9.81;
    assert!(
        last[8] < 0.0 && last[5] < 0.02,
        "w = {}, z = {}",
        last[8],
        last[5]
    );
    assert!(
        last[14] > 0.0 && last[14] < weight,
        "fz = {} N, weight {weight} N",
        last[14]
    );
    let resolved = Case::load(&dir.path().join("run/case.toml")).unwrap();
    let original = Case::from_toml(SMALL_SETTLING, "settling.toml").unwrap();
    assert_eq!(resolved, original);
}

#[test]
fn a_packing_is_written_back_as_its_explicit_spheres() {
    let text = SMALL_SETTLING.replace(
        "[[particles]]\ndiameter = 0.008\ndensity = 1500.0\nposition = [0.012, 0.012, 0.02]\n",
        "[packing]\nseed = 3\nvolume_fraction = 0.08\n[[packing.species]]\ndiameter = 0.008\ndensity = 1500.0\n",
    );
    let case = Case::from_toml(&text, "packed.toml").unwrap();
    assert!(
        case.particles.len() >= 5,
        "{} spheres",
        case.particles.len()
    );
    let again = Case::from_toml(&case.to_toml(), "resolved.toml").unwrap();
    assert_eq!(again, case);
}

#[test]
fn a_sphere_about_to_touch_the_bottom_stops_the_run_with_status_1() {
    let dir = tempfile::tempdir().unwrap();
    let text = SMALL_SETTLING
        .replace(
            "position = [0.012, 0.012, 0.02]",
            "position = [0.012, 0.012, 0.00502]",
        )
        .replace("density = 1500.0", "density = 8000.0")
        .replace("steps = 6", "steps = 400");
    std::fs::write(dir.path().join("falling.toml"), text).unwrap();
    let out = settle(&["run", "falling.toml", "--out", "run"], dir.path());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("from the z_min boundary, closer than one cell"),
        "{stderr}"
    );
    let (_, rows) = read_csv(&dir.path().join("run/particles.csv"));
    let last = rows.last().unwrap();
    assert!(
        last[5] - 0.004 < 0.001,
        "gap at the stop {}",
        last[5] - 0.004
    );
    let index = std::fs::read_to_string(dir.path().join("run/fields.pvd")).unwrap();
    assert!(index.matches("part=\"1\"").count() >= 2, "{index}");
}

/// With `[contacts]` the same sphere lands on the bottom instead of stopping the run: lubrication
/// brakes the last cells of its fall, the Hertz contact holds it, and it ends at rest on the
/// floor. Its deepest overlap is at most a dry Hertz impact's at its fastest speed v: the
/// material's pair overlaps v_ref t_c/2.94 at v_ref = 0.2 m/s, the overlap grows as v^(4/5), and
/// a wall's (twice the effective mass and radius of a pair) is 2^(1/5) times a pair's. At the
/// 0.12 m/s this sphere reaches that is 1.3 % of its radius (measured 1.0–1.05 %, the explicit
/// and the implicit coupling alike).
#[test]
fn a_sphere_with_contacts_lands_on_the_bottom_and_rests_there() {
    let dir = tempfile::tempdir().unwrap();
    let text = SMALL_SETTLING
        .replace(
            "position = [0.012, 0.012, 0.02]",
            "position = [0.012, 0.012, 0.0055]",
        )
        .replace("density = 1500.0", "density = 8000.0\nmaterial = \"steel\"")
        .replace("steps = 6", "end_time = 0.4")
        + CONTACTS;
    std::fs::write(dir.path().join("landing.toml"), text).unwrap();
    let out = settle(&["run", "landing.toml", "--out", "run"], dir.path());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    let (header, rows) = read_csv(&dir.path().join("run/particles.csv"));
    let column = |name: &str| header.iter().position(|h| h == name).unwrap();
    let (z, w) = (column("z"), column("w"));
    let lowest = rows.iter().map(|r| r[z]).fold(f64::INFINITY, f64::min);
    let fastest = rows.iter().map(|r| r[w].abs()).fold(0.0, f64::max);
    let (v_ref, contact_time) = (0.2, 1e-3);
    let hertz = 2f64.powf(0.2) * v_ref * contact_time / 2.94 * (fastest / v_ref).powf(0.8);
    assert!(
        0.004 - lowest < hertz,
        "overlap {} above the dry Hertz impact's {hertz} at {fastest} m/s",
        0.004 - lowest
    );
    let last = rows.last().unwrap();
    assert!(
        (last[z] - 0.004).abs() < 0.004 * 0.01,
        "rests at z = {}",
        last[z]
    );
    assert!(last[w].abs() < 1e-3, "still moving at {} m/s", last[w]);
}

#[test]
fn a_sphere_settling_in_a_bingham_fluid_runs_stably_with_its_yielded_envelope() {
    let dir = tempfile::tempdir().unwrap();
    // Y = τ_y/(Δρ g d) = 0.5/(500 · 9.81 · 0.008) ≈ 0.013, below the critical 0.048: it moves.
    // The steps are held at τ_p ≈ 1e-4 s at the plateau viscosity μ_p + τ_y m = 50 Pa s: at its
    // CFL step (νΔt/h² ≈ 500 there) a sphere released into the unyielded fluid rings for some
    // 20 steps and moves up at the tenth (docs/VALIDATION.md, issue 20).
    let text = SMALL_SETTLING
        .replace(
            "viscosity = 0.05",
            "\n[fluid.rheology]\nmodel = \"bingham\"\nyield_stress = 0.5\nplastic_viscosity = 0.05\nregularisation = \"papanastasiou\"\nexponent = 100.0",
        )
        .replace("steps = 6", "steps = 10\ndt_max = 1e-4");
    let text = text.replace(
        "[fluid]\ndensity = 1000.0\n\n[fluid.rheology]",
        "[fluid]\ndensity = 1000.0\ngravity = [0.0, 0.0, -9.81]\n\n[fluid.rheology]",
    );
    let text = text.replacen("gravity = [0.0, 0.0, -9.81]\n\n[time]", "\n[time]", 1);
    std::fs::write(dir.path().join("bingham.toml"), &text).unwrap();
    let out = settle(&["run", "bingham.toml", "--out", "run"], dir.path());
    assert!(
        out.status.success(),
        "{}\n{text}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (header, rows) = read_csv(&dir.path().join("run/timeseries.csv"));
    let column = |name: &str| header.iter().position(|h| h == name).unwrap();
    let last = rows.last().unwrap();
    let (along, across) = (
        last[column("envelope_along")],
        last[column("envelope_across")],
    );
    let radius = 0.004;
    assert!(
        along > radius && along < 0.016,
        "envelope along gravity {along} m"
    );
    assert!(
        across > radius && across < 0.012,
        "envelope across {across} m"
    );
    assert!(last[column("yielded_volume")] > 0.0);
    let (_, particles) = read_csv(&dir.path().join("run/particles.csv"));
    assert!(particles.iter().all(|r| r.iter().all(|v| v.is_finite())));
    assert!(particles.last().unwrap()[8] < 0.0, "the sphere moves down");
}

#[test]
fn the_bundled_ten_cate_example_is_a_valid_case() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps/examples/ten_cate_e1.toml");
    let case = Case::load(&path).unwrap();
    assert_eq!(case.particles.len(), 1);
    assert!((case.particles[0].diameter / case.grid.spacing[0] - 12.0).abs() < 1e-9);
    assert!(case.contacts.is_some(), "it lands on the bottom");
}

#[test]
fn the_bundled_held_sphere_example_is_the_coarse_clift_grace_weber_case() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("sweeps/examples/held_sphere_re20.toml");
    let case = Case::load(&path).unwrap();
    let stream = case.stream.expect("a stream");
    let p = &case.particles[0];
    let reynolds = case.fluid.density * stream.velocity[0] * p.diameter
        / case.fluid.rheology.constant_viscosity().unwrap();
    assert!((reynolds - 20.0).abs() < 1e-9, "Re = {reynolds}");
    assert!((p.diameter / case.grid.spacing[0] - 8.0).abs() < 1e-9);
}

#[test]
fn the_bundled_far_field_example_holds_its_sphere_at_re_20_in_the_stretched_core() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("sweeps/examples/held_sphere_far_field.toml");
    let case = Case::load(&path).unwrap();
    assert!(!case.grid.is_uniform());
    let stream = case.grid.boundaries[0][0].velocity();
    let p = &case.particles[0];
    let reynolds = case.fluid.density * stream[0] * p.diameter
        / case.fluid.rheology.constant_viscosity().unwrap();
    assert!((reynolds - 20.0).abs() < 1e-9, "Re = {reynolds}");
    assert!((p.diameter / case.grid.spacing[0] - 8.0).abs() < 1e-9);
    for a in 0..3 {
        assert!(case.grid.axes[a].max_ratio() <= 1.1 + 1e-12);
    }
}

#[test]
fn a_sphere_held_in_a_stream_feels_more_than_the_stokes_drag_along_it() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("stream.toml"), SMALL_STREAM).unwrap();
    let out = settle(&["run", "stream.toml", "--out", "run"], dir.path());
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (_, rows) = read_csv(&dir.path().join("run/particles.csv"));
    let last = rows.last().unwrap();
    assert_eq!(&last[3..9], &[0.008, 0.008, 0.008, 0.0, 0.0, 0.0], "held");
    // Confinement (walls 2 d apart) and inertia (Re = 8) only add to 3πμdU.
    let stokes = 3.0 * std::f64::consts::PI * 0.1 * 0.008 * 0.1;
    let (fx, fy, fz) = (last[12], last[13], last[14]);
    assert!(fx > stokes, "fx = {fx} N, Stokes {stokes} N");
    // The Fibonacci markers are not mirror-symmetric: a lateral force of their discretisation.
    assert!(
        fy.abs() < 1e-2 * fx && fz.abs() < 1e-2 * fx,
        "fx = {fx}, fy = {fy}, fz = {fz} N"
    );
    let resolved = Case::load(&dir.path().join("run/case.toml")).unwrap();
    assert_eq!(
        resolved,
        Case::from_toml(SMALL_STREAM, "stream.toml").unwrap()
    );
}

#[test]
fn a_uniform_stream_without_a_body_stays_uniform_through_its_fringe() {
    let end = SMALL_STREAM.find("[[particles]]").unwrap();
    let text = SMALL_STREAM[..end]
        .replace("z_min = \"wall\"", "z_min = \"periodic\"")
        .replace("z_max = \"wall\"", "z_max = \"periodic\"");
    let mut sim = Simulation::new(&Case::from_toml(&text, "stream.toml").unwrap());
    for _ in 0..10 {
        sim.step(0.005);
    }
    let deviation = |c: usize, target: f64| {
        sim.state.velocity[c]
            .data
            .iter()
            .fold(0.0f64, |m, u| m.max((u - target).abs()))
    };
    assert!(deviation(0, 0.1) < 1e-14, "u: {}", deviation(0, 0.1));
    assert!(deviation(1, 0.0) < 1e-14 && deviation(2, 0.0) < 1e-14);
}

/// Galilean invariance: a sphere towed at −U through fluid at rest (`prescribed`) feels the
/// drag of the same sphere held in fluid that starts at +U, in a periodic box (no fringe, no
/// walls, so the two are the same problem seen from two frames). They differ by where the moving
/// sphere sits on the grid: the ratio oscillates by about ±1 % with a period of one cell of
/// travel (measured), so the drags are compared as means over four cells of travel, within 1 %.
/// The towed sphere moves exactly at its velocity.
#[test]
fn a_towed_sphere_feels_the_drag_of_a_held_one_in_the_oncoming_stream() {
    let periodic = SMALL_STREAM
        .replace("z_min = \"wall\"", "z_min = \"periodic\"")
        .replace("z_max = \"wall\"", "z_max = \"periodic\"")
        .replace("cfl = 0.5", "dt = 0.002");
    let end = periodic.find("[stream]").unwrap();
    let body = |motion: &str| {
        format!(
            "{}[[particles]]\ndiameter = 0.008\ndensity = 1000.0\nposition = [0.016, 0.008, 0.008]\n{motion}\n",
            &periodic[..end]
        )
    };
    let mut held = Simulation::new(&Case::from_toml(&body("motion = \"fixed\""), "held").unwrap());
    held.state.velocity[0].fill(0.1);
    held.state.previous_velocity = held.state.velocity.clone();
    let towed_case = body("motion = \"prescribed\"\nvelocity = [-0.1, 0.0, 0.0]");
    let mut towed = Simulation::new(&Case::from_toml(&towed_case, "towed").unwrap());
    // 0.2 mm (a fifth of a cell) per step; the last 20 steps are averaged.
    let (dt, steps, averaged) = (0.002, 60, 20);
    let (mut f_held, mut f_towed) = (nalgebra::Vector3::zeros(), nalgebra::Vector3::zeros());
    for step in 0..steps {
        held.step(dt);
        towed.step(dt);
        if step >= steps - averaged {
            f_held += held.loads[0].force / averaged as f64;
            f_towed += towed.loads[0].force / averaged as f64;
        }
    }
    assert!(f_held.x > 0.0, "drag along the stream: {f_held:?}");
    assert!(
        (f_towed - f_held).norm() < 0.01 * f_held.norm(),
        "held {f_held:?}, towed {f_towed:?}"
    );
    let travelled = 0.016 - towed.particles[0].position.x;
    assert!(
        (travelled - 0.1 * dt * steps as f64).abs() < 1e-12,
        "{travelled}"
    );
}

#[test]
fn the_fluid_inside_a_sphere_leaving_the_floor_moves_with_it() {
    // A sphere 8 cells across lifted off the floor at 0.05 m/s from a gap of 0.2 h. Its
    // markers within 1.5 h of the floor cannot be forced where they are (`ibm::film`): left
    // unforced they open the shell, and the refilling gap draws the fluid inside the sphere
    // out through it (its momentum swings between 0.93 and 1.19 of the rigid body's over
    // these steps). Lifted to the film's edge they close it. Once the impulsive start has
    // rung down (20 steps, to a gap of 0.41 h; the sphere is still in the film until 1.15 h),
    // the fluid inside moves with the sphere within 5 %, the inner integral's own error as
    // the sphere crosses the cells (1–2 %) with a margin.
    let text = SMALL_SETTLING.replace(
        "position = [0.012, 0.012, 0.02]",
        "position = [0.012, 0.012, 0.0042]\nvelocity = [0.0, 0.0, 0.05]\nmotion = \"prescribed\"\nmaterial = \"steel\"",
    ) + CONTACTS;
    let case = Case::from_toml(&text, "leaving").unwrap();
    let mut sim = Simulation::new(&case);
    let rigid = sim.particles[0].volume() * 0.05;
    for step in 1..=40 {
        sim.step(2e-4);
        let p = &sim.particles[0];
        let grid = &sim.solver.grid;
        let (inner, _) =
            settle::ibm::inner_momentum(grid, &sim.state.velocity, &p.position, p.radius());
        let gap = (p.position.z - p.radius()) / grid.spacing[2];
        assert!(
            step < 20 || (inner.z / rigid - 1.0).abs() < 0.05,
            "at a gap of {gap:.2} h the fluid inside has {:.3} of the sphere's momentum",
            inner.z / rigid
        );
    }
}
