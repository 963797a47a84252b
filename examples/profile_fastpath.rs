//! A loop for profilers (callgrind, perf) over the bench group `fastpath_nodiag`
//! (`benches/certify.rs`): `Problem::new` + `analyse` without the direction diagnostic, or
//! the float corner path (`float`), at one of the bench cases, many times.
//!
//! Usage: `cargo run --release --example profile_fastpath -- <case> [fast|float] [N]`, with
//! `<case>` one of the bench ids (`3rpr/0.05,0.02,0deg`, `3prr/0,0,0deg`,
//! `agile-eye/60,25,45deg`, `design-3rrr/0.02,-0.01,5deg`, …; `list` prints them). Under
//! callgrind the instruction count per iteration is `(total − N=0 total) / N`, or simply the
//! difference of two runs with different `N` divided by the difference of `N`.
use std::hint::black_box;

use robacc_verify::certify::robots::{Kinematics, Robot};
use robacc_verify::model::Model;
use robacc_verify::solve::bnb::Options;
use robacc_verify::solve::corners::FloatKinematics;
use robacc_verify::solve::fastpath::analyse;
use robacc_verify::solve::problem::Problem;
use robacc_verify::Real;

/// The cases of `benches/certify.rs`: robot, pose label, pose (m or degrees).
const CASES: [(&str, &str, [&str; 3], bool); 13] = [
    ("3rpr", "0.05,0.02,0deg", ["0.05", "0.02", "0"], false),
    ("3rpr", "-0.1,-0.1,10deg", ["-0.1", "-0.1", "10"], false),
    ("3rpr", "0.2,0.05,0deg", ["0.2", "0.05", "0"], false),
    ("3prr", "0.1,0,0deg", ["0.1", "0", "0"], false),
    ("3prr", "-0.05,0.15,10deg", ["-0.05", "0.15", "10"], false),
    ("3prr", "0,0,0deg", ["0", "0", "0"], false),
    ("agile-eye", "60,25,45deg", ["60", "25", "45"], true),
    ("agile-eye", "200,45,110deg", ["200", "45", "110"], true),
    ("agile-eye", "0,0,60deg", ["0", "0", "60"], true),
    (
        "design-3rpr",
        "0.05,-0.03,10deg",
        ["0.05", "-0.03", "10"],
        false,
    ),
    (
        "design-3rpr-prismatic",
        "0.05,-0.03,10deg",
        ["0.05", "-0.03", "10"],
        false,
    ),
    (
        "design-3prr",
        "0.02,0.01,5deg",
        ["0.02", "0.01", "5"],
        false,
    ),
    (
        "design-3rrr",
        "0.02,-0.01,5deg",
        ["0.02", "-0.01", "5"],
        false,
    ),
];

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let case = a.get(1).map_or("3rpr/0.05,0.02,0deg", |s| s.as_str());
    if case == "list" {
        for (r, l, _, _) in CASES {
            println!("{r}/{l}");
        }
        return;
    }
    let float = a.get(2).is_some_and(|s| s == "float");
    let n: u32 = a.get(3).and_then(|s| s.parse().ok()).unwrap_or(1000);
    let (name, _, p, angles) = CASES
        .iter()
        .find(|(r, l, _, _)| format!("{r}/{l}") == case)
        .unwrap_or_else(|| panic!("unknown case {case} (try `list`)"));
    let d = |s: &str| Real::decimal(s).expect("decimal");
    let deg = |s: &str| d(s).scaled(Real::deg());
    let pose: [Real; 3] = std::array::from_fn(|k| {
        if *angles || k == 2 {
            deg(p[k])
        } else {
            d(p[k])
        }
    });
    let r = match name.strip_prefix("design-") {
        Some(family) => Robot::resolve(
            &format!(
                "{}/examples/designs/{family}.toml",
                env!("CARGO_MANIFEST_DIR")
            ),
            None,
        )
        .expect("example design"),
        None => Robot::by_name(name, None).expect("built-in robot"),
    };
    let t = std::time::Instant::now();
    let cpu0 = thread_cpu();
    match r.kinematics() {
        Kinematics::Rpr3(m) => run(m, &pose, float, n),
        Kinematics::Prr3(m) => run(m, &pose, float, n),
        Kinematics::Rpr3Prismatic(m) => run(m, &pose, float, n),
        Kinematics::Rrr3(m) => run(m, &pose, float, n),
        Kinematics::Srrr3(m) => run(m, &pose, float, n),
        Kinematics::GoughStewart(_) => panic!("three joints only"),
    }
    let what = if float {
        "float corners"
    } else {
        "fastpath_nodiag"
    };
    let cpu = thread_cpu() - cpu0;
    println!(
        "{case} {what}: {:?} per iteration (wall), {:?} (thread CPU), {n} iterations",
        t.elapsed() / n.max(1),
        cpu / n.max(1)
    );
}

/// CPU time of the calling thread (Linux; zero elsewhere).
fn thread_cpu() -> std::time::Duration {
    #[cfg(all(target_os = "linux", target_pointer_width = "64"))]
    {
        #[repr(C)]
        struct Timespec {
            tv_sec: i64,
            tv_nsec: i64,
        }
        extern "C" {
            fn clock_gettime(clock: i32, tp: *mut Timespec) -> i32;
        }
        let mut ts = Timespec {
            tv_sec: 0,
            tv_nsec: 0,
        };
        // SAFETY: a valid pointer to a `struct timespec` of 64-bit Linux;
        // CLOCK_THREAD_CPUTIME_ID = 3.
        if unsafe { clock_gettime(3, &mut ts) } == 0 {
            return std::time::Duration::new(ts.tv_sec as u64, ts.tv_nsec as u32);
        }
    }
    std::time::Duration::ZERO
}

fn run<M: Model<3>>(model: &M, pose: &[Real; 3], float: bool, n: u32) {
    let eps = [model.reference_eps(); 3];
    let opts = Options {
        direction_diagnostic: false,
        ..Options::default()
    };
    if !float {
        let p = Problem::new(model, pose, &eps).expect("problem");
        let fp = analyse(&p, model.measures(), &opts).expect("branch proved");
        assert!(fp.iter().all(|f| f.certified.is_some()), "fast path proved");
    }
    for _ in 0..n {
        if float {
            let fk = FloatKinematics::new(black_box(model), black_box(pose), black_box(&eps))
                .expect("float kinematics");
            black_box(fk.corners(black_box(model.measures())));
        } else {
            let p =
                Problem::new(black_box(model), black_box(pose), black_box(&eps)).expect("problem");
            black_box(analyse(&p, black_box(model.measures()), &opts));
        }
    }
}
