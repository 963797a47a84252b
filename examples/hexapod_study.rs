//! Are the hexapod's maximal errors at corners of the 6-D input-error box? Certified over a
//! grid of a documented workspace (the README, "The hexapod"):
//! - positions `x, y ∈ {−50, 0, 50} mm`, `z ∈ {450, 550} mm`;
//! - orientations in Tilt-and-Torsion angles: `θ ∈ {0°, 5°, 10°, 15°}`, `φ ∈ {0°, 60°, …,
//!   300°}` (only `φ = 0` at `θ = 0`), `σ ∈ {−30°, 0°, 30°}`;
//! - ε = 10 µm on every leg, `Method::Both`, relative tolerance 1e-9.
//!
//! Every pose and measure is classified by its fast-path verdict: `corners_exact` (interval
//! tests prove the maximum is at a corner), `corners_agree` (not proved, the certified maximum
//! is within the tolerance of the corner value), `corners_underestimate` (the certified lower
//! bound exceeds the corner value: the maximum is inside the box; the witness is printed),
//! refused (near a singularity).
//!
//! `--timing`: also times, at two poses, the certificate with the fast path, the float corner
//! path (64 direct kinematics solves) and the branch and bound at tolerance 1e-9 (fastest of
//! repeated batches, single thread).
//!
//! Usage: `cargo run --release --example hexapod_study [-- --timing]`.

use std::collections::BTreeMap;
use std::time::{Duration, Instant};

use robacc_verify::certify::robots::{Kinematics, Robot};
use robacc_verify::certify::{Agreement, Method, Request};
use robacc_verify::model::Model;
use robacc_verify::solve::bnb::{Options, Status};
use robacc_verify::solve::corners::FloatKinematics;
use robacc_verify::Real;

fn pose(x: [f64; 6]) -> [Real; 6] {
    std::array::from_fn(|k| {
        let r = Real::decimal(&format!("{:?}", x[k])).expect("decimal");
        if k < 3 {
            r
        } else {
            r.scaled(Real::deg())
        }
    })
}

fn request(p: [Real; 6], eps: Real, method: Method, rel_tol: f64) -> Request<6> {
    Request {
        pose: p,
        eps: [eps; 6],
        options: Options {
            rel_tol,
            ..Default::default()
        },
        method,
        edges: None,
    }
}

/// The fastest of `batches` batches of `n` runs, per run.
fn time(batches: usize, n: usize, mut f: impl FnMut()) -> Duration {
    let mut best = Duration::MAX;
    for _ in 0..batches {
        let t = Instant::now();
        for _ in 0..n {
            f();
        }
        best = best.min(t.elapsed() / n as u32);
    }
    best
}

