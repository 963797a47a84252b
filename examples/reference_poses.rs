use robacc_verify::model::{agile_eye::AgileEye, prr3::Prr3, rpr3::Rpr3, Model};
use robacc_verify::solve::bnb::{maximise, Options};
use robacc_verify::solve::problem::Problem;
use robacc_verify::Real;

fn run<M: Model<3>>(m: &M, pose: [Real; 3], eps: Real, tol: f64) {
    let t0 = std::time::Instant::now();
    let p = Problem::new(m, &pose, &[eps; 3]).unwrap();
    println!("{} root: {:?}", m.name(), p.root.as_ref().map(|_| "ok"));
    let opts = Options {
        rel_tol: tol,
        ..Default::default()
    };
    for meas in m.measures() {
        let b = maximise(&p, *meas, &opts);
        println!(
            "  {:12} [{:.12e}, {:.12e}] {:?} {:?} w={:?} {:?}",
            meas.key(),
            b.lower,
            b.upper,
            b.status,
            b.reason,
            b.witness.map(|w| w.map(|x| (x / eps.f).round())),
            b.stats
        );
    }
    println!("  total {:?}", t0.elapsed());
}

fn main() {
    let d = |s: &str| Real::decimal(s).unwrap();
    let deg = |s: &str| d(s).scaled(Real::deg());
    run(
        &Rpr3::default(),
        [d("0.05"), d("0.02"), deg("0")],
        d("2e-4"),
        1e-9,
    );
    run(
        &Rpr3::default(),
        [d("-0.1"), d("-0.1"), deg("10")],
        d("2e-4"),
        1e-9,
    );
    run(
        &Prr3::default(),
        [d("0.1"), d("0"), deg("0")],
        d("1e-5"),
        1e-9,
    );
    run(
        &Prr3::default(),
        [d("-0.05"), d("0.15"), deg("10")],
        d("1e-5"),
        1e-9,
    );
    run(
        &Prr3::default(),
        [d("0"), d("0"), deg("0")],
        d("1e-5"),
        1e-9,
    );
    let e = deg("0.01");
    run(
        &AgileEye::default(),
        [deg("60"), deg("25"), deg("45")],
        e,
        1e-9,
    );
    run(
        &AgileEye::default(),
        [deg("200"), deg("45"), deg("110")],
        e,
        1e-9,
    );
}
