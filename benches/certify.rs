//! Phase-by-phase timing of the certification of one pose, against the paper's plain float
//! corner method as the baseline.
//!
//! Groups (one benchmark per robot × pose in each, ids `<robot>/<pose>`):
//! - `corners_float`: [`FloatKinematics::new`] + [`FloatKinematics::corners`] (the baseline);
//! - `certify_both_1e-6`: [`Robot::certify`] with [`Method::Both`] at `rel_tol = 1e-6`;
//! - `certify_both_nodiag_1e-6`: the same without the direction diagnostic;
//! - `certify_bnb_1e-6`, `certify_bnb_1e-9`: [`Method::Certify`] (branch and bound only);
//! - `setup`: [`Problem::new`] alone (nominal data and branch proof);
//! - `fastpath_nodiag`: [`Problem::new`] + [`analyse`] without the direction diagnostic: the
//!   fast path's certificate alone, without the report that `Robot::certify` builds around it.
//!
//! Robots: the built-ins (the hexapod in `hexapod_benches`: `corners_float`,
//! `certify_both_1e-6`, `certify_bnb_1e-9`), and one example design per planar family (`design-<family>`, from
//! `examples/designs/`). All inputs are fixed: the poses are exact decimals and ε is the
//! robot's reference ε (a design's `eps`).
//! Before timing, every certify configuration is run once and its status printed to
//! stderr, so that a fast time cannot hide a failed certificate.
//!
//! Clock: per-thread CPU time (`CLOCK_THREAD_CPUTIME_ID`) on 64-bit Linux, so that other
//! processes on a shared machine do not inflate the numbers (everything timed here is
//! single-threaded); `ROBACC_BENCH_CLOCK=wall` selects criterion's wall clock instead (the
//! only clock on other platforms). Criterion's reports store values in ns either way.
//!
//! Run with `cargo bench --bench certify`; `cargo bench --bench certify -- corners_float`
//! selects a group.

use std::hint::black_box;
use std::time::Duration;

use criterion::measurement::Measurement;
use criterion::{BenchmarkGroup, BenchmarkId, Criterion};

use robacc_verify::certify::robots::{Kinematics, Robot};
use robacc_verify::certify::{Method, Request};
use robacc_verify::model::Model;
use robacc_verify::solve::bnb::Options;
use robacc_verify::solve::corners::FloatKinematics;
use robacc_verify::solve::fastpath::analyse;
use robacc_verify::solve::problem::Problem;
use robacc_verify::Real;

/// One benchmark case: a robot at a nominal pose.
struct Case {
    robot: &'static str,
    /// Short label of the pose for the benchmark id (user units: m and degrees).
    label: &'static str,
    pose: [Real; 3],
}

fn d(s: &str) -> Real {
    Real::decimal(s).expect("decimal literal")
}

fn deg(s: &str) -> Real {
    d(s).scaled(Real::deg())
}

fn cases() -> Vec<Case> {
    vec![
        Case {
            robot: "3rpr",
            label: "0.05,0.02,0deg",
            pose: [d("0.05"), d("0.02"), deg("0")],
        },
        Case {
            robot: "3rpr",
            label: "-0.1,-0.1,10deg",
            pose: [d("-0.1"), d("-0.1"), deg("10")],
        },
        Case {
            robot: "3rpr",
            label: "0.2,0.05,0deg",
            pose: [d("0.2"), d("0.05"), deg("0")],
        },
        Case {
            robot: "3prr",
            label: "0.1,0,0deg",
            pose: [d("0.1"), d("0"), deg("0")],
        },
        Case {
            robot: "3prr",
            label: "-0.05,0.15,10deg",
            pose: [d("-0.05"), d("0.15"), deg("10")],
        },
        Case {
            robot: "3prr",
            label: "0,0,0deg",
            pose: [d("0"), d("0"), deg("0")],
        },
        Case {
            robot: "agile-eye",
            label: "60,25,45deg",
            pose: [deg("60"), deg("25"), deg("45")],
        },
        Case {
            robot: "agile-eye",
            label: "200,45,110deg",
            pose: [deg("200"), deg("45"), deg("110")],
        },
        Case {
            robot: "agile-eye",
            label: "0,0,60deg",
            pose: [deg("0"), deg("0"), deg("60")],
        },
        // One design per planar family (examples/designs/), at its documented pose.
        Case {
            robot: "design-3rpr",
            label: "0.05,-0.03,10deg",
            pose: [d("0.05"), d("-0.03"), deg("10")],
        },
        Case {
            robot: "design-3rpr-prismatic",
            label: "0.05,-0.03,10deg",
            pose: [d("0.05"), d("-0.03"), deg("10")],
        },
        Case {
            robot: "design-3prr",
            label: "0.02,0.01,5deg",
            pose: [d("0.02"), d("0.01"), deg("5")],
        },
        Case {
            robot: "design-3rrr",
            label: "0.02,-0.01,5deg",
            pose: [d("0.02"), d("-0.01"), deg("5")],
        },
    ]
}

