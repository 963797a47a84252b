//! Issue 23: certified bounds over the actuator box × geometric tolerances × joint
//! clearances, checked against dense independent samples of the whole set with the plain-f64
//! kinematics of `tests/common/families.rs` (perturbed geometry, displaced joint centres),
//! never the library's models or solver.

// Negated comparisons are deliberate: a NaN must fail every check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod common;
#[path = "common/families.rs"]
mod families;

use common::Rng;
use families::{planar_of, Planar};
use robacc_verify::design::{Design, Geometry};
use robacc_verify::model::Model;
use robacc_verify::solve::bnb::Status;
use robacc_verify::solve::sources::{certify_sources, SourceOptions, Sources};
use robacc_verify::Real;

fn d(s: &str) -> Real {
    Real::decimal(s).unwrap()
}

/// The independent geometry of a planar design perturbed by `g` in the README's layout
/// (per leg, the components of the family's parameters in order), and the displacements of
/// the passive joints' centres `[base-side, platform]` per leg from the clearance part.
fn perturbed(p: &Planar, g: &[f64]) -> (Planar, [[[f64; 2]; 2]; 3]) {
    let mut p = p.clone();
    let mut clear = [[[0.0; 2]; 2]; 3];
    let add = |v: &mut [f64; 2], k: usize| {
        v[0] += g[k];
        v[1] += g[k + 1];
    };
    match &mut p {
        Planar::Rpr { a, b } => {
            for i in 0..3 {
                add(&mut a[i], 4 * i);
                add(&mut b[i], 4 * i + 2);
                clear[i][1] = [g[12 + 2 * i], g[13 + 2 * i]];
            }
        }
        Planar::RprPrismatic { a, b } => {
            for i in 0..3 {
                add(&mut a[i], 4 * i);
                add(&mut b[i], 4 * i + 2);
                clear[i] = [[g[12 + 4 * i], g[13 + 4 * i]], [g[14 + 4 * i], g[15 + 4 * i]]];
            }
        }
        Planar::Prr { g: go, t, l, c, .. } => {
            for i in 0..3 {
                let k = 6 * i;
                add(&mut go[i], k);
                let (s, co) = g[k + 2].sin_cos();
                t[i] = [co * t[i][0] - s * t[i][1], s * t[i][0] + co * t[i][1]];
                l[i] += g[k + 3];
                add(&mut c[i], k + 4);
                clear[i] = [[g[18 + 4 * i], g[19 + 4 * i]], [g[20 + 4 * i], g[21 + 4 * i]]];
            }
        }
        Planar::Rrr { a, l1, l2, b, .. } => {
            for i in 0..3 {
                let k = 6 * i;
                add(&mut a[i], k);
                l1[i] += g[k + 2];
                l2[i] += g[k + 3];
                add(&mut b[i], k + 4);
                clear[i] = [[g[18 + 4 * i], g[19 + 4 * i]], [g[20 + 4 * i], g[21 + 4 * i]]];
            }
        }
    }
    (p, clear)
}

/// A random point of the set: each box coordinate at a corner (probability 0.8) or inside,
/// each ball's point on its sphere (0.8) or inside.
fn sample(rng: &mut Rng, s: &Sources, inner: &[f64]) -> Vec<f64> {
    let n = s.radius.len();
    let mut e = vec![0.0; n];
    let mut k = 0;
    while k < n {
        if let Some(&(b, dim)) = s.balls.iter().find(|&&(b, _)| b == k) {
            let ang = rng.range(0.0, std::f64::consts::TAU);
            let rad = if rng.unit() < 0.8 { 1.0 } else { rng.unit().sqrt() };
            let r = inner[b] * rad;
            assert_eq!(dim, 2);
            e[b] = r * ang.cos() * (1.0 - 1e-15);
            e[b + 1] = r * ang.sin() * (1.0 - 1e-15);
            k += dim;
            continue;
        }
        e[k] = if rng.unit() < 0.8 {
            if rng.unit() < 0.5 {
                inner[k]
            } else {
                -inner[k]
            }
        } else {
            rng.range(-inner[k], inner[k])
        };
        k += 1;
    }
    e
}

/// `(position, orientation)` error of the perturbed robot at the sources `e`.
fn errors(p: &Planar, p0: &[f64; 3], q0: &[f64; 3], e: &[f64]) -> Option<[f64; 2]> {
    let (pp, clear) = perturbed(p, &e[3..]);
    let t = [e[0], e[1], e[2]];
    let x = pp.dk_c(p0, q0, &t, &clear)?;
    Some([(x[0] - p0[0]).hypot(x[1] - p0[1]), (x[2] - p0[2]).abs()])
}

