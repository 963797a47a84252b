//! Issue 23 for six joints: certified bounds of the hexapod over the actuator box × the
//! tolerances of its 12 joints' places × the clearance balls of its 12 passive joints,
//! checked against the independent float kinematics of `tests/common/hexapod.rs` (Newton on
//! `(p, R)`, matrix definitions of the measures), never the library's model or solver.
//!
//! The independent geometry of a point `e` of the sources: base joints `A_i + ΔA_i + c_Ai`,
//! platform joints `b_i + Δb_i` (platform frame; the tool frame is the platform frame for the
//! reference hexapod), and the platform joint's centre moved by `c_Bi` in the base frame,
//! which for the leg vector `p + R b_i + c_Bi − A_i` is the base joint moved by `−c_Bi`.
//! The leg lengths are the nominal design's `q_i0` plus the joint offsets.

#![allow(clippy::neg_cmp_op_on_partial_ord)]

#[path = "common/hexapod.rs"]
mod hx;

use hx::{errors, pose, Hexa, Pose, Rng};
use robacc_verify::certify::robots::Robot;
use robacc_verify::certify::sources::{SourcesReport, SourcesWitness};
use robacc_verify::solve::sources::SourceOptions;
use robacc_verify::Real;

const KEYS: [&str; 3] = ["position", "tilt", "torsion"];

fn example() -> Robot {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/designs/hexapod-tolerances.toml"
    );
    Robot::resolve(path, None).unwrap()
}

fn exact_pose(x: [f64; 6]) -> Vec<Real> {
    (0..6)
        .map(|k| {
            let r = Real::decimal(&format!("{:?}", x[k])).unwrap();
            if k < 3 {
                r
            } else {
                Real::decimal(&format!("{:?}", x[k].to_degrees()))
                    .unwrap()
                    .scaled(Real::deg())
            }
        })
        .collect()
}

/// One point of the sources in the layout of the witness: joint offsets, `(ΔA_i, Δb_i)` per
/// leg, `(c_Ai, c_Bi)` per leg.
#[derive(Clone, Debug)]
struct Point {
    t: [f64; 6],
    da: [[f64; 3]; 6],
    db: [[f64; 3]; 6],
    ca: [[f64; 3]; 6],
    cb: [[f64; 3]; 6],
}

/// The measures at a point of the sources around the nominal pose `x0`, independently.
fn measures_at(h: &Hexa, x0: &Pose, e: &Point) -> Option<[f64; 3]> {
    let q0 = h.ik(x0);
    let mut g = h.clone();
    for i in 0..6 {
        for k in 0..3 {
            g.a[i][k] += e.da[i][k] + e.ca[i][k] - e.cb[i][k];
            g.b[i][k] += e.db[i][k];
        }
    }
    let q: [f64; 6] = std::array::from_fn(|i| q0[i] + e.t[i]);
    let x1 = g.dk(&q, x0)?;
    Some(errors(x0, &x1))
}

fn point_of(w: &SourcesWitness) -> Point {
    let mut p = Point {
        t: std::array::from_fn(|i| w.joints[i]),
        da: [[0.0; 3]; 6],
        db: [[0.0; 3]; 6],
        ca: [[0.0; 3]; 6],
        cb: [[0.0; 3]; 6],
    };
    let leg = |name: &str| -> (usize, String) {
        let mut it = name.split('.');
        assert_eq!(it.next(), Some("leg"), "{name}");
        let i: usize = it.next().unwrap().parse().unwrap();
        (i - 1, it.next().unwrap().to_string())
    };
    for (name, v) in &w.parameters {
        let (i, kind) = leg(name);
        let v = [v[0], v[1], v[2]];
        match kind.as_str() {
            "base" => p.da[i] = v,
            "platform" => p.db[i] = v,
            other => panic!("unknown parameter kind {other}"),
        }
    }
    for (name, v) in &w.clearances {
        let (i, kind) = leg(name);
        let v = [v[0], v[1], v[2]];
        match kind.as_str() {
            "base" => p.ca[i] = v,
            "platform" => p.cb[i] = v,
            other => panic!("unknown joint kind {other}"),
        }
    }
    p
}

/// A random point of the set: every box coordinate at an end or inside, every ball's centre
/// on its sphere or inside.
fn random_point(rng: &mut Rng, eps: f64, tol: f64, clear: f64, ends: bool) -> Point {
    let mut pick = |r: f64| {
        if ends {
            if rng.unit() < 0.5 {
                -r
            } else {
                r
            }
        } else {
            rng.range(-r, r)
        }
    };
    let t = std::array::from_fn(|_| pick(eps));
    let da = std::array::from_fn(|_| std::array::from_fn(|_| pick(tol)));
    let db = std::array::from_fn(|_| std::array::from_fn(|_| pick(tol)));
    let ball = |rng: &mut Rng| -> [f64; 3] {
        let v: [f64; 3] = std::array::from_fn(|_| rng.range(-1.0, 1.0));
        let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt().max(1e-9);
        let s = if ends { 1.0 } else { rng.unit() };
        v.map(|x| x / n * clear * s * (1.0 - 1e-12))
    };
    let ca = std::array::from_fn(|_| ball(rng));
    let cb = std::array::from_fn(|_| ball(rng));
    Point { t, da, db, ca, cb }
}

fn certify(robot: &Robot, x: [f64; 6]) -> SourcesReport {
    let sources = robot.sources(&robot.default_eps(), None).unwrap();
    robot
        .certify_sources(&exact_pose(x), &sources, &SourceOptions::default())
        .unwrap()
}

