//! The Gough–Stewart hexapod (issue 14): six joints through the whole solver.
//!
//! Every expected value comes from the independent float kinematics of
//! `tests/common/hexapod.rs` (written from the README's definitions, Newton on `(p, R)`), or
//! from the README's check values:
//! - check values of the leg lengths at two poses (1e-11 m);
//! - the library's inverse and direct kinematics against the independent ones;
//! - soundness over random poses of the workspace: the certified upper bound is at least every
//!   sampled error (64 corners, the 192 edges, interior points), and the witness of the lower
//!   bound attains it (re-evaluated independently);
//! - near the torsional Type 2 singularity (σ = 90° at the home height, found independently as
//!   the sign change of the Jacobian determinant): refused, or certified soundly;
//! - the design round trip of `hexapod`, a random `gough-stewart` design certified soundly;
//! - the CLI with six pose coordinates, JSON parsed.

#![allow(clippy::neg_cmp_op_on_partial_ord)]

#[path = "common/hexapod.rs"]
mod hx;

use hx::{box_points, errors, pose, sampled_max, Hexa, Rng};
use robacc_verify::certify::robots::{Kinematics, Robot};
use robacc_verify::certify::{Method, PoseReport, Request};
use robacc_verify::design::Design;
use robacc_verify::model::Model;
use robacc_verify::solve::bnb::{Options, Status};
use robacc_verify::solve::corners::FloatKinematics;
use robacc_verify::Real;

const KEYS: [&str; 3] = ["position", "tilt", "torsion"];

fn hexapod() -> Robot {
    Robot::by_name("hexapod", None).unwrap()
}

/// The exact pose of decimal texts: metres and degrees.
fn exact_pose(x: [f64; 6]) -> [Real; 6] {
    std::array::from_fn(|k| {
        if k < 3 {
            Real::decimal(&format!("{:?}", x[k])).unwrap()
        } else {
            Real::decimal(&format!("{:?}", x[k]))
                .unwrap()
                .scaled(Real::deg())
        }
    })
}

/// The float pose (radians) of the same decimals.
fn float_pose(x: [f64; 6]) -> [f64; 6] {
    std::array::from_fn(|k| if k < 3 { x[k] } else { x[k].to_radians() })
}

fn request(pose: [Real; 6], eps: f64, method: Method, rel_tol: f64) -> Request<6> {
    Request {
        pose,
        eps: [Real::decimal(&format!("{eps:?}")).unwrap(); 6],
        options: Options {
            rel_tol,
            max_time: std::time::Duration::from_secs(10),
            ..Options::default()
        },
        method,
        edges: None,
    }
}

/// Slack for float sampling error (the sampled values are accurate to about 1e-15 m or rad).
const SLACK: f64 = 1e-13;

/// Checks a report against dense independent sampling: every claimed upper bound is at least
/// the sampled maximum, every lower bound at most the upper, and the witness attains the lower
/// bound. Returns the number of certified measures.
fn check_sound(rep: &PoseReport, h: &Hexa, x: [f64; 6], eps: f64, seed: u64, what: &str) -> usize {
    if rep
        .measures
        .iter()
        .all(|m| m.upper.is_none() && m.lower.is_none())
    {
        // Nothing claimed (a refusal): nothing to check.
        return 0;
    }
    let x0 = pose(float_pose(x));
    let pts = box_points(eps, 2, 100, &mut Rng(seed));
    let best = sampled_max(h, &x0, &pts).unwrap_or_else(|| panic!("{what}: DK failed"));
    let q0 = h.ik(&x0);
    let mut certified = 0;
    for (k, key) in KEYS.iter().enumerate() {
        let m = rep.measure(key).unwrap();
        if let Some(u) = m.upper {
            assert!(
                u + SLACK >= best[k],
                "{what}: {key} upper {u:e} below the sampled {:e}",
                best[k]
            );
        }
        if let (Some(l), Some(u)) = (m.lower, m.upper) {
            assert!(l <= u, "{what}: {key} lower {l:e} > upper {u:e}");
        }
        if let (Some(l), Some(w)) = (m.lower, &m.witness) {
            assert!(
                w.offset.iter().all(|t| t.abs() <= eps),
                "{what}: witness outside"
            );
            let q: [f64; 6] = std::array::from_fn(|i| q0[i] + w.offset[i]);
            let x1 = h.dk(&q, &x0).unwrap();
            let v = errors(&x0, &x1)[k];
            assert!(
                v + SLACK >= l,
                "{what}: {key} witness gives {v:e}, below the lower bound {l:e}"
            );
        }
        if m.status == Status::Certified {
            certified += 1;
        }
    }
    certified
}