/// A built-in robot by name, or for `design-<family>` the example design file of that family.
fn robot(c: &Case) -> Robot {
    match c.robot.strip_prefix("design-") {
        Some(family) => Robot::resolve(
            &format!(
                "{}/examples/designs/{family}.toml",
                env!("CARGO_MANIFEST_DIR")
            ),
            None,
        )
        .expect("example design"),
        None => Robot::by_name(c.robot, None).expect("built-in robot"),
    }
}

fn request(r: &Robot, c: &Case, method: Method, rel_tol: f64, diag: bool) -> Request<3> {
    Request {
        pose: c.pose,
        eps: [r.reference_eps(); 3],
        options: Options {
            rel_tol,
            direction_diagnostic: diag,
            ..Options::default()
        },
        method,
        edges: None,
    }
}

fn id(c: &Case) -> BenchmarkId {
    BenchmarkId::new(c.robot, c.label)
}

fn configure<T: Measurement>(g: &mut BenchmarkGroup<'_, T>) {
    g.sample_size(30)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
}

/// The certify configurations timed below, with their group names.
/// `certify_both_nodiag` skips the fast path's direction diagnostic (a reported figure that
/// no proof uses): the cost of the certificate alone.
const CERTIFY: [(&str, Method, f64, bool); 4] = [
    ("certify_both_1e-6", Method::Both, 1e-6, true),
    ("certify_both_nodiag_1e-6", Method::Both, 1e-6, false),
    ("certify_bnb_1e-6", Method::Certify, 1e-6, true),
    ("certify_bnb_1e-9", Method::Certify, 1e-9, true),
];

/// Runs every certify configuration once and prints what it proved (not timed).
fn sanity(cases: &[Case]) {
    for c in cases {
        let r = robot(c);
        for (name, method, tol, diag) in CERTIFY {
            match r.certify(&request(&r, c, method, tol, diag)) {
                Ok(rep) => {
                    let ms: Vec<String> = rep
                        .measures
                        .iter()
                        .map(|m| {
                            format!(
                                "{}={:?}/{}/boxes={}",
                                m.key,
                                m.status,
                                m.fast_path.verdict.as_str(),
                                m.stats.boxes
                            )
                        })
                        .collect();
                    eprintln!(
                        "[sanity] {}/{} {name}: {:?} branch_proved={} {}",
                        c.robot,
                        c.label,
                        rep.status,
                        rep.branch_proved,
                        ms.join(" ")
                    );
                }
                Err(e) => eprintln!("[sanity] {}/{} {name}: setup error: {e}", c.robot, c.label),
            }
        }
    }
}

/// One group timing a model-generic phase: dispatches on the robot to call `$iter` (generic in
/// the model) with the concrete model of each case.
macro_rules! model_group {
    ($cr:expr, $name:literal, $cases:expr, $iter:ident) => {{
        let mut g = $cr.benchmark_group($name);
        configure(&mut g);
        for c in $cases {
            match robot(c).kinematics() {
                Kinematics::Rpr3(m) => {
                    g.bench_with_input(id(c), &c.pose, |b, pose| $iter(b, m, pose))
                }
                Kinematics::Prr3(m) => {
                    g.bench_with_input(id(c), &c.pose, |b, pose| $iter(b, m, pose))
                }
                Kinematics::Rpr3Prismatic(m) => {
                    g.bench_with_input(id(c), &c.pose, |b, pose| $iter(b, m, pose))
                }
                Kinematics::Rrr3(m) => {
                    g.bench_with_input(id(c), &c.pose, |b, pose| $iter(b, m, pose))
                }
                Kinematics::Srrr3(m) => {
                    g.bench_with_input(id(c), &c.pose, |b, pose| $iter(b, m, pose))
                }
                // Six joints: timed by `hexapod_benches`.
                Kinematics::GoughStewart(_) => continue,
            };
        }
        g.finish();
    }};
}

fn benches<T: Measurement + 'static>(cr: &mut Criterion<T>) {
    let cases = cases();
    sanity(&cases);

    // One group per phase, in the order of the module docs. The model-generic phases
    // dispatch on the robot to call the generic `FloatKinematics` and `Problem` directly.
    model_group!(cr, "corners_float", &cases, corners_iter);
    for (name, method, tol, diag) in CERTIFY {
        let mut g = cr.benchmark_group(name);
        configure(&mut g);
        for c in &cases {
            let r = robot(c);
            let req = request(&r, c, method, tol, diag);
            g.bench_with_input(id(c), &req, |b, req| {
                b.iter(|| black_box(r.certify(black_box(req))))
            });
        }
        g.finish();
    }
    model_group!(cr, "setup", &cases, setup_iter);
    model_group!(cr, "fastpath_nodiag", &cases, fastpath_iter);
    hexapod_benches(cr);
}

