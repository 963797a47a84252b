use robacc_verify::corners::FloatKinematics;
use robacc_verify::model::{agile_eye::AgileEye, Model};
use robacc_verify::Real;
fn main() {
    let d = |s: &str| Real::decimal(s).unwrap();
    let deg = |s: &str| d(s).scaled(Real::deg());
    let m = AgileEye::default();
    let pose = [deg("60"), deg("25"), deg("45")];
    let e = [deg("0.01"); 3];
    let t = std::time::Instant::now();
    for _ in 0..200000 {
        let f = FloatKinematics::new(&m, &pose, &e).unwrap();
        std::hint::black_box(f.corners(m.measures()));
    }
    println!("{:?}", t.elapsed() / 200000);
}
