use robacc_verify::certify::{Agreement, Method, Request};
use robacc_verify::robots::Robot;
use robacc_verify::Real;
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let name = a.get(1).map_or("3prr", |s| s.as_str());
    let r = Robot::by_name(name, None).unwrap();
    let eps = r.reference_eps();
    let mut seed = 12345u64;
    let mut rnd = || { seed ^= seed << 13; seed ^= seed >> 7; seed ^= seed << 17; (seed >> 11) as f64 / (1u64 << 53) as f64 };
    let mut shown = 0;
    for _ in 0..3000 {
        let pose = match name {
            "3rpr" => { let rr = 0.245 * rnd().sqrt(); let th = 6.283 * rnd(); [rr * th.cos(), rr * th.sin(), (if rnd() < 0.5 {0.0} else {10.0f64}).to_radians()] }
            _ => loop { let x = 0.6 * rnd() - 0.3; let y = 0.6 * rnd() - 0.3; if y >= -0.15 && y <= 0.3 - 3f64.sqrt() * x.abs() { break [x, y, (if rnd() < 0.5 {0.0} else {10.0f64}).to_radians()] } },
        };
        let req = Request { pose: pose.map(Real::from_f64), eps: [eps; 3], options: Default::default(), method: Method::Both, edges: None };
        let Ok(rep) = r.certify(&req) else { continue };
        for m in &rep.measures {
            if m.fast_path.verdict != Agreement::CornersExact && shown < 6 {
                shown += 1;
                println!("{name} {:?} {} {:?} {:?}", pose, m.key, m.fast_path.verdict, m.status);
                for c in &m.fast_path.conditions { println!("   {} {:?}", c.name, c.per_joint); }
            }
        }
    }
}
#[allow(dead_code)]
fn unused() {}
