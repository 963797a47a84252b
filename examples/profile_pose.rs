//! A loop for profilers (callgrind, perf): certifies one pose many times.
//! Usage: cargo run --release --example profile_pose -- [3rpr|3prr|agile-eye] [both|certify|corners] [N] [diag|nodiag]
use robacc_verify::certify::{Method, Request};
use robacc_verify::robots::Robot;
use robacc_verify::Real;
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let name = a.get(1).map_or("3rpr", |s| s.as_str());
    let method = match a.get(2).map(|s| s.as_str()) {
        Some("certify") => Method::Certify,
        Some("corners") => Method::Corners,
        _ => Method::Both,
    };
    let n: u32 = a.get(3).and_then(|s| s.parse().ok()).unwrap_or(300);
    let r = Robot::by_name(name, None).expect("robot");
    let d = |s: &str| Real::decimal(s).expect("decimal");
    let deg = |s: &str| d(s).scaled(Real::deg());
    let pose = if name == "agile-eye" {
        [deg("60"), deg("25"), deg("45")]
    } else {
        [d("0.05"), d("0.02"), deg("0")]
    };
    let req = Request {
        pose,
        eps: [r.reference_eps(); 3],
        options: robacc_verify::bnb::Options {
            direction_diagnostic: a.get(4).is_none_or(|s| s != "nodiag"),
            ..Default::default()
        },
        method,
        edges: None,
    };
    // The fastest of ten batches (the machine is shared: the minimum is the stable figure).
    let mut best = std::time::Duration::MAX;
    for _ in 0..10 {
        let t = std::time::Instant::now();
        for _ in 0..n.div_ceil(10) {
            std::hint::black_box(r.certify(&req).expect("certify"));
        }
        best = best.min(t.elapsed() / n.div_ceil(10));
    }
    println!("{name} {method:?}: {best:?} per pose (fastest of 10 batches)");
}
