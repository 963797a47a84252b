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
                clear[i] = [
                    [g[12 + 4 * i], g[13 + 4 * i]],
                    [g[14 + 4 * i], g[15 + 4 * i]],
                ];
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
                clear[i] = [
                    [g[18 + 4 * i], g[19 + 4 * i]],
                    [g[20 + 4 * i], g[21 + 4 * i]],
                ];
            }
        }
        Planar::Rrr { a, l1, l2, b, .. } => {
            for i in 0..3 {
                let k = 6 * i;
                add(&mut a[i], k);
                l1[i] += g[k + 2];
                l2[i] += g[k + 3];
                add(&mut b[i], k + 4);
                clear[i] = [
                    [g[18 + 4 * i], g[19 + 4 * i]],
                    [g[20 + 4 * i], g[21 + 4 * i]],
                ];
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
            let rad = if rng.unit() < 0.8 {
                1.0
            } else {
                rng.unit().sqrt()
            };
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
        // The first level alone (first-order maximum + remainder over the whole set, before
        // any branch and bound) is already an upper bound.
        let root = b.first_order + b.remainder;
        let root = if m == 0 { root } else { 2.0 * root.atan() };
        assert!(
            max[m] <= root * (1.0 + 1e-9) && lo <= root * (1.0 + 1e-9),
            "measure {m}: the root bound {root} is below the sampled max {} or the lower {lo}",
            max[m]
        );
        // The lower bound is attained at the reported point (independent evaluation).
        let w = b.witness.as_ref().unwrap();
        for (k, v) in w.iter().enumerate() {
            assert!(
                v.abs() <= inner[k] * (1.0 + 1e-12),
                "witness outside the set"
            );
        }
        let at = errors(&planar, &p0, &q0, w).unwrap()[m];
        assert!(
            (at - lo).abs() <= 1e-9 * lo + 1e-15,
            "measure {m}: lower {lo} is not the independent value {at} at the witness"
        );
        // And it is near the sampled maximum (the witness is the worst case, not any point).
        assert!(
            lo >= max[m] * (1.0 - 2e-3),
            "lower {lo} far below the sampled max {}",
            max[m]
        );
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
        let s = Sources::new(
            &eps,
            &params,
            &within,
            &joints,
            &vec![d("5e-6"); joints.len()],
        );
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
    let b = check_design(
        &design,
        model,
        [d("0.05"), d("-0.03"), deg("10")],
        &s,
        3000,
        7,
    );
    eprintln!("{b:?}");
}

fn example(file: &str) -> String {
    format!("{}/examples/designs/{file}", env!("CARGO_MANIFEST_DIR"))
}

/// The sources `e` of a witness in the JSON form of the report (joints, then every
/// parameter's components, then every clearance's), when every parameter is toleranced.
fn witness_vector(w: &serde_json::Value) -> Vec<f64> {
    let num = |v: &serde_json::Value| v.as_f64().unwrap();
    let mut e: Vec<f64> = w["joints"].as_array().unwrap().iter().map(num).collect();
    for key in ["parameters", "clearances"] {
        for p in w[key].as_array().unwrap() {
            e.extend(p[1].as_array().unwrap().iter().map(num));
        }
    }
    e
}

/// The `tolerance` bracket of the example: at `s_ok` the certificates meet every requirement
/// (and dense independent samples of the scaled set stay below the maxima), at `s_fail` the
/// reported point, evaluated independently, violates one; the bracket is 1 % wide.
#[test]
fn bracket_is_certified_at_both_ends() {
    use robacc_verify::solve::sources::ScaleWhat;
    use robacc_verify::study::gate::robot_of;
    use robacc_verify::study::tolerance::tolerance_bracket;
    let design = Design::load(example("3rpr-tolerances.toml")).unwrap();
    let robot = robot_of(&design).unwrap();
    let base = robot.sources(&robot.default_eps(), None).unwrap();
    let b = tolerance_bracket(&robot, &base, &design.requirements, ScaleWhat::All, 0.01).unwrap();
    let (ok, fail) = (b.s_ok.unwrap(), b.s_fail.unwrap());
    assert!(b.converged && ok < fail && fail - ok <= 0.01 * ok, "{b:?}");
    // At s_ok: every requirement's certified upper bound is within its max, and samples agree.
    let planar = planar_of(&design);
    let sources = base.scaled(ScaleWhat::All, Real::from_f64(ok));
    let inner: Vec<f64> = sources.radius.iter().map(|r| r.iv.inf()).collect();
    let mut rng = Rng(99);
    for req in &design.requirements {
        let robacc_verify::design::Target::Poses(poses) = &req.target else {
            panic!()
        };
        for p in poses {
            let pose = [p[0], p[1], p[2]];
            let rep = robot
                .certify_sources(&pose, &sources, &SourceOptions::default())
                .unwrap();
            let m = rep.measure(req.measure).unwrap();
            assert!(m.upper.unwrap() <= req.max.iv.inf(), "{} at s_ok", req.name);
            let p0 = pose.map(|r| r.f);
            let q0 = planar.ik(&p0).unwrap();
            let idx = usize::from(req.measure == "orientation");
            for _ in 0..400 {
                let e = sample(&mut rng, &sources, &inner);
                let v = errors(&planar, &p0, &q0, &e).unwrap()[idx];
                assert!(v <= m.upper.unwrap() * (1.0 + 1e-9));
            }
        }
    }
    // At s_fail: the violating point, independently.
    let d = b.at_fail.as_ref().unwrap();
    let e = witness_vector(b.fail_witness.as_ref().unwrap());
    let scaled = base.scaled(ScaleWhat::All, Real::from_f64(fail));
    for (k, v) in e.iter().enumerate() {
        assert!(
            v.abs() <= scaled.radius[k].iv.inf() * (1.0 + 1e-12),
            "outside the set"
        );
    }
    let p0 = [d.pose[0], d.pose[1], d.pose[2]];
    let q0 = planar.ik(&p0).unwrap();
    let idx = usize::from(d.measure == "orientation");
    let v = errors(&planar, &p0, &q0, &e).unwrap()[idx];
    assert!(v > d.max, "the point at s_fail gives {v}, max {}", d.max);
    assert!((v - d.lower.unwrap()).abs() <= 1e-9 * v);
}

/// Random 3-RPR designs and poses, random tolerance and clearance sizes: the certificate
/// contains dense independent samples and its lower bound is attained (sound or refused).
#[test]
fn random_rpr3_designs_are_sound() {
    let mut rng = Rng(0x7013_2026);
    let mut certified = 0;
    for case in 0..10 {
        let pt = |rng: &mut Rng, r: f64, a: f64| {
            let a = a + rng.range(-0.2, 0.2);
            let r = r * rng.range(0.8, 1.2);
            format!("[\"{:.6}\", \"{:.6}\"]", r * a.cos(), r * a.sin())
        };
        let mut text = String::from("family = \"3rpr\"\neps = \"2e-4\"\n");
        for a in [90.0f64, 210.0, 330.0] {
            let a = a.to_radians();
            text.push_str(&format!(
                "[[leg]]\nbase = {}\nplatform = {}\n",
                pt(&mut rng, 0.35, a),
                pt(&mut rng, 0.1, a)
            ));
        }
        let tol = rng.range(1e-6, 5e-5);
        let clear = rng.range(0.0, 2e-5);
        text.push_str(&format!(
            "[[tolerance]]\nparameter = \"base\"\nwithin = \"{tol:.3e}\"\n\
             [[tolerance]]\nparameter = \"platform\"\nwithin = \"{tol:.3e}\"\n\
             [[clearance]]\njoint = \"platform\"\nradius = \"{clear:.3e}\"\n"
        ));
        let design = Design::from_toml_str(&text).unwrap();
        let Geometry::Rpr3(model) = &design.geometry else {
            panic!()
        };
        let pose = [
            Real::from_f64(rng.range(-0.1, 0.1)),
            Real::from_f64(rng.range(-0.1, 0.1)),
            Real::from_f64(rng.range(-0.2, 0.2)),
        ];
        let t = design.tolerances.as_ref().unwrap();
        let s = Sources::new(
            &design.default_eps(),
            &t.params,
            &t.within,
            &t.joints,
            &t.clearance,
        );
        let Ok(rep) = certify_sources(model, &pose, &s, &SourceOptions::default()) else {
            continue;
        };
        if rep.branch.is_err() || rep.bounds.iter().any(|b| b.upper.is_none()) {
            continue;
        }
        let planar = planar_of(&design);
        let p0 = pose.map(|r| r.f);
        let q0 = planar.ik(&p0).unwrap();
        let inner: Vec<f64> = s.radius.iter().map(|r| r.iv.inf()).collect();
        for _ in 0..300 {
            let e = sample(&mut rng, &s, &inner);
            let v = errors(&planar, &p0, &q0, &e).unwrap();
            for (m, b) in rep.bounds.iter().enumerate() {
                assert!(
                    v[m] <= b.upper.unwrap() * (1.0 + 1e-9),
                    "case {case}: {v:?} {b:?}"
                );
            }
        }
        for (m, b) in rep.bounds.iter().enumerate() {
            let w = b.witness.as_ref().unwrap();
            let at = errors(&planar, &p0, &q0, w).unwrap()[m];
            assert!(
                (at - b.lower.unwrap()).abs() <= 1e-9 * at + 1e-15,
                "case {case}"
            );
        }
        certified += 1;
    }
    assert!(certified >= 8, "{certified} of 10 certified");
}

/// With no tolerances or clearances the sources' bounds agree with the actuator-only
/// certificate of the existing solver (an independent computation: corner fast path and
/// branch and bound).
#[test]
fn zero_tolerances_agree_with_the_actuator_certificate() {
    let design = Design::from_toml_str(robacc_verify::design::builtin("3rpr").unwrap()).unwrap();
    let Geometry::Rpr3(model) = &design.geometry else {
        panic!()
    };
    let s = rpr3_sources(model, "0", "0");
    let deg = |x: &str| d(x).scaled(Real::deg());
    let pose = [d("0.05"), d("-0.03"), deg("10")];
    let rep = certify_sources(model, &pose, &s, &SourceOptions::default()).unwrap();
    let robot = robacc_verify::Robot::by_name("3rpr", None).unwrap();
    let old = robot
        .certify(&robacc_verify::Request::new(pose, [d("2e-4"); 3]))
        .unwrap();
    for b in &rep.bounds {
        let m = old.measure(b.measure.key()).unwrap();
        let (lo, up) = (m.lower.unwrap(), m.upper.unwrap());
        assert!(b.lower.unwrap() <= up && lo <= b.upper.unwrap());
        assert!((b.upper.unwrap() - up).abs() <= 1e-3 * up);
    }
}

fn err_of(text: &str) -> String {
    Design::from_toml_str(text).unwrap_err().to_string()
}

const HEAD: &str = "robot = \"3rpr\"\n";

/// Bad tolerance and clearance tables: one message naming the line, column, field and
/// problem (and the nearest name).
#[test]
fn bad_tolerances_are_clear_errors() {
    let cases = [
        (
            "[[tolerance]]\nparameter = \"base\"\nwithin = \"-5um\"\n",
            "line 4, column 10: tolerance[1].within: expected a length (m, cm, mm, um) >= 0, found \"-5um\"",
        ),
        (
            "[[tolerance]]\nparameter = \"leg.2.bsae\"\nwithin = \"5um\"\n",
            "line 3, column 13: tolerance[1].parameter: unknown parameter \"leg.2.bsae\"",
        ),
        (
            "[[tolerance]]\nparameter = \"base\"\nwithin = \"nan\"\n",
            "line 4, column 10: tolerance[1].within: expected a length",
        ),
        (
            "[[tolerance]]\nparameter = \"base\"\nwithin = \"5deg\"\n",
            "line 4, column 10: tolerance[1].within: expected a length",
        ),
        (
            "[[tolerance]]\nparameter = \"base\"\nwithin = \"5um\"\n[[tolerance]]\nparameter = \"base\"\nwithin = \"6um\"\n",
            "line 6, column 13: tolerance[2].parameter: duplicate tolerance of \"base\" (also tolerance[1])",
        ),
        (
            "[[clearance]]\njoint = \"leg.4.platform\"\nradius = \"5um\"\n",
            "line 3, column 9: clearance[1].joint: unknown joint \"leg.4.platform\"",
        ),
        (
            "[[clearance]]\njoint = \"platform\"\n",
            "line 2, column 1: clearance[1]: missing key \"radius\"",
        ),
        (
            "[[tolerance]]\nparameter = \"base\"\nwithin = \"5um\"\nwidth = 1\n",
            "line 5, column 1: tolerance[1].width: unknown key \"width\"; expected one of parameter, within",
        ),
    ];
    for (body, want) in cases {
        let e = err_of(&format!("{HEAD}{body}"));
        assert!(e.starts_with(want), "{e}\n  wanted: {want}");
    }
    let e = err_of(&format!(
        "{HEAD}[[tolerance]]\nparameter = \"leg.2.bsae\"\nwithin = \"5um\"\n"
    ));
    assert!(e.ends_with("(did you mean \"leg.2.base\"?)"), "{e}");
    let e =
        err_of("robot = \"agile-eye\"\n[[tolerance]]\nparameter = \"base\"\nwithin = \"5um\"\n");
    assert!(
        e.contains("unknown parameter \"base\"")
            && e.contains("(base_axis, distal, platform_axis, proximal)"),
        "{e}"
    );
    let e =
        err_of("robot = \"agile-eye\"\n[[clearance]]\njoint = \"platform\"\nradius = \"5um\"\n");
    assert!(
        e.starts_with(
            "line 2, column 1: clearance: the spherical-3rrr family has no joints with a clearance"
        ),
        "{e}"
    );
}

/// Kind defaults, parameter and component overrides; JSON gives the same design; the
/// design written back parses to the same tolerances.
#[test]
fn tolerance_precedence_json_and_round_trip() {
    let text = format!(
        "{HEAD}[[tolerance]]\nparameter = \"leg.2.base.x\"\nwithin = \"1um\"\n\
         [[tolerance]]\nparameter = \"base\"\nwithin = \"10um\"\n\
         [[tolerance]]\nparameter = \"leg.2.base\"\nwithin = \"20um\"\n\
         [[clearance]]\njoint = \"leg.3.platform\"\nradius = \"3um\"\n"
    );
    let d1 = Design::from_toml_str(&text).unwrap();
    let t = d1.tolerances.as_ref().unwrap();
    let w: Vec<f64> = t.within.iter().map(|r| r.f).collect();
    // Components: A1 (x, y), b1 (x, y), A2, b2, A3, b3.
    assert_eq!(
        w,
        [10e-6, 10e-6, 0.0, 0.0, 1e-6, 20e-6, 0.0, 0.0, 10e-6, 10e-6, 0.0, 0.0]
    );
    let c: Vec<f64> = t.clearance.iter().map(|r| r.f).collect();
    assert_eq!(c, [0.0, 0.0, 3e-6]);
    let back = Design::from_toml_str(&d1.to_toml_string()).unwrap();
    assert_eq!(back.tolerances, d1.tolerances);
    let json = r#"{"family": "3rpr", "leg": [
        {"base": ["0", "0.35"], "platform": ["0", "0.1"]},
        {"base": ["-0.3", "-0.175"], "platform": ["-0.0866", "-0.05"]},
        {"base": ["0.3", "-0.175"], "platform": ["0.0866", "-0.05"]}],
        "tolerance": [{"parameter": "platform", "within": "5um"}],
        "clearance": [{"joint": "platform", "radius": "2um"}]}"#;
    let toml =
        "family = \"3rpr\"\n[[leg]]\nbase = [\"0\", \"0.35\"]\nplatform = [\"0\", \"0.1\"]\n\
        [[leg]]\nbase = [\"-0.3\", \"-0.175\"]\nplatform = [\"-0.0866\", \"-0.05\"]\n\
        [[leg]]\nbase = [\"0.3\", \"-0.175\"]\nplatform = [\"0.0866\", \"-0.05\"]\n\
        [[tolerance]]\nparameter = \"platform\"\nwithin = \"5um\"\n\
        [[clearance]]\njoint = \"platform\"\nradius = \"2um\"\n";
    assert_eq!(
        Design::from_json_str(json).unwrap(),
        Design::from_toml_str(toml).unwrap()
    );
}

