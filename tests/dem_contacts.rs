//! Dry contacts against their analytic behaviour (`../shared/reference/VALIDATION.md` §6):
//! restitution independent of the impact speed, the Hertz contact time, sliding that ends in
//! rolling at 5/7 of the initial speed, energy conservation of an elastic frictionless box, and
//! the solid fraction of a poured packing.

use nalgebra::Vector3;
use settle::dem::{Dem, DemSettings, Domain, Material, PairConstants, Wall, WallShape};
use settle::particles::{Motion, Particle};

const RADIUS: f64 = 5e-4;
const DENSITY: f64 = 2500.0;

fn material(restitution: f64, friction: f64) -> Material {
    Material {
        young_modulus: 1e7,
        poisson_ratio: 0.3,
        restitution,
        friction,
        rolling_friction: 0.0,
    }
}

fn open_box(size: f64) -> Domain {
    Domain {
        origin: [0.0; 3],
        length: [size; 3],
        periodic: [false; 3],
    }
}

fn floor() -> Wall {
    Wall {
        shape: WallShape::Plane {
            point: Vector3::zeros(),
            normal: Vector3::z(),
        },
        velocity: Vector3::zeros(),
        material: 0,
    }
}

fn sphere(position: Vector3<f64>, velocity: Vector3<f64>) -> Particle {
    let mut p = Particle::new(2.0 * RADIUS, DENSITY, position, Motion::Free);
    p.velocity = velocity;
    p
}

/// A seeded xorshift stream of numbers uniform in [−½, ½).
fn centred_uniform(mut state: u64) -> impl FnMut() -> f64 {
    move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    }
}

/// Runs a head-on impact to its end; returns (achieved restitution, contact duration).
fn impact(restitution: f64, speed: f64, steps_per_collision: f64, on_wall: bool) -> (f64, f64) {
    let settings = DemSettings {
        steps_per_collision,
        impact_velocity: speed,
        skin: 0.2 * RADIUS,
    };
    let centre = Vector3::new(5e-3, 5e-3, 5e-3);
    let (particles, walls) = if on_wall {
        let start = Vector3::new(5e-3, 5e-3, RADIUS + 1e-9);
        (
            vec![sphere(start, Vector3::new(0.0, 0.0, -speed))],
            vec![floor()],
        )
    } else {
        let offset = Vector3::new(RADIUS + 5e-10, 0.0, 0.0);
        (
            vec![
                sphere(centre - offset, Vector3::new(0.5 * speed, 0.0, 0.0)),
                sphere(centre + offset, Vector3::new(-0.5 * speed, 0.0, 0.0)),
            ],
            vec![],
        )
    };
    let mut particles = particles;
    let mut dem = Dem::new(
        settings,
        vec![material(restitution, 0.0)],
        walls,
        open_box(1e-2),
    );
    let dt = dem.time_step(&particles);
    let overlapping = |p: &[Particle]| {
        if on_wall {
            p[0].position.z < RADIUS
        } else {
            (p[1].position - p[0].position).norm() < 2.0 * RADIUS
        }
    };
    let (mut touched, mut duration) = (false, 0.0);
    for _ in 0..100_000 {
        dem.step(&mut particles, &[], Vector3::zeros(), dt, None);
        if overlapping(&particles) {
            touched = true;
            duration += dt;
        } else if touched {
            break;
        }
    }
    assert!(touched);
    let achieved = if on_wall {
        particles[0].velocity.z / speed
    } else {
        (particles[1].velocity.x - particles[0].velocity.x) / speed
    };
    (achieved, duration)
}

/// LIGGGHTS' damping gives exactly the requested restitution at any impact speed once the
/// step is converged (`../shared/reference/VALIDATION.md` §6). At 5000 sub-steps per contact
/// the measured |e_achieved − e| is at most 1.0e-5 (e = 0.5, 5 m/s). The step error comes from
/// the contact's partial first and last steps: at the default 20 sub-steps the achieved e is
/// 2.5 % (wall) / 0.9 % (pair) high for e = 0.1, 0.2 % / 1.4 % for e = 0.5, 1e-4 for e = 0.9.
#[test]
fn achieved_restitution_equals_the_requested_one_at_every_impact_speed() {
    for e in [0.1, 0.5, 0.9] {
        for speed in [0.05, 0.5, 5.0] {
            for on_wall in [true, false] {
                let (achieved, _) = impact(e, speed, 5000.0, on_wall);
                assert!(
                    (achieved - e).abs() < 1e-4,
                    "e = {e}, v0 = {speed}, wall {on_wall}: achieved {achieved}"
                );
            }
        }
    }
}