#[test]
fn check_values_of_the_readme() {
    let r = hexapod();
    let home = r
        .certify(&request(
            exact_pose([0.0, 0.0, 0.5, 0.0, 0.0, 0.0]),
            1e-5,
            Method::Corners,
            1e-6,
        ))
        .unwrap();
    assert_eq!(home.q0.len(), 6);
    for q in &home.q0 {
        assert!((q - 0.600155535727).abs() < 1e-11, "{q}");
    }
    let x = [0.05, -0.03, 0.55, 30.0, 8.0, 5.0];
    let rep = r
        .certify(&request(exact_pose(x), 1e-5, Method::Corners, 1e-6))
        .unwrap();
    let want = [
        0.594064103956,
        0.635287599457,
        0.703992894098,
        0.657392763562,
        0.675190657479,
        0.606873091887,
    ];
    let ind = hx::reference().ik(&pose(float_pose(x)));
    for i in 0..6 {
        assert!(
            (rep.q0[i] - want[i]).abs() < 1e-11,
            "leg {i}: {}",
            rep.q0[i]
        );
        assert!(
            (ind[i] - want[i]).abs() < 1e-11,
            "independent leg {i}: {}",
            ind[i]
        );
    }
}

/// The library's float IK and DK (the corner path's solver and `actual_pose`) against the
/// independent ones, at random poses and offsets.
#[test]
fn ik_and_dk_match_the_independent_kinematics() {
    let r = hexapod();
    let Kinematics::GoughStewart(m) = r.kinematics() else {
        panic!("not a Gough–Stewart model")
    };
    let h = hx::reference();
    let mut rng = Rng(7);
    for case in 0..40 {
        let x = [
            rng.range(-0.08, 0.08),
            rng.range(-0.08, 0.08),
            rng.range(0.42, 0.62),
            rng.range(-180.0, 180.0),
            rng.range(0.0, 15.0),
            rng.range(-40.0, 40.0),
        ];
        let eps = 10f64.powf(rng.range(-6.0, -3.0));
        let p = exact_pose(x);
        let e = [Real::decimal(&format!("{eps:?}")).unwrap(); 6];
        let fk = FloatKinematics::new(m, &p, &e).unwrap();
        let nom = m.nominal::<f64>(&p).unwrap();
        let q0 = m.nominal_joints(&nom);
        let x0 = pose(float_pose(x));
        let qi = h.ik(&x0);
        for i in 0..6 {
            assert!((q0[i] - qi[i]).abs() < 1e-14, "case {case} leg {i}");
        }
        for _ in 0..5 {
            let t: [f64; 6] = std::array::from_fn(|_| rng.range(-eps, eps));
            let d = fk.solve(&t).unwrap();
            let lib = m.actual_pose(&nom, &d);
            let q: [f64; 6] = std::array::from_fn(|i| qi[i] + t[i]);
            let ind = h.dk(&q, &x0).unwrap();
            // Round trip of the independent kinematics.
            let back = h.ik(&ind);
            assert!((0..6).all(|i| (back[i] - q[i]).abs() < 1e-14));
            // Same actual pose: position, and rotation matrices of the T&T angles.
            for k in 0..3 {
                assert!((lib[k] - ind.p[k]).abs() < 1e-13, "case {case}: {lib:?}");
            }
            let rl = hx::tt(lib[3], lib[4], lib[5]);
            for i in 0..3 {
                for j in 0..3 {
                    assert!((rl[i][j] - ind.r[i][j]).abs() < 1e-13, "case {case}");
                }
            }
            // Same measures.
            let e_ind = errors(&x0, &ind);
            for (k, meas) in m.measures().iter().enumerate() {
                let v = meas.value_f64(meas.merit(&d));
                assert!(
                    (v - e_ind[k]).abs() < 1e-13 * (1.0 + e_ind[k] / eps),
                    "case {case}"
                );
            }
        }
    }
}