fn run_cli(args: &[&str]) -> (i32, String, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_robacc-verify"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

/// `pose` and `tolerance` on the example: JSON fields and exit codes; bad input exits 2
/// with one line naming the field and nothing on stdout.
#[test]
fn command_line_pose_tolerance_and_errors() {
    let file = "examples/designs/3rpr-tolerances.toml";
    let (code, out, _) = run_cli(&[
        "pose",
        "--robot",
        file,
        "--pose",
        "0.05,-0.03,10deg",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["schema"], "robacc-verify/pose-sources/1");
    let m = &v["measures"][0];
    assert_eq!(
        (m["key"].as_str(), m["status"].as_str()),
        (Some("position"), Some("certified"))
    );
    let shares = m["breakdown"]["shares"].as_array().unwrap();
    let names: Vec<&str> = shares
        .iter()
        .map(|s| s["source"].as_str().unwrap())
        .collect();
    assert_eq!(names[0], "joints");
    assert_eq!(names[names.len() - 1], "clearances");
    assert_eq!(names.len(), 8);
    // Each share is at most the first order of all together; the upper bound is the first
    // order plus the remainder.
    let fo = m["breakdown"]["first_order"].as_f64().unwrap();
    let rem = m["breakdown"]["remainder"].as_f64().unwrap();
    assert!(shares
        .iter()
        .all(|s| s["first_order"].as_f64().unwrap() <= fo));
    assert!((fo + rem - m["upper"].as_f64().unwrap()).abs() <= 1e-12 * fo);
    // The same file without its tolerances: the actuator-only report.
    let (code, out, _) = run_cli(&[
        "pose",
        "--robot",
        file,
        "--pose",
        "0.05,-0.03,10deg",
        "--no-tolerances",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(v["measures"]["position"]["upper"].as_f64().unwrap() < fo);
    // The corner method and the edge samples are of the actuator box alone: refused over
    // all sources, naming the flag (they work with --no-tolerances).
    for (flag, value) in [("--method", "corners"), ("--edges", "2")] {
        let args = [
            "pose",
            "--robot",
            file,
            "--pose",
            "0.05,-0.03,10deg",
            flag,
            value,
        ];
        let (code, out, err) = run_cli(&args);
        assert_eq!(code, 2, "{err}");
        assert!(
            out.is_empty() && err.contains(&format!("error: {flag}: ")),
            "{err}"
        );
        assert!(err.contains("--no-tolerances"), "{err}");
        let mut args = args.to_vec();
        args.push("--no-tolerances");
        let (code, _, err) = run_cli(&args);
        assert_eq!(code, 0, "{err}");
    }
    // tolerance: a converged bracket.
    let (code, out, _) = run_cli(&["tolerance", file, "--format", "json"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let (ok, fail) = (v["s_ok"].as_f64().unwrap(), v["s_fail"].as_f64().unwrap());
    assert!(ok < fail && fail - ok <= 0.01 * ok && v["converged"] == true);
    // Bad input.
    let dir = std::env::temp_dir().join(format!("robacc-tol-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.toml");
    std::fs::write(
        &bad,
        "robot = \"3rpr\"\n[[clearance]]\njoint = \"platform\"\nradius = \"-1um\"\n",
    )
    .unwrap();
    let bad = bad.to_str().unwrap();
    for args in [
        vec!["pose", "--robot", bad, "--pose", "0,0,0"],
        vec!["tolerance", bad],
        vec!["check", bad],
    ] {
        let (code, out, err) = run_cli(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(out.is_empty());
        assert!(
            err.contains("bad.toml:4:10: clearance[1].radius: expected a length (m, cm, mm, um) >= 0, found \"-1um\""),
            "{err}"
        );
    }
    let (code, _, err) = run_cli(&["tolerance", file, "--rel", "NaN"]);
    assert_eq!(code, 2);
    assert!(err.contains("--rel"), "{err}");
    let (code, _, err) = run_cli(&["tolerance", file, "--ratio", "1,0,1"]);
    assert_eq!(code, 2);
    assert!(err.contains("--ratio"), "{err}");
    // A region requirement with tolerances is decided over them (`check`, `tolerance`).
    let region = dir.join("region.toml");
    std::fs::write(
        &region,
        "robot = \"3rpr\"\n[[tolerance]]\nparameter = \"base\"\nwithin = \"5um\"\n\
         [[requirement]]\nname = \"r\"\nmeasure = \"position\"\nmax = \"1mm\"\n\
         region = \"disk:10mm\"\nphi = \"0deg\"\n\
         [[requirement]]\nname = \"tight\"\nmeasure = \"position\"\nmax = \"10um\"\n\
         region = \"disk:10mm\"\nphi = \"0deg\"\n",
    )
    .unwrap();
    let (code, out, err) = run_cli(&["check", region.to_str().unwrap()]);
    assert_eq!(code, 1, "{err}");
    assert!(
        out.contains("PASSED     r ") && out.contains("VIOLATED   tight "),
        "{out}"
    );
    // `tolerance` brackets the scale over the region (both requirements).
    let (code, out, err) = run_cli(&["tolerance", region.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.starts_with("largest scale of all meeting every requirement: s in ["),
        "{out}"
    );
    // `region` and `path` over every source, or the actuators alone with --no-tolerances.
    for args in [
        vec![
            "region",
            "--robot",
            file,
            "--region",
            "disk:10mm",
            "--gap",
            "1e-2",
        ],
        vec![
            "path",
            "--robot",
            file,
            "--line",
            "0,0,0..10mm,0,0",
            "--gap",
            "1e-3",
        ],
    ] {
        let json = |extra: &[&str]| -> serde_json::Value {
            let mut a = args.clone();
            a.extend_from_slice(&["--format", "json", "--max-time", "20s"]);
            a.extend_from_slice(extra);
            let (code, out, err) = run_cli(&a);
            assert!(code == 0 || code == 3, "{a:?}: {err}");
            serde_json::from_str(&out).unwrap()
        };
        let all = json(&[]);
        let alone = json(&["--no-tolerances"]);
        let n = all["sources"]["tolerances"].as_array().unwrap().len();
        assert_eq!(n, 12, "{all}");
        assert_eq!(all["sources"]["clearances"].as_array().unwrap().len(), 3);
        assert!(alone["sources"].is_null());
        let w = &all["measures"]["position"]["witness"];
        assert_eq!(
            w["sources"]["parameters"].as_array().unwrap().len(),
            6,
            "{w}"
        );
        assert!(alone["measures"]["position"]["witness"]["sources"].is_null());
        // The sources add to the error: the lower bound over all of them is above the
        // actuators' upper bound.
        let lo_all = all["measures"]["position"]["lower"].as_f64().unwrap();
        let up_alone = alone["measures"]["position"]["upper"].as_f64().unwrap();
        assert!(lo_all > up_alone, "{args:?}: {lo_all} vs {up_alone}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `map` over all sources (library): a 5 × 5 map of the example at φ = 10°. Every node's
/// certified upper bound contains the maximum of dense independent samples of the whole set
/// at that node, its lower bound is near that maximum, and it is the `pose` certificate of
/// the node bit for bit; every node is above the actuator-only map's (the tolerances double
/// the error here); without the tolerances the map is the built-in 3-RPR's map, node for node.
#[test]
fn map_over_all_sources_contains_samples_and_the_actuator_map() {
    use robacc_verify::sets::Region;
    use robacc_verify::study::gate::robot_of;
    use robacc_verify::study::map::{run, Domain, MapSpec, RunOptions};
    use robacc_verify::{Method, Options, Robot};
    let design = Design::load(example("3rpr-tolerances.toml")).unwrap();
    let robot = robot_of(&design).unwrap();
    let phi = 10f64.to_radians();
    let spec = |rel_tol: f64| MapSpec {
        domain: Domain::Planar {
            region: Region::parse("box:-0.1,0.1,-0.1,0.1").unwrap(),
            phi: vec![phi],
        },
        grid: 5,
        eps: robot.default_eps_n().unwrap(),
        options: Options {
            rel_tol,
            direction_diagnostic: false,
            ..Options::default()
        },
        method: Method::Both,
        command: String::new(),
    };
    let opts = RunOptions {
        threads: Some(2),
        ..Default::default()
    };
    let all = run(&robot, &spec(1e-3), &opts).unwrap();
    assert_eq!(all.nodes.len(), 25);
    assert!(all.all_certified());
    let rec = all
        .params
        .sources
        .as_ref()
        .expect("the sources are recorded");
    assert_eq!((rec.tolerances.len(), rec.clearances.len()), (12, 3));
    assert_eq!(rec.tolerances[0].name, "leg.1.base.x");
    assert_eq!(rec.tolerances[0].value, 20e-6);
    assert_eq!(rec.clearances[2].name, "leg.3.platform");
    assert_eq!(all.params.method, "certify");
    // Actuators alone: the same design without its tables, and the built-in.
    let act = run(&robot.clone().with_tolerances(None), &spec(1e-6), &opts).unwrap();
    assert!(act.params.sources.is_none() && act.all_certified());
    let builtin = run(&Robot::by_name("3rpr", None).unwrap(), &spec(1e-6), &opts).unwrap();
    assert_eq!(act.nodes, builtin.nodes);
    // The independent samples.
    let sources = robot.sources(&robot.default_eps(), None).unwrap();
    let inner: Vec<f64> = sources.radius.iter().map(|r| r.iv.inf()).collect();
    let planar = planar_of(&design);
    let mut rng = Rng(2323);
    let sopts = SourceOptions {
        rel_tol: 1e-3,
        ..SourceOptions::default()
    };
    for (n, a) in all.nodes.iter().zip(&act.nodes) {
        assert_eq!(n.node, a.node);
        let p0 = n.node.pose;
        let q0 = planar.ik(&p0).unwrap();
        let mut max = [0.0f64; 2];
        for _ in 0..600 {
            let e = sample(&mut rng, &sources, &inner);
            let v = errors(&planar, &p0, &q0, &e).expect("independent DK converges");
            for m in 0..2 {
                max[m] = max[m].max(v[m]);
            }
        }
        let pose = robot
            .certify_sources(&p0.map(Real::from_f64), &sources, &sopts)
            .unwrap();
        for (m, (c, ca)) in n.measures.iter().zip(&a.measures).enumerate() {
            let (lo, up) = (c.lower.unwrap(), c.upper.unwrap());
            assert_eq!(c.status, Status::Certified, "{:?}", n.node);
            assert!(
                max[m] <= up * (1.0 + 1e-9),
                "node {:?} measure {m}: sampled max {} above the upper bound {up}",
                n.node,
                max[m]
            );
            assert!(lo <= up && up - lo <= 1e-3 * up, "{lo} {up}");
            assert!(
                lo >= max[m] * (1.0 - 2e-3),
                "node {:?} measure {m}: lower {lo} far below the sampled max {}",
                n.node,
                max[m]
            );
            // No corner method over all sources.
            assert!(c.verdict.is_none() && c.corner.is_none() && c.direction_deg.is_none());
            // The certificate of `pose` at the node, bit for bit.
            let pm = &pose.measures[m];
            assert_eq!(c.lower.map(f64::to_bits), pm.lower.map(f64::to_bits));
            assert_eq!(c.upper.map(f64::to_bits), pm.upper.map(f64::to_bits));
            // Its lower bound is the error at its witness, evaluated independently.
            let e = witness_vector(&serde_json::to_value(pm.witness.as_ref().unwrap()).unwrap());
            let at = errors(&planar, &p0, &q0, &e).unwrap()[m];
            assert!((at - lo).abs() <= 1e-9 * lo + 1e-15, "{at} {lo}");
            // Above the actuator-only node: even the all-sources lower bound exceeds the
            // actuators' certified upper bound.
            let (alo, aup) = (ca.lower.unwrap(), ca.upper.unwrap());
            assert!(
                alo <= aup && aup < lo,
                "node {:?} measure {m}: {aup} vs {lo}",
                n.node
            );
        }
    }
}

/// The columns of `nodes.csv` by name, and its rows.
fn csv_of(dir: &std::path::Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(dir.join("nodes.csv")).unwrap();
    let mut lines = text.lines();
    let head = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    (head, rows)
}

/// `map` on the example from the command line: over all sources (the sources in `map.json`,
/// the node bounds above the actuators'), `--no-tolerances` gives the files of the same file
/// without its tables (the old map), shards merge and a run resumes to the same files;
/// refusals exit 2 with nothing on stdout.
#[test]
fn command_line_map_over_all_sources() {
    let file = "examples/designs/3rpr-tolerances.toml";
    let dir = std::env::temp_dir().join(format!("robacc-tol-map-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let out = |name: &str| dir.join(name).to_str().unwrap().to_string();
    let map = |robot: &str, o: &str, extra: &[&str]| {
        let mut args = vec![
            "map",
            "--robot",
            robot,
            "--region",
            "disk:0.1",
            "--grid",
            "5",
            "--out",
            o,
            "--threads",
            "2",
        ];
        args.extend_from_slice(extra);
        run_cli(&args)
    };
    let (code, stdout, err) = map(file, &out("all"), &[]);
    assert_eq!(code, 0, "{err}");
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(
        lines[0],
        "all error sources: actuators, 12 tolerances, 3 clearances (--no-tolerances: actuators alone)"
    );
    assert!(lines[1].starts_with("position phi=0deg: 13 nodes, 13 certified (100.00%)"));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("all/map.json")).unwrap()).unwrap();
    let s = &v["parameters"]["sources"];
    assert_eq!(s["included"], "actuators, tolerances, clearances");
    assert_eq!(s["tolerances"].as_array().unwrap().len(), 12);
    assert_eq!(s["clearances"][0]["name"], "leg.1.platform");
    assert_eq!(s["clearances"][0]["value"], "1e-5");
    assert_eq!(v["parameters"]["rel_tol"], "0.001");
    assert!(v["command"].as_str().unwrap().contains("--tol '1e-3'"));
    // Actuators alone: the map of the file without its tables, byte for byte (the command
    // aside), with no sources recorded.
    let plain = dir.join("plain.toml");
    let text = std::fs::read_to_string(file).unwrap();
    let (a, b) = (
        text.find("[[tolerance]]").unwrap(),
        text.find("[[requirement]]").unwrap(),
    );
    std::fs::write(&plain, format!("{}{}", &text[..a], &text[b..])).unwrap();
    let (code, act_out, err) = map(file, &out("act"), &["--no-tolerances"]);
    assert_eq!(code, 0, "{err}");
    let (code, old_out, err) = map(plain.to_str().unwrap(), &out("old"), &[]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(
        act_out.replace(&out("act"), "D"),
        old_out.replace(&out("old"), "D")
    );
    for f in [
        "nodes.csv",
        "position_phi0deg.png",
        "orientation_phi0deg.svg",
        "journal/chunk-000000.csv",
    ] {
        let read = |d: &str| std::fs::read(dir.join(d).join(f)).unwrap();
        assert!(read("act") == read("old"), "{f} differs");
    }
    let json = |d: &str| {
        let mut v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join(d).join("map.json")).unwrap())
                .unwrap();
        v["command"] = serde_json::Value::Null;
        v["parameters"]["command"] = serde_json::Value::Null;
        v
    };
    assert_eq!(json("act"), json("old"));
    assert!(json("act")["parameters"].get("sources").is_none());
    // Every node over all sources is above the actuators' (lower bound over all sources >
    // the actuators' upper bound), with no corner columns.
    let (head, all) = csv_of(&dir.join("all"));
    let (_, act) = csv_of(&dir.join("act"));
    let col = |n: &str| head.iter().position(|h| h == n).unwrap();
    assert_eq!(all.len(), 13);
    for (r, a) in all.iter().zip(&act) {
        for m in ["position", "orientation"] {
            let u = if m == "position" { "m" } else { "rad" };
            let f = |row: &Vec<String>, c: &str| row[col(c)].parse::<f64>().unwrap();
            let (lo, up) = (
                f(r, &format!("{m}_lower_{u}")),
                f(r, &format!("{m}_upper_{u}")),
            );
            assert!(
                lo <= up && f(a, &format!("{m}_upper_{u}")) < lo,
                "{r:?} {a:?}"
            );
            assert_eq!(r[col(&format!("{m}_status"))], "certified");
            assert_eq!(r[col(&format!("{m}_verdict"))], "");
            assert_eq!(a[col(&format!("{m}_verdict"))], "corners_exact");
        }
    }
    // Shards merge into the same files; a finished run resumes to the same files.
    for k in ["1/2", "2/2"] {
        let (code, _, err) = map(file, &out(&format!("s{}", &k[..1])), &["--shard", k]);
        assert_eq!(code, 0, "{err}");
    }
    let (code, _, err) = run_cli(&["merge", &out("s1"), &out("s2"), "--out", &out("merged")]);
    assert_eq!(code, 0, "{err}");
    let read = |d: &str, f: &str| std::fs::read(dir.join(d).join(f)).unwrap();
    assert!(read("merged", "nodes.csv") == read("all", "nodes.csv"));
    assert!(read("merged", "map.json") == read("all", "map.json"));
    let (code, _, err) = map(file, &out("all"), &["--resume"]);
    assert_eq!(code, 0, "{err}");
    assert!(read("merged", "nodes.csv") == read("all", "nodes.csv"));
    // Resuming the map over all sources without them is another map: refused.
    let (code, stdout, err) = map(file, &out("all"), &["--resume", "--no-tolerances"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        stdout.is_empty() && err.contains("parameters or shard differ"),
        "{err}"
    );
    // Refusals: the corner method and the direction diagnostic are the actuators'.
    for (extra, flag) in [
        (vec!["--method", "corners"], "--method"),
        (vec!["--direction"], "--direction"),
    ] {
        let (code, stdout, err) = map(file, &out("bad"), &extra);
        assert_eq!(code, 2, "{extra:?}: {err}");
        assert!(stdout.is_empty());
        assert!(
            err.contains(flag) && err.contains("--no-tolerances"),
            "{err}"
        );
    }
    assert!(!dir.join("bad").exists());
    let (code, _, err) = map(
        file,
        &out("corners"),
        &["--method", "corners", "--no-tolerances"],
    );
    assert_eq!(code, 0, "{err}");
    // A spherical design with clearances: refused (exit 2; the family has none), not mapped
    // without them; with tolerances, mapped over them.
    let sph = dir.join("agile-eye-tol.toml");
    std::fs::write(
        &sph,
        "robot = \"agile-eye\"\n[[clearance]]\njoint = \"platform\"\nradius = \"5um\"\n",
    )
    .unwrap();
    let map_sph = || {
        run_cli(&[
            "map",
            "--robot",
            sph.to_str().unwrap(),
            "--sigma",
            "0deg",
            "--theta-max",
            "30deg",
            "--grid",
            "3",
            "--out",
            &out("sph"),
        ])
    };
    let (code, stdout, err) = map_sph();
    assert_eq!(code, 2, "{err}");
    assert!(stdout.is_empty());
    assert!(
        err.contains("--robot")
            && err.contains("the spherical-3rrr family has no joints with a clearance"),
        "{err}"
    );
    assert!(!dir.join("sph").exists());
    std::fs::write(
        &sph,
        "robot = \"agile-eye\"\n[[tolerance]]\nparameter = \"base_axis\"\nwithin = \"0.01deg\"\n",
    )
    .unwrap();
    let (code, stdout, err) = map_sph();
    assert_eq!(code, 0, "{err}");
    assert!(
        stdout.starts_with("all error sources: actuators, 6 tolerances"),
        "{stdout}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `map` over all sources for every planar family: 3 × 3 maps of the example designs with
/// every parameter toleranced and every passive joint with a clearance; each node's upper
/// bound contains dense independent samples there and its lower bound is near their maximum.
#[test]
fn map_over_all_sources_every_planar_family() {
    use robacc_verify::design::tolerance::source_lists;
    use robacc_verify::design::Tolerances;
    use robacc_verify::sets::Region;
    use robacc_verify::study::map::{run, Domain, MapSpec, RunOptions};
    use robacc_verify::{Method, Options, Robot};
    let cases = [
        ("3rpr-prismatic.toml", "box:0.03,0.07,-0.05,-0.01", 10.0),
        ("3prr.toml", "box:0,0.04,-0.01,0.03", 5.0),
        ("3rrr.toml", "box:0,0.04,-0.03,0.01", 5.0),
    ];
    for (k, (file, region, phi_deg)) in cases.into_iter().enumerate() {
        let design = Design::load(example(file)).unwrap();
        let (params, joints) = source_lists(&design.geometry);
        let within = params
            .iter()
            .flat_map(|p| {
                p.components
                    .iter()
                    .map(|_| d(if p.angle { "1e-4" } else { "20e-6" }))
            })
            .collect();
        let clearance = vec![d("5e-6"); joints.len()];
        let tol = Tolerances {
            params,
            within,
            joints,
            clearance,
        };
        let robot = Robot::from_design(design.clone())
            .unwrap()
            .with_tolerances(Some(tol));
        let spec = MapSpec {
            domain: Domain::Planar {
                region: Region::parse(region).unwrap(),
                phi: vec![f64::to_radians(phi_deg)],
            },
            grid: 3,
            eps: robot.default_eps_n().unwrap(),
            options: Options {
                rel_tol: 1e-3,
                direction_diagnostic: false,
                ..Options::default()
            },
            method: Method::Certify,
            command: String::new(),
        };
        let m = run(&robot, &spec, &RunOptions::default()).unwrap();
        assert_eq!(m.nodes.len(), 9, "{file}");
        assert!(m.all_certified(), "{file}");
        assert!(m.params.sources.is_some());
        let sources = robot.sources(&robot.default_eps(), None).unwrap();
        let inner: Vec<f64> = sources.radius.iter().map(|r| r.iv.inf()).collect();
        let planar = planar_of(&design);
        let mut rng = Rng(400 + k as u64);
        for n in &m.nodes {
            let p0 = n.node.pose;
            let q0 = planar.ik(&p0).unwrap();
            let mut max = [0.0f64; 2];
            for _ in 0..500 {
                let e = sample(&mut rng, &sources, &inner);
                let v = errors(&planar, &p0, &q0, &e).expect("independent DK converges");
                for i in 0..2 {
                    max[i] = max[i].max(v[i]);
                }
            }
            for (i, c) in n.measures.iter().enumerate() {
                let (lo, up) = (c.lower.unwrap(), c.upper.unwrap());
                assert!(
                    max[i] <= up * (1.0 + 1e-9) && lo <= up,
                    "{file} {:?} measure {i}: sampled {} bounds [{lo}, {up}]",
                    n.node,
                    max[i]
                );
                assert!(
                    lo >= max[i] * (1.0 - 5e-3),
                    "{file} {:?} measure {i}: lower {lo} far below the sampled max {}",
                    n.node,
                    max[i]
                );
            }
            // The node's bounds are `pose`'s certificate there, bit for bit, and its lower
            // bound is the error at its witness, evaluated independently (random samples of
            // so many coordinates rarely come near the worst case).
            let rep = robot
                .certify_sources(&p0.map(Real::from_f64), &sources, &SourceOptions::default())
                .unwrap();
            for (i, c) in n.measures.iter().enumerate() {
                let pm = &rep.measures[i];
                assert_eq!(c.lower.map(f64::to_bits), pm.lower.map(f64::to_bits));
                assert_eq!(c.upper.map(f64::to_bits), pm.upper.map(f64::to_bits));
                let w = serde_json::to_value(pm.witness.as_ref().unwrap()).unwrap();
                let e = witness_vector(&w);
                for (j, v) in e.iter().enumerate() {
                    assert!(
                        v.abs() <= inner[j] * (1.0 + 1e-12),
                        "witness outside the set"
                    );
                }
                let at = errors(&planar, &p0, &q0, &e).unwrap()[i];
                let lo = c.lower.unwrap();
                assert!(
                    (at - lo).abs() <= 1e-9 * lo + 1e-15,
                    "{file} {:?} measure {i}: lower {lo}, independent value {at} at the witness",
                    n.node
                );
            }
        }
    }
}

/// Region and path studies over every source: each upper bound is at least the independent
/// error (perturbed float kinematics) at random nominal poses of the set × random points of
/// the sources, and the witness (a pose of the set and a point of the sources) attains the
/// lower bound independently.
#[test]
fn region_and_path_over_all_sources_contain_samples() {
    use robacc_verify::certify::robots::Robot;
    use robacc_verify::sets::{PoseSet, Region};
    use robacc_verify::solve::bnb::Options;
    use robacc_verify::study::worst::{certify_worst, WorstSpec};
    let text = std::fs::read_to_string(example("3rpr-tolerances.toml")).unwrap();
    let design = Design::from_toml_str(&text).unwrap();
    let robot = Robot::from_design(design.clone()).unwrap();
    let eps = robot.default_eps();
    let sources = robot.sources(&eps, None).unwrap();
    let planar = planar_of(&design);
    let inner: Vec<f64> = sources.radius.iter().map(|r| r.iv.inf()).collect();
    let deg = |x: &str| d(x).scaled(Real::deg());
    let path = [
        [d("0.05"), d("-0.03"), deg("10")],
        [d("0.06"), d("-0.02"), deg("12")],
    ];
    let sets = [
        (
            PoseSet::Path {
                vertices: path.iter().map(|v| v.to_vec()).collect(),
            },
            1e-3,
        ),
        (
            PoseSet::Planar {
                region: Region::parse("box:0.04,0.05,-0.03,-0.02").unwrap(),
                phi: [deg("10"), deg("11")],
            },
            3e-2,
        ),
    ];
    let mut rng = Rng(0x7017_2026);
    for (set, gap) in sets {
        let spec = WorstSpec {
            set: set.clone(),
            eps: eps.clone(),
            gap,
            options: Options {
                max_boxes: 3000,
                max_time: std::time::Duration::from_secs(60),
                ..Options::default()
            },
            measures: None,
            threshold: None,
            sources: Some(sources.clone()),
        };
        let rep = certify_worst(&robot, &spec).unwrap();
        assert!(rep.failed.is_empty(), "{:?}", rep.failed);
        let mut max = [0.0f64; 2];
        for _ in 0..60 {
            let u = rng.unit();
            let p0: [f64; 3] = match &set {
                PoseSet::Path { .. } => {
                    std::array::from_fn(|k| path[0][k].f + u * (path[1][k].f - path[0][k].f))
                }
                _ => [
                    0.04 + 0.01 * u,
                    rng.range(-0.03, -0.02),
                    rng.range(10f64.to_radians(), 11f64.to_radians()),
                ],
            };
            let q0 = planar.ik(&p0).unwrap();
            for _ in 0..40 {
                let e = sample(&mut rng, &sources, &inner);
                let v = errors(&planar, &p0, &q0, &e).unwrap();
                for m in 0..2 {
                    max[m] = max[m].max(v[m]);
                }
            }
        }
        for (m, wm) in rep.measures.iter().enumerate() {
            let up = wm.upper.unwrap();
            assert!(
                max[m] <= up,
                "{} {}: sampled {} > upper {up}",
                wm.key,
                m,
                max[m]
            );
            let w = wm.witness.as_ref().unwrap();
            let e = w.sources.as_ref().expect("the whole point of the sources");
            assert_eq!(e.len(), sources.radius.len());
            assert_eq!(&e[..3], &w.offsets[..]);
            let p0: [f64; 3] = std::array::from_fn(|k| w.pose[k]);
            let q0 = planar.ik(&p0).unwrap();
            let at = errors(&planar, &p0, &q0, e).unwrap()[m];
            let lo = wm.lower.unwrap();
            assert!(
                (at - lo).abs() <= 1e-9 * lo && at <= up,
                "{}: the witness gives {at}, bounds [{lo}, {up}]",
                wm.key
            );
            assert!(up - lo <= gap * up * 1.5 || wm.status != Status::Certified);
        }
    }
}

/// The wide-pose argument over every source: a certificate with a cell of nominal poses as
/// its interval pose bounds the error at every pose of the cell, here at the cell's corners
/// at their own worst points of the sources (the witnesses of point certificates there,
/// re-evaluated independently). Fails if the cell is replaced by its midpoint.
#[test]
fn a_cell_of_poses_bounds_every_pose_over_all_sources() {
    use robacc_verify::arith::interval::Interval;
    use robacc_verify::certify::robots::Robot;
    let text = std::fs::read_to_string(example("3rpr-tolerances.toml")).unwrap();
    let design = Design::from_toml_str(&text).unwrap();
    let robot = Robot::from_design(design.clone()).unwrap();
    let sources = robot.sources(&robot.default_eps(), None).unwrap();
    let planar = planar_of(&design);
    let opts = SourceOptions::default();
    let (lo, hi) = (
        [0.045, -0.035, 9f64.to_radians()],
        [0.055, -0.025, 11f64.to_radians()],
    );
    let cell: Vec<Real> = (0..3)
        .map(|k| {
            let iv = Interval::new(lo[k], hi[k]).unwrap();
            Real { iv, f: iv.mid() }
        })
        .collect();
    let rep = robot.certify_sources(&cell, &sources, &opts).unwrap();
    assert!(rep.branch_proved, "{:?}", rep.branch_reason);
    for mask in 0..8 {
        let p0: [f64; 3] = std::array::from_fn(|k| if mask >> k & 1 == 1 { hi[k] } else { lo[k] });
        let pose: Vec<Real> = p0.iter().map(|&x| Real::from_f64(x)).collect();
        let at = robot.certify_sources(&pose, &sources, &opts).unwrap();
        let q0 = planar.ik(&p0).unwrap();
        for (m, key) in ["position", "orientation"].iter().enumerate() {
            let w = at.measure(key).unwrap().witness.as_ref().unwrap();
            let e: Vec<f64> = w.joints.iter().copied().chain(witness_params(w)).collect();
            let v = errors(&planar, &p0, &q0, &e).unwrap()[m];
            let up = rep.measure(key).unwrap().upper.unwrap();
            assert!(
                v <= up,
                "corner {mask} {key}: {v} above the cell's upper {up}"
            );
        }
    }
}

/// The perturbations of a witness in the model's layout (every parameter toleranced: the
/// components in order, then the clearances).
fn witness_params(w: &robacc_verify::certify::sources::SourcesWitness) -> Vec<f64> {
    w.parameters
        .iter()
        .chain(&w.clearances)
        .flat_map(|(_, v)| v.iter().copied())
        .collect()
}

/// `tolerance` over a set of poses (a line requirement): at `s_ok` the study's certified
/// upper bound is within the max and independent samples along the line agree; at `s_fail`
/// the reported pose and point of the sources violate it, independently.
#[test]
fn tolerance_over_a_line_is_certified_at_both_ends() {
    use robacc_verify::solve::sources::ScaleWhat;
    use robacc_verify::study::gate::robot_of;
    use robacc_verify::study::tolerance::tolerance_bracket;
    let text = std::fs::read_to_string(example("3rpr-tolerances.toml")).unwrap();
    let head = text.split("[[requirement]]").next().unwrap();
    let design = Design::from_toml_str(&format!(
        "{head}[[requirement]]\nname = \"line\"\nmeasure = \"position\"\nmax = \"200um\"\n\
         line = \"50mm,-30mm,10deg..60mm,-20mm,10deg\"\n"
    ))
    .unwrap();
    let robot = robot_of(&design).unwrap();
    let base = robot.sources(&robot.default_eps(), None).unwrap();
    let b = tolerance_bracket(
        &robot,
        &base,
        &design.requirements,
        ScaleWhat::Tolerances,
        0.01,
    )
    .unwrap();
    let (ok, fail) = (b.s_ok.unwrap(), b.s_fail.unwrap());
    assert!(b.converged && ok < fail && fail - ok <= 0.01 * ok, "{b:?}");
    let max = 200e-6;
    assert!(b.at_ok[0].upper.unwrap() <= max, "{b:?}");
    let planar = planar_of(&design);
    let sources = base.scaled(ScaleWhat::Tolerances, Real::from_f64(ok));
    let inner: Vec<f64> = sources.radius.iter().map(|r| r.iv.inf()).collect();
    let mut rng = Rng(4242);
    for _ in 0..40 {
        let f = rng.unit();
        let p0 = [0.05 + 0.01 * f, -0.03 + 0.01 * f, 10f64.to_radians()];
        let q0 = planar.ik(&p0).unwrap();
        for _ in 0..50 {
            let e = sample(&mut rng, &sources, &inner);
            let v = errors(&planar, &p0, &q0, &e).unwrap()[0];
            assert!(v <= max, "s_ok {ok}: {v} at {p0:?}");
        }
    }
    // At s_fail: the pose of the line and the point of the sources, independently.
    let w = b.fail_witness.as_ref().unwrap();
    let pose: Vec<f64> = w["pose"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let e = witness_vector(&w["sources"]);
    let scaled = base.scaled(ScaleWhat::Tolerances, Real::from_f64(fail));
    for (k, v) in e.iter().enumerate() {
        assert!(
            v.abs() <= scaled.radius[k].iv.inf() * (1.0 + 1e-12),
            "outside the set"
        );
    }
    let p0 = [pose[0], pose[1], pose[2]];
    assert!((p0[0] - 0.05 - (p0[1] + 0.03)).abs() < 1e-12 && (0.05..=0.06).contains(&p0[0]));
    let q0 = planar.ik(&p0).unwrap();
    let v = errors(&planar, &p0, &q0, &e).unwrap()[0];
    let d = b.at_fail.as_ref().unwrap();
    assert!(v > max, "the point at s_fail gives {v}");
    assert!((v - d.lower.unwrap()).abs() <= 1e-9 * v);
}

/// Every example file with tolerances is read, certified at the pose its header names, and
/// passes its requirements (`check`, exit 0); the header's command is the one run here.
#[test]
fn every_example_with_tolerances_is_certified_and_passes() {
    for file in [
        "3rpr-tolerances.toml",
        "3prr-tolerances.toml",
        "agile-eye-tolerances.toml",
        "hexapod-tolerances.toml",
    ] {
        let path = example(file);
        let text = std::fs::read_to_string(&path).unwrap();
        let cmd = text
            .lines()
            .find_map(|l| l.strip_prefix("# `robacc-verify "))
            .and_then(|l| l.strip_suffix('`'))
            .unwrap_or_else(|| panic!("{file}: no command in the header"));
        let args: Vec<&str> = cmd.split_whitespace().collect();
        let full: Vec<String> = args
            .iter()
            .map(|a| {
                if a.starts_with("examples/") {
                    format!("{}/{a}", env!("CARGO_MANIFEST_DIR"))
                } else {
                    a.to_string()
                }
            })
            .collect();
        let refs: Vec<&str> = full.iter().map(String::as_str).collect();
        let (code, out, err) = run_cli(&refs);
        assert_eq!(code, 0, "{file}: {cmd}: {err}");
        assert!(out.contains("all error sources:"), "{file}: {out}");
        let (code, out, err) = run_cli(&["check", &path]);
        assert_eq!(code, 0, "{file}: check: {err}\n{out}");
    }
}
