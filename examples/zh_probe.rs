use settle::config::Case;
use settle::simulation::Simulation;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let phi: f64 = args[1].parse().unwrap();
    let n: usize = args[2].parse().unwrap();
    let dtf: f64 = args[3].parse().unwrap();
    let iters: usize = args[4].parse().unwrap();
    let h = 1.0 / n as f64;
    let d = (6.0 * phi / std::f64::consts::PI).cbrt();
    let text = format!(r#"
[domain]
size = [1, 1, 1]
cells = [{n}, {n}, {n}]
[boundary]
x_min = "periodic"
x_max = "periodic"
y_min = "periodic"
y_max = "periodic"
z_min = "periodic"
z_max = "periodic"
[fluid]
density = 1.0
viscosity = 1.0
body_force = [0.01, 0.0, 0.0]
[time]
steps = 1
dt = 1
[solver]
divergence_tolerance = 1e-13
viscous_tolerance = 1e-11
[ibm]
forcing_iterations = {iters}
[[particles]]
diameter = {d}
density = 1.0
position = [0.5, 0.5, 0.5]
motion = "fixed"
"#);
    let case = Case::from_toml(&text, "p").unwrap();
    let mut sim = Simulation::new(&case);
    let dt = dtf * h * h;
    let steps: usize = args[5].parse().unwrap();
    for step in 1..=steps {
        sim.step(dt);
        if step % (steps / 10) == 0 {
            let u = &sim.state.velocity[0];
            let mut m = 0.0;
            for k in 1..=n { for j in 1..=n { for i in 1..=n { m += u.at(i,j,k); } } }
            let m = m * h*h*h;
            let p = &sim.particles[0];
            let (inside, _) = settle::ibm::inner_momentum(sim.grid(), &sim.state.velocity, &p.position, p.radius());
            let pmean: f64 = sim.state.pressure.data.iter().sum::<f64>();
            println!("   mean {m:.8e} inside {:.6e} Us {:.8e} pmean {pmean:.3e}", inside.x, m - inside.x);
            let f = sim.loads[0].force.x;
            let k_force = f / (6.0 * std::f64::consts::PI * 0.5 * d);
            println!("{step} sum {m:.6e} Fx {f:.6e}  F/(6piR) {k_force:.5e}");
        }
    }
}
