//! Searches 3-PRR (or 3-RPR) poses where two legs are parallel at the nominal pose
//! (∂φ/∂q_k = 0, the paper's Fig. 13) for boxes whose maximum is not at a corner
//! (`corners_underestimate`). Usage: cargo run --release --example parallel_legs -- ROBOT
use robacc_verify::certify::robots::Robot;
use robacc_verify::certify::{Agreement, Method, Request};
use robacc_verify::model::{prr3::Prr3, rpr3::Rpr3, Model};
use robacc_verify::solve::bnb::Options;
use robacc_verify::solve::problem::Problem;
use robacc_verify::Real;

fn dphi<M: Model<3>>(m: &M, x: f64, y: f64, phi: f64, k: usize) -> Option<f64> {
    let pose = [x, y, phi].map(Real::from_f64);
    let p = Problem::new(m, &pose, &[Real::from_f64(1e-9); 3]).ok()?;
    p.linearised.then_some(p.jf[2][k])
}

fn search<M: Model<3>>(name: &str, m: &M) {
    let r = Robot::by_name(name, None).expect("robot");
    let base = r.reference_eps().f;
    let mut found = 0;
    let mut tried = 0;
    for phi_deg in (-60..=60).step_by(10) {
        let phi = (phi_deg as f64).to_radians();
        for iy in 0..=16 {
            let y = -0.4 + 0.05 * iy as f64;
            for k in 0..3 {
                // Sign changes of ∂φ/∂q_k along x.
                let xs: Vec<f64> = (0..=80).map(|i| -0.4 + 0.01 * i as f64).collect();
                for w in xs.windows(2) {
                    let (Some(fa), Some(fb)) = (dphi(m, w[0], y, phi, k), dphi(m, w[1], y, phi, k))
                    else {
                        continue;
                    };
                    if fa * fb > 0.0 || (fa - fb).abs() > 1e3 {
                        continue;
                    }
                    let (mut a, mut b, mut fa) = (w[0], w[1], fa);
                    for _ in 0..50 {
                        let c = 0.5 * (a + b);
                        let Some(fc) = dphi(m, c, y, phi, k) else {
                            break;
                        };
                        if fa * fc <= 0.0 {
                            b = c;
                        } else {
                            a = c;
                            fa = fc;
                        }
                    }
                    let x = 0.5 * (a + b);
                    for fac in [1.0, 10.0, 100.0, 1000.0] {
                        tried += 1;
                        let req = Request {
                            pose: [x, y, phi].map(Real::from_f64),
                            eps: [Real::from_f64(base * fac); 3],
                            options: Options {
                                rel_tol: 1e-9,
                                max_time: std::time::Duration::from_secs(5),
                                direction_diagnostic: false,
                                ..Default::default()
                            },
                            method: Method::Both,
                            edges: None,
                        };
                        let Ok(rep) = r.certify(&req) else { continue };
                        for mr in &rep.measures {
                            if mr.fast_path.verdict == Agreement::CornersUnderestimate {
                                found += 1;
                                println!(
                                    "UNDER {name} pose ({x:.6}, {y:.3}, {phi_deg}°) eps {:e} joint {k} parallel: {} lower {:?} corner {:?} shortfall {:?}",
                                    base * fac,
                                    mr.key,
                                    mr.lower,
                                    mr.corner.as_ref().map(|c| c.value),
                                    mr.fast_path.shortfall
                                );
                            }
                        }
                    }
                }
            }
        }
    }
    println!("{name}: {tried} certificates at parallel-leg poses, {found} underestimates");
}

fn main() {
    match std::env::args().nth(1).as_deref() {
        Some("3rpr") => search("3rpr", &Rpr3::default()),
        _ => search("3prr", &Prr3::default()),
    }
}
