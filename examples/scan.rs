//! Scans poses for the fast-path verdicts (share of corners_exact per workspace, and cases
//! where the corners underestimate). Usage: cargo run --release --example scan -- ROBOT EPS_FACTOR N
use robacc_verify::certify::robots::Robot;
use robacc_verify::certify::{Agreement, Method, Request};
use robacc_verify::solve::bnb::{Options, Status};
use robacc_verify::Real;
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let name = a.get(1).map_or("3prr", |s| s.as_str());
    let fac: f64 = a.get(2).map_or(1.0, |s| s.parse().unwrap());
    let n: usize = a.get(3).map_or(2000, |s| s.parse().unwrap());
    let r = Robot::by_name(name, None).unwrap();
    let eps = Real::from_f64(r.reference_eps().f * fac);
    let mut seed = 12345u64;
    let mut rnd = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut counts = std::collections::BTreeMap::new();
    for _ in 0..n {
        let wide = std::env::var("REGION").is_ok_and(|v| v == "wide");
        let pose = match name {
            // Anywhere reachable, near singularities too: x, y in [-0.4, 0.4] m, phi in
            // [-60°, 60°] (unreachable poses are counted as setup errors).
            "3rpr" | "3prr" if wide => [
                0.8 * rnd() - 0.4,
                0.8 * rnd() - 0.4,
                (120.0 * rnd() - 60.0f64).to_radians(),
            ],
            "3rpr" => {
                let rr = 0.245 * rnd().sqrt();
                let th = std::f64::consts::TAU * rnd();
                [
                    rr * th.cos(),
                    rr * th.sin(),
                    (if rnd() < 0.5 { 0.0 } else { 10.0f64 }).to_radians(),
                ]
            }
            "3prr" => loop {
                let x = 0.6 * rnd() - 0.3;
                let y = 0.6 * rnd() - 0.3;
                if y >= -0.15 && y <= 0.3 - 3f64.sqrt() * x.abs() {
                    break [
                        x,
                        y,
                        if std::env::var("WIDE").is_ok() {
                            (60.0 * rnd() - 30.0f64).to_radians()
                        } else {
                            (if rnd() < 0.5 { 0.0 } else { 10.0f64 }).to_radians()
                        },
                    ];
                }
            },
            _ => [std::f64::consts::TAU * rnd(), 1.4 * rnd(), 2.1 * rnd()],
        };
        let req = Request {
            pose: pose.map(Real::from_f64),
            eps: [eps; 3],
            options: Options {
                rel_tol: 1e-6,
                ..Default::default()
            },
            method: Method::Both,
            edges: None,
        };
        let Ok(rep) = r.certify(&req) else {
            *counts.entry(("setup-error", "")).or_insert(0) += 1;
            continue;
        };
        for m in &rep.measures {
            let v = match (m.status, m.fast_path.verdict) {
                (Status::NotCertified, _) => "not_certified",
                (Status::BudgetExhausted, _) => "budget",
                (_, v) => v.as_str(),
            };
            *counts.entry((m.key, v)).or_insert(0) += 1;
            if m.fast_path.verdict == Agreement::CornersUnderestimate {
                println!(
                    "UNDER {} {:?} {} lower={:?} corner={:?} shortfall={:?} witness={:?}",
                    name,
                    pose,
                    m.key,
                    m.lower,
                    m.corner.as_ref().map(|c| c.value),
                    m.fast_path.shortfall,
                    m.witness.as_ref().map(|w| w
                        .offset
                        .iter()
                        .map(|x| x / eps.f)
                        .collect::<Vec<_>>())
                );
            }
        }
    }
    for (k, v) in counts {
        println!("{k:?}: {v}");
    }
}