/// Checks a certificate over `sources` at `pose` against `samples` independent samples and
/// the witness; returns the bounds `[(lower, upper); 2]`.
fn check_design<M: Model<3>>(
    design: &Design,
    model: &M,
    pose: [Real; 3],
    sources: &Sources,
    samples: usize,
    seed: u64,
) -> [(f64, f64); 2] {
    let rep = certify_sources(model, &pose, sources, &SourceOptions::default()).unwrap();
    assert!(rep.branch.is_ok(), "{:?}", rep.branch);
    let planar = planar_of(design);
    let p0 = pose.map(|r| r.f);
    let q0 = planar.ik(&p0).unwrap();
    let inner: Vec<f64> = sources.radius.iter().map(|r| r.iv.inf()).collect();
    let mut rng = Rng(seed);
    let mut max = [0.0f64; 2];
    for _ in 0..samples {
        let e = sample(&mut rng, sources, &inner);
        let v = errors(&planar, &p0, &q0, &e).expect("independent DK converges");
        for m in 0..2 {
            max[m] = max[m].max(v[m]);
        }
    }
    let mut out = [(0.0, 0.0); 2];
    for (m, b) in rep.bounds.iter().enumerate() {
        assert_eq!(b.status, Status::Certified, "{b:?}");
        let (lo, up) = (b.lower.unwrap(), b.upper.unwrap());
        assert!(
            max[m] <= up * (1.0 + 1e-9),
            "measure {m}: sampled max {} above the upper bound {up}",
            max[m]
        );
        assert!(lo <= up && (up - lo) <= 1e-3 * up, "{lo} {up}");
        // The lower bound is attained at the reported point (independent evaluation).
        let w = b.witness.as_ref().unwrap();
        for (k, v) in w.iter().enumerate() {
            assert!(v.abs() <= inner[k] * (1.0 + 1e-12), "witness outside the set");
        }
        let at = errors(&planar, &p0, &q0, w).unwrap()[m];
        assert!(
            (at - lo).abs() <= 1e-9 * lo + 1e-15,
            "measure {m}: lower {lo} is not the independent value {at} at the witness"
        );
        // And it is near the sampled maximum (the witness is the worst case, not any point).
        assert!(lo >= max[m] * (1.0 - 2e-3), "lower {lo} far below the sampled max {}", max[m]);
        out[m] = (lo, up);
    }
    out
}

fn rpr3_sources(model: &robacc_verify::model::rpr3::Rpr3, tol: &str, clear: &str) -> Sources {
    let params = model.geometric_parameters();
    let within = vec![d(tol); 12];
    let joints = model.clearance_joints();
    Sources::new(&model.eps, &params, &within, &joints, &[d(clear); 3])
}

/// Every planar family's example design with every parameter toleranced (20 µm on lengths,
/// 1e-4 rad on the 3-PRR's guide directions) and every passive joint with 5 µm of clearance.
#[test]
fn every_planar_family_all_sources_against_samples() {
    use robacc_verify::design::tolerance::source_lists;
    let deg = |x: &str| d(x).scaled(Real::deg());
    let cases = [
        ("3rpr.toml", [d("0.05"), d("-0.03"), deg("10")]),
        ("3rpr-prismatic.toml", [d("0.05"), d("-0.03"), deg("10")]),
        ("3prr.toml", [d("0.02"), d("0.01"), deg("5")]),
        ("3rrr.toml", [d("0.02"), d("-0.01"), deg("5")]),
    ];
    for (k, (file, pose)) in cases.into_iter().enumerate() {
        let path = format!("{}/examples/designs/{file}", env!("CARGO_MANIFEST_DIR"));
        let design = Design::load(&path).unwrap();
        let (params, joints) = source_lists(&design.geometry);
        let mut within = Vec::new();
        for p in &params {
            for _ in p.components {
                within.push(if p.angle { d("1e-4") } else { d("20e-6") });
            }
        }
        let eps = design.default_eps();
        let s = Sources::new(&eps, &params, &within, &joints, &vec![d("5e-6"); joints.len()]);
        let b = match &design.geometry {
            Geometry::Rpr3(m) => check_design(&design, m, pose, &s, 1500, 11 + k as u64),
            Geometry::Rpr3Prismatic(m) => check_design(&design, m, pose, &s, 1500, 11 + k as u64),
            Geometry::Prr3(m) => check_design(&design, m, pose, &s, 1500, 11 + k as u64),
            Geometry::Rrr3(m) => check_design(&design, m, pose, &s, 1500, 11 + k as u64),
            _ => unreachable!(),
        };
        eprintln!("{file}: {b:?}");
    }
}

#[test]
fn rpr3_reference_all_sources_against_samples() {
    let design = Design::from_toml_str(robacc_verify::design::builtin("3rpr").unwrap()).unwrap();
    let Geometry::Rpr3(model) = &design.geometry else {
        panic!()
    };
    let s = rpr3_sources(model, "20e-6", "10e-6");
    let deg = |x: &str| d(x).scaled(Real::deg());
    let b = check_design(&design, model, [d("0.05"), d("-0.03"), deg("10")], &s, 3000, 7);
    eprintln!("{b:?}");
}

#[test]
#[ignore]
fn print_rpr3_details() {
    let design = Design::from_toml_str(robacc_verify::design::builtin("3rpr").unwrap()).unwrap();
    let Geometry::Rpr3(model) = &design.geometry else {
        panic!()
    };
    let s = rpr3_sources(model, "20e-6", "10e-6");
    let deg = |x: &str| d(x).scaled(Real::deg());
    let t = std::time::Instant::now();
    let rep = certify_sources(model, &[d("0.05"), d("-0.03"), deg("10")], &s, &SourceOptions::default()).unwrap();
    eprintln!("{:?}", t.elapsed());
    for b in &rep.bounds {
        eprintln!("{:?} {:?} pieces {} fo {} rem {} shares {:?}", b.lower, b.upper, b.pieces, b.first_order, b.remainder, b.shares);
    }
}
