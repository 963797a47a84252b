//! Per-stage timing of one pose and the cost of one residual evaluation per number type
//! (a development aid; the benchmarks are `benches/certify.rs`).
//! Usage: cargo run --release --example stage_timing
use robacc_verify::model::{agile_eye::AgileEye, prr3::Prr3, rpr3::Rpr3, Model};
use robacc_verify::solve::bnb::Options;
use robacc_verify::solve::corners::FloatKinematics;
use robacc_verify::solve::fastpath::analyse;
use robacc_verify::solve::problem::Problem;
use robacc_verify::Real;
use std::hint::black_box;
use std::time::Instant;

fn time<F: FnMut()>(name: &str, n: u32, mut f: F) {
    let t = Instant::now();
    for _ in 0..n {
        f();
    }
    println!(
        "  {name:<24} {:>8.2} µs",
        t.elapsed().as_secs_f64() * 1e6 / n as f64
    );
}

fn run<M: Model<3>>(name: &str, m: &M, pose: [Real; 3], eps: Real) {
    let nodiag = Options {
        direction_diagnostic: false,
        ..Options::default()
    };
    println!("{name}");
    let n = 3000;
    let e = [eps; 3];
    time("nominal<Interval>", n, || {
        black_box(m.nominal::<robacc_verify::Interval>(&pose).unwrap());
    });
    time("float corners", n, || {
        let f = FloatKinematics::new(m, &pose, &e).unwrap();
        black_box(f.corners(m.measures()));
    });
    time("Problem::new", n, || {
        black_box(Problem::new(m, &pose, &e).unwrap());
    });
    time("new+corner enclosures", n, || {
        let p = Problem::new(m, &pose, &e).unwrap();
        let root = *p.root.as_ref().unwrap();
        black_box(robacc_verify::solve::fastpath::corner_enclosures(&p, &root));
    });
    {
        let p = Problem::new(m, &pose, &e).unwrap();
        let root = *p.root.as_ref().unwrap();
        time("jacobian (cell data)", n, || {
            black_box(p.jacobian(&root, &p.t_outer));
        });
        let t = p.t_outer.map(|v| v.mid());
        time("centre_f", n, || {
            black_box(p.centre_f(black_box(&t)));
        });
        time("nominal f64", n, || {
            black_box(m.nominal::<f64>(&pose).unwrap());
        });
    }
    time("new+analyse nodiag", n, || {
        let p = Problem::new(m, &pose, &e).unwrap();
        black_box(analyse(&p, m.measures(), &nodiag));
    });
    time("new+analyse diag", n, || {
        let p = Problem::new(m, &pose, &e).unwrap();
        black_box(analyse(&p, m.measures(), &Options::default()));
    });
    let p = Problem::new(m, &pose, &e).unwrap();
    println!("  pieces {}", p.pieces.len());
    let fp = analyse(&p, m.measures(), &nodiag).unwrap();
    for f in &fp {
        println!(
            "  exact {} {:?}",
            f.corners_exact,
            f.conditions
                .iter()
                .map(|c| (c.name, c.per_joint))
                .collect::<Vec<_>>()
        );
    }
}

fn main() {
    let d = |s: &str| Real::decimal(s).unwrap();
    let deg = |s: &str| d(s).scaled(Real::deg());
    residual_costs(&Rpr3::default(), [d("0.05"), d("0.02"), deg("0")]);
    residual_costs(&Prr3::default(), [d("0.1"), d("0"), deg("0")]);
    residual_costs(&AgileEye::default(), [deg("60"), deg("25"), deg("45")]);
    run(
        "3rpr",
        &Rpr3::default(),
        [d("0.05"), d("0.02"), deg("0")],
        d("2e-4"),
    );
    run(
        "3prr",
        &Prr3::default(),
        [d("0.1"), d("0"), deg("0")],
        d("1e-5"),
    );
    run(
        "agile",
        &AgileEye::default(),
        [deg("60"), deg("25"), deg("45")],
        deg("0.01"),
    );
}

fn residual_costs<M: Model<3>>(m: &M, pose: [Real; 3]) {
    use robacc_verify::arith::ad::{Dual, Jet2};
    use robacc_verify::Interval;
    let nf = m.nominal::<f64>(&pose).unwrap();
    let ni = m.nominal::<Interval>(&pose).unwrap();
    let n = 100000;
    let d = [1e-5, -2e-5, 3e-5];
    let t = [1e-4, 2e-4, -1e-4];
    time("residual f64", n, || {
        black_box(m.residual(&nf, black_box(&d), &t));
    });
    let di = d.map(Interval::point);
    let ti = t.map(|x| Interval::point(x).inflate(1e-4));
    time("residual Interval", n, || {
        black_box(m.residual(&ni, black_box(&di), &ti));
    });
    let dd: [Dual<Interval, 3>; 3] = std::array::from_fn(|i| Dual::var(di[i], i));
    let td = ti.map(Dual::constant);
    time("residual Dual<I,3>", n, || {
        black_box(m.residual(&ni, black_box(&dd), &td));
    });
    let dj = di.map(|v| Jet2::new(v, Interval::point(1.0), Interval::ZERO));
    let tj = ti.map(|v| Jet2::new(v, Interval::point(1.0), Interval::ZERO));
    time("residual Jet2<I>", n, || {
        black_box(m.residual(&ni, black_box(&dj), &tj));
    });
    let a = Interval::point(1.2345);
    let b = Interval::new(-0.5, 0.7).unwrap();
    time("1000 interval mul", 1000, || {
        let mut x = black_box(a);
        for _ in 0..1000 {
            x = black_box(x * b);
        }
        black_box(x);
    });
}
