//! The cost of a certificate with the general spherical 3-RRR model (`Srrr3`, the Agile Eye
//! as a design) against the hand-written `AgileEye` model, at the same poses in the same run,
//! and against the float corner path (the columns of the bench table). Per-thread CPU time,
//! as in `benches/certify.rs`. Rounds alternate between the models; per measurement
//! the smallest mean over the rounds is reported (the machine is shared: the minimum is the
//! least disturbed).
//!
//! Usage: `cargo run --release --example srrr3_timing [rounds]`

use std::hint::black_box;
use std::time::Instant;

use robacc_verify::certify::{certify_pose, Method, Request};
use robacc_verify::model::agile_eye::AgileEye;
use robacc_verify::model::srrr3::Srrr3;
use robacc_verify::model::srrr3_params::Srrr3Params;
use robacc_verify::model::Model;
use robacc_verify::solve::bnb::Options;
use robacc_verify::solve::corners::FloatKinematics;
use robacc_verify::solve::fastpath::analyse;
use robacc_verify::solve::problem::Problem;
use robacc_verify::Real;

fn deg(x: f64) -> Real {
    Real::degrees(x)
}

/// CPU time of the calling thread (s) on 64-bit Linux (as the benches measure), wall time
/// elsewhere.
#[cfg(all(target_os = "linux", target_pointer_width = "64"))]
fn now_s(_start: &Instant) -> f64 {
    #[repr(C)]
    struct Timespec {
        tv_sec: i64,
        tv_nsec: i64,
    }
    extern "C" {
        fn clock_gettime(clock: i32, tp: *mut Timespec) -> i32;
    }
    const CLOCK_THREAD_CPUTIME_ID: i32 = 3;
    let mut ts = Timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid, writable `struct timespec` for this target.
    let rc = unsafe { clock_gettime(CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    assert_eq!(rc, 0, "clock_gettime(CLOCK_THREAD_CPUTIME_ID) failed");
    ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
}

#[cfg(not(all(target_os = "linux", target_pointer_width = "64")))]
fn now_s(start: &Instant) -> f64 {
    start.elapsed().as_secs_f64()
}

/// Mean time (µs) of `n` calls of `f`.
fn mean_us<F: FnMut()>(n: u32, mut f: F) -> f64 {
    let origin = Instant::now();
    let t0 = now_s(&origin);
    for _ in 0..n {
        f();
    }
    (now_s(&origin) - t0) * 1e6 / f64::from(n)
}

/// Mean times (µs) for one model at one pose, in the order of [`COLUMNS`].
fn measure<M: Model<3>>(m: &M, pose: [Real; 3], eps: Real, n: u32) -> [f64; 5] {
    let nodiag = Options {
        direction_diagnostic: false,
        ..Options::default()
    };
    let req = |options: Options| Request {
        pose,
        eps: [eps; 3],
        options,
        method: Method::Both,
        edges: None,
    };
    let (both_nodiag, both) = (req(nodiag.clone()), req(Options::default()));
    let e = [eps; 3];
    [
        mean_us(n, || {
            let f = FloatKinematics::new(m, &pose, &e).expect("float kinematics");
            black_box(f.corners(m.measures()));
        }),
        mean_us(n, || {
            black_box(Problem::new(m, &pose, &e).expect("problem"));
        }),
        mean_us(n, || {
            let p = Problem::new(m, &pose, &e).expect("problem");
            black_box(analyse(&p, m.measures(), &nodiag));
        }),
        mean_us(n, || {
            black_box(certify_pose(m, &both_nodiag).expect("certificate"));
        }),
        mean_us(n, || {
            black_box(certify_pose(m, &both).expect("certificate"));
        }),
    ]
}

/// The measurements, as in the bench table.
const COLUMNS: [&str; 5] = [
    "corners (float)",
    "setup",
    "fast path, no report",
    "both, no diagnostic",
    "both",
];

fn main() {
    let rounds: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(7);
    let eps = deg(0.01);
    let ae = AgileEye::default();
    let general = Srrr3::new(Srrr3Params::agile_eye()).expect("the Agile Eye design");
    let poses = [(60.0, 25.0, 45.0), (200.0, 45.0, 110.0), (0.0, 0.0, 60.0)];
    println!("per pose, µs of thread CPU time (min over {rounds} rounds of the mean of 400 calls)");
    for (phi, theta, sigma) in poses {
        let pose = [deg(phi), deg(theta), deg(sigma)];
        let n = 400;
        let mut best_a = [f64::INFINITY; 5];
        let mut best_g = [f64::INFINITY; 5];
        for _ in 0..rounds {
            let a = measure(&ae, pose, eps, n);
            let g = measure(&general, pose, eps, n);
            for k in 0..5 {
                best_a[k] = best_a[k].min(a[k]);
                best_g[k] = best_g[k].min(g[k]);
            }
        }
        println!("T&T ({phi}, {theta}, {sigma}) deg");
        println!(
            "  {:<22} {:>9} {:>9} {:>9}",
            "", "AgileEye", "Srrr3", "Srrr3/AE"
        );
        for k in 0..5 {
            println!(
                "  {:<22} {:>9.2} {:>9.2} {:>+8.1}%",
                COLUMNS[k],
                best_a[k],
                best_g[k],
                100.0 * (best_g[k] / best_a[k] - 1.0)
            );
        }
        println!(
            "  fast path / corners: AgileEye {:.1}x, Srrr3 {:.1}x; both / corners: {:.1}x, {:.1}x",
            best_a[2] / best_a[0],
            best_g[2] / best_g[0],
            best_a[4] / best_a[0],
            best_g[4] / best_g[0]
        );
    }
}