/// A documented workspace: |x|, |y| ≤ 80 mm, z ∈ [420, 620] mm, any φ, θ ≤ 15°, |σ| ≤ 40°.
#[test]
fn certified_bounds_are_sound_over_random_poses() {
    let r = hexapod();
    let h = hx::reference();
    let mut rng = Rng(20261215);
    let mut certified = 0;
    for case in 0..24 {
        let x = [
            (rng.range(-0.08, 0.08) * 1e4).round() / 1e4,
            (rng.range(-0.08, 0.08) * 1e4).round() / 1e4,
            (rng.range(0.42, 0.62) * 1e4).round() / 1e4,
            rng.range(-180.0, 180.0).round(),
            rng.range(0.0, 15.0).round(),
            rng.range(-40.0, 40.0).round(),
        ];
        let eps = if case % 3 == 0 { 1e-4 } else { 1e-5 };
        let method = if case % 4 == 1 {
            Method::Certify
        } else {
            Method::Both
        };
        let rep = r
            .certify(&request(exact_pose(x), eps, method, 1e-6))
            .unwrap();
        certified += check_sound(&rep, &h, x, eps, case, &format!("case {case} {x:?}"));
    }
    // Away from singularities every measure is certified.
    assert_eq!(certified, 24 * 3);
}

/// σ = 90° at the home height is a Type 2 singularity of this design (the determinant of the
/// independent pose Jacobian changes sign there): refused; close to it refused or sound.
#[test]
fn near_the_type_2_singularity_refused_or_sound() {
    let h = hx::reference();
    let det = |s: f64| h.det(&pose([0.0, 0.0, 0.5, 0.0, 0.0, s.to_radians()]));
    assert!(
        det(89.0) * det(91.0) < 0.0,
        "the singularity is between 89° and 91°"
    );
    let r = hexapod();
    let at = r
        .certify(&request(
            exact_pose([0.0, 0.0, 0.5, 0.0, 0.0, 90.0]),
            1e-5,
            Method::Both,
            1e-6,
        ))
        .unwrap();
    assert_eq!(at.status, Status::NotCertified);
    assert!(!at.branch_proved);
    let reason = at.branch_reason.clone().unwrap();
    assert!(reason.contains("singular"), "{reason}");
    assert!(at.measures.iter().all(|m| m.upper.is_none()));
    let mut refused = 0;
    for (k, s) in [89.9999, 90.001, 90.1, 89.0, 85.0, 80.0].iter().enumerate() {
        let x = [0.0, 0.0, 0.5, 0.0, 0.0, *s];
        let rep = r
            .certify(&request(exact_pose(x), 1e-5, Method::Both, 1e-6))
            .unwrap();
        if rep.status == Status::NotCertified {
            refused += 1;
            assert!(rep.measures.iter().all(|m| m.upper.is_none()));
        }
        check_sound(&rep, &h, x, 1e-5, k as u64, &format!("sigma {s}"));
    }
    assert!(refused >= 1, "a pose 1e-4° from the singularity is refused");
}

