use robacc_verify::model::{agile_eye::AgileEye, Model};
use robacc_verify::Real;
fn main() {
    let d = |s: &str| Real::decimal(s).unwrap();
    let deg = |s: &str| d(s).scaled(Real::deg());
    let m = AgileEye::default();
    let nf = m.nominal::<f64>(&[deg("60"), deg("25"), deg("45")]).unwrap();
    let n = 2_000_000;
    let t0 = std::time::Instant::now();
    let mut acc = [1e-5, 2e-5, -1e-5];
    let t = [1e-4, -1e-4, 1e-4];
    for _ in 0..n {
        let g = m.residual(&nf, &acc, &t);
        acc = [acc[0] - 1e-3 * g[0], acc[1] - 1e-3 * g[1], acc[2] - 1e-3 * g[2]];
    }
    println!("{:?} {:?}", t0.elapsed() / n, acc);
}
