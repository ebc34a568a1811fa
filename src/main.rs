fn main() {
    let only: Vec<String> = std::env::args().skip(1).collect();
    for case in settle::verify::registry() {
        if !only.is_empty() && !only.contains(&case.name.to_string()) { continue; }
        let o = (case.run)();
        println!("{} measured {:.4e} ref {} pass {} ({:.1}s) {}", o.name, o.measured, o.reference, o.passed, o.seconds, o.detail);
    }
}
