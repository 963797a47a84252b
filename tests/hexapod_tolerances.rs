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
//!
//! Random `gough-stewart` designs with a tool centre point `c` and a tilted tool axis: the
//! independent geometry has the platform joints in tool coordinates `Tᵀ(b_i' − c)` (the
//! README's tool frame `T`, computed here), and a platform tolerance `Δb'` (platform frame)
//! moves them by `TᵀΔb'`. Besides random points of the sources, near-worst points found
//! independently (the linearised error's worst corners and sphere points) make the upper
//! bounds' checks tight: a bound 0.1 % too low fails.

#![allow(clippy::neg_cmp_op_on_partial_ord)]

#[path = "common/hexapod.rs"]
mod hx;

use hx::{errors, pose, Hexa, Pose, Rng};
use robacc_verify::certify::robots::Robot;
use robacc_verify::certify::sources::{SourcesReport, SourcesWitness};
use robacc_verify::design::Design;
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
    measures_in_tool(h, &IDENTITY, x0, e)
}

const IDENTITY: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

/// The measures at a point of the sources around the nominal pose `x0` of a design whose
/// platform joints `h.b` are in tool coordinates, `tt = Tᵀ` (rows: the tool frame's axes in
/// platform coordinates): a platform tolerance `Δb'` (platform frame) moves the tool-frame
/// joint by `Tᵀ Δb'`.
fn measures_in_tool(h: &Hexa, tt: &[[f64; 3]; 3], x0: &Pose, e: &Point) -> Option<[f64; 3]> {
    Some(errors(x0, &pose_in_tool(h, tt, x0, e)?))
}