fn main() {
    let robot = Robot::by_name("hexapod", None).expect("built-in");
    let eps = robot.reference_eps();
    if std::env::args().any(|a| a == "--timing") {
        timing(&robot, eps);
    }
    let mut summary: BTreeMap<(&str, &str), usize> = BTreeMap::new();
    let mut inside = Vec::new();
    let mut poses = 0;
    let start = Instant::now();
    for x in [-0.05, 0.0, 0.05] {
        for y in [-0.05, 0.0, 0.05] {
            for z in [0.45, 0.55] {
                for theta in [0.0, 5.0, 10.0, 15.0] {
                    let phis: &[f64] = if theta == 0.0 {
                        &[0.0]
                    } else {
                        &[0.0, 60.0, 120.0, 180.0, 240.0, 300.0]
                    };
                    for &phi in phis {
                        for sigma in [-30.0, 0.0, 30.0] {
                            let xp = [x, y, z, phi, theta, sigma];
                            poses += 1;
                            let req = request(pose(xp), eps, Method::Both, 1e-9);
                            let Ok(rep) = robot.certify(&req) else {
                                *summary.entry(("any", "refused (setup)")).or_default() += 1;
                                continue;
                            };
                            for m in &rep.measures {
                                let class = match (m.status, m.fast_path.verdict) {
                                    (Status::NotCertified, _) => "refused (near singularity)",
                                    (Status::BudgetExhausted, _) => "budget exhausted",
                                    (_, Agreement::CornersExact) => "corner (proved)",
                                    (_, Agreement::CornersAgree) => "corner (within tolerance)",
                                    (_, Agreement::CornersUnderestimate) => {
                                        inside.push((xp, m.key, m.clone()));
                                        "INSIDE (proved)"
                                    }
                                    (_, Agreement::Undecided) => "undecided",
                                    (_, Agreement::Unverified) => "unverified",
                                };
                                *summary.entry((m.key, class)).or_default() += 1;
                            }
                        }
                    }
                }
            }
        }
    }
    println!(
        "{poses} poses, eps = 10 um, tolerance 1e-9, {:.1} s",
        start.elapsed().as_secs_f64()
    );
    for ((m, class), n) in &summary {
        println!("{m:<9} {class:<28} {n}");
    }
    for (xp, key, m) in &inside {
        let w = m.fast_path.interior_witness.as_ref();
        println!(
            "inside: pose {xp:?} {key}: certified [{:e}, {:e}], corner {:e}, witness offsets \
             {:?}",
            m.lower.unwrap_or(f64::NAN),
            m.upper.unwrap_or(f64::NAN),
            m.corner.as_ref().map_or(f64::NAN, |c| c.value),
            w.map(|w| w.offset.clone())
        );
    }
}

fn timing(robot: &Robot, eps: Real) {
    let Kinematics::GoughStewart(model) = robot.kinematics() else {
        return;
    };
    for xp in [
        [0.0, 0.0, 0.5, 0.0, 0.0, 0.0],
        [0.05, -0.03, 0.55, 30.0, 8.0, 5.0],
    ] {
        let p = pose(xp);
        let both = request(p, eps, Method::Both, 1e-6);
        let rep = robot.certify(&both).expect("certify");
        let fast = rep
            .measures
            .iter()
            .all(|m| m.fast_path.verdict == Agreement::CornersExact);
        let t_cert = time(20, 20, || {
            std::hint::black_box(robot.certify(&both).ok());
        });
        let t_float = time(20, 20, || {
            let fk = FloatKinematics::new(model, &p, &[eps; 6]).expect("float");
            std::hint::black_box(fk.corners(model.measures()));
        });
        let mut nodiag = both.clone();
        nodiag.options.direction_diagnostic = false;
        let t_nodiag = time(20, 20, || {
            std::hint::black_box(robot.certify(&nodiag).ok());
        });
        let t_setup = time(20, 20, || {
            let mut r = both.clone();
            r.method = Method::Corners;
            r.options.direction_diagnostic = false;
            std::hint::black_box(robot.certify(&r).ok());
        });
        println!(
            "  without the direction diagnostic {:.1} us; corners method {:.1} us",
            t_nodiag.as_secs_f64() * 1e6,
            t_setup.as_secs_f64() * 1e6
        );
        let bnb = request(p, eps, Method::Certify, 1e-9);
        let rb = robot.certify(&bnb).expect("certify");
        let boxes: usize = rb.measures.iter().map(|m| m.stats.boxes).sum();
        let t_bnb = time(5, 5, || {
            std::hint::black_box(robot.certify(&bnb).ok());
        });
        println!(
            "timing {xp:?}: certificate (fast path proved: {fast}) {:.1} us, float corners \
             {:.1} us (ratio {:.2}), branch and bound 1e-9 {:.2} ms ({boxes} boxes, {:?})",
            t_cert.as_secs_f64() * 1e6,
            t_float.as_secs_f64() * 1e6,
            t_cert.as_secs_f64() / t_float.as_secs_f64(),
            t_bnb.as_secs_f64() * 1e3,
            rb.status
        );
    }
}
