//! Settles the rotational-error paper's claim that, for the Agile Eye, the maximal tilt and
//! torsion errors occur *inside* the input-error box most of the time, with certificates.
//!
//! For ε = 0.01°, σ ∈ {0°, 30°, 60°, 90°, 120°} and a grid over (φ, θ), every pose is
//! certified (`Method::Both`, tolerance 1e-9) and classified by its fast-path verdict:
//! - `corners_exact`: interval tests prove the maximum is at a corner;
//! - `corners_agree`: not proved, but the certified maximum is within the tolerance of the
//!   verified corner value;
//! - `corners_underestimate`: the certified lower bound exceeds the corner value, i.e. the
//!   maximum is proved to be strictly inside the box;
//! - refused: the pose is too close to a singularity to certify.
//!
//! Usage: `cargo run --release --example agile_eye_study [-- --csv out.csv]`.

use std::collections::BTreeMap;
use std::io::Write;

use robacc_verify::certify::robots::Robot;
use robacc_verify::certify::{Agreement, Method, Request};
use robacc_verify::solve::bnb::{Options, Status};
use robacc_verify::Real;

fn main() {
    let csv_path = std::env::args().skip_while(|a| a != "--csv").nth(1);
    let robot = Robot::by_name("agile-eye", None).expect("built-in");
    let eps = robot.reference_eps();
    let deg = |x: f64| Real::from_f64(x).scaled(Real::deg());
    let mut rows = Vec::new();
    let mut summary: BTreeMap<(i64, &str, &str), usize> = BTreeMap::new();
    let start = std::time::Instant::now();
    for sigma in [0.0, 30.0, 60.0, 90.0, 120.0] {
        for i in 0..24 {
            let phi = 15.0 * i as f64;
            for j in 1..=17 {
                let theta = 5.0 * j as f64;
                let req = Request {
                    pose: [deg(phi), deg(theta), deg(sigma)],
                    eps: [eps; 3],
                    options: Options {
                        rel_tol: 1e-9,
                        ..Default::default()
                    },
                    method: Method::Both,
                    edges: None,
                };
                let Ok(rep) = robot.certify(&req) else {
                    for m in ["tilt", "torsion"] {
                        *summary
                            .entry((sigma as i64, m, "refused (singular)"))
                            .or_default() += 1;
                    }
                    continue;
                };
                for m in &rep.measures {
                    let class = match (m.status, m.fast_path.verdict) {
                        (Status::NotCertified, _) => "refused (near singularity)",
                        (Status::BudgetExhausted, _) => "budget exhausted",
                        (_, Agreement::CornersExact) => "corner (proved)",
                        (_, Agreement::CornersAgree) => "corner (within tolerance)",
                        (_, Agreement::CornersUnderestimate) => "INSIDE (proved)",
                        (_, Agreement::Undecided | Agreement::Unverified) => "unverified",
                    };
                    *summary.entry((sigma as i64, m.key, class)).or_default() += 1;
                    rows.push(format!(
                        "{sigma},{phi},{theta},{},{},{},{},{},{}",
                        m.key,
                        class,
                        m.lower.map_or(String::new(), |v| format!("{v:.12e}")),
                        m.upper.map_or(String::new(), |v| format!("{v:.12e}")),
                        m.corner
                            .as_ref()
                            .map_or(String::new(), |c| format!("{:.12e}", c.value)),
                        m.fast_path
                            .shortfall
                            .map_or(String::new(), |v| format!("{v:.3e}")),
                    ));
                }
            }
        }
    }
    println!("| σ | measure | classification | poses |");
    println!("|---|---|---|---|");
    for ((s, m, c), n) in &summary {
        println!("| {s}° | {m} | {c} | {n} |");
    }
    println!(
        "\n{} measure certificates in {:.2?}",
        rows.len(),
        start.elapsed()
    );
    if let Some(path) = csv_path {
        let mut f = std::fs::File::create(&path).expect("create csv");
        writeln!(
            f,
            "sigma_deg,phi_deg,theta_deg,measure,class,lower,upper,corner,shortfall"
        )
        .expect("write");
        for r in rows {
            writeln!(f, "{r}").expect("write");
        }
        println!("wrote {path}");
    }
}
