use robacc_verify::certify::{Method, Request};
use robacc_verify::robots::Robot;
use robacc_verify::Real;
fn main() {
    let r = Robot::by_name("3rpr", None).unwrap();
    for pose in [[0.25, 0.0, 0.0], [0.2499, 0.0, 0.0], [0.0, 0.25, 0.0], [-0.05569440090219352, -0.23792520581910603, 0.17453292519943295], [-0.24409029467139398, -0.017742417332874124, 0.0], [0.245, 0.0, 0.0], [0.0, 0.245, 0.0], [0.0, -0.245, 0.0], [-0.245, 0.0, 0.0]] {
        let req = Request { pose: pose.map(Real::from_f64), eps: [r.reference_eps(); 3], options: Default::default(), method: Method::Both, edges: None };
        let rep = r.certify(&req).unwrap();
        println!("{:?} r={:.4} {:?} {:?} {:?}", pose, pose[0].hypot(pose[1]), rep.status, rep.branch_reason, rep.measures.iter().map(|m| (m.lower, m.upper)).collect::<Vec<_>>());
    }
}