/// An elastic contact lasts the Hertz time t_c = 2.8683 (m*²/(R* E*² v0))^(1/5).
#[test]
fn an_elastic_impact_lasts_the_hertz_contact_time() {
    let m = material(1.0, 0.0);
    let mass = DENSITY * std::f64::consts::PI * (2.0 * RADIUS).powi(3) / 6.0;
    for speed in [0.05, 0.5, 5.0] {
        for on_wall in [true, false] {
            let pair = if on_wall {
                PairConstants::wall((RADIUS, mass, &m), &m, 0.0)
            } else {
                PairConstants::spheres((RADIUS, mass, &m), (RADIUS, mass, &m))
            };
            let (achieved, duration) = impact(1.0, speed, 2000.0, on_wall);
            let expected = pair.contact_time(speed);
            assert!((achieved - 1.0).abs() < 1e-6, "elastic: {achieved}");
            assert!(
                (duration / expected - 1.0).abs() < 0.01,
                "v0 = {speed}, wall {on_wall}: {duration} s against {expected} s"
            );
        }
    }
}

/// A sphere launched sliding on a plane with friction ends rolling without slip at (5/7) v0
/// (friction takes 2/7 of its momentum while its spin grows to v/R).
#[test]
fn a_sliding_sphere_ends_rolling_at_five_sevenths_of_its_speed() {
    let g = Vector3::new(0.0, 0.0, -9.81);
    let (v0, friction) = (0.1, 0.5);
    let m = material(0.5, friction);
    let mass = DENSITY * std::f64::consts::PI * (2.0 * RADIUS).powi(3) / 6.0;
    let pair = PairConstants::wall((RADIUS, mass, &m), &m, 0.0);
    // Resting on its static overlap, (4/3) E* sqrt(R*) δ^(3/2) = m g.
    let rest = (mass * 9.81 / (4.0 / 3.0 * pair.young * RADIUS.sqrt())).powf(2.0 / 3.0);
    let start = Vector3::new(2e-3, 5e-3, RADIUS - rest);
    let mut particles = vec![sphere(start, Vector3::new(v0, 0.0, 0.0))];
    let settings = DemSettings {
        steps_per_collision: 50.0,
        impact_velocity: v0,
        skin: 0.2 * RADIUS,
    };
    let mut dem = Dem::new(settings, vec![m], vec![floor()], open_box(1e-2));
    let dt = dem.time_step(&particles);
    let sliding_time = 2.0 * v0 / (7.0 * friction * 9.81);
    let steps = (3.0 * sliding_time / dt) as usize;
    for _ in 0..steps {
        dem.step(&mut particles, &[], g, dt, None);
    }
    // Rigid rolling is v = (5/7) v0 about the lever R; the static overlap (δ/R = 3.7e-4 here)
    // shortens the lever to s = R − δ, which conservation of the angular momentum about the
    // contact point turns into v = v0 / (1 + (2/5)(R/s)²) with spin v/s.
    let p = &particles[0];
    let lever = p.position.z;
    let expected = v0 / (1.0 + 0.4 * (RADIUS / lever).powi(2));
    assert!((expected / (5.0 / 7.0 * v0) - 1.0).abs() < 5e-4);
    assert!(
        (p.velocity.x / expected - 1.0).abs() < 1e-5,
        "{} against {expected}",
        p.velocity.x
    );
    let slip = p.velocity.x - p.angular_velocity.y * lever;
    assert!(slip.abs() < 1e-5 * v0, "slip {slip}");
}

