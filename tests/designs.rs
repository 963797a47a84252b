//! Design files and the planar families (issue 11):
//! - (a) check values and IK/DK round trips of every planar family against the independent
//!   float kinematics of `tests/common/families.rs`;
//! - (b) the example designs certify at their documented poses, and the certificates contain
//!   the independently sampled maxima;
//! - (c) soundness over random designs of every planar family and random poses, including
//!   poses near each family's Type 1 singularities (refused, or sound);
//! - (d) the parser never panics on mutated or random files;
//! - (e) error messages, verbatim;
//! - the command line: `--robot FILE`, `--eps` over the file's, `robots list|show`, exit 2.

// Negated comparisons are deliberate: a NaN must fail every check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod common;
#[path = "common/families.rs"]
mod families;

use common::{box_points, eps_inner, sample_max, Rng};
use families::planar_of;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestCaseError, TestRunner};
use robacc_verify::certify::robots::{Kinematics, Robot};
use robacc_verify::certify::{Method, PoseReport, Request};
use robacc_verify::design::{builtin, Design, Family, Geometry};
use robacc_verify::model::Model;
use robacc_verify::solve::bnb::{Options, Status};
use robacc_verify::solve::corners::FloatKinematics;
use robacc_verify::Real;

const DEG: f64 = std::f64::consts::PI / 180.0;

fn runner(cases: u32) -> TestRunner {
    let mut config = Config::with_cases(cases);
    config.failure_persistence = None;
    if config.rng_seed == RngSeed::Random {
        config.rng_seed = RngSeed::Fixed(0xde51_9e5f_11e5);
    }
    TestRunner::new(config)
}

