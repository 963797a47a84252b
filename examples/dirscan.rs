use robacc_verify::certify::{Method, Request};
use robacc_verify::robots::Robot;
use robacc_verify::Real;
fn main() {
    for name in ["3rpr", "3prr"] {
        let r = Robot::by_name(name, None).unwrap();
        for phi in [0.0f64, 10.0] {
            let mut worst: f64 = 0.0;
            let mut at = [0.0; 2];
            let mut n = 0;
            let mut vals = vec![];
            for i in 0..=40 {
                for j in 0..=40 {
                    let (x, y) = (-0.3 + 0.015 * i as f64, -0.3 + 0.015 * j as f64);
                    let inside = if name == "3rpr" {
                        x.hypot(y) <= 0.245
                    } else {
                        y >= -0.145 && y <= 0.29 - 3f64.sqrt() * x.abs()
                    };
                    if !inside {
                        continue;
                    }
                    let req = Request {
                        pose: [Real::from_f64(x), Real::from_f64(y), Real::degrees(phi)],
                        eps: [r.reference_eps(); 3],
                        options: Default::default(),
                        method: Method::Corners,
                        edges: None,
                    };
                    let Ok(rep) = r.certify(&req) else { continue };
                    let Some(v) = rep
                        .measure("position")
                        .and_then(|m| m.fast_path.direction_variation_deg.clone())
                    else {
                        continue;
                    };
                    n += 1;
                    let m = v
                        .iter()
                        .map(|x| x.unwrap_or(f64::INFINITY))
                        .fold(0.0, f64::max);
                    vals.push(m);
                    if m > worst {
                        worst = m;
                        at = [x, y];
                    }
                }
            }
            vals.sort_by(|a, b| a.total_cmp(b));
            println!("{name} phi={phi}: n={n} max certified variation {worst:.4} deg at {at:?}; median {:.4}; 95% {:.4}", vals[vals.len()/2], vals[vals.len()*95/100]);
        }
    }
}