/// The actual pose at a point of the sources (see [`measures_in_tool`]).
fn pose_in_tool(h: &Hexa, tt: &[[f64; 3]; 3], x0: &Pose, e: &Point) -> Option<Pose> {
    let q0 = h.ik(x0);
    let mut g = h.clone();
    for i in 0..6 {
        for k in 0..3 {
            g.a[i][k] += e.da[i][k] + e.ca[i][k] - e.cb[i][k];
            g.b[i][k] += (0..3).map(|j| tt[k][j] * e.db[i][j]).sum::<f64>();
        }
    }
    let q: [f64; 6] = std::array::from_fn(|i| q0[i] + e.t[i]);
    g.dk(&q, x0)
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

fn unit3(v: [f64; 3]) -> [f64; 3] {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    v.map(|x| x / n)
}

fn dot3(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The tool frame of the README, independently: `â = a/|a|`, `x̂ = normalised(e − (e·â)â)`
/// with `e = e_x`, or `e_y` when `|â_x| > 0.9`, `ŷ = â × x̂`; returned as `Tᵀ` (rows x̂, ŷ, â).
fn tool_frame_t(axis: [f64; 3]) -> [[f64; 3]; 3] {
    let z = unit3(axis);
    let e = if z[0].abs() > 0.9 {
        [0.0, 1.0, 0.0]
    } else {
        [1.0, 0.0, 0.0]
    };
    let ez = dot3(&e, &z);
    let x = unit3(std::array::from_fn(|k| e[k] - ez * z[k]));
    let y = [
        z[1] * x[2] - z[2] * x[1],
        z[2] * x[0] - z[0] * x[2],
        z[0] * x[1] - z[1] * x[0],
    ];
    [x, y, z]
}

/// A random `gough-stewart` design as TOML text with 20 µm tolerances on every joint's place
/// and 5 µm clearances on both joints: the reference joints each moved by up to 3 cm per
/// coordinate, a tool centre point off the origin and the tool axis `axis`. Returns the text,
/// the independent geometry in tool coordinates, `Tᵀ` and the tool centre point.
fn random_tool_design(rng: &mut Rng, axis: [f64; 3]) -> (String, Hexa, [[f64; 3]; 3], [f64; 3]) {
    let r = hx::reference();
    let round = |v: f64| (v * 1e5).round() / 1e5;
    let tool = [
        round(rng.range(-0.05, 0.05)),
        round(rng.range(-0.05, 0.05)),
        round(rng.range(0.02, 0.1)),
    ];
    let mut s = String::from("family = \"gough-stewart\"\neps = \"10um\"\n");
    s += &format!("tool = [{:?}, {:?}, {:?}]\n", tool[0], tool[1], tool[2]);
    s += &format!(
        "tool_axis = [{:?}, {:?}, {:?}]\n",
        axis[0], axis[1], axis[2]
    );
    let mut a = [[0.0; 3]; 6];
    let mut b = [[0.0; 3]; 6];
    for i in 0..6 {
        a[i] = std::array::from_fn(|k| round(r.a[i][k] + rng.range(-0.03, 0.03)));
        b[i] = std::array::from_fn(|k| round(r.b[i][k] + rng.range(-0.03, 0.03)));
        s += &format!(
            "\n[[leg]]\nbase = [{:?}, {:?}, {:?}]\nplatform = [{:?}, {:?}, {:?}]\n",
            a[i][0], a[i][1], a[i][2], b[i][0], b[i][1], b[i][2]
        );
    }
    s += "\n[[tolerance]]\nparameter = \"base\"\nwithin = \"20um\"\n\
          \n[[tolerance]]\nparameter = \"platform\"\nwithin = \"20um\"\n\
          \n[[clearance]]\njoint = \"base\"\nradius = \"5um\"\n\
          \n[[clearance]]\njoint = \"platform\"\nradius = \"5um\"\n";
    let tt = tool_frame_t(axis);
    let h = Hexa {
        a,
        b: b.map(|p| {
            let d = [p[0] - tool[0], p[1] - tool[1], p[2] - tool[2]];
            [dot3(&tt[0], &d), dot3(&tt[1], &d), dot3(&tt[2], &d)]
        }),
    };
    (s, h, tt, tool)
}

/// Tilt-and-Torsion angles `(φ, θ, σ)` of a rotation `R = Rz(φ) Ry(θ) Rz(σ − φ)` (0 < θ < π):
/// `r33 = cos θ`, `(r13, r23) = sin θ (cos φ, sin φ)`, `(r31, r32) = sin θ (−cos(σ − φ),
/// sin(σ − φ))`.
fn tt_angles_of(r: &[[f64; 3]; 3]) -> [f64; 3] {
    let theta = r[2][2].clamp(-1.0, 1.0).acos();
    let phi = r[1][2].atan2(r[0][2]);
    let sp = r[2][1].atan2(-r[2][0]);
    [phi, theta, sp + phi]
}

/// Random `gough-stewart` designs with a tool centre point off the origin and a tilted tool
/// axis (one of them nearly along x, so that the helper direction is `e_y`), tolerances on
/// both joints' places (platform frame) and clearances on both joints, at poses near home
/// (the tool frame of the platform at `(0, 0, 0.5)` unrotated, moved by up to 3 cm and 4° in
/// each coordinate): every bound is certified, contains the independent measures at random
/// points of the sources (box corners and interiors, balls' spheres and interiors) and at the
/// witness's neighbours, and the witness, re-evaluated independently (the platform tolerance
/// turned into tool coordinates by `Tᵀ`), gives the lower bound.
#[test]
fn tool_frame_designs_bounds_contain_independent_samples() {
    let (eps, tol, clear) = (10e-6, 20e-6, 5e-6);
    let mut rng = Rng(0x7001_7a11_5eed_0004);
    let mut helper_y = false;
    let mut cases = 0;
    for design in 0..3 {
        let axis: [f64; 3] = if design == 2 {
            [1.0, 0.2, -0.3]
        } else {
            // Tilted by 10°..35° from z, in a random direction, of a random length.
            let (t, psi, len) = (
                rng.range(10.0, 35.0).to_radians(),
                rng.range(0.0, 360.0).to_radians(),
                rng.range(0.5, 3.0),
            );
            [
                len * t.sin() * psi.cos(),
                len * t.sin() * psi.sin(),
                len * t.cos(),
            ]
            .map(|v| (v * 1e4).round() / 1e4)
        };
        let (text, h, tt, tool) = random_tool_design(&mut rng, axis);
        helper_y |= unit3(axis)[0].abs() > 0.9;
        let d = Design::from_toml_str(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
        let robot = Robot::from_design(d).unwrap();
        // The tool frame at home: position `(0, 0, 0.5) + c`, orientation `T`.
        let t_cols: [[f64; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| tt[j][i]));
        let home_angles = tt_angles_of(&t_cols);
        for _ in 0..2 {
            let dp = 0.03;
            let da = 4f64.to_radians();
            let x = [
                tool[0] + rng.range(-dp, dp),
                tool[1] + rng.range(-dp, dp),
                0.5 + tool[2] + rng.range(-dp, dp),
                home_angles[0] + rng.range(-da, da),
                home_angles[1] + rng.range(-da, da),
                home_angles[2] + rng.range(-da, da),
            ];
            let x = x.map(|v| (v * 1e6).round() / 1e6);
            let ctx = format!("design {design} pose {x:?}\n{text}");
            let rep = certify(&robot, x);
            assert!(rep.branch_proved, "{ctx}: {:?}", rep.branch_reason);
            let x0 = pose(x);
            let mut sampled = [0.0f64; 3];
            for n in 0..400 {
                let p = random_point(&mut rng, eps, tol, clear, n % 3 != 0);
                let m = measures_in_tool(&h, &tt, &x0, &p).expect("direct kinematics");
                for k in 0..3 {
                    sampled[k] = sampled[k].max(m[k]);
                }
            }
            let worst = near_worst_points(&h, &tt, &x0, (eps, tol, clear), &mut rng);
            for (k, pts) in worst.iter().enumerate() {
                for p in pts {
                    let m = measures_in_tool(&h, &tt, &x0, p).expect("direct kinematics");
                    sampled[k] = sampled[k].max(m[k]);
                }
            }
            for (k, key) in KEYS.iter().enumerate() {
                let m = rep.measure(key).unwrap();
                assert_eq!(m.status, "certified", "{ctx} {key}: {:?}", m.reason);
                let (lo, up) = (m.lower.unwrap(), m.upper.unwrap());
                assert!(
                    up >= sampled[k],
                    "{ctx} {key}: upper {up} < sampled {}",
                    sampled[k]
                );
                assert!(
                    lo <= up && up - lo <= 1e-3 * up,
                    "{ctx} {key}: [{lo}, {up}]"
                );
                // The near-worst samples reach the certified maximum: the check above bites.
                assert!(
                    sampled[k] >= lo * (1.0 - 1e-4),
                    "{ctx} {key}: samples reach only {} of lower {lo}",
                    sampled[k]
                );
                let w = point_of(m.witness.as_ref().unwrap());
                assert!(w.t.iter().all(|t| t.abs() <= eps), "{ctx} {key}: {w:?}");
                let inside = |v: &[[f64; 3]; 6], r: f64| v.iter().flatten().all(|c| c.abs() <= r);
                assert!(inside(&w.da, tol) && inside(&w.db, tol), "{key}: {w:?}");
                let ball = |v: &[[f64; 3]; 6]| v.iter().all(|c| dot3(c, c).sqrt() <= clear);
                assert!(ball(&w.ca) && ball(&w.cb), "{key}: {w:?}");
                let at = measures_in_tool(&h, &tt, &x0, &w).unwrap()[k];
                assert!(
                    (at - lo).abs() <= 1e-9 * lo && at <= up,
                    "{ctx} {key}: witness gives {at}, bounds [{lo}, {up}]"
                );
                // Neighbours of the witness: each box coordinate to its other end.
                for c in 0..42 {
                    let mut q = w.clone();
                    let flip = |v: &mut f64, r: f64| *v = if *v > 0.0 { -r } else { r };
                    match c {
                        0..=5 => flip(&mut q.t[c], eps),
                        6..=23 => flip(&mut q.da[(c - 6) / 3][(c - 6) % 3], tol),
                        _ => flip(&mut q.db[(c - 24) / 3][(c - 24) % 3], tol),
                    }
                    let v = measures_in_tool(&h, &tt, &x0, &q).unwrap()[k];
                    assert!(v <= up, "{ctx} {key}: neighbour {c} gives {v} > upper {up}");
                }
            }
            cases += 1;
        }
    }
    assert!(helper_y, "no tool axis with |a_x| > 0.9");
    assert_eq!(cases, 6);
}

/// The point of the sources of 78 coordinates: `t` (6), `ΔA` (18), `Δb` (18), then the 12 balls
/// `c_A` (18), `c_B` (18).
fn unflat(v: &[f64]) -> Point {
    let m = |o: usize| -> [[f64; 3]; 6] {
        std::array::from_fn(|i| std::array::from_fn(|k| v[o + 3 * i + k]))
    };
    Point {
        t: std::array::from_fn(|i| v[i]),
        da: m(6),
        db: m(24),
        ca: m(42),
        cb: m(60),
    }
}

/// The pose error `(Δp, ω)`, `ω` the (small-angle) rotation vector of `R0ᵀR1` in tool
/// coordinates, whose norm along `(x, y)` is the tilt and whose `z` component the torsion.
fn error_vector(x0: &Pose, x1: &Pose) -> [f64; 6] {
    let r: [[f64; 3]; 3] = std::array::from_fn(|i| {
        std::array::from_fn(|j| (0..3).map(|k| x0.r[k][i] * x1.r[k][j]).sum())
    });
    [
        x1.p[0] - x0.p[0],
        x1.p[1] - x0.p[1],
        x1.p[2] - x0.p[2],
        0.5 * (r[2][1] - r[1][2]),
        0.5 * (r[0][2] - r[2][0]),
        0.5 * (r[1][0] - r[0][1]),
    ]
}

/// Near-worst points of the sources for each measure, found independently of the library:
/// the error vector's Jacobian by central differences over each coordinate's full radius,
/// then for a measure `‖J_S e‖` (`S` its components) the iteration `e ← argmax uᵀJ_S e` over
/// the box (signs) and the balls (normalised `J_Sᵀu` on each sphere), `u ← J_S e/‖J_S e‖`,
/// from several random starts. The exact independent measure at those points comes close
/// to the maximum (a few 1e-6 of nonlinearity), so an upper bound a little too low fails.
fn near_worst_points(
    h: &Hexa,
    tt: &[[f64; 3]; 3],
    x0: &Pose,
    r: (f64, f64, f64),
    rng: &mut Rng,
) -> [Vec<Point>; 3] {
    let (eps, tol, clear) = r;
    let radius = |c: usize| {
        if c < 6 {
            eps
        } else if c < 42 {
            tol
        } else {
            clear
        }
    };
    let at = |v: &[f64]| error_vector(x0, &pose_in_tool(h, tt, x0, &unflat(v)).unwrap());
    let jac: Vec<[f64; 6]> = (0..78)
        .map(|c| {
            let (mut p, mut m) = (vec![0.0; 78], vec![0.0; 78]);
            p[c] = radius(c);
            m[c] = -radius(c);
            let (ep, em) = (at(&p), at(&m));
            std::array::from_fn(|j| (ep[j] - em[j]) / (2.0 * radius(c)))
        })
        .collect();
    let sels: [&[usize]; 3] = [&[0, 1, 2], &[3, 4], &[5]];
    sels.map(|sel| {
        let mut out = Vec::new();
        for _ in 0..12 {
            let mut u: Vec<f64> = sel.iter().map(|_| rng.range(-1.0, 1.0)).collect();
            let mut e = vec![0.0; 78];
            for _ in 0..30 {
                let dir = |c: usize| sel.iter().zip(&u).map(|(&s, w)| w * jac[c][s]).sum::<f64>();
                for (c, ec) in e.iter_mut().enumerate().take(42) {
                    *ec = radius(c) * dir(c).signum();
                }
                for blk in 0..12 {
                    let g: [f64; 3] = std::array::from_fn(|k| dir(42 + 3 * blk + k));
                    let n = dot3(&g, &g).sqrt().max(1e-300);
                    for k in 0..3 {
                        e[42 + 3 * blk + k] = clear * (1.0 - 1e-12) * g[k] / n;
                    }
                }
                let v: Vec<f64> = sel
                    .iter()
                    .map(|&s| (0..78).map(|c| jac[c][s] * e[c]).sum())
                    .collect();
                let n = v.iter().map(|x| x * x).sum::<f64>().sqrt();
                u = v.iter().map(|x| x / n).collect();
            }
            out.push(unflat(&e));
        }
        out
    })
}