fn example(name: &str) -> String {
    let path = format!("{}/examples/designs/{name}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn q(s: &str) -> Real {
    robacc_verify::arith::quantity::parse_quantity(
        s,
        if s.ends_with("deg") {
            robacc_verify::arith::quantity::Kind::Angle
        } else {
            robacc_verify::arith::quantity::Kind::Length
        },
    )
    .unwrap()
}

fn request(pose: [Real; 3], eps: impl AsRef<[Real]>) -> Request<3> {
    Request {
        pose,
        eps: eps.as_ref().try_into().expect("three joints"),
        options: Options {
            max_time: std::time::Duration::from_secs(5),
            ..Options::default()
        },
        method: Method::Both,
        edges: None,
    }
}

/// Nominal joints, and the poses at sample offsets (`None` where the float DK failed).
type JointsAndPoses = ([f64; 3], Vec<Option<[f64; 3]>>);

/// Library float nominal joints and float DK (pose increments → poses) at offsets `t`.
fn library_ik_dk<M: Model<3>>(
    m: &M,
    pose: &[Real; 3],
    eps: f64,
    ts: &[[f64; 3]],
) -> Option<JointsAndPoses> {
    let nom = m.nominal::<f64>(pose).ok()?;
    let q0 = m.nominal_joints(&nom);
    let fk = FloatKinematics::new(m, pose, &[Real::from_f64(eps); 3]).ok()?;
    let poses = ts
        .iter()
        .map(|t| fk.solve(t).map(|d| m.actual_pose(&nom, &d)))
        .collect();
    Some((q0, poses))
}

fn robot_ik_dk(r: &Robot, pose: &[Real; 3], eps: f64, ts: &[[f64; 3]]) -> Option<JointsAndPoses> {
    match r.kinematics() {
        Kinematics::Rpr3(m) => library_ik_dk(m, pose, eps, ts),
        Kinematics::Rpr3Prismatic(m) => library_ik_dk(m, pose, eps, ts),
        Kinematics::Prr3(m) => library_ik_dk(m, pose, eps, ts),
        Kinematics::Rrr3(m) => library_ik_dk(m, pose, eps, ts),
        Kinematics::Srrr3(_) | Kinematics::GoughStewart(_) => None,
    }
}

/// (a): the library's IK equals the independent IK, and its float DK at sample offsets the
/// independent DK (poses to 1e-13 m/rad); the independent DK inverts the independent IK.
fn check_ik_dk(d: &Design, pose: [f64; 3], eps: f64) -> Result<bool, String> {
    let indep = planar_of(d);
    let robot = Robot::from_design(d.clone()).map_err(|e| e.to_string())?;
    let p = pose.map(Real::from_f64);
    let mut rng = Rng(7);
    let ts = box_points(&[eps; 3], 1, 1, 3, &mut rng);
    let (q0, poses) = robot_ik_dk(&robot, &p, eps, &ts).ok_or("library IK/DK failed")?;
    let qi = indep.ik(&pose).ok_or("independent IK failed")?;
    for k in 0..3 {
        if (q0[k] - qi[k]).abs() > 1e-13 {
            return Err(format!("IK joint {k}: {} vs {}", q0[k], qi[k]));
        }
    }
    for (t, lp) in ts.iter().zip(poses) {
        let Some(lp) = lp else {
            // The library's float DK gave up (near a singularity): nothing to compare.
            return Ok(false);
        };
        let ip = indep.dk(&pose, &qi, t).ok_or("independent DK failed")?;
        for k in 0..3 {
            if (lp[k] - ip[k]).abs() > 1e-13 {
                return Err(format!("DK at {t:?}: {lp:?} vs {ip:?}"));
            }
        }
        // Round trip: IK of the DK pose gives the joints back.
        let qb = indep.ik(&ip).ok_or("IK of the DK pose failed")?;
        for k in 0..3 {
            if (qb[k] - (qi[k] + t[k])).abs() > 1e-12 {
                return Err(format!(
                    "round trip joint {k}: {} vs {}",
                    qb[k],
                    qi[k] + t[k]
                ));
            }
        }
    }
    Ok(true)
}

#[derive(Default, Debug)]
struct Tally {
    cases: usize,
    refused: usize,
    certified: usize,
    checked: usize,
}

/// (b), (c): every sampled error ≤ certified upper; lower ≤ the independent value at the
/// witness. Returns whether both measures were certified.
fn check_sound(d: &Design, pose: [f64; 3], eps: f64, tally: &mut Tally) -> Result<bool, String> {
    tally.cases += 1;
    let robot = Robot::from_design(d.clone()).map_err(|e| e.to_string())?;
    let p = pose.map(Real::from_f64);
    let e = Real::from_f64(eps);
    let rep: PoseReport = match robot.certify(&request(p, [e; 3])) {
        Ok(r) => r,
        Err(_) => {
            tally.refused += 1;
            return Ok(false);
        }
    };
    let indep = planar_of(d);
    let Some(q0) = indep.ik(&pose) else {
        return Err("the library set up a pose the independent IK cannot reach".into());
    };
    let ei = eps_inner(e);
    let mut rng = Rng(pose[0].to_bits() ^ 0x5eed);
    let pts = box_points(&[ei; 3], 3, 4, 24, &mut rng);
    let s = sample_max(&pts, &|t| indep.errors(&pose, &q0, t));
    let mut all = true;
    for (k, key) in ["position", "orientation"].iter().enumerate() {
        let m = rep.measure(key).ok_or("measure missing")?;
        if m.status != Status::Certified {
            all = false;
        }
        if let Some(u) = m.upper {
            if s.points > 0 && !(u >= s.max[k] * (1.0 - 1e-9) - 1e-18) {
                return Err(format!(
                    "{key}: upper {u:e} < sampled {:e} at {:?} (pose {pose:?})",
                    s.max[k], s.at[k]
                ));
            }
            tally.checked += 1;
        }
        if let (Some(l), Some(w)) = (m.lower, &m.witness) {
            let t = [w.offset[0], w.offset[1], w.offset[2]];
            if let Some(v) = indep.errors(&pose, &q0, &t) {
                if !(l <= v[k] * (1.0 + 1e-9) + 1e-18) {
                    return Err(format!(
                        "{key}: lower {l:e} > value {:e} at the witness",
                        v[k]
                    ));
                }
            }
        }
        if let (Some(l), Some(u)) = (m.lower, m.upper) {
            if !(l <= u) {
                return Err(format!("{key}: lower {l:e} > upper {u:e}"));
            }
        }
    }
    if all {
        tally.certified += 1;
    }
    Ok(all)
}

fn load(name: &str) -> Design {
    Design::from_toml_str(&example(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// The example designs and their documented poses.
const EXAMPLES: [(&str, [&str; 3]); 4] = [
    ("3rpr.toml", ["0.05", "-0.03", "10deg"]),
    ("3rpr-prismatic.toml", ["0.05", "-0.03", "10deg"]),
    ("3prr.toml", ["0.02", "0.01", "5deg"]),
    ("3rrr.toml", ["20mm", "-10mm", "5deg"]),
];

#[test]
fn examples_certify_and_contain_the_sampled_maxima() {
    for (file, pose) in EXAMPLES {
        let d = load(file);
        let p = pose.map(q);
        let pf = p.map(|r| r.f);
        let eps = d.default_eps()[0].f;
        assert!(
            check_ik_dk(&d, pf, eps).unwrap_or_else(|e| panic!("{file}: {e}")),
            "{file}"
        );
        let mut tally = Tally::default();
        let all = check_sound(&d, pf, eps, &mut tally).unwrap_or_else(|e| panic!("{file}: {e}"));
        assert!(all, "{file}: not certified at {pose:?}");
        assert_eq!(tally.checked, 2, "{file}");
        // Through the file path too, with the file's eps.
        let r = Robot::resolve(
            &format!("{}/examples/designs/{file}", env!("CARGO_MANIFEST_DIR")),
            None,
        )
        .unwrap();
        let rep = r.certify(&request(p, r.default_eps())).unwrap();
        assert_eq!(rep.status, Status::Certified, "{file}");
    }
}

#[test]
fn check_values_of_the_families() {
    // 3rpr built-in: MODELS.md check value, through the embedded design.
    let r = Robot::by_name("3rpr", None).unwrap();
    let p = [q("0.05"), q("-0.03"), q("10deg")];
    let (q0, _) = robot_ik_dk(&r, &p, 2e-4, &[]).unwrap();
    for (qi, want) in q0.iter().zip([-83.3875, 16.2744, 145.1532]) {
        assert!((qi / DEG - want).abs() < 1e-4, "{}", qi / DEG);
    }
    // 3prr built-in: home pose → sqrt(0.4² − 0.25²) = sqrt(0.0975) on every slider.
    let r = Robot::by_name("3prr", None).unwrap();
    let (q0, _) = robot_ik_dk(&r, &[q("0"), q("0"), q("0deg")], 1e-5, &[]).unwrap();
    assert!(
        q0.iter().all(|x| (x - 0.0975f64.sqrt()).abs() < 1e-15),
        "{q0:?}"
    );
    // 3rrr example at home: d_i = −0.3 n_i, cos γ = (0.09 + l1² − l2²)/(2·0.25·0.3) = 0.6,
    // q_i = (a_i + 180°) + acos(0.6) (in (−180°, 180°]): leg 1 −90° + 53.130102354°.
    let d = load("3rrr.toml");
    let r = Robot::from_design(d).unwrap();
    let (q0, _) = robot_ik_dk(&r, &[q("0"), q("0"), q("0deg")], 2e-4, &[]).unwrap();
    let g = 0.6f64.acos() / DEG;
    for (qi, a) in q0.iter().zip([90.0, 210.0, 330.0]) {
        let mut want = a + 180.0 + g;
        while want > 180.0 {
            want -= 360.0;
        }
        assert!((qi / DEG - want).abs() < 1e-12, "{} vs {want}", qi / DEG);
    }
    assert!((q0[0] / DEG - (-36.869897645844)).abs() < 1e-9);
    // 3rpr-prismatic example at home: |0.1 u(a − 60°) − 0.35 u(a)|² = 0.01 + 0.1225 −
    // 2·0.035·cos 60° = 0.0975 on every leg; at (0.05, 0, 0) leg 1 (a = 90°):
    // b1 = 0.1 (cos 30°, sin 30°) = (0.05·√3, 0.05), so B1 − A1 = (0.05 + 0.05·√3, 0.05 − 0.35).
    let d = load("3rpr-prismatic.toml");
    let r = Robot::from_design(d).unwrap();
    let (q0, _) = robot_ik_dk(&r, &[q("0"), q("0"), q("0deg")], 1e-5, &[]).unwrap();
    assert!(
        q0.iter().all(|x| (x - 0.0975f64.sqrt()).abs() < 1e-15),
        "{q0:?}"
    );
    let (q0, _) = robot_ik_dk(&r, &[q("0.05"), q("0"), q("0deg")], 1e-5, &[]).unwrap();
    let want = (0.05 + 0.05 * 3f64.sqrt()).hypot(0.05 - 0.35);
    assert!((q0[0] - want).abs() < 1e-15, "{q0:?} vs {want}");
    // 3prr example at (0.02, 0.01, 0): leg 3's guide (3, −1)/√10 from (−0.3, 0.4).
    let d = load("3prr.toml");
    let r = Robot::from_design(d).unwrap();
    let (q0, _) = robot_ik_dk(&r, &[q("0.02"), q("0.01"), q("0deg")], 1e-5, &[]).unwrap();
    let (t, n) = (
        [3.0 / 10f64.sqrt(), -1.0 / 10f64.sqrt()],
        [1.0 / 10f64.sqrt(), 3.0 / 10f64.sqrt()],
    );
    let dd = [0.02 + 0.3, 0.11 - 0.4];
    let nd = n[0] * dd[0] + n[1] * dd[1];
    let want3 = t[0] * dd[0] + t[1] * dd[1] + (0.09 - nd * nd).sqrt();
    // leg 1: guide x = −0.4 vertical, C1 = (−0.08, −0.04): q = (−0.04 + 0.3) − sqrt(0.35² − 0.32²)
    let want1 = 0.26 - (0.35f64 * 0.35 - 0.32 * 0.32).sqrt();
    assert!(
        (q0[2] - want3).abs() < 1e-15 && (q0[0] - want1).abs() < 1e-15,
        "{q0:?}"
    );
}

/// A random design of a planar family near a reference layout, as TOML text, and a pose
/// generator for it.
fn random_design(family: Family, rng: &mut Rng) -> String {
    random_design_with(family, rng, false)
}

/// `radial`: platform points at nearly the polar angles of the base points (0.01° to 10°), so
/// that for `3rpr-prismatic` the leg lines nearly meet at the centre at the home pose (near a
/// Type 2 singularity).
fn random_design_with(family: Family, rng: &mut Rng, radial: bool) -> String {
    let mut s = format!("family = \"{}\"\n", family.name());
    for i in 0..3 {
        let spread = if radial { 0.0 } else { 25.0 };
        let a = (90.0 + 120.0 * i as f64 + rng.range(-spread, spread)) * DEG;
        let ra = rng.range(0.3, 0.5);
        let pa = rng.range(0.06, 0.15);
        // Platform points turned from the base points (by 60° for actuated legs, whose lines
        // would otherwise all meet near the centre: a Type 2 singularity).
        let turn = if family == Family::Rpr3Prismatic && !radial {
            60.0
        } else {
            0.0
        };
        let wobble = if radial {
            10f64.powf(rng.range(-2.0, 1.0))
        } else {
            20.0
        };
        let ap = a + (turn + rng.range(-wobble, wobble)) * DEG;
        let base = [ra * a.cos(), ra * a.sin()];
        let plat = [pa * ap.cos(), pa * ap.sin()];
        s.push_str("\n[[leg]]\n");
        match family {
            Family::Rpr3 | Family::Rpr3Prismatic => {
                s += &format!(
                    "base = [{:?}, {:?}]\nplatform = [{:?}, {:?}]\n",
                    base[0], base[1], plat[0], plat[1]
                );
            }
            Family::Prr3 => {
                let tdir = a - 90.0 * DEG + rng.range(-30.0, 30.0) * DEG;
                let l = rng.range(0.3, 0.45);
                let mode = if rng.unit() < 0.8 { "+" } else { "-" };
                s += &format!(
                    "guide_origin = [{:?}, {:?}]\nguide_direction = [{:?}, {:?}]\nlength = {:?}\nplatform = [{:?}, {:?}]\nmode = \"{mode}\"\n",
                    base[0], base[1], 2.0 * tdir.cos(), 2.0 * tdir.sin(), l, plat[0], plat[1]
                );
            }
            Family::Rrr3 => {
                let l1 = rng.range(0.18, 0.3);
                let l2 = rng.range(0.18, 0.3);
                let mode = if rng.unit() < 0.5 { "+" } else { "-" };
                s += &format!(
                    "base = [{:?}, {:?}]\nproximal = {l1:?}\ndistal = {l2:?}\nplatform = [{:?}, {:?}]\nmode = \"{mode}\"\n",
                    base[0], base[1], plat[0], plat[1]
                );
            }
            Family::Spherical3rrr | Family::GoughStewart => unreachable!(),
        }
    }
    s
}

fn planar_soundness(family: Family, cases: u32, near_singular: bool) {
    let tally = std::cell::RefCell::new(Tally::default());
    let mut run = runner(cases);
    let result = run.run(&(any::<u64>(), 0.0f64..1.0, 0.0f64..1.0), |(seed, u, v)| {
        let mut rng = Rng(seed);
        let radial = near_singular && family == Family::Rpr3Prismatic;
        let text = random_design_with(family, &mut rng, radial);
        let d = Design::from_toml_str(&text)
            .map_err(|e| TestCaseError::fail(format!("{e}\n{text}")))?;
        let eps = d.default_eps()[0].f * rng.range(0.3, 3.0);
        let pose = if near_singular {
            near_singular_pose(&d, &mut rng).ok_or_else(|| TestCaseError::reject("no pose"))?
        } else {
            let r = 0.12 * u.sqrt();
            let th = std::f64::consts::TAU * v;
            [r * th.cos(), r * th.sin(), rng.range(-15.0, 15.0) * DEG]
        };
        if planar_of(&d).ik(&pose).is_none() {
            return Err(TestCaseError::reject("unreachable"));
        }
        check_sound(&d, pose, eps, &mut tally.borrow_mut())
            .map_err(|e| TestCaseError::fail(format!("{e}\n{text}")))?;
        Ok(())
    });
    let tally = tally.into_inner();
    eprintln!("{} near_singular={near_singular}: {tally:?}", family.name());
    result.unwrap();
    assert!(
        tally.checked > 0 || near_singular,
        "{}: nothing was checked: {tally:?}",
        family.name()
    );
}

/// A pose close to a singularity (3rpr: B_1 near A_1 (Type 1); 3rpr-prismatic: the centre
/// of a radial design (Type 2); 3prr: leg 1 nearly perpendicular to its guide; 3rrr: leg 1 nearly stretched
/// or folded).
fn near_singular_pose(d: &Design, rng: &mut Rng) -> Option<[f64; 3]> {
    let phi = rng.range(-10.0, 10.0) * DEG;
    let (s, c) = phi.sin_cos();
    let rot = |b: [f64; 2]| [c * b[0] - s * b[1], s * b[0] + c * b[1]];
    // Distances to the singularity from clearly certifiable to clearly not.
    let gap = match d.family {
        Family::Rpr3 => 10f64.powf(rng.range(-3.5, -1.5)),
        Family::Rpr3Prismatic => 10f64.powf(rng.range(-6.0, -1.0)),
        Family::Prr3 => 10f64.powf(rng.range(-12.0, -2.0)),
        _ => 10f64.powf(rng.range(-10.0, -4.0)),
    };
    let th = rng.range(0.0, std::f64::consts::TAU);
    let dir = [th.cos(), th.sin()];
    let (b1, target) = match &d.geometry {
        Geometry::Rpr3(m) => {
            let a = [m.base[0][0].f, m.base[0][1].f];
            (
                rot([m.platform[0][0].f, m.platform[0][1].f]),
                [a[0] + gap * dir[0], a[1] + gap * dir[1]],
            )
        }
        // Near the centre of a radial design, where the leg lines nearly meet (Type 2).
        Geometry::Rpr3Prismatic(_) => {
            return Some([gap * dir[0], gap * dir[1], gap * rng.range(-1.0, 1.0)])
        }
        Geometry::Prr3(m) => {
            let l = &m.legs[0];
            let t = [l.guide_direction[0].f, l.guide_direction[1].f];
            let tn = t[0].hypot(t[1]);
            let (t, n) = ([t[0] / tn, t[1] / tn], [-t[1] / tn, t[0] / tn]);
            let side = if rng.unit() < 0.5 { 1.0 } else { -1.0 };
            let along = rng.range(-0.1, 0.3);
            let off = side * l.length.f * (1.0 - gap);
            let g = [l.guide_origin[0].f, l.guide_origin[1].f];
            (
                rot([l.platform[0].f, l.platform[1].f]),
                [
                    g[0] + along * t[0] + off * n[0],
                    g[1] + along * t[1] + off * n[1],
                ],
            )
        }
        Geometry::Rrr3(m) => {
            let l = &m.legs[0];
            let r = if rng.unit() < 0.7 {
                (l.proximal.f + l.distal.f) * (1.0 - gap)
            } else {
                (l.proximal.f - l.distal.f).abs() + gap
            };
            let a = [l.base[0].f, l.base[1].f];
            (
                rot([l.platform[0].f, l.platform[1].f]),
                [a[0] + r * dir[0], a[1] + r * dir[1]],
            )
        }
        Geometry::Spherical3rrr(_) | Geometry::GoughStewart(_) => return None,
    };
    Some([target[0] - b1[0], target[1] - b1[1], phi])
}

#[test]
fn soundness_3rpr_random_designs() {
    planar_soundness(Family::Rpr3, 12, false);
    planar_soundness(Family::Rpr3, 8, true);
}

#[test]
fn soundness_3rpr_prismatic_random_designs() {
    planar_soundness(Family::Rpr3Prismatic, 12, false);
    planar_soundness(Family::Rpr3Prismatic, 8, true);
}

#[test]
fn soundness_3prr_random_designs() {
    planar_soundness(Family::Prr3, 12, false);
    planar_soundness(Family::Prr3, 8, true);
}

#[test]
fn soundness_3rrr_random_designs() {
    planar_soundness(Family::Rrr3, 12, false);
    planar_soundness(Family::Rrr3, 8, true);
}

#[test]
fn ik_dk_random_designs() {
    for family in [
        Family::Rpr3,
        Family::Rpr3Prismatic,
        Family::Prr3,
        Family::Rrr3,
    ] {
        let mut rng = Rng(42);
        let mut checked = 0;
        for _ in 0..40 {
            let d = Design::from_toml_str(&random_design(family, &mut rng)).unwrap();
            let pose = [
                rng.range(-0.08, 0.08),
                rng.range(-0.08, 0.08),
                rng.range(-10.0, 10.0) * DEG,
            ];
            let indep = planar_of(&d);
            if indep.ik(&pose).is_none() {
                continue;
            }
            let robot = Robot::from_design(d.clone()).unwrap();
            if robot_ik_dk(&robot, &pose.map(Real::from_f64), 1e-5, &[]).is_none() {
                continue;
            }
            if check_ik_dk(&d, pose, d.default_eps()[0].f)
                .unwrap_or_else(|e| panic!("{}: {e}", family.name()))
            {
                checked += 1;
            }
        }
        assert!(checked >= 10, "{}: only {checked} poses", family.name());
    }
}

// ---------------------------------------------------------------------------------------
// The parser.

#[test]
fn agile_eye_design_parses_into_the_expected_params() {
    let text = example("agile-eye.toml");
    assert_eq!(
        text,
        builtin("agile-eye").unwrap(),
        "example and built-in differ"
    );
    let d = Design::from_toml_str(&text).unwrap();
    assert_eq!(d.family, Family::Spherical3rrr);
    let Geometry::Spherical3rrr(p) = &d.geometry else {
        panic!("not spherical")
    };
    let (r2, r3, r6) = (2f64.sqrt(), 3f64.sqrt(), 6f64.sqrt());
    let frame = [
        [0.0, 1.0 / r2, -1.0 / r2],
        [2.0 / r6, -1.0 / r6, -1.0 / r6],
        [-1.0 / r3, -1.0 / r3, -1.0 / r3],
    ];
    let v = [
        [0.0, -(2.0f64 / 3.0).sqrt(), -1.0 / r3],
        [-1.0 / r2, 1.0 / r6, -1.0 / r3],
        [1.0 / r2, 1.0 / r6, -1.0 / r3],
    ];
    let e = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let close = |r: &Real, x: f64| {
        (r.f - x).abs() <= 2e-16
            && r.iv.inf() <= x + 2e-16
            && r.iv.sup() >= x - 2e-16
            && r.iv.wid() < 1e-15
    };
    for a in 0..3 {
        for k in 0..3 {
            assert!(close(&p.frame[a][k], frame[a][k]), "frame {a} {k}");
            let leg = &p.legs[a];
            assert!(close(&leg.base_axis[k], e[a][k]));
            // x_i = u_(i−1)
            assert!(close(&leg.zero[k], e[(a + 2) % 3][k]));
            assert!(close(&leg.platform_axis[k], v[a][k]), "v {a} {k}");
        }
        let leg = &p.legs[a];
        assert!(close(&leg.proximal, std::f64::consts::FRAC_PI_2));
        assert!(close(&leg.distal, std::f64::consts::FRAC_PI_2));
        assert_eq!(leg.mode, 1);
    }
    // v_i = Rz(−60°) Qᵀ v_i' with v' = (e2, e3, e1) and Q = [x_S y_S z_S] (MODELS.md).
    let rz = |x: [f64; 3]| {
        let (s, c) = (-60.0 * DEG).sin_cos();
        [c * x[0] - s * x[1], s * x[0] + c * x[1], x[2]]
    };
    for (i, vp) in [e[1], e[2], e[0]].iter().enumerate() {
        let qt: [f64; 3] = std::array::from_fn(|a| (0..3).map(|k| frame[a][k] * vp[k]).sum());
        let w = rz(qt);
        for k in 0..3 {
            assert!((w[k] - v[i][k]).abs() < 1e-15, "v {i}: {w:?}");
        }
    }
    // The file certifies exactly as the Agile Eye built from its exact parameters in code.
    let from_file = Robot::from_design(d).unwrap();
    let in_code = Robot::from_kinematics(
        Kinematics::Srrr3(
            robacc_verify::model::srrr3::Srrr3::new(
                robacc_verify::model::srrr3_params::Srrr3Params::agile_eye(),
            )
            .unwrap(),
        ),
        "agile-eye",
    );
    let dg = common::deg;
    let req = request([dg("30"), dg("20"), dg("60")], [dg("0.01"); 3]);
    let (a, b) = (
        from_file.certify(&req).unwrap(),
        in_code.certify(&req).unwrap(),
    );
    for (ma, mb) in a.measures.iter().zip(&b.measures) {
        assert_eq!(ma.status, Status::Certified);
        let (la, ua, lb, ub) = (
            ma.lower.unwrap(),
            ma.upper.unwrap(),
            mb.lower.unwrap(),
            mb.upper.unwrap(),
        );
        assert!(
            ((la - lb) / lb).abs() < 1e-12 && ((ua - ub) / ub).abs() < 1e-12,
            "{}: [{la:e}, {ua:e}] vs [{lb:e}, {ub:e}]",
            ma.key
        );
    }
}

#[test]
fn to_toml_string_parses_back_to_the_same_design() {
    let mut texts: Vec<String> = [
        "3rpr.toml",
        "3rpr-prismatic.toml",
        "3prr.toml",
        "3rrr.toml",
        "agile-eye.toml",
    ]
    .iter()
    .map(|f| example(f))
    .collect();
    texts.extend(
        ["3rpr", "3prr", "agile-eye"]
            .iter()
            .map(|b| builtin(b).unwrap().to_string()),
    );
    for t in texts {
        let d = Design::from_toml_str(&t).unwrap();
        let back = d.to_toml_string();
        let d2 = Design::from_toml_str(&back).unwrap_or_else(|e| panic!("{e}\n{back}"));
        assert_eq!(d, d2, "{back}");
        assert_eq!(back, d2.to_toml_string());
    }
}

/// A JSON number is the nearest double (serde_json's `float_roundtrip`): the default parser
/// read `0.13124999999989997` as the next double up, `0.1312499999999`, so a JSON design
/// differed from the same TOML one in the last bit.
#[test]
fn json_numbers_are_the_nearest_double() {
    let text = "0.13124999999989997";
    let nearest: f64 = text.parse().unwrap();
    let legs = |leg: &dyn Fn(u32) -> String| (0..3).map(|k| leg(90 + 120 * k)).collect::<Vec<_>>();
    let toml = format!(
        "family = \"3rpr\"\neps = {text}\n{}",
        legs(&|a| format!(
            "[[leg]]\nbase = {{ radius = \"0.35\", angle = \"{a}deg\" }}\n\
             platform = {{ radius = \"0.10\", angle = \"{a}deg\" }}\n"
        ))
        .join("")
    );
    let json = format!(
        r#"{{"family": "3rpr", "eps": {text}, "leg": [{}]}}"#,
        legs(&|a| format!(
            r#"{{"base": {{"radius": "0.35", "angle": "{a}deg"}}, "platform": {{"radius": "0.10", "angle": "{a}deg"}}}}"#
        ))
        .join(", ")
    );
    let (t, j) = (
        Design::from_toml_str(&toml).unwrap(),
        Design::from_json_str(&json).unwrap(),
    );
    let (te, je) = (t.eps.clone().unwrap(), j.eps.clone().unwrap());
    // TOML: the exact decimal, enclosed; JSON: the double nearest to it, then its shortest
    // text, the same decimal here.
    assert!(te[0].iv.inf() <= nearest && nearest <= te[0].iv.sup());
    assert!(
        je[0].iv.inf() <= nearest && nearest <= je[0].iv.sup(),
        "{:?}",
        je[0]
    );
    assert!(!(je[0].iv.inf() <= 0.1312499999999 && 0.1312499999999 <= je[0].iv.sup()));
    assert_eq!(je, te);
    assert_eq!(j, t);
}

#[test]
fn json_is_the_same_structure() {
    let json = r#"{"family": "3rpr", "eps": "2e-4", "leg": [
        {"base": {"radius": "0.35", "angle": "90deg"}, "platform": {"radius": "0.10", "angle": "90deg"}},
        {"base": {"radius": "0.35", "angle": "210deg"}, "platform": {"radius": "0.10", "angle": "210deg"}},
        {"base": {"radius": "0.35", "angle": "330deg"}, "platform": {"radius": "0.10", "angle": "330deg"}}]}"#;
    let j = Design::from_json_str(json).unwrap();
    let mut t = Design::from_toml_str(builtin("3rpr").unwrap()).unwrap();
    t.name = None;
    assert_eq!(j, t);
    let e = Design::from_json_str(r#"{"family": "3rpr", "leg": [1, 2]"#).unwrap_err();
    assert_eq!(
        e.to_string(),
        "line 1, column 32: invalid JSON: EOF while parsing an object"
    );
}

/// Broken files and their messages, verbatim (issue 11 item 4).
#[test]
fn error_messages_verbatim() {
    let good = example("3rrr.toml");
    let cases: Vec<(String, &str)> = vec![
        (
            good.replace("family = \"3rrr\"", "family = \"3rr\""),
            "line 4, column 10: family: unknown family \"3rr\"; expected one of 3rpr, 3rpr-prismatic, 3prr, 3rrr, spherical-3rrr, gough-stewart (did you mean \"3rrr\"?)",
        ),
        (
            good.replacen("platform = {", "platfrom = {", 2),
            "line 12, column 1: leg[1].platfrom: unknown key \"platfrom\"; expected one of base, proximal, distal, platform, mode, stroke (did you mean \"platform\"?)",
        ),
        (
            good.replacen("eps = \"2e-4\"", "esp = \"2e-4\"", 1),
            "line 6, column 1: esp: unknown key \"esp\"; expected one of family, name, eps, leg, frame, requirement, tolerance, clearance (did you mean \"eps\"?)",
        ),
        (
            good.replacen("distal = \"0.25\"\n", "", 1),
            "line 8, column 1: leg[1]: missing key \"distal\" (the distal link length l2_i)",
        ),
        (
            good[..good.rfind("[[leg]]").unwrap()].to_string(),
            "line 8, column 1: leg: expected 3 [[leg]] tables (one per leg, in joint order), found 2",
        ),
        (
            good.replacen("proximal = \"0.25\"", "proximal = \"-0.25\"", 2),
            "line 10, column 12: leg[1].proximal: expected a length (m, cm, mm, um) greater than zero, found \"-0.25\"",
        ),
        (
            good.replacen("proximal = \"0.25\"", "proximal = 0", 1),
            "line 10, column 12: leg[1].proximal: expected a length (m, cm, mm, um) greater than zero, found 0",
        ),
        (
            good.replacen("distal = \"0.25\"", "distal = \"10deg\"", 1),
            "line 11, column 10: leg[1].distal: expected a length (m, cm, mm, um), found \"10deg\" (an angle)",
        ),
        (
            good.replacen("proximal = \"0.25\"", "proximal = \"25in\"", 1),
            "line 10, column 12: leg[1].proximal: expected a length (m, cm, mm, um), found \"25in\" (unknown unit \"in\")",
        ),
        (
            good.replacen("eps = \"2e-4\"", "eps = \"10um\"", 1),
            "line 6, column 7: eps: expected an angle (rad, mrad, urad, deg, arcmin, arcsec), found \"10um\" (a length)",
        ),
        (
            good.replacen("angle = \"90deg\" }\nproximal", "angle = \"90mm\" }\nproximal", 1),
            "line 9, column 34: leg[1].base.angle: expected an angle (rad, mrad, urad, deg, arcmin, arcsec), found \"90mm\" (a length)",
        ),
        (
            good.replacen("radius = \"0.4\", angle = \"210deg\"", "radius = \"0.4\", angle = \"90deg\"", 1),
            "line 15, column 1: leg[2]: degenerate geometry: base joints A1 and A2 coincide",
        ),
        (
            good.replacen("mode = \"+\"", "mode = \"up\"", 1),
            "line 13, column 8: leg[1].mode: expected \"+\" or \"-\", found \"up\"",
        ),
        (
            good.replacen("platform = { radius = \"0.1\", angle = \"90deg\" }", "platform = [\"0.1\"]", 1),
            "line 12, column 12: leg[1].platform: expected a point: an array of two lengths, or { radius = <length>, angle = <angle> }, found an array of 1 values",
        ),
        (
            good.replacen("mode = \"+\"\n", "mode = \"+\"\nstroke = [\"1rad\", \"-1rad\"]\n", 1),
            "line 14, column 10: leg[1].stroke: expected [min, max] with min < max, found [\"1rad\", \"-1rad\"]",
        ),
        (
            good.replacen("name = ", "name = = ", 1),
            "line 5, column 8: invalid TOML: extra `=`, expected nothing",
        ),
        (
            example("3prr.toml").replacen("guide_direction = [\"0\", \"1\"]", "guide_direction = [\"0\", \"0mm\"]", 1),
            "line 10, column 19: leg[1].guide_direction: degenerate geometry: the guide direction has length 0",
        ),
    ];
    for (text, want) in &cases {
        let e = Design::from_toml_str(text).expect_err(want);
        assert_eq!(e.to_string(), *want);
        // One line, always.
        assert!(!e.to_string().contains('\n'));
    }
    // Files: the name is part of the message; a missing file and a wrong extension too.
    let dir = std::env::temp_dir().join(format!("robacc-designs-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bad.toml");
    std::fs::write(&path, &cases[0].0).unwrap();
    let e = Design::load(&path).unwrap_err().to_string();
    assert_eq!(e, format!("{}:4:10: family: unknown family \"3rr\"; expected one of 3rpr, 3rpr-prismatic, 3prr, 3rrr, spherical-3rrr, gough-stewart (did you mean \"3rrr\"?)", path.display()));
    let missing = dir.join("none.toml");
    assert!(Design::load(&missing)
        .unwrap_err()
        .to_string()
        .starts_with(&format!("{}: cannot read the file: ", missing.display())));
    assert_eq!(
        Design::load(dir.join("x.yaml")).unwrap_err().to_string(),
        format!(
            "{}: expected a design file ending in .toml or .json",
            dir.join("x.yaml").display()
        )
    );
    // A pose the legs cannot reach (at certify time): a clean setup error naming the leg
    // (B1 = (0.5, 0.1), A1 = (0, 0.4): sqrt(0.34) = 0.583095 m > l1 + l2 = 0.5 m).
    let r = Robot::from_design(Design::from_toml_str(&good).unwrap()).unwrap();
    let e = r
        .certify(&request([q("0.5"), q("0"), q("0deg")], r.default_eps()))
        .unwrap_err();
    assert_eq!(
        e.to_string(),
        "pose is not reachable: leg 1 cannot reach: B1 is 583.095 mm from A1, the links reach 0 mm to 500 mm"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// Mutations of a text: delete, duplicate or swap lines, change, insert or delete characters,
/// swap units.
fn mutate(text: &str, rng: &mut Rng, n: usize) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    const PIECES: [&str; 16] = [
        "deg", "mm", "um", "rad", "m", "\"", "[", "]", "{", "}", "=", ",", "-", "0", "1e999",
        "[[leg]]",
    ];
    for _ in 0..n {
        if lines.is_empty() {
            lines.push(String::new());
        }
        let i = (rng.unit() * lines.len() as f64) as usize % lines.len();
        match (rng.unit() * 8.0) as usize {
            0 => {
                lines.remove(i);
            }
            1 => {
                let l = lines[i].clone();
                lines.insert(i, l);
            }
            2 => {
                let j = (rng.unit() * lines.len() as f64) as usize % lines.len();
                lines.swap(i, j);
            }
            3 | 4 => {
                let mut cs: Vec<char> = lines[i].chars().collect();
                if !cs.is_empty() {
                    let k = (rng.unit() * cs.len() as f64) as usize % cs.len();
                    cs[k] = char::from_u32(32 + (rng.unit() * 95.0) as u32).unwrap_or('x');
                }
                lines[i] = cs.into_iter().collect();
            }
            5 => {
                let mut cs: Vec<char> = lines[i].chars().collect();
                let k = (rng.unit() * (cs.len() + 1) as f64) as usize % (cs.len() + 1);
                let p = PIECES[(rng.unit() * 16.0) as usize % 16];
                for (o, c) in p.chars().enumerate() {
                    cs.insert(k + o, c);
                }
                lines[i] = cs.into_iter().collect();
            }
            6 => {
                let mut cs: Vec<char> = lines[i].chars().collect();
                if !cs.is_empty() {
                    let k = (rng.unit() * cs.len() as f64) as usize % cs.len();
                    cs.remove(k);
                }
                lines[i] = cs.into_iter().collect();
            }
            _ => {
                let (a, b) = [
                    ("deg", "mm"),
                    ("mm", "deg"),
                    ("m\"", "rad\""),
                    ("0.", "-0."),
                    ("\"+\"", "\"-\""),
                    ("um", "µm"),
                ][(rng.unit() * 6.0) as usize % 6];
                lines[i] = lines[i].replacen(a, b, 1);
            }
        }
    }
    lines.join("\n")
}

#[test]
fn the_parser_cannot_be_made_to_panic() {
    let files: Vec<String> = [
        "3rpr.toml",
        "3rpr-prismatic.toml",
        "3prr.toml",
        "3rrr.toml",
        "agile-eye.toml",
    ]
    .iter()
    .map(|f| example(f))
    .collect();
    let mut run = runner(3000);
    let ok = std::cell::Cell::new(0usize);
    let err = std::cell::Cell::new(0usize);
    run.run(&(0usize..5, any::<u64>(), 1usize..6), |(f, seed, n)| {
        let mut rng = Rng(seed);
        let text = mutate(&files[f], &mut rng, n);
        let r = std::panic::catch_unwind(|| Design::from_toml_str(&text));
        let r = r.map_err(|_| TestCaseError::fail(format!("panic on:\n{text}")))?;
        match r {
            Ok(d) => {
                ok.set(ok.get() + 1);
                // A valid design writes and parses back to itself.
                let back = Design::from_toml_str(&d.to_toml_string())
                    .map_err(|e| TestCaseError::fail(format!("{e}\n{text}")))?;
                prop_assert_eq!(back, d);
            }
            Err(e) => {
                err.set(err.get() + 1);
                prop_assert!(!e.to_string().contains('\n'), "{}", e);
            }
        }
        Ok(())
    })
    .unwrap();
    // Random bytes, as TOML and as JSON.
    let mut run = runner(2000);
    run.run(&proptest::collection::vec(any::<u8>(), 0..300), |bytes| {
        let text = String::from_utf8_lossy(&bytes).to_string();
        let _ = std::panic::catch_unwind(|| Design::from_toml_str(&text))
            .map_err(|_| TestCaseError::fail("panic (toml)"))?;
        let _ = std::panic::catch_unwind(|| Design::from_json_str(&text))
            .map_err(|_| TestCaseError::fail("panic (json)"))?;
        Ok(())
    })
    .unwrap();
    let (ok, err) = (ok.get(), err.get());
    eprintln!("mutated files: {ok} valid, {err} errors");
    assert!(ok > 10 && err > 1000, "{ok} valid, {err} errors");
}

// ---------------------------------------------------------------------------------------
// The command line.

fn cli(args: &[&str]) -> (i32, String, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_robacc-verify"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).to_string(),
        String::from_utf8_lossy(&out.stderr).to_string(),
    )
}

#[test]
fn cli_design_files_and_robots_commands() {
    let (code, out, _) = cli(&["robots", "list"]);
    assert_eq!(code, 0);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 4, "{out}");
    assert!(
        lines[0].starts_with("3rpr ")
            && lines[1].starts_with("3prr ")
            && lines[2].starts_with("agile-eye ")
            && lines[3].starts_with("hexapod ")
    );
    for name in ["3rpr", "3prr", "agile-eye", "hexapod"] {
        let (code, out, _) = cli(&["robots", "show", name]);
        assert_eq!(code, 0);
        let shown = Design::from_toml_str(&out).unwrap();
        assert_eq!(
            shown,
            Design::from_toml_str(builtin(name).unwrap()).unwrap()
        );
    }
    let (code, _, err) = cli(&["robots", "show", "4rpr"]);
    assert_eq!(code, 2);
    assert_eq!(
        err.trim(),
        "robacc-verify: error: NAME: unknown robot '4rpr': did you mean 3rpr? (known: 3rpr, 3prr, \
         agile-eye, hexapod)"
    );
    // Far from every name: no suggestion; an alias names its built-in.
    let (code, _, err) = cli(&["robots", "show", "stewart"]);
    assert_eq!(code, 2);
    assert_eq!(
        err.trim(),
        "robacc-verify: error: NAME: unknown robot 'stewart' (known: 3rpr, 3prr, agile-eye, hexapod)"
    );
    let (code, out, _) = cli(&["robots", "show", "3-RPR"]);
    assert_eq!(
        (code, out.as_str()),
        (0, cli(&["robots", "show", "3rpr"]).1.as_str())
    );

    let file = format!("{}/examples/designs/3rrr.toml", env!("CARGO_MANIFEST_DIR"));
    let (code, out, err) = cli(&[
        "pose",
        "--robot",
        &file,
        "--pose",
        "20mm,-10mm,5deg",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["robot"], "symmetric 3-RRR", "the design's name");
    assert_eq!(v["design"]["family"], "3rrr");
    // --eps overrides the file's eps: a larger box gives a larger bound.
    let (code, out2, _) = cli(&[
        "pose",
        "--robot",
        &file,
        "--pose",
        "20mm,-10mm,5deg",
        "--eps",
        "4e-4",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0);
    let v2: serde_json::Value = serde_json::from_str(&out2).unwrap();
    let up = |v: &serde_json::Value| v["measures"]["position"]["upper"].as_f64().unwrap();
    let (a, b) = (up(&v), up(&v2));
    // The error is nearly linear in ε at this size: twice the ε, twice the bound.
    assert!(b > 1.99 * a && b < 2.01 * a, "{a} {b}");

    // A bad file: exit 2, one line naming the file, line, column and key.
    let dir = std::env::temp_dir().join(format!("robacc-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.toml");
    std::fs::write(
        &bad,
        example("3rrr.toml").replacen("distal = \"0.25\"", "distal = \"10deg\"", 1),
    )
    .unwrap();
    let (code, out, err) = cli(&["pose", "--robot", bad.to_str().unwrap(), "--pose", "0,0,0"]);
    assert_eq!(code, 2);
    assert!(out.is_empty());
    assert_eq!(
        err.trim(),
        format!("robacc-verify: error: --robot: {}:11:10: leg[1].distal: expected a length (m, cm, mm, um), found \"10deg\" (an angle)", bad.display())
    );
    // Unreachable: exit 2 too.
    let (code, _, err) = cli(&["pose", "--robot", &file, "--pose", "0.5,0,0"]);
    assert_eq!(code, 2, "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

/// Cost of a certificate of each example design against its own float corner path (the
/// paper's method: float nominal data and the 8 corners), min of 40 interleaved rounds.
#[test]
#[ignore = "timing: cargo test --test designs design_timing -- --ignored --nocapture"]
fn design_timing() {
    fn corners<M: Model<3>>(m: &M, p: &[Real; 3], e: &[Real; 3]) -> usize {
        let fk = FloatKinematics::new(m, p, e).unwrap();
        fk.corners(m.measures()).len()
    }
    for (file, pose) in EXAMPLES {
        let r = Robot::from_design(load(file)).unwrap();
        let p = pose.map(q);
        let e: [Real; 3] = r.default_eps_n().unwrap();
        let req = request(p, e);
        let (mut tc, mut tf) = (f64::MAX, f64::MAX);
        for _ in 0..40 {
            let t = std::time::Instant::now();
            for _ in 0..50 {
                std::hint::black_box(r.certify(&req).unwrap());
            }
            tc = tc.min(t.elapsed().as_secs_f64() / 50.0);
            let t = std::time::Instant::now();
            for _ in 0..50 {
                std::hint::black_box(match r.kinematics() {
                    Kinematics::Rpr3(m) => corners(m, &p, &e),
                    Kinematics::Rpr3Prismatic(m) => corners(m, &p, &e),
                    Kinematics::Prr3(m) => corners(m, &p, &e),
                    Kinematics::Rrr3(m) => corners(m, &p, &e),
                    Kinematics::Srrr3(m) => corners(m, &p, &e),
                    Kinematics::GoughStewart(_) => unreachable!("a 3-DOF design"),
                });
            }
            tf = tf.min(t.elapsed().as_secs_f64() / 50.0);
        }
        eprintln!(
            "{file}: certificate {:.1} us, float corners {:.1} us, ratio {:.2}",
            tc * 1e6,
            tf * 1e6,
            tc / tf
        );
    }
}

/// Strokes are proved on the branch: a stroke well around q0 certifies, one that excludes q0
/// is an unreachable pose, one that q0 + t can cross inside the box is not certified (for
/// 3rrr, whose stroke is an angle, and 3prr).
#[test]
fn strokes_are_proved_on_the_branch() {
    // 3rrr example at (20mm, −10mm, 5°): q1 = −36.31954° = −0.6338956 rad (leg 1), ε = 2e-4
    // rad = 0.0115°.
    let base = example("3rrr.toml");
    let with = |stroke: &str| {
        let t = base.replacen(
            "mode = \"+\"\n",
            &format!("mode = \"+\"\nstroke = {stroke}\n"),
            1,
        );
        Robot::from_design(Design::from_toml_str(&t).unwrap()).unwrap()
    };
    let p = [q("20mm"), q("-10mm"), q("5deg")];
    let r = with("[\"-40deg\", \"-30deg\"]");
    let rep = r.certify(&request(p, r.default_eps())).unwrap();
    assert_eq!(rep.status, Status::Certified);
    let r = with("[\"-36.3deg\", \"0deg\"]");
    let e = r
        .certify(&request(p, r.default_eps()))
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with(
            "pose is not reachable: joint 1 would be at q = -0.633896 rad, outside its stroke"
        ),
        "{e}"
    );
    let r = with("[\"-36.3196deg\", \"0deg\"]");
    let rep = r.certify(&request(p, r.default_eps())).unwrap();
    assert!(!rep.branch_proved, "{:?}", rep.branch_reason);
    let why = rep.branch_reason.unwrap_or_default();
    assert!(
        why.contains("joint 1 stays above its lower stroke limit"),
        "{why}"
    );
    assert!(rep.measures.iter().all(|m| m.upper.is_none()));
    // 3prr example: leg 1 has a stroke [−0.2, 0.7] m, proved along with the rest.
    let r = Robot::from_design(load("3prr.toml")).unwrap();
    let p = [q("0.02"), q("0.01"), q("5deg")];
    assert_eq!(
        r.certify(&request(p, r.default_eps())).unwrap().status,
        Status::Certified
    );
}

/// `--working-mode` on a design with a mode per leg: the flipped leg takes the other IK root
/// (mirror image about the direction A_2 → B_2, computed here independently), the others keep
/// theirs; a family with a single mode refuses it.
#[test]
fn working_mode_of_a_design_flips_the_leg_root() {
    let file = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/designs/3rrr.toml");
    let plus = Robot::resolve(file, None).unwrap();
    let minus = Robot::resolve(file, Some("+,-,+")).unwrap();
    assert_eq!(minus.working_mode().as_deref(), Some("+,-,+"));
    let dg = common::deg;
    let pose = [common::d("0.02"), common::d("-0.01"), dg("5")];
    let (a, b) = (
        plus.certify(&request(pose, plus.default_eps())).unwrap(),
        minus.certify(&request(pose, minus.default_eps())).unwrap(),
    );
    assert_eq!(a.status, Status::Certified);
    assert_eq!(b.status, Status::Certified);
    // Leg 2: A = 0.4 (cos 210°, sin 210°), B = P + Rot(5°) 0.1 (cos 210°, sin 210°).
    let (c, s) = (210f64.to_radians().cos(), 210f64.to_radians().sin());
    let ph = 5f64.to_radians();
    let bx = 0.02 + 0.1 * (ph.cos() * c - ph.sin() * s) - 0.4 * c;
    let by = -0.01 + 0.1 * (ph.sin() * c + ph.cos() * s) - 0.4 * s;
    let mid = by.atan2(bx);
    let wrap = |x: f64| {
        (x + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI) - std::f64::consts::PI
    };
    assert!(
        wrap(a.q0[1] + b.q0[1] - 2.0 * mid).abs() < 1e-12,
        "{:?} {:?}",
        a.q0,
        b.q0
    );
    assert!(wrap(a.q0[1] - b.q0[1]).abs() > 0.1, "the root changed");
    for k in [0, 2] {
        assert_eq!(a.q0[k], b.q0[k]);
    }
    assert!(matches!(
        Robot::by_name("3rpr", Some("+,+,+")),
        Err(robacc_verify::RobotError::NoWorkingModes(_))
    ));
}
