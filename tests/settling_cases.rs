//! Case kinds end to end: dimensionless inputs resolve into a full case that reads back the
//! same, the kinds' rules refuse what they cannot run, and the physics of the terminal state:
//! a Newtonian settling column has the drag of the same sphere towed at its Reynolds number,
//! a Bingham sphere well above the critical yield number (Beris et al. 1985, JFM 158, 219:
//! Y_c = 0.048, `../shared/reference/VALIDATION.md` §4) is reported arrested, and a suspension
//! settles hindered (Richardson & Zaki 1954, §7).

mod common;

use common::{rejected_with, settle};
use settle::config::{Input, DEFAULT_VISCOUS_REDUCTION};
use settle::fluid::StepLimit;
use std::path::Path;

/// A Newtonian column 4 d wide and 8 d tall at 8 cells per diameter.
fn column(galileo: f64, yield_number: f64) -> String {
    format!(
        "kind = \"settling-column\"\n[settling]\ndensity_ratio = 2.0\ngalileo = {galileo}\nyield_number = {yield_number}\nwidth = 4\nheight = 8\n[output]\nseries_every = 10\n"
    )
}

/// A Newtonian suspension at φ = 0.1 in a 4 d cube (12 spheres).
const SUSPENSION: &str = "kind = \"suspension\"\n[suspension]\ndensity_ratio = 2.0\ngalileo = 10.0\nvolume_fraction = 0.1\nwidth = 4\n[terminal]\ntransient = 1.0\nwindow = 2.0\nbatches = 4\n[output]\nseries_every = 10\n";

fn towed(reynolds: f64) -> String {
    format!("kind = \"towed\"\n[towed]\nreynolds = {reynolds}\nlength = 8\nwidth = 4\n[output]\nseries_every = 10\n")
}

/// A Newtonian sphere settling through unbounded fluid on a grid that follows it, the far
/// field `far_field` diameters away.
fn falling(galileo: f64, density_ratio: f64, far_field: f64) -> String {
    format!("kind = \"settling-column\"\n[settling]\ndensity_ratio = {density_ratio}\ngalileo = {galileo}\nunbounded = true\nfar_field = {far_field}\n[output]\nseries_every = 10\n")
}

/// A Newtonian sphere held in an unbounded stream, its far field `far_field` diameters away.
fn unbounded(reynolds: f64, far_field: f64) -> String {
    format!("kind = \"towed\"\n[towed]\nreynolds = {reynolds}\nunbounded = true\nfar_field = {far_field}\n[output]\nseries_every = 10\n")
}

