use robacc_verify::certify::{Agreement, Method, Request};
use robacc_verify::robots::Robot;
use robacc_verify::Real;
fn main() {
    let r = Robot::by_name("3rpr", None).unwrap();
    let n = 24;
    for i in 0..=n { for j in 0..=n {
        let x = -0.3 + 0.6 * i as f64 / n as f64; let y = -0.3 + 0.6 * j as f64 / n as f64;
        if x.hypot(y) > 0.245 { continue; }
        let req = Request { pose: [Real::from_f64(x), Real::from_f64(y), Real::degrees(0.0)], eps: [r.reference_eps(); 3], options: Default::default(), method: Method::Corners, edges: None };
        let rep = r.certify(&req).unwrap();
        let m = rep.measure("orientation").unwrap();
        if m.fast_path.verdict != Agreement::CornersExact {
            print!("({x:.3},{y:.3}) ");
            for c in &m.fast_path.conditions { print!("{}={:?} ", c.name, c.per_joint.iter().map(|p| format!("{:?}", p).chars().next().unwrap()).collect::<String>()); }
            println!();
        }
    }}
}
