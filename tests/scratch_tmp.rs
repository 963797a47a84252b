mod common;
use common::*;
#[test]
fn dump() {
    let mut rng = Rng(7);
    for _ in 0..40 {
        let r = 0.245 * rng.unit().sqrt();
        let th = rng.range(0.0, 6.283);
        let phi = if rng.unit() < 0.5 { 0.0 } else { rng.range(-20.0, 20.0) * DEG };
        let p = [r * th.cos(), r * th.sin(), phi];
        let s = RprSampler::new(p);
        let e = 2e-4 * rng.range(0.2, 5.0);
        for m in 0..8 {
            let t: [f64; 3] = std::array::from_fn(|k| if m >> k & 1 == 1 { e } else { -e });
            if let Some(v) = s.eval(&t) {
                println!("rpr {:e} {:e} {:e} {:e} {} {:e} {:e}", p[0], p[1], p[2], e, m, v[0], v[1]);
            }
        }
    }
    for _ in 0..40 {
        let x = rng.range(-0.12, 0.12);
        let y = rng.range(-0.12, 0.12);
        let phi = rng.range(-10.0, 10.0) * DEG;
        let p = [x, y, phi];
        if robacc_verify::kin::planar::prr_ik(p).is_err() { continue; }
        let s = PrrSampler::new(p);
        let e = 1e-5 * rng.range(0.2, 5.0);
        for m in 0..8 {
            let t: [f64; 3] = std::array::from_fn(|k| if m >> k & 1 == 1 { e } else { -e });
            if let Some(v) = s.eval(&t) {
                println!("prr {:e} {:e} {:e} {:e} {} {:e} {:e}", p[0], p[1], p[2], e, m, v[0], v[1]);
            }
        }
    }
}