fn run_summary(dir: &Path, name: &str, text: &str, threads: &str) -> serde_json::Value {
    std::fs::write(dir.join(format!("{name}.toml")), text).unwrap();
    let out = settle(
        &[
            "run",
            &format!("{name}.toml"),
            "--out",
            name,
            "--threads",
            threads,
        ],
        dir,
    );
    assert!(
        out.status.success(),
        "{name}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(dir.join(name).join("summary.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

#[test]
fn a_dimensionless_case_is_written_back_in_full_and_reads_back_the_same() {
    let dir = tempfile::tempdir().unwrap();
    for (name, text) in [
        ("column", column(10.0, 0.02)),
        (
            "towed",
            towed(5.0).replace("[output]", "bingham = 2.0\nflow_index = 0.6\n[output]"),
        ),
        ("unbounded", unbounded(1.0, 25.0)),
        ("falling", falling(10.0, 2.0, 25.0)),
    ] {
        let case = Input::from_toml(&text, name).unwrap();
        let resolved = case.to_toml();
        assert!(
            !resolved.contains("[settling]") && !resolved.contains("[towed]"),
            "{resolved}"
        );
        assert_eq!(Input::from_toml(&resolved, name).unwrap(), case, "{name}");
        std::fs::write(dir.path().join(format!("{name}.toml")), &resolved).unwrap();
    }
    // The unbounded sphere: a 2 d core at 8 cells per diameter, 31 cells a side to 25 d at a ratio
    // of at most 1.1, the stream in through five faces and out through the sixth, the sphere
    // at the centre.
    let Input::Coupled(case) = Input::from_toml(&unbounded(1.0, 25.0), "unbounded").unwrap() else {
        panic!("a coupled case");
    };
    let (d, grid) = (case.particles[0].diameter, &case.grid);
    assert_eq!(grid.cells, [16 + 2 * 31; 3]);
    assert!((d / grid.spacing[0] - 8.0).abs() < 1e-12);
    for a in 0..3 {
        assert!((grid.length(a) / d - 50.0).abs() < 1e-9);
        assert!((case.particles[0].position[a] / d - 25.0).abs() < 1e-12);
    }
    assert_eq!(case.grid.free_stream(), Some([0.1, 0.0, 0.0]));
    // Its steps: CFL steps for a Newtonian fluid, the stability limit with inexact viscous
    // solves for a yield-stress one, CFL steps again where the case asks for them.
    let steps = |text: &str| {
        let Input::Coupled(case) = Input::from_toml(text, "unbounded").unwrap() else {
            panic!("a coupled case");
        };
        (case.step_limit(), case.solver.viscous_reduction)
    };
    let bingham = unbounded(1.0, 25.0).replace("[output]", "bingham = 10.0\n[output]");
    assert_eq!(steps(&unbounded(1.0, 25.0)), (StepLimit::Advective, None));
    assert_eq!(
        steps(&bingham),
        (
            StepLimit::LeastLaggedViscosity,
            Some(DEFAULT_VISCOUS_REDUCTION)
        )
    );
    let bingham_cfl = bingham.replace("[output]", "step_limit = \"cfl\"\n[output]");
    assert_eq!(steps(&bingham_cfl), (StepLimit::Advective, None));
    // The falling sphere: the same grid, the fluid at rest on every face but the wake's, the
    // top for a heavy sphere and the bottom for a light one, and the grid following the sphere.
    for (ratio, wake) in [(2.0, [2, 1]), (0.5, [2, 0])] {
        let text = falling(10.0, ratio, 25.0);
        let Input::Coupled(case) = Input::from_toml(&text, "falling").unwrap() else {
            panic!("a coupled case");
        };
        assert_eq!(case.grid.cells, [16 + 2 * 31; 3]);
        assert_eq!(case.frame, Some(0));
        assert_eq!(case.grid.free_stream(), Some([0.0; 3]));
        assert_eq!(case.body_force, [0.0; 3]);
        for (a, sides) in case.grid.boundaries.iter().enumerate() {
            for (side, face) in sides.iter().enumerate() {
                let outflow = face.kind() == settle::grid::BoundaryKind::Outflow;
                assert_eq!(outflow, [a, side] == wake, "{ratio}: face {a} {side}");
            }
        }
    }
    // The inputs come back as the groups they define.
    let Input::Coupled(case) = Input::from_toml(&column(10.0, 0.02), "column").unwrap() else {
        panic!("a coupled case");
    };
    let p = &case.particles[0];
    assert_eq!(case.grid.cells, [32, 32, 64]);
    assert!((p.diameter / case.grid.spacing[0] - 8.0).abs() < 1e-12);
    let rho_f = case.fluid.density;
    let u_g = ((p.density / rho_f - 1.0) * 9.81 * p.diameter).sqrt();
    let settle::rheology::Rheology::HerschelBulkley(hb) = case.fluid.rheology else {
        panic!("a Bingham fluid");
    };
    assert!((rho_f * u_g * p.diameter / hb.consistency / 10.0 - 1.0).abs() < 1e-12);
    let y = hb.yield_stress / ((p.density - rho_f) * 9.81 * p.diameter);
    assert!((y / 0.02 - 1.0).abs() < 1e-12);
}

#[test]
fn kinds_refuse_what_they_cannot_run() {
    let dir = tempfile::tempdir().unwrap();
    let base = column(10.0, 0.0);
    let resolved_falling = Input::from_toml(&falling(10.0, 2.0, 4.0), "falling")
        .unwrap()
        .to_toml();
    for (what, text, expected) in [
        (
            "a dimensionless table without its kind",
            base.replace("kind = \"settling-column\"\n", ""),
            "settling must come with kind = \"settling-column\" or kind = \"settling-box\", got no kind",
        ),
        (
            "an unknown kind",
            base.replace("settling-column\"", "sedimenting\""),
            "kind must be one of \"settling-box\", \"settling-column\", \"towed\"",
        ),
        (
            "a key the table sets",
            format!("{base}[domain]\ncells = [8, 8, 8]\n"),
            "domain.cells must be left out: [settling] sets it",
        ),
        (
            "an unknown input",
            base.replace("galileo", "gallileo"),
            "unknown key `settling.gallileo`",
        ),
        (
            "a width that is not a power of two in cells",
            base.replace("width = 4", "width = 5"),
            "settling.width × settling.cells_per_diameter must be a power of two",
        ),
        (
            "a neutrally buoyant sphere",
            base.replace("density_ratio = 2.0", "density_ratio = 1.0"),
            "settling.density_ratio must differ from 1",
        ),
        (
            "too coarse",
            base.replace("[output]", "cells_per_diameter = 4\n[output]"),
            "settling.cells_per_diameter must be ≥ 8",
        ),
        (
            "a [terminal] table without a kind",
            format!("{}[terminal]\ntolerance = 1e-3\n", common::SMALL_CAVITY),
            "terminal must come with a kind",
        ),
        (
            "a relaxation bound for a held sphere (withdrawn)",
            towed(1.0).replace("[output]", "steps_per_relaxation = 20\n[output]"),
            "towed.steps_per_relaxation is no longer an input: a held sphere's steady drag does not depend on the step",
        ),
        (
            "an unbounded sphere given a box length",
            unbounded(1.0, 25.0).replace("[output]", "length = 8\n[output]"),
            "towed.length must be left out with unbounded = true",
        ),
        (
            "an unknown step limit",
            unbounded(1.0, 25.0).replace("[output]", "step_limit = \"fast\"\n[output]"),
            "towed.step_limit must be \"cfl\" or \"stability\", got \"fast\"",
        ),
        (
            "a far field given to a periodic box",
            towed(1.0).replace("[output]", "far_field = 50\n[output]"),
            "towed.far_field must be given only with unbounded = true",
        ),
        (
            "a far field inside the core",
            unbounded(1.0, 0.8),
            "towed.far_field must exceed half the core, 1 d",
        ),
        (
            "a stretching ratio of 1",
            unbounded(1.0, 25.0).replace("[output]", "max_ratio = 1.0\n[output]"),
            "towed.max_ratio must be above 1 and at most 1.3",
        ),
        (
            "a stretching ratio above the limit",
            unbounded(1.0, 25.0).replace("[output]", "max_ratio = 1.5\n[output]"),
            "towed.max_ratio must be above 1 and at most 1.3",
        ),
        (
            "a core of a fractional cell count",
            unbounded(1.0, 25.0).replace("[output]", "core = 2.05\n[output]"),
            "towed.core × towed.cells_per_diameter must be a whole number",
        ),
        (
            "a core smaller than the sphere's kernels",
            unbounded(1.0, 25.0).replace("[output]", "core = 1.25\n[output]"),
            "towed.core must be at least 1.5 d at 8 cells per diameter",
        ),
        (
            "a falling sphere given a column's width",
            falling(10.0, 2.0, 25.0).replace("[output]", "width = 8\n[output]"),
            "settling.width must be left out with unbounded = true",
        ),
        (
            "a far field for a periodic column",
            base.replace("[output]", "far_field = 25\n[output]"),
            "settling.far_field must be given only with unbounded = true",
        ),
        (
            "an unbounded box",
            base.replace("settling-column", "settling-box")
                .replace("width = 4\nheight = 8\n", "unbounded = true\n"),
            "settling.unbounded must be given only with kind = \"settling-column\"",
        ),
        (
            "a grid that follows a second sphere",
            resolved_falling.replace("follow = 0", "follow = 1"),
            "frame.follow must be 0, the index of the case's only sphere",
        ),
        (
            "a grid that follows a held sphere",
            resolved_falling.replace("motion = \"free\"", "motion = \"fixed\""),
            "particles[0].motion must be \"free\" for the sphere the grid follows",
        ),
        (
            "a grid that follows a sphere past a wall",
            resolved_falling.replace("z_max = \"outflow\"", "z_max = \"wall\""),
            "boundary must be free-stream or outflow on every face with a [frame]",
        ),
        (
            "a landing for a column",
            base.replace("[output]", "release_height = 6.0\n[output]"),
            "settling.release_height must be given only with kind = \"settling-box\"",
        ),
        (
            "a box's sphere released outside it",
            base.replace("settling-column", "settling-box")
                .replace("[output]", "release_height = 7.8\n[output]"),
            "settling.release_height must keep the sphere inside the box",
        ),
        (
            "a suspension's statistics for a single sphere",
            format!("{base}[terminal]\ntransient = 5.0\n"),
            "terminal.transient must be given only with kind = \"suspension\"",
        ),
        (
            "a suspension without its volume fraction",
            SUSPENSION.replace("volume_fraction = 0.1\n", ""),
            "suspension.volume_fraction is required",
        ),
        (
            "a suspension too dilute for two spheres",
            SUSPENSION.replace("volume_fraction = 0.1", "volume_fraction = 0.005"),
            "suspension.volume_fraction must give two or more spheres in the box",
        ),
        (
            "a small share without a second size",
            SUSPENSION.replace("width = 4", "width = 4\nsmall_share = 0.5"),
            "suspension.small_share must come with a size_ratio below 1",
        ),
        (
            "a second size without its share",
            SUSPENSION.replace("width = 4", "width = 4\nsize_ratio = 0.5"),
            "suspension.small_share is required",
        ),
        (
            "small spheres below the resolution",
            SUSPENSION.replace("width = 4", "width = 4\nsize_ratio = 0.5\nsmall_share = 0.5"),
            "suspension.size_ratio × suspension.cells_per_diameter must be ≥ 8",
        ),
        (
            "a suspension without contacts",
            Input::from_toml(SUSPENSION, "suspension")
                .unwrap()
                .to_toml()
                .split("[contacts]")
                .next()
                .unwrap()
                .replace("material = \"particle\"\n", ""),
            "contacts must be given (the spheres of a suspension collide) for kind = \"suspension\"",
        ),
    ] {
        rejected_with(dir.path(), "bad", &text, what, expected);
    }
    // A hand-written column without the mixture-weight balance.
    let resolved = Input::from_toml(&base, "column").unwrap().to_toml();
    let unbalanced = resolved.replace(
        "body_force = [-0.0, -0.0, 9.85",
        "body_force = [-0.0, -0.0, 9.81",
    );
    assert_ne!(unbalanced, resolved);
    rejected_with(
        dir.path(),
        "unbalanced",
        &unbalanced,
        "no mixture-weight balance",
        "fluid.body_force must balance the mixture weight",
    );
}

/// Runs the settling column `text` to its steady state and the same sphere towed at its Re in
/// the same box; returns the column's Re and both drag coefficients (column, towed).
fn column_and_towed_drag(dir: &Path, text: &str) -> (f64, f64, f64) {
    let settled = run_summary(dir, "column", text, "2");
    assert_eq!(settled["status"], "steady", "{settled}");
    let re = settled["groups"]["re"].as_f64().unwrap();
    let held = run_summary(dir, "towed", &towed(re), "2");
    assert_eq!(held["status"], "steady", "{held}");
    let cd = |s: &serde_json::Value| s["groups"]["cd"].as_f64().unwrap();
    eprintln!("Re {re}: C_d column {}, towed {}", cd(&settled), cd(&held));
    (re, cd(&settled), cd(&held))
}

#[test]
fn a_newtonian_settling_column_at_re_1_has_the_drag_of_the_same_sphere_towed() {
    // The column's sphere settles to Re ≈ 1; the same sphere held in the same periodic box
    // (4 d × 4 d × 8 d) with the fluid driven past it at that Re is the same flow seen from the
    // sphere (Galilean invariance), so it must feel the same drag coefficient. 2 % allows for
    // the two discretisations differing (a moving against a fixed immersed boundary: the moving
    // one's time-step error is 0.3–0.7 % at τ/20, docs/VALIDATION.md).
    let dir = tempfile::tempdir().unwrap();
    let (re, cd_column, cd_towed) = column_and_towed_drag(dir.path(), &column(5.5, 0.0));
    assert!((0.8..1.25).contains(&re), "Re = {re}");
    assert!(
        (cd_column / cd_towed - 1.0).abs() < 0.02,
        "C_d column {cd_column} against towed {cd_towed}"
    );
}

#[test]
fn beris_bingham_sphere_well_above_the_critical_yield_number_is_arrested() {
    // Y = 0.1, twice Beris et al.'s Y_c = 0.048: the yield stress holds the sphere.
    let dir = tempfile::tempdir().unwrap();
    let s = run_summary(dir.path(), "held", &column(10.0, 0.1), "2");
    assert_eq!(s["status"], "arrested", "{s}");
    assert!(s["outputs"]["velocity"].is_null() && s["groups"]["cd"].is_null());
    assert!(s["outputs"]["creep_velocity"].as_f64().unwrap() > 0.0);
    assert_eq!(s["groups"]["y"].as_f64().unwrap(), 0.1);
}

#[test]
#[ignore = "2.5 minutes on one core (470 steps): cargo test --release --test settling_cases -- --ignored"]
fn beris_bingham_sphere_well_below_the_critical_yield_number_settles() {
    // Y = 0.01, a fifth of Y_c = 0.048: the sphere yields the fluid around it and settles.
    let dir = tempfile::tempdir().unwrap();
    let s = run_summary(dir.path(), "settles", &column(10.0, 0.01), "2");
    assert_eq!(s["status"], "steady", "{s}");
    assert!(s["outputs"]["velocity"].as_f64().unwrap() > 0.0, "{s}");
    // It moves through a yielded envelope that reaches beyond its surface.
    let along = s["outputs"]["envelope_along"].as_f64().unwrap();
    assert!(along > 0.5, "yielded envelope along the motion: {along} d");
}

#[test]
fn a_case_run_on_1_and_on_2_threads_gives_the_same_summary() {
    let dir = tempfile::tempdir().unwrap();
    let text = towed(5.0).replace("[output]", "bingham = 1.0\nduration = 1.0\n[output]");
    let strip = |mut s: serde_json::Value| {
        s["run"]["wall_time"] = serde_json::Value::Null;
        s
    };
    let one = strip(run_summary(dir.path(), "one", &text, "1"));
    let two = strip(run_summary(dir.path(), "two", &text, "2"));
    assert_eq!(one["status"], "unsteady", "{one}");
    assert_eq!(one, two);
}

#[test]
fn a_light_sphere_rises_and_its_velocity_is_counted_along_its_buoyant_weight() {
    let dir = tempfile::tempdir().unwrap();
    let text = column(10.0, 0.0)
        .replace("density_ratio = 2.0", "density_ratio = 0.8")
        .replace("[output]", "duration = 3.0\n[output]");
    let s = run_summary(dir.path(), "light", &text, "2");
    let u = s["outputs"]["velocity"].as_f64().unwrap();
    assert!(u > 0.0, "{s}");
    assert!(s["groups"]["re"].as_f64().unwrap() > 0.0, "{s}");
}

#[test]
fn a_sphere_at_half_the_fluid_density_rises_stably_with_the_drag_of_the_same_sphere_towed() {
    // The explicit coupling diverged here (issue 20); the implicit one must hold it at its CFL
    // step, with the drag of the sphere held in the stream at its Reynolds number (Galilean
    // invariance, as for the heavy sphere above; 2 % is the criterion). It rises
    // through the grid at ~0.3 cells a step, and its velocity wobbles by ~0.2 % as it crosses
    // the cells, so its steadiness is judged at 3e-3.
    let dir = tempfile::tempdir().unwrap();
    let text = column(4.5, 0.0)
        .replace("density_ratio = 2.0", "density_ratio = 0.5")
        .replace("[output]", "[terminal]\ntolerance = 3e-3\n[output]");
    let (re, cd_rising, cd_towed) = column_and_towed_drag(dir.path(), &text);
    assert!((0.5..1.0).contains(&re), "Re = {re}");
    assert!(
        (cd_rising / cd_towed - 1.0).abs() < 0.02,
        "C_d rising {cd_rising} against towed {cd_towed}"
    );
}

/// A Newtonian suspension at φ = 0.1 in a 4 d cube (12 spheres): its statistics end the run,
/// and it settles slower than Richardson & Zaki allow in any regime, (1 − φ)^2.39 times the
/// unbounded sphere's terminal velocity at the same Ga (Clift–Grace–Weber).
#[test]
fn a_suspension_settles_hindered_and_reports_its_velocity_with_a_standard_error() {
    let dir = tempfile::tempdir().unwrap();
    let s = run_summary(dir.path(), "suspension", SUSPENSION, "2");
    assert_eq!(s["status"], "steady", "{s}");
    let case = settle::config::Case::load(&dir.path().join("suspension/case.toml")).unwrap();
    assert_eq!(case.particles.len(), 12);
    let phi = s["inputs"]["volume_fraction"].as_f64().unwrap();
    assert!((phi - 12.0 * case.particles[0].volume() / 0.04f64.powi(3)).abs() < 1e-12);

    let u = s["outputs"]["velocity"].as_f64().unwrap();
    let stderr = s["outputs"]["velocity_stderr"].as_f64().unwrap();
    assert!(stderr > 0.0 && stderr < 0.2 * u, "U = {u} ± {stderr}");
    // The unbounded sphere at Ga 10: C_d(Re) Re² = (4/3) Ga², Re = U d/ν, u_g = Ga ν/d.
    let (ga, nu, d) = (
        10.0,
        case.fluid.rheology.constant_viscosity().unwrap() / 1000.0,
        0.01,
    );
    let (mut low, mut high) = (1e-3, 100.0);
    for _ in 0..60 {
        let re = 0.5 * (low + high);
        if settle::verify::clift_grace_weber(re) * re * re < 4.0 / 3.0 * ga * ga {
            low = re;
        } else {
            high = re;
        }
    }
    let u_t = low * nu / d;
    let bound = (1.0 - phi).powf(2.39);
    assert!(
        u > 0.0 && u < bound * u_t,
        "U/U_t = {} against (1 − φ)^2.39 = {bound}",
        u / u_t
    );
}

/// ten Cate et al. 2002 E1 given by its groups (`sweeps/examples/settling_box.toml`) is the
/// dimensional E1 case (`sweeps/examples/ten_cate_e1.toml`): the same box, grid, fluid and sphere.
#[test]
fn a_settling_box_given_by_its_groups_resolves_into_ten_cate_e1() {
    let examples = Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps/examples");
    let load = |name: &str| settle::config::Case::load(&examples.join(name)).unwrap();
    let (groups, dimensional) = (load("settling_box.toml"), load("ten_cate_e1.toml"));
    let close = |a: f64, b: f64| (a / b - 1.0).abs() < 1e-12;
    assert_eq!(groups.kind, dimensional.kind);
    assert_eq!(groups.grid.cells, dimensional.grid.cells);
    assert_eq!(groups.grid.boundaries, dimensional.grid.boundaries);
    assert!((0..3).all(|a| close(groups.size[a], dimensional.size[a])));
    assert_eq!(groups.gravity, dimensional.gravity);
    assert_eq!(groups.body_force, [0.0; 3]);
    assert!(close(groups.fluid.density, dimensional.fluid.density));
    let viscosity = |c: &settle::config::Case| c.fluid.rheology.constant_viscosity().unwrap();
    assert!(close(viscosity(&groups), viscosity(&dimensional)));
    let (p, q) = (&groups.particles[0], &dimensional.particles[0]);
    assert_eq!(groups.particles.len(), 1);
    assert!(close(p.diameter, q.diameter) && close(p.density, q.density));
    assert!((0..3).all(|a| close(p.position[a], q.position[a])));
    assert!(groups.contacts.is_some(), "it lands through its contacts");
}

/// The same suspension in a Bingham fluid at Y = 0.1, twice the single sphere's critical yield
/// number (Beris et al. 1985): the yield stress holds it, and it is reported arrested.
#[test]
fn a_suspension_well_above_the_critical_yield_number_is_arrested() {
    let dir = tempfile::tempdir().unwrap();
    let text = SUSPENSION.replace("volume_fraction", "yield_number = 0.1\nvolume_fraction");
    let s = run_summary(dir.path(), "held", &text, "2");
    assert_eq!(s["status"], "arrested", "{s}");
    assert!(s["outputs"]["velocity"].is_null() && s["outputs"]["velocity_stderr"].is_null());
    assert!(
        s["outputs"]["creep_velocity"].as_f64().unwrap() > 0.0,
        "{s}"
    );
}
