use robacc_verify::certify::{Method, Request};
use robacc_verify::corners::FloatKinematics;
use robacc_verify::model::{rpr3::Rpr3, Model};
use robacc_verify::robots::Robot;
use robacc_verify::Real;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let method = match args.get(1).map(|s| s.as_str()) { Some("certify") => Method::Certify, Some("corners") => Method::Corners, _ => Method::Both };
    let d = |s: &str| Real::decimal(s).unwrap();
    let pose = [d("0.05"), d("0.02"), d("0").scaled(Real::deg())];
    let r = Robot::by_name("3rpr", None).unwrap();
    let req = Request { pose, eps: [r.reference_eps(); 3], options: Default::default(), method, edges: None };
    let n = 300;
    let t = std::time::Instant::now();
    for _ in 0..n { std::hint::black_box(r.certify(&req).unwrap()); }
    println!("certify {:?}: {:?}/pose", method, t.elapsed() / n);
    let m = Rpr3::default();
    let t = std::time::Instant::now();
    for _ in 0..n { let f = FloatKinematics::new(&m, &pose, &[m.reference_eps(); 3]).unwrap(); std::hint::black_box(f.corners(m.measures())); }
    println!("corners float: {:?}/pose", t.elapsed() / n);
}