/// Rolling resistance (constant directional torque μ_r R* F_n) decelerates a sphere rolling
/// without slip at a = (5/7) μ_r g: the torque's loss shared between translation and spin.
#[test]
fn rolling_friction_decelerates_a_rolling_sphere_at_five_sevenths_of_mu_r_g() {
    let g = Vector3::new(0.0, 0.0, -9.81);
    let (v0, rolling) = (0.1, 0.01);
    let m = Material {
        rolling_friction: rolling,
        ..material(0.5, 0.5)
    };
    let mass = DENSITY * std::f64::consts::PI * (2.0 * RADIUS).powi(3) / 6.0;
    let pair = PairConstants::wall((RADIUS, mass, &m), &m, 0.0);
    let rest = (mass * 9.81 / (4.0 / 3.0 * pair.young * RADIUS.sqrt())).powf(2.0 / 3.0);
    let lever = RADIUS - rest;
    let mut p = sphere(Vector3::new(2e-3, 5e-3, lever), Vector3::new(v0, 0.0, 0.0));
    p.angular_velocity = Vector3::new(0.0, v0 / lever, 0.0);
    let mut particles = vec![p];
    let settings = DemSettings {
        steps_per_collision: 50.0,
        impact_velocity: v0,
        skin: 0.2 * RADIUS,
    };
    let mut dem = Dem::new(settings, vec![m], vec![floor()], open_box(1e-2));
    let dt = dem.time_step(&particles);
    let (settle_time, window) = (0.002, 0.02);
    let mut t = 0.0;
    while t < settle_time {
        dem.step(&mut particles, &[], g, dt, None);
        t += dt;
    }
    let (v_start, t_start) = (particles[0].velocity.x, t);
    while t < settle_time + window {
        dem.step(&mut particles, &[], g, dt, None);
        t += dt;
    }
    let deceleration = (v_start - particles[0].velocity.x) / (t - t_start);
    // On the lever s = R − δ the rigid result is μ_r R g / (s (1 + (2/5)(R/s)²)).
    let ratio = RADIUS / lever;
    let expected = rolling * ratio * 9.81 / (1.0 + 0.4 * ratio * ratio);
    assert!((expected / (5.0 / 7.0 * rolling * 9.81) - 1.0).abs() < 1e-3);
    // Measured 8e-10 off: the rolling is steady once the tangential spring has settled.
    assert!(
        (deceleration / expected - 1.0).abs() < 1e-6,
        "{deceleration} m/s² against {expected}"
    );
}

/// With e = 1 and no friction, contacts conserve energy: 1000 spheres bouncing in a closed box
/// (φ = 0.30, speeds up to 0.35 m/s) for 10⁵ steps keep their kinetic plus elastic energy to
/// 1e-4. Velocity Verlet conserves it between contacts; each contact's partial first and last
/// steps add a small error of either sign, so the total wanders: at 50 sub-steps per contact
/// time the worst of the 100 checks is 3.1e-5 (measured), at 20 it is 2.3e-4.
#[test]
fn an_elastic_frictionless_box_of_1000_spheres_conserves_energy_over_1e5_steps() {
    let side = 10;
    let spacing = 2.4 * RADIUS;
    let size = side as f64 * spacing;
    let mut uniform = centred_uniform(0x2545_f491_4f6c_dd1du64);
    let mut particles = Vec::new();
    for k in 0..side {
        for j in 0..side {
            for i in 0..side {
                let at = Vector3::new(i as f64 + 0.5, j as f64 + 0.5, k as f64 + 0.5) * spacing;
                let v = Vector3::new(uniform(), uniform(), uniform()) * 0.4;
                particles.push(sphere(at, v));
            }
        }
    }
    let plane = |axis: usize, side: f64| {
        let mut normal = Vector3::zeros();
        normal[axis] = if side == 0.0 { 1.0 } else { -1.0 };
        let mut point = Vector3::zeros();
        point[axis] = side;
        Wall {
            shape: WallShape::Plane { point, normal },
            velocity: Vector3::zeros(),
            material: 0,
        }
    };
    let walls = (0..3)
        .flat_map(|a| [plane(a, 0.0), plane(a, size)])
        .collect();
    let settings = DemSettings {
        steps_per_collision: 50.0,
        impact_velocity: 0.5,
        skin: 0.2 * RADIUS,
    };
    let mut dem = Dem::new(settings, vec![material(1.0, 0.0)], walls, open_box(size));
    let dt = dem.time_step(&particles);
    let g = Vector3::zeros();
    dem.contact_loads(&particles);
    let start = dem.energy(&particles, g).total();
    let mut worst = 0.0f64;
    for step in 1..=100_000 {
        dem.step(&mut particles, &[], g, dt, None);
        if step % 1000 == 0 {
            let drift = (dem.energy(&particles, g).total() / start - 1.0).abs();
            worst = worst.max(drift);
        }
    }
    assert!(worst < 1e-4, "energy drift {worst}");
}

