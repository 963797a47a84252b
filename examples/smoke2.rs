use robacc_verify::certify::{Method, Request};
use robacc_verify::robots::Robot;
use robacc_verify::Real;
fn main() {
    let d = |s: &str| Real::decimal(s).unwrap();
    let deg = |s: &str| d(s).scaled(Real::deg());
    let cases = [
        ("3rpr", [d("0.05"), d("0.02"), deg("0")]),
        ("3rpr", [d("0.0"), d("0.0"), deg("0")]),
        ("3rpr", [d("0.24"), d("0.0"), deg("0")]),
        ("3prr", [d("0.1"), d("0"), deg("0")]),
        ("agile-eye", [deg("60"), deg("25"), deg("45")]),
        ("agile-eye", [deg("0"), deg("0"), deg("60")]),
    ];
    for (name, pose) in cases {
        let r = Robot::by_name(name, None).unwrap();
        for method in [Method::Both, Method::Certify] {
            let req = Request { pose, eps: [r.reference_eps(); 3], options: Default::default(), method, edges: Some(5) };
            let t = std::time::Instant::now();
            let rep = r.certify(&req).unwrap();
            let el = t.elapsed();
            for m in &rep.measures {
                println!("{name} {:?} {:12} [{:?}, {:?}] {:?} {} corner={:?} var={:?} boxes={} {:?}", method, m.key, m.lower, m.upper, m.status, m.fast_path.verdict.as_str(), m.corner.as_ref().map(|c| (c.value, c.signs.clone())), m.fast_path.direction_variation_deg, m.stats.boxes, el);
            }
        }
    }
}