/// The hexapod (six joints) at its home pose and at the README's second check pose, ε = 10 µm:
/// the same groups as above with ids `hexapod/<pose>` (`corners_float`: 64 float direct
/// kinematics solves).
fn hexapod_benches<T: Measurement + 'static>(cr: &mut Criterion<T>) {
    let r = Robot::by_name("hexapod", None).expect("built-in");
    let Kinematics::GoughStewart(model) = r.kinematics() else {
        return;
    };
    let poses: [(&str, [Real; 6]); 2] = [
        (
            "home",
            [d("0"), d("0"), d("0.5"), deg("0"), deg("0"), deg("0")],
        ),
        (
            "0.05,-0.03,0.55,30deg,8deg,5deg",
            [
                d("0.05"),
                d("-0.03"),
                d("0.55"),
                deg("30"),
                deg("8"),
                deg("5"),
            ],
        ),
    ];
    let eps = [r.reference_eps(); 6];
    let req = |pose: [Real; 6], method: Method, rel_tol: f64| Request {
        pose,
        eps,
        options: Options {
            rel_tol,
            ..Options::default()
        },
        method,
        edges: None,
    };
    for (label, pose) in &poses {
        let rep = r.certify(&req(*pose, Method::Both, 1e-6)).expect("certify");
        eprintln!(
            "[sanity] hexapod/{label}: {:?} fast path {:?}",
            rep.status,
            rep.measures
                .iter()
                .map(|m| m.fast_path.verdict.as_str())
                .collect::<Vec<_>>()
        );
    }
    let mut g = cr.benchmark_group("corners_float");
    configure(&mut g);
    for (label, pose) in &poses {
        g.bench_with_input(BenchmarkId::new("hexapod", label), pose, |b, pose| {
            b.iter(|| {
                let fk = FloatKinematics::new(black_box(model), black_box(pose), &eps)
                    .expect("float kinematics");
                black_box(fk.corners(model.measures()))
            })
        });
    }
    g.finish();
    for (name, method, tol) in [
        ("certify_both_1e-6", Method::Both, 1e-6),
        ("certify_bnb_1e-9", Method::Certify, 1e-9),
    ] {
        let mut g = cr.benchmark_group(name);
        configure(&mut g);
        for (label, pose) in &poses {
            let rq = req(*pose, method, tol);
            g.bench_with_input(BenchmarkId::new("hexapod", label), &rq, |b, rq| {
                b.iter(|| black_box(r.certify(black_box(rq))))
            });
        }
        g.finish();
    }
}

/// The baseline: float nominal data and the `2ⁿ` corner solves, all measures.
fn corners_iter<M: Model<3>, T: Measurement>(
    b: &mut criterion::Bencher<'_, T>,
    model: &M,
    pose: &[Real; 3],
) {
    let eps = [model.reference_eps(); 3];
    let measures = model.measures();
    b.iter(|| {
        let fk = FloatKinematics::new(black_box(model), black_box(pose), black_box(&eps))
            .expect("float kinematics");
        black_box(fk.corners(black_box(measures)))
    })
}

/// The fast path's certificate without the report: branch proof, tests, verified corners.
fn fastpath_iter<M: Model<3>, T: Measurement>(
    b: &mut criterion::Bencher<'_, T>,
    model: &M,
    pose: &[Real; 3],
) {
    let eps = [model.reference_eps(); 3];
    let opts = Options {
        direction_diagnostic: false,
        ..Options::default()
    };
    let p = Problem::new(model, pose, &eps).expect("problem");
    let fp = analyse(&p, model.measures(), &opts).expect("branch proved");
    assert!(
        fp.iter().all(|f| f.certified.is_some()),
        "the fast path certifies every measure at the benchmark poses"
    );
    b.iter(|| {
        let p = Problem::new(black_box(model), black_box(pose), black_box(&eps)).expect("problem");
        black_box(analyse(&p, black_box(model.measures()), &opts))
    })
}

/// Interval setup: nominal data in floats and intervals, and the branch proof.
fn setup_iter<M: Model<3>, T: Measurement>(
    b: &mut criterion::Bencher<'_, T>,
    model: &M,
    pose: &[Real; 3],
) {
    let eps = [model.reference_eps(); 3];
    b.iter(|| {
        black_box(Problem::new(
            black_box(model),
            black_box(pose),
            black_box(&eps),
        ))
    })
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

fn run<T: Measurement + 'static>(c: Criterion<T>) {
    let mut c = c.configure_from_args();
    benches(&mut c);
    c.final_summary();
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
