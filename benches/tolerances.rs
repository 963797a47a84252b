//! Issue 23: the certificate of one pose over every error source, and the `tolerance`
//! bracket, against the actuator-only certificate of the same pose as the baseline (same run).
//!
//! Groups (the built-in 3-RPR at the reference pose (0.05, −0.03, 10°), ε = 2e-4 rad, the 12
//! geometric tolerances of `examples/designs/3rpr-tolerances.toml` (20 µm on every coordinate
//! of every base and platform point) and its 3 clearances (10 µm at the platform revolutes)):
//! - `actuators_only`: [`Robot::certify`] (corner fast path and branch and bound, 1e-6), the
//!   baseline;
//! - `all_sources_gap_1e-3`: [`Robot::certify_sources`] at a relative gap of 1e-3;
//! - `bracket_1pc`: [`tolerance_bracket`] of all sources to 1 % (the file's two requirements
//!   at the reference pose);
//! - `hexapod_actuators_only` / `hexapod_all_sources`: the hexapod at home
//!   (0, 0, 500 mm, 0, 0, 0) with the 36 tolerance coordinates and 12 clearance balls of
//!   `examples/designs/hexapod-tolerances.toml`, against its actuator-only certificate;
//! - `agile_eye_actuators_only` / `agile_eye_all_sources`: the Agile Eye at (30°, 20°, 60°)
//!   with the 18 tolerances of `examples/designs/agile-eye-tolerances.toml`.
//!
//! Clock: per-thread CPU time on 64-bit Linux (as `benches/certify.rs`);
//! `ROBACC_BENCH_CLOCK=wall` for wall time. Run with `cargo bench --bench tolerances`.

use std::hint::black_box;
use std::time::Duration;

use criterion::measurement::Measurement;
use criterion::Criterion;

use robacc_verify::certify::Request;
use robacc_verify::solve::sources::{ScaleWhat, SourceOptions};
use robacc_verify::study::gate::robot_of;
use robacc_verify::study::tolerance::tolerance_bracket;
use robacc_verify::{Design, Real};

fn run<M: Measurement + 'static>(c: Criterion<M>) {
    let mut c = c.configure_from_args();
    let d = |s: &str| Real::decimal(s).expect("literal");
    let pose = [d("0.05"), d("-0.03"), d("10").scaled(Real::deg())];
    let text = include_str!("../examples/designs/3rpr-tolerances.toml");
    let design = Design::from_toml_str(text).expect("example");
    let robot = robot_of(&design).expect("robot");
    let eps = robot.default_eps();
    let sources = robot.sources(&eps, None).expect("planar");
    let req = Request::new(pose, [eps[0], eps[1], eps[2]]);
    let opts = SourceOptions::default();
    // Print what is timed, so a fast time cannot hide a failed certificate.
    let rep = robot
        .certify_sources(&pose, &sources, &opts)
        .expect("certificate");
    for m in &rep.measures {
        eprintln!(
            "[all sources] {}: [{:?}, {:?}] {} ({} pieces)",
            m.key, m.lower, m.upper, m.status, m.pieces
        );
    }
    let b = tolerance_bracket(&robot, &sources, &design.requirements, ScaleWhat::All, 0.01)
        .expect("bracket");
    eprintln!(
        "[bracket] s in [{:?}, {:?}], converged {}, {} certificates",
        b.s_ok, b.s_fail, b.converged, b.certificates
    );
    let mut g = c.benchmark_group("tolerances");
    g.warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    g.bench_function("actuators_only", |bch| {
        bch.iter(|| black_box(robot.certify(black_box(&req)).expect("certificate")))
    });
    g.bench_function("all_sources_gap_1e-3", |bch| {
        bch.iter(|| {
            black_box(
                robot
                    .certify_sources(black_box(&pose), &sources, &opts)
                    .expect("certificate"),
            )
        })
    });
    g.bench_function("bracket_1pc", |bch| {
        bch.iter(|| {
            black_box(
                tolerance_bracket(&robot, &sources, &design.requirements, ScaleWhat::All, 0.01)
                    .expect("bracket"),
            )
        })
    });
    // Six joints and the spherical family, each against its own actuator-only certificate.
    let others: [(&str, &str, Vec<Real>); 2] = [
        (
            "hexapod",
            include_str!("../examples/designs/hexapod-tolerances.toml"),
            vec![d("0"), d("0"), d("0.5"), d("0"), d("0"), d("0")],
        ),
        (
            "agile_eye",
            include_str!("../examples/designs/agile-eye-tolerances.toml"),
            ["30", "20", "60"]
                .map(|a| d(a).scaled(Real::deg()))
                .to_vec(),
        ),
    ];
    for (name, text, pose) in others {
        let design = Design::from_toml_str(text).expect("example");
        let robot = robot_of(&design).expect("robot");
        let eps = robot.default_eps();
        let sources = robot.sources(&eps, None).expect("sources");
        let rep = robot
            .certify_sources(&pose, &sources, &opts)
            .expect("certificate");
        for m in &rep.measures {
            eprintln!(
                "[{name} all sources] {}: [{:?}, {:?}] {} ({} pieces)",
                m.key, m.lower, m.upper, m.status, m.pieces
            );
        }
        let actuators = |bch: &mut criterion::Bencher<'_, M>| {
            if pose.len() == 6 {
                let p: [Real; 6] = pose.clone().try_into().expect("six");
                let e: [Real; 6] = eps.clone().try_into().expect("six");
                let req = Request::new(p, e);
                bch.iter(|| black_box(robot.certify(black_box(&req)).expect("certificate")))
            } else {
                let req = Request::new([pose[0], pose[1], pose[2]], [eps[0], eps[1], eps[2]]);
                bch.iter(|| black_box(robot.certify(black_box(&req)).expect("certificate")))
            }
        };
        g.bench_function(format!("{name}_actuators_only"), actuators);
        g.bench_function(format!("{name}_all_sources"), |bch| {
            bch.iter(|| {
                black_box(
                    robot
                        .certify_sources(black_box(&pose), &sources, &opts)
                        .expect("certificate"),
                )
            })
        });
    }
    g.finish();
    c.final_summary();
}