#[test]
fn design_round_trip_of_the_builtin() {
    let text = robacc_verify::design::builtin("hexapod").unwrap();
    let d = Design::from_toml_str(text).unwrap();
    assert_eq!(d.family.name(), "gough-stewart");
    let back = Design::from_toml_str(&d.to_toml_string()).unwrap();
    assert!(d == back);
    assert_eq!(d.default_eps().len(), 6);
    let r = Robot::from_design(back).unwrap();
    assert_eq!(r.dof(), 6);
    assert_eq!(r.pose_labels(), ["x", "y", "z", "phi", "theta", "sigma"]);
    // The base points of the file are the README's, to rounding.
    let h = hx::reference();
    let robacc_verify::design::Geometry::GoughStewart(g) = &d.geometry else {
        panic!()
    };
    for i in 0..6 {
        for k in 0..3 {
            assert!((g.base[i][k].f - h.a[i][k]).abs() < 1e-16);
            assert!(g.base[i][k].iv.inf() <= h.a[i][k] + 1e-16);
            assert!((g.platform[i][k].f - h.b[i][k]).abs() < 1e-16);
        }
    }
    // A 3-joint request for a 6-joint robot is a typed error.
    let three = Request::new(
        [Real::from_f64(0.0); 3],
        [Real::decimal("1e-5").unwrap(); 3],
    );
    assert!(matches!(
        r.certify(&three),
        Err(robacc_verify::solve::problem::SetupError::Dof {
            dof: 6,
            found: 3,
            ..
        })
    ));
}

/// A random `gough-stewart` design (joints in general position, a tool centre point off the
/// origin and a tilted tool axis), certified soundly against the independent kinematics of the
/// same geometry in tool coordinates.
#[test]
fn random_designs_are_certified_soundly() {
    let mut rng = Rng(99);
    let mut certified = 0;
    for case in 0..6 {
        let mut s = String::from("family = \"gough-stewart\"\n");
        let tool = [
            rng.range(-0.05, 0.05),
            rng.range(-0.05, 0.05),
            rng.range(0.0, 0.1),
        ];
        let tilted = case % 2 == 1;
        s += &format!("tool = [{:?}, {:?}, {:?}]\n", tool[0], tool[1], tool[2]);
        if tilted {
            s += "tool_axis = [\"0\", \"0.1\", \"1\"]\n";
        }
        let mut a = [[0.0; 3]; 6];
        let mut b = [[0.0; 3]; 6];
        // The reference layout, each joint moved by up to 6° and the radii changed.
        let ra_deg = [10.0, 110.0, 130.0, 230.0, 250.0, 350.0];
        let rb_deg = [50.0, 70.0, 170.0, 190.0, 290.0, 310.0];
        for i in 0..6 {
            let aa = (ra_deg[i] + rng.range(-6.0, 6.0)).to_radians();
            let ba = (rb_deg[i] + rng.range(-6.0, 6.0)).to_radians();
            let (ra, rb) = (rng.range(0.4, 0.6), rng.range(0.2, 0.35));
            a[i] = [ra * aa.cos(), ra * aa.sin(), rng.range(-0.01, 0.01)];
            b[i] = [rb * ba.cos(), rb * ba.sin(), rng.range(-0.01, 0.01)];
            s += &format!(
                "\n[[leg]]\nbase = [{:?}, {:?}, {:?}]\nplatform = [{:?}, {:?}, {:?}]\n",
                a[i][0], a[i][1], a[i][2], b[i][0], b[i][1], b[i][2]
            );
        }
        let d = Design::from_toml_str(&s).unwrap_or_else(|e| panic!("{e}\n{s}"));
        let r = Robot::from_design(d).unwrap();
        // Independent tool frame: z = axis, x from e_x (the README's construction).
        let ax: [f64; 3] = if tilted {
            [0.0, 0.1, 1.0]
        } else {
            [0.0, 0.0, 1.0]
        };
        let n = (ax[0] * ax[0] + ax[1] * ax[1] + ax[2] * ax[2]).sqrt();
        let z = ax.map(|v| v / n);
        let xp = [1.0 - z[0] * z[0], -z[0] * z[1], -z[0] * z[2]];
        let m = (xp[0] * xp[0] + xp[1] * xp[1] + xp[2] * xp[2]).sqrt();
        let x = xp.map(|v| v / m);
        let y = [
            z[1] * x[2] - z[2] * x[1],
            z[2] * x[0] - z[0] * x[2],
            z[0] * x[1] - z[1] * x[0],
        ];
        let h = Hexa {
            a,
            b: b.map(|p| {
                let dd = [p[0] - tool[0], p[1] - tool[1], p[2] - tool[2]];
                let dot = |u: [f64; 3]| u[0] * dd[0] + u[1] * dd[1] + u[2] * dd[2];
                [dot(x), dot(y), dot(z)]
            }),
        };
        let xpose = [
            rng.range(-0.02, 0.02),
            rng.range(-0.02, 0.02),
            rng.range(0.45, 0.55),
            rng.range(-180.0, 180.0),
            rng.range(0.0, 10.0),
            rng.range(-20.0, 20.0),
        ];
        let xpose = xpose.map(|v| (v * 1e4).round() / 1e4);
        let rep = r
            .certify(&request(exact_pose(xpose), 1e-5, Method::Both, 1e-6))
            .unwrap();
        certified += check_sound(&rep, &h, xpose, 1e-5, case, &format!("design {case}\n{s}"));
    }
    assert!(certified >= 15, "{certified} of 18 measures certified");
}

