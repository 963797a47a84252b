use robacc_verify::model::{rpr3::Rpr3, prr3::Prr3, Model};
use robacc_verify::problem::{jac_f, Problem};
use robacc_verify::linalg::inverse;
use robacc_verify::Real;
fn var<M: Model<3>>(m: &M, pose: [Real; 3], eps: Real) -> [f64; 3] {
    let p = Problem::new(m, &pose, &[eps; 3]).unwrap();
    let mut out = [0.0; 3];
    for k in 0..3 {
        let mut angs = vec![];
        let n = 6;
        for a in 0..=n { for b in 0..=n { for c in 0..=n {
            let t = [a, b, c].map(|i| eps.f * (2.0 * i as f64 / n as f64 - 1.0));
            let d = p.solve_f(&t).unwrap();
            let gd = jac_f(m, &p.nom_f, &d, &t, true);
            let gt = jac_f(m, &p.nom_f, &d, &t, false);
            let c = inverse(&gd).unwrap();
            let jx = -(0..3).map(|j| c[0][j] * gt[j][k]).sum::<f64>();
            let jy = -(0..3).map(|j| c[1][j] * gt[j][k]).sum::<f64>();
            angs.push(jy.atan2(jx));
        }}}
        let mn = angs.iter().cloned().fold(f64::INFINITY, f64::min);
        let mx = angs.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        out[k] = (mx - mn).to_degrees();
    }
    out
}
fn main() {
    let d = |s: &str| Real::decimal(s).unwrap();
    let deg = |s: &str| d(s).scaled(Real::deg());
    for r in ["0", "0.1", "0.2", "0.24", "0.245"] {
        println!("3rpr r={r} phi=0: {:?}", var(&Rpr3::default(), [d(r), d("0"), deg("0")], d("2e-4")));
        println!("3rpr r={r} phi=10 (y): {:?}", var(&Rpr3::default(), [d("0"), d(r), deg("10")], d("2e-4")));
    }
    for r in ["0", "0.1"] {
        println!("3prr x={r}: {:?}", var(&Prr3::default(), [d(r), d("0"), deg("0")], d("1e-5")));
    }
}
