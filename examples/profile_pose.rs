//! A loop for profilers (callgrind, perf): certifies one pose many times.
//! Usage: cargo run --release --example profile_pose -- [3rpr|3prr|agile-eye] [both|certify|corners|float] [N] [diag|nodiag]
//! (`float`: the baseline of the benchmarks, the plain float corner path alone).
use robacc_verify::certify::robots::{Kinematics, Robot};
use robacc_verify::certify::{Method, Request};
use robacc_verify::model::Model;
use robacc_verify::solve::corners::FloatKinematics;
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
        options: robacc_verify::solve::bnb::Options {
            direction_diagnostic: a.get(4).is_none_or(|s| s != "nodiag"),
            ..Default::default()
        },
        method,
        edges: None,
    };
    let float = a.get(2).is_some_and(|s| s == "float");
    // The fastest of forty batches (the machine is shared: the minimum is the stable figure).
    let mut best = std::time::Duration::MAX;
    for _ in 0..40 {
        let t = std::time::Instant::now();
        for _ in 0..n.div_ceil(40) {
            if float {
                std::hint::black_box(float_corners(&r, &req.pose, &req.eps));
            } else {
                std::hint::black_box(r.certify(&req).expect("certify"));
            }
        }
        best = best.min(t.elapsed() / n.div_ceil(40));
    }
    let method = if float {
        "Float".to_string()
    } else {
        format!("{method:?}")
    };
    println!("{name} {method}: {best:?} per pose (fastest of 40 batches)");
}

/// The benchmarks' baseline: float nominal data and the `2ⁿ` corner solves, all measures.
fn float_corners(r: &Robot, pose: &[Real; 3], eps: &[Real; 3]) -> usize {
    fn run<M: Model<3>>(m: &M, pose: &[Real; 3], eps: &[Real; 3]) -> usize {
        let fk = FloatKinematics::new(m, pose, eps).expect("float kinematics");
        fk.corners(m.measures()).len()
    }
    match r.kinematics() {
        Kinematics::Rpr3(m) => run(m, pose, eps),
        Kinematics::Prr3(m) => run(m, pose, eps),
        Kinematics::Rpr3Prismatic(m) => run(m, pose, eps),
        Kinematics::Rrr3(m) => run(m, pose, eps),
        Kinematics::Srrr3(m) => run(m, pose, eps),
        Kinematics::GoughStewart(_) => 0,
    }
}