#[test]
fn cli_pose_with_six_coordinates() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_robacc-verify"))
        .args([
            "pose",
            "--robot",
            "hexapod",
            "--pose",
            "0,0,500mm,0,5deg,0",
            "--eps",
            "10um",
            "--format",
            "json",
        ])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{text}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["robot"], "hexapod");
    assert_eq!(v["pose"].as_object().unwrap().len(), 6);
    assert!((v["pose"]["z"].as_f64().unwrap() - 0.5).abs() < 1e-15);
    assert!((v["pose"]["theta"].as_f64().unwrap() - 5f64.to_radians()).abs() < 1e-15);
    assert_eq!(v["q0"].as_array().unwrap().len(), 6);
    assert_eq!(v["eps"].as_array().unwrap().len(), 6);
    assert_eq!(v["units"]["joints"].as_array().unwrap().len(), 6);
    let h = hx::reference();
    let x0 = pose([0.0, 0.0, 0.5, 0.0, 5f64.to_radians(), 0.0]);
    let best = sampled_max(&h, &x0, &box_points(1e-5, 1, 50, &mut Rng(3))).unwrap();
    for (k, key) in KEYS.iter().enumerate() {
        let m = &v["measures"][key];
        assert_eq!(m["status"], "certified", "{key}");
        let u = m["upper"].as_f64().unwrap();
        assert!(
            u + SLACK >= best[k] && u < best[k] * 1.001,
            "{key}: {u} vs {}",
            best[k]
        );
        assert_eq!(m["witness"]["offset"].as_array().unwrap().len(), 6);
    }
    // The table fits 100 columns.
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_robacc-verify"))
        .args([
            "pose",
            "--robot",
            "hexapod",
            "--pose",
            "10mm,0,0.5,20deg,5deg,-3deg",
        ])
        .output()
        .unwrap();
    let table = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{table}");
    assert!(table.lines().all(|l| l.chars().count() <= 100), "{table}");
    // Five coordinates: a one-line error naming --pose, exit 2.
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_robacc-verify"))
        .args(["pose", "--robot", "hexapod", "--pose", "0,0,0.5,0,0"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--pose") && err.contains("6"), "{err}");
    // `robots list` names it.
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_robacc-verify"))
        .args(["robots", "list"])
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&out.stdout).contains("hexapod"));
}
