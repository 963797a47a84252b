//! Stage timing of 3-RPR map nodes near the singular circle (issue 12): the branch proof
//! (how many pieces), the fast path, the branch and bound.
//! Usage: cargo run --release --example near_circle_stages -- [GRID] [R_MIN]
use std::collections::BTreeMap;
use std::time::Instant;

use robacc_verify::model::{rpr3::Rpr3, Model};
use robacc_verify::sets::Region;
use robacc_verify::solve::bnb::{maximise, Options};
use robacc_verify::solve::fastpath::analyse;
use robacc_verify::solve::problem::Problem;
use robacc_verify::study::map::{nodes, Domain};
use robacc_verify::Real;

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let grid: usize = a.get(1).and_then(|s| s.parse().ok()).unwrap_or(1001);
    let r_min: f64 = a.get(2).and_then(|s| s.parse().ok()).unwrap_or(0.2435);
    let m = Rpr3::default();
    let eps = [Real::decimal("2e-4").unwrap(); 3];
    let opts = Options {
        direction_diagnostic: false,
        ..Options::default()
    };
    let domain = Domain::Planar {
        region: Region::parse("disk:0.245").expect("region"),
        phi: vec![0.0],
    };
    let all = nodes(&domain, grid);
    // pieces -> (count, setup s, fast s, bnb s, not exact)
    let mut by: BTreeMap<usize, (usize, f64, f64, f64, usize)> = BTreeMap::new();
    for n in all.iter().filter(|n| n.pose[0].hypot(n.pose[1]) >= r_min) {
        let pose = n.pose.map(Real::from_f64);
        let t0 = Instant::now();
        let p = Problem::new(&m, &pose, &eps).unwrap();
        let t1 = Instant::now();
        let f = analyse(&p, m.measures(), &opts);
        let t2 = Instant::now();
        let mut bad = 0;
        for (i, meas) in m.measures().iter().enumerate() {
            let ok = f.as_ref().is_some_and(|f| f[i].corners_exact);
            if !ok {
                bad += 1;
                std::hint::black_box(maximise(&p, *meas, &opts));
            }
        }
        let t3 = Instant::now();
        let e = by.entry(p.pieces.len()).or_default();
        e.0 += 1;
        e.1 += (t1 - t0).as_secs_f64();
        e.2 += (t2 - t1).as_secs_f64();
        e.3 += (t3 - t2).as_secs_f64();
        e.4 += usize::from(bad > 0);
    }
    println!("pieces: nodes, setup us/node, fast path us/node, bnb us/node, nodes with bnb");
    for (k, (c, s, f, b, bad)) in by {
        let c2 = c as f64;
        println!(
            "{k:>5}: {c:>6} {:>10.1} {:>10.1} {:>10.1} {bad}",
            s / c2 * 1e6,
            f / c2 * 1e6,
            b / c2 * 1e6
        );
    }
}
