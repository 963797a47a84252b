//! The cost of a certificate with the general spherical 3-RRR model (`Srrr3`, the Agile Eye
//! as a design) against the hand-written `AgileEye` model, at the same poses in the same run,
//! and against the float corner path. Rounds alternate between the models; per measurement
//! the smallest mean over the rounds is reported (the machine is shared: the minimum is the
//! least disturbed).
//!
//! Usage: `cargo run --release --example srrr3_timing [rounds]`

use std::hint::black_box;
use std::time::Instant;

use robacc_verify::bnb::Options;
use robacc_verify::certify::{certify_pose, Method, Request};
use robacc_verify::corners::FloatKinematics;
use robacc_verify::model::agile_eye::AgileEye;
use robacc_verify::model::srrr3::Srrr3;
use robacc_verify::model::srrr3_params::Srrr3Params;
use robacc_verify::model::Model;
use robacc_verify::Real;

fn deg(x: f64) -> Real {
    Real::degrees(x)
}

/// Mean time (µs) of `n` calls of `f`.
fn mean_us<F: FnMut()>(n: u32, mut f: F) -> f64 {
    let t = Instant::now();
    for _ in 0..n {
        f();
    }
    t.elapsed().as_secs_f64() * 1e6 / f64::from(n)
}

/// `[corners, fast path only, both]` mean times (µs) for one model at one pose.
fn measure<M: Model<3>>(m: &M, pose: [Real; 3], eps: Real, n: u32) -> [f64; 3] {
    let req = |method| Request {
        pose,
        eps: [eps; 3],
        options: Options::default(),
        method,
        edges: None,
    };
    let (corners_req, both_req) = (req(Method::Corners), req(Method::Both));
    let e = [eps; 3];
    [
        mean_us(n, || {
            let f = FloatKinematics::new(m, &pose, &e).expect("float kinematics");
            black_box(f.corners(m.measures()));
        }),
        mean_us(n, || {
            black_box(certify_pose(m, &corners_req).expect("certificate"));
        }),
        mean_us(n, || {
            black_box(certify_pose(m, &both_req).expect("certificate"));
        }),
    ]
}

fn main() {
    let rounds: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(7);
    let eps = deg(0.01);
    let ae = AgileEye::default();
    let general = Srrr3::new(Srrr3Params::agile_eye()).expect("the Agile Eye design");
    let poses = [(60.0, 25.0, 45.0), (200.0, 45.0, 110.0), (0.0, 0.0, 60.0)];
    println!(
        "per pose, µs (min over {rounds} rounds): float corners | fast path only \
         (--method corners) | both (default)"
    );
    for (phi, theta, sigma) in poses {
        let pose = [deg(phi), deg(theta), deg(sigma)];
        let n = 400;
        let mut best_a = [f64::INFINITY; 3];
        let mut best_g = [f64::INFINITY; 3];
        for _ in 0..rounds {
            let a = measure(&ae, pose, eps, n);
            let g = measure(&general, pose, eps, n);
            for k in 0..3 {
                best_a[k] = best_a[k].min(a[k]);
                best_g[k] = best_g[k].min(g[k]);
            }
        }
        println!("T&T ({phi}, {theta}, {sigma}) deg");
        for (name, b) in [
            ("agile-eye (AgileEye)", best_a),
            ("spherical-3rrr (Srrr3)", best_g),
        ] {
            println!(
                "  {name:<24} {:>8.2} | {:>8.2} | {:>8.2}   fast path / corners {:.1}x, \
                 both / corners {:.1}x",
                b[0],
                b[1],
                b[2],
                b[1] / b[0],
                b[2] / b[0]
            );
        }
        println!(
            "  Srrr3 / AgileEye: corners {:+.1}%, fast path {:+.1}%, both {:+.1}%",
            100.0 * (best_g[0] / best_a[0] - 1.0),
            100.0 * (best_g[1] / best_a[1] - 1.0),
            100.0 * (best_g[2] / best_a[2] - 1.0)
        );
    }
}