/// Every upper bound is at least the independent measures at random points of the whole set
/// and at the neighbours of the witness (each box coordinate of it moved to its other end),
/// the witness attains its lower bound independently, and the gap is met.
#[test]
fn hexapod_bounds_over_all_sources_contain_independent_samples() {
    let robot = example();
    let h = hx::reference();
    let (eps, tol, clear) = (10e-6, 20e-6, 5e-6);
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    for x in [
        [0.0, 0.0, 0.5, 0.0, 0.0, 0.0],
        [
            0.03,
            -0.02,
            0.52,
            5f64.to_radians(),
            10f64.to_radians(),
            3f64.to_radians(),
        ],
        [
            -0.06,
            0.04,
            0.47,
            120f64.to_radians(),
            15f64.to_radians(),
            -8f64.to_radians(),
        ],
    ] {
        let rep = certify(&robot, x);
        assert!(rep.branch_proved, "{x:?}: {:?}", rep.branch_reason);
        let x0 = pose(x);
        let mut sampled = [0.0f64; 3];
        for n in 0..600 {
            let p = random_point(&mut rng, eps, tol, clear, n % 3 != 0);
            let m = measures_at(&h, &x0, &p).expect("direct kinematics");
            for k in 0..3 {
                sampled[k] = sampled[k].max(m[k]);
            }
        }
        for (k, key) in KEYS.iter().enumerate() {
            let m = rep.measure(key).unwrap();
            assert_eq!(m.status, "certified", "{x:?} {key}: {:?}", m.reason);
            let (lo, up) = (m.lower.unwrap(), m.upper.unwrap());
            assert!(
                up >= sampled[k],
                "{x:?} {key}: upper {up} < sampled {}",
                sampled[k]
            );
            assert!(up - lo <= 1e-3 * up, "{x:?} {key}: [{lo}, {up}]");
            // The witness, independently.
            let w = point_of(m.witness.as_ref().unwrap());
            let at = measures_at(&h, &x0, &w).unwrap()[k];
            assert!(
                at >= lo * (1.0 - 1e-9) && at <= up,
                "{x:?} {key}: witness gives {at}, bounds [{lo}, {up}]"
            );
            assert!(w.t.iter().all(|t| t.abs() <= eps));
            let inside = |v: &[[f64; 3]; 6], r: f64| v.iter().flatten().all(|c| c.abs() <= r);
            assert!(inside(&w.da, tol) && inside(&w.db, tol), "{key}: {w:?}");
            let ball = |v: &[[f64; 3]; 6]| {
                v.iter()
                    .all(|c| (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt() <= clear)
            };
            assert!(ball(&w.ca) && ball(&w.cb), "{key}: {w:?}");
            // Neighbours of the witness: each box coordinate to its other end.
            for c in 0..42 {
                let mut q = w.clone();
                let flip = |v: &mut f64, r: f64| *v = if *v > 0.0 { -r } else { r };
                match c {
                    0..=5 => flip(&mut q.t[c], eps),
                    6..=23 => flip(&mut q.da[(c - 6) / 3][(c - 6) % 3], tol),
                    _ => flip(&mut q.db[(c - 24) / 3][(c - 24) % 3], tol),
                }
                let v = measures_at(&h, &x0, &q).unwrap()[k];
                assert!(v <= up, "{x:?} {key}: neighbour {c} gives {v} > upper {up}");
            }
        }
    }
}

/// With no tolerance and no clearance the bounds are the actuator box's: they contain the
/// independent corner maximum of the plain certificate's box (64 corners, the maximum of the
/// convex-like measures there, within the gap).
#[test]
fn hexapod_without_tolerances_is_the_actuator_box() {
    let robot = Robot::by_name("hexapod", None).unwrap();
    let sources = robot.sources(&robot.default_eps(), None).unwrap();
    let x = [0.02, 0.01, 0.5, 0.0, 5f64.to_radians(), 0.0];
    let rep = robot
        .certify_sources(&exact_pose(x), &sources, &SourceOptions::default())
        .unwrap();
    let h = hx::reference();
    let x0 = pose(x);
    let mut corners = [0.0f64; 3];
    for mask in 0..64usize {
        let t = std::array::from_fn(|k| if mask >> k & 1 == 1 { 10e-6 } else { -10e-6 });
        let p = Point {
            t,
            da: [[0.0; 3]; 6],
            db: [[0.0; 3]; 6],
            ca: [[0.0; 3]; 6],
            cb: [[0.0; 3]; 6],
        };
        let m = measures_at(&h, &x0, &p).unwrap();
        for k in 0..3 {
            corners[k] = corners[k].max(m[k]);
        }
    }
    for (k, key) in KEYS.iter().enumerate() {
        let m = rep.measure(key).unwrap();
        let up = m.upper.unwrap();
        assert!(
            up >= corners[k] && up <= corners[k] * 1.002,
            "{key}: {up} vs {}",
            corners[k]
        );
    }
}

/// A pose with the wrong number of coordinates is a typed error naming both counts.
#[test]
fn hexapod_sources_need_six_coordinates() {
    let robot = example();
    let sources = robot.sources(&robot.default_eps(), None).unwrap();
    let three = exact_pose([0.0, 0.0, 0.5, 0.0, 0.0, 0.0])[..3].to_vec();
    let err = robot
        .certify_sources(&three, &sources, &SourceOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("3 coordinates") && err.contains("has 6"),
        "{err}"
    );
}