/// Volume of the part of a sphere (centre height `z`, radius `r`) between heights `lo` and `hi`.
fn sphere_volume_in_slab(z: f64, r: f64, lo: f64, hi: f64) -> f64 {
    // Volume below height t of a sphere centred at 0: π (r t'² − t'³/3) with t' = t + r clamped.
    let below = |t: f64| {
        let s = (t - z + r).clamp(0.0, 2.0 * r);
        std::f64::consts::PI * (r * s * s - s * s * s / 3.0)
    };
    below(hi) - below(lo)
}

/// 1000 spheres poured onto a floor (periodic sideways, d = 1 mm, E = 10⁷ Pa, e = 0.5,
/// μ_f = 0.5) come to rest as a random packing: the solid fraction of the bed's interior, away
/// from the floor and the free surface, lies in the random-packing range 0.55–0.64 (measured
/// 0.5946 between 2d and 3d below the top centre, at rest after 0.28 s).
#[test]
fn a_poured_packing_of_1000_spheres_comes_to_rest_in_the_random_packing_range() {
    let d = 2.0 * RADIUS;
    let width = 10.0 * d;
    let per_row = 7;
    let spacing = width / per_row as f64;
    let mut uniform = centred_uniform(0x9e37_79b9_7f4a_7c15u64);
    let mut particles = Vec::new();
    'fill: for k in 0.. {
        for j in 0..per_row {
            for i in 0..per_row {
                if particles.len() == 1000 {
                    break 'fill;
                }
                let jitter = Vector3::new(uniform(), uniform(), uniform()) * 0.2 * d;
                let at = Vector3::new(i as f64 + 0.5, j as f64 + 0.5, k as f64 + 1.0) * spacing;
                let v = Vector3::new(uniform(), uniform(), uniform()) * 0.05;
                particles.push(sphere(at + jitter, v));
            }
        }
    }
    let domain = Domain {
        origin: [0.0; 3],
        length: [width, width, 40.0 * d],
        periodic: [true, true, false],
    };
    let settings = DemSettings {
        steps_per_collision: 20.0,
        impact_velocity: 1.0,
        skin: 0.1 * d,
    };
    let mut dem = Dem::new(settings, vec![material(0.5, 0.5)], vec![floor()], domain);
    let dt = dem.time_step(&particles);
    let g = Vector3::new(0.0, 0.0, -9.81);
    let mut time = 0.0;
    let mut resting = false;
    while time < 1.0 {
        for _ in 0..1000 {
            dem.step(&mut particles, &[], g, dt, None);
        }
        time += 1000.0 * dt;
        let fastest = particles
            .iter()
            .map(|p| p.velocity.norm())
            .fold(0.0, f64::max);
        if time > 0.1 && fastest < 1e-3 {
            resting = true;
            break;
        }
    }
    assert!(resting, "still moving at t = {time} s");
    let top = particles.iter().map(|p| p.position.z).fold(0.0, f64::max);
    let (lo, hi) = (2.0 * d, top - 3.0 * d);
    let solid: f64 = particles
        .iter()
        .map(|p| sphere_volume_in_slab(p.position.z, RADIUS, lo, hi))
        .sum();
    let fraction = solid / (width * width * (hi - lo));
    assert!(
        (0.55..=0.64).contains(&fraction),
        "solid fraction {fraction} between {lo} and {hi} m"
    );
}