/// Per-thread CPU time as a criterion measurement (64-bit Linux).
#[cfg(all(target_os = "linux", target_pointer_width = "64"))]
mod thread_cpu {
    use std::time::Duration;

    use criterion::measurement::{Measurement, ValueFormatter, WallTime};

    /// `struct timespec` of 64-bit Linux (`time_t` and `long` are 64 bits).
    #[repr(C)]
    struct Timespec {
        tv_sec: i64,
        tv_nsec: i64,
    }

    extern "C" {
        fn clock_gettime(clock: i32, tp: *mut Timespec) -> i32;
    }

    const CLOCK_THREAD_CPUTIME_ID: i32 = 3;

    /// CPU time consumed so far by the calling thread.
    fn now() -> Duration {
        let mut ts = Timespec {
            tv_sec: 0,
            tv_nsec: 0,
        };
        // SAFETY: `ts` is a valid, writable `struct timespec` for this target.
        let rc = unsafe { clock_gettime(CLOCK_THREAD_CPUTIME_ID, &mut ts) };
        assert_eq!(rc, 0, "clock_gettime(CLOCK_THREAD_CPUTIME_ID) failed");
        Duration::new(ts.tv_sec as u64, ts.tv_nsec as u32)
    }

    /// CPU time of the benchmark thread (the timed routines are single-threaded).
    pub struct ThreadCpu;

    impl Measurement for ThreadCpu {
        type Intermediate = Duration;
        type Value = Duration;

        fn start(&self) -> Duration {
            now()
        }
        fn end(&self, start: Duration) -> Duration {
            now().saturating_sub(start)
        }
        fn add(&self, a: &Duration, b: &Duration) -> Duration {
            *a + *b
        }
        fn zero(&self) -> Duration {
            Duration::ZERO
        }
        fn to_f64(&self, v: &Duration) -> f64 {
            v.as_nanos() as f64
        }
        fn formatter(&self) -> &dyn ValueFormatter {
            // Same unit (ns) as the wall clock, so the same formatting applies.
            WallTime.formatter()
        }
    }
}

fn main() {
    #[cfg(all(target_os = "linux", target_pointer_width = "64"))]
    if !std::env::var("ROBACC_BENCH_CLOCK").is_ok_and(|v| v == "wall") {
        eprintln!("[clock] per-thread CPU time (ROBACC_BENCH_CLOCK=wall for wall time)");
        return run(Criterion::default().with_measurement(thread_cpu::ThreadCpu));
    }
    eprintln!("[clock] wall time");
    run(Criterion::default());
}
