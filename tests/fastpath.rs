//! The corner fast path (issue 4): the interval conditions hold where the paper says they do,
//! the direction diagnostic is a sound enclosure, a constructed case where the corners
//! underestimate is detected, and a proved `corners_exact` never disagrees with the
//! branch-and-bound certificate.

mod common;

use common::kin::agile_eye as ae;
use proptest::prelude::*;
use robacc_verify::certify::robots::Robot;
use robacc_verify::certify::{Agreement, Method, PoseReport, Request};
use robacc_verify::model::{prr3::Prr3, rpr3::Rpr3, Model};
use robacc_verify::solve::bnb::{Options, Status};
use robacc_verify::solve::problem::{jac_f, Problem};
use robacc_verify::{arith::linalg::inverse, Real};

fn certify(robot: &str, pose: [f64; 3], eps: Option<f64>, method: Method, tol: f64) -> PoseReport {
    let r = Robot::by_name(robot, None).unwrap();
    let e = eps.map_or(r.reference_eps(), Real::from_f64);
    let req = Request {
        pose: pose.map(Real::from_f64),
        eps: [e; 3],
        options: Options {
            rel_tol: tol,
            ..Default::default()
        },
        method,
        edges: None,
    };
    r.certify(&req).unwrap()
}

fn deg(x: f64) -> f64 {
    x.to_radians()
}

/// Grid of the studied workspaces: 3-RPR disk r ≤ 0.245 m, 3-PRR triangle (3 mm inside).
fn workspace(robot: &str, n: usize) -> Vec<[f64; 2]> {
    let mut out = Vec::new();
    for i in 0..=n {
        for j in 0..=n {
            let x = -0.3 + 0.6 * i as f64 / n as f64;
            let y = -0.3 + 0.6 * j as f64 / n as f64;
            let inside = if robot == "3rpr" {
                x.hypot(y) <= 0.245
            } else {
                y >= -0.147 && y <= 0.297 - 3f64.sqrt() * x.abs()
            };
            if inside {
                out.push([x, y]);
            }
        }
    }
    out
}

/// The paper (section 4) says the corner method is exact over these workspaces; the interval
/// tests must prove it at (almost) every pose, and the fast path's certificate must agree.
#[test]
fn conditions_hold_where_the_paper_says() {
    for robot in ["3rpr", "3prr"] {
        for phi in [0.0, 10.0] {
            let pts = workspace(robot, 24);
            let mut total = 0;
            let mut exact = [0usize; 2];
            for p in &pts {
                let Ok(rep) = Robot::by_name(robot, None).unwrap().certify(&Request {
                    pose: [
                        Real::from_f64(p[0]),
                        Real::from_f64(p[1]),
                        Real::degrees(phi),
                    ],
                    eps: [Robot::by_name(robot, None).unwrap().reference_eps(); 3],
                    options: Options::default(),
                    method: Method::Corners,
                    edges: None,
                }) else {
                    continue; // unreachable (3-PRR at 10° near the vertices)
                };
                total += 1;
                for (k, m) in rep.measures.iter().enumerate() {
                    if m.fast_path.verdict == Agreement::CornersExact {
                        exact[k] += 1;
                        assert_eq!(m.status, Status::Certified);
                        let (l, u) = (m.lower.unwrap(), m.upper.unwrap());
                        let c = m.corner.as_ref().unwrap().value;
                        assert!(
                            l <= c * (1.0 + 1e-12) && c <= u * (1.0 + 1e-12),
                            "{robot} {p:?}"
                        );
                    }
                }
            }
            assert!(total > 150, "{robot} {phi}: only {total} poses");
            for (k, e) in exact.iter().enumerate() {
                let share = *e as f64 / total as f64;
                // The 3-RPR orientation at φ = 0 has lines of poses where two legs are parallel
                // at the nominal pose (e.g. y = −0.125 m: legs 2 and 3 horizontal), the paper's
                // case (a): a minimum of the orientation error, but the interval tests cannot
                // prove it there; the branch and bound certifies those poses (checked below).
                let need = if robot == "3rpr" && k == 1 { 0.9 } else { 0.99 };
                assert!(
                    share >= need,
                    "{robot} phi={phi} measure {k}: corners proved exact at {e}/{total} poses"
                );
            }
        }
    }
}

/// Where the interval tests cannot prove the corners exact on the paper's workspaces (legs
/// parallel at the nominal pose), the certificate still agrees with the corner value.
#[test]
fn unproved_paper_poses_still_agree_with_the_corners() {
    for x in [-0.2, -0.05, 0.0, 0.1, 0.175] {
        let rep = certify("3rpr", [x, -0.125, 0.0], None, Method::Both, 1e-9);
        let m = rep.measure("orientation").unwrap();
        assert_eq!(m.status, Status::Certified);
        assert_ne!(
            m.fast_path.verdict,
            Agreement::CornersUnderestimate,
            "x = {x}"
        );
        let c = m.corner.as_ref().unwrap().value;
        assert!(
            m.upper.unwrap() <= c * (1.0 + 2e-9),
            "x = {x}: {:?} vs {c}",
            m.upper
        );
    }
}

/// Sampled variation (degrees) of the direction of ∂X/∂q_k over the box, with float
/// Jacobians on a 5×5×5 grid (an independent estimate from below).
fn sampled_variation<M: Model<3>>(m: &M, pose: [f64; 3], eps: f64) -> [f64; 3] {
    let p = Problem::new(m, &pose.map(Real::from_f64), &[Real::from_f64(eps); 3]).unwrap();
    let mut out = [0.0; 3];
    for (k, o) in out.iter_mut().enumerate() {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for a in 0..5 {
            for b in 0..5 {
                for c in 0..5 {
                    let t = [a, b, c].map(|i| eps * (i as f64 / 2.0 - 1.0));
                    let d = p.solve_f(&t).unwrap();
                    let c = inverse(&jac_f(m, &p.nom_f, &d, &t, true)).unwrap();
                    let gt = jac_f(m, &p.nom_f, &d, &t, false);
                    let jx: f64 = -(0..3).map(|j| c[0][j] * gt[j][k]).sum::<f64>();
                    let jy: f64 = -(0..3).map(|j| c[1][j] * gt[j][k]).sum::<f64>();
                    let a = jy.atan2(jx);
                    lo = lo.min(a);
                    hi = hi.max(a);
                }
            }
        }
        *o = (hi - lo).to_degrees();
    }
    out
}

/// The direction diagnostic of the paper (Figs. 9, 14) is a certified enclosure: it is never
/// below the sampled variation, it is tight (within 25 % of it away from singularities), and
/// at these poses it is under the paper's bounds (0.6° for the 3-RPR, 0.01° for the 3-PRR).
#[test]
fn direction_variation_is_sound_and_of_the_papers_size() {
    let cases: [(&str, [f64; 3]); 6] = [
        ("3rpr", [0.0, 0.0, 0.0]),
        ("3rpr", [0.1, -0.05, deg(10.0)]),
        ("3rpr", [0.0, 0.2, 0.0]),
        ("3prr", [0.0, 0.0, 0.0]),
        ("3prr", [0.1, 0.05, deg(10.0)]),
        ("3prr", [-0.1, -0.05, 0.0]),
    ];
    for (robot, pose) in cases {
        let rep = certify(robot, pose, None, Method::Corners, 1e-6);
        let cert = rep
            .measure("position")
            .unwrap()
            .fast_path
            .direction_variation_deg
            .clone()
            .unwrap();
        let sampled = if robot == "3rpr" {
            sampled_variation(&Rpr3::default(), pose, 2e-4)
        } else {
            sampled_variation(&Prr3::default(), pose, 1e-5)
        };
        for k in 0..3 {
            let c = cert[k].expect("the direction is enclosed");
            assert!(
                c >= sampled[k],
                "{robot} {pose:?} joint {k}: certified {c} < sampled {}",
                sampled[k]
            );
            // Tight: the mean-value form in the frame of the nominal direction leaves only
            // second-order overestimation (the 5×5×5 sample is itself a little below the
            // true variation).
            assert!(
                c <= 1.25 * sampled[k] + 1e-4,
                "{robot} {pose:?} joint {k}: certified {c} vs sampled {}",
                sampled[k]
            );
            // The paper: under 0.6° (3-RPR) and under 0.01° (3-PRR) in their workspaces.
            let bound = if robot == "3rpr" { 0.6 } else { 0.01 };
            assert!(
                c < bound,
                "{robot} {pose:?} joint {k}: {c}° / paper {bound}°"
            );
        }
    }
}

/// A constructed case where the corner method is wrong: the Agile Eye with ε = 1° (100× the
/// paper's) at a pose whose tilt maximum is inside an edge of the box. The verdict must be
/// `corners_underestimate`, and the certified interval must contain a value sampled with the
/// independent closed-form kinematics at an interior point, above every corner value.
#[test]
fn constructed_case_where_corners_underestimate() {
    let pose = [0.12755865265981098, 1.0893761968370783, 1.2822897661325172];
    let eps = 1f64.to_radians();
    let rep = certify("agile-eye", pose, Some(eps), Method::Both, 1e-9);
    let m = rep.measure("tilt").unwrap();
    assert_eq!(m.status, Status::Certified, "{:?}", m.reason);
    assert_eq!(m.fast_path.verdict, Agreement::CornersUnderestimate);
    let (l, u) = (m.lower.unwrap(), m.upper.unwrap());
    let shortfall = m.fast_path.shortfall.unwrap();
    assert!(shortfall > 1e-5, "{shortfall}");
    let w = m.fast_path.interior_witness.as_ref().unwrap();
    assert!(
        w.offset.iter().any(|t| t.abs() < 0.99 * eps),
        "witness not interior: {:?}",
        w.offset
    );

    // Independent check with kin::agile_eye: tilt along the witness's edge.
    let rs0 = ae::tt_to_rs(pose[0], pose[1], pose[2]);
    let q0 = ae::ik(&ae::rs_to_ra(&rs0), ae::WorkingMode::PPP).unwrap();
    let ra0 = ae::rs_to_ra(&rs0);
    let tilt = |q: [f64; 3]| {
        let ra = ae::dk_nearest(q, &ra0).unwrap();
        let r = ae::mat_mul(&ae::transpose(&rs0), &ae::ra_to_rs(&ra));
        (r[0][2].hypot(r[1][2])).asin()
    };
    let mut corner_max: f64 = 0.0;
    for mask in 0..8 {
        let q: [f64; 3] =
            std::array::from_fn(|k| q0[k] + if mask >> k & 1 == 1 { eps } else { -eps });
        corner_max = corner_max.max(tilt(q));
    }
    let free = (0..3).find(|&k| w.offset[k].abs() < 0.99 * eps).unwrap();
    let along = |x: f64| {
        let mut q: [f64; 3] = std::array::from_fn(|k| q0[k] + w.offset[k]);
        q[free] = q0[free] + x;
        tilt(q)
    };
    let (mut best, mut at) = (0.0f64, 0.0f64);
    for i in 0..=400 {
        let x = -eps + 2.0 * eps * i as f64 / 400.0;
        if along(x) > best {
            best = along(x);
            at = x;
        }
    }
    assert!(
        best > corner_max * (1.0 + 1e-4),
        "sampled {best} vs corners {corner_max}"
    );
    assert!(
        best <= u * (1.0 + 1e-12),
        "sampled {best} above the upper bound {u}"
    );
    // Golden-section refinement of the sampled maximum: the certified lower bound is attained.
    let (mut a, mut b) = (at - 2.0 * eps / 400.0, at + 2.0 * eps / 400.0);
    let g = (5f64.sqrt() - 1.0) / 2.0;
    for _ in 0..80 {
        let (c, d) = (b - g * (b - a), a + g * (b - a));
        if along(c) > along(d) {
            b = d;
        } else {
            a = c;
        }
    }
    let refined = along(0.5 * (a + b));
    assert!(
        l <= refined * (1.0 + 1e-9) && refined <= u * (1.0 + 1e-12),
        "[{l}, {u}] vs {refined}"
    );
    assert!((m.corner.as_ref().unwrap().value - corner_max).abs() < 1e-9 * corner_max);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(60))]

    /// A proved `corners_exact` never disagrees with the branch-and-bound certificate, with the
    /// line lemma and without it (the second-derivative and cell-by-cell tests alone).
    #[test]
    fn proved_corners_never_disagree_with_branch_and_bound(
        robot in 0usize..3, a in 0.0f64..1.0, b in 0.0f64..1.0, c in 0.0f64..1.0, f in 0.3f64..3.0,
        line_lemma in proptest::bool::ANY
    ) {
        let (name, pose) = match robot {
            0 => { let r = 0.24 * a.sqrt(); let th = std::f64::consts::TAU * b; ("3rpr", [r * th.cos(), r * th.sin(), deg(20.0 * c - 10.0)]) }
            1 => { let x = 0.2 * (2.0 * a - 1.0); let y = -0.12 + 0.3 * b * (1.0 - x.abs() / 0.2); ("3prr", [x, y, deg(20.0 * c - 10.0)]) }
            _ => ("agile-eye", [deg(360.0 * a), deg(70.0 * b), deg(120.0 * c)]),
        };
        let r = Robot::by_name(name, None).unwrap();
        let eps = r.reference_eps().f * f;
        let req = |method| Request { pose: pose.map(Real::from_f64), eps: [Real::from_f64(eps); 3], options: Options { rel_tol: 1e-9, line_lemma, ..Default::default() }, method, edges: None };
        let (Ok(fast), Ok(bnb)) = (r.certify(&req(Method::Corners)), r.certify(&req(Method::Certify))) else { return Ok(()); };
        for (mf, mb) in fast.measures.iter().zip(&bnb.measures) {
            if mf.fast_path.verdict != Agreement::CornersExact || mb.status != Status::Certified { continue; }
            let (lf, uf) = (mf.lower.unwrap(), mf.upper.unwrap());
            let (lb, ub) = (mb.lower.unwrap(), mb.upper.unwrap());
            prop_assert!(lf <= ub && lb <= uf, "{name} {pose:?} {}: fast [{lf}, {uf}] vs bnb [{lb}, {ub}]", mf.key);
            prop_assert!((uf - ub).abs() <= 2e-9 * ub, "{name} {pose:?} {}: {uf} vs {ub}", mf.key);
        }
    }
}

/// The rotational-error paper's claim (§3.1) that the Agile Eye's maximal tilt and torsion
/// errors are "most of the time" inside the input-error box, checked with certificates on a
/// coarse version of the README's grid: the certified maxima are at corners at every pose.
#[test]
fn agile_eye_maxima_are_at_corners() {
    let mut total = 0;
    let mut proved = 0;
    for sigma in [0.0, 30.0, 60.0, 90.0, 120.0] {
        for i in 0..8 {
            for theta in [15.0, 35.0, 55.0, 75.0] {
                let pose = [deg(45.0 * i as f64 + 10.0), deg(theta), deg(sigma)];
                let Ok(rep) = Robot::by_name("agile-eye", None)
                    .unwrap()
                    .certify(&Request {
                        pose: pose.map(Real::from_f64),
                        eps: [Real::decimal("0.01").unwrap().scaled(Real::deg()); 3],
                        options: Options {
                            rel_tol: 1e-9,
                            ..Default::default()
                        },
                        method: Method::Both,
                        edges: None,
                    })
                else {
                    continue;
                };
                for m in &rep.measures {
                    if m.status != Status::Certified {
                        continue;
                    }
                    total += 1;
                    assert_ne!(
                        m.fast_path.verdict,
                        Agreement::CornersUnderestimate,
                        "{pose:?} {}",
                        m.key
                    );
                    let c = m.corner.as_ref().unwrap().value;
                    assert!(m.upper.unwrap() <= c * (1.0 + 2e-9), "{pose:?} {}", m.key);
                    proved += usize::from(m.fast_path.verdict == Agreement::CornersExact);
                }
            }
        }
    }
    assert!(total >= 300, "only {total} certified measures");
    assert!(
        proved * 100 >= total * 95,
        "{proved}/{total} proved at corners"
    );
}

/// Where the fast path certifies every measure, the reported corner maximum comes from the
/// verified corner enclosures (the float corner solves are skipped): it must be the float
/// corner method's value and corner, computed independently here by `FloatKinematics`.
#[test]
fn corner_values_from_the_fast_path_are_the_float_corner_values() {
    use robacc_verify::solve::corners::FloatKinematics;
    fn compare<M: Model<3>>(m: &M, robot: &str, pose: [f64; 3]) -> usize {
        let rep = certify(robot, pose, None, Method::Both, 1e-6);
        if rep
            .measures
            .iter()
            .any(|r| r.fast_path.verdict != Agreement::CornersExact)
        {
            return 0;
        }
        let eps = [m.reference_eps(); 3];
        let fk = FloatKinematics::new(m, &pose.map(Real::from_f64), &eps).unwrap();
        let float = fk.corners(m.measures());
        for (r, f) in rep.measures.iter().zip(&float) {
            let (c, f) = (r.corner.as_ref().unwrap(), f.as_ref().unwrap());
            assert!(
                (c.value - f.value).abs() <= 1e-12 * f.value,
                "{robot} {pose:?} {}: {} vs {}",
                r.key,
                c.value,
                f.value
            );
            assert_eq!(c.signs, f.signs, "{robot} {pose:?} {}", r.key);
            assert_eq!(c.points, 8);
            for k in 0..3 {
                assert!((c.offset[k] - f.offset[k]).abs() <= 1e-15 * f.offset[k].abs());
                assert!((c.q[k] - f.q[k]).abs() <= 1e-12 * f.q[k].abs().max(1.0));
            }
        }
        1
    }
    let ae = robacc_verify::model::agile_eye::AgileEye::default();
    let mut n = 0;
    for i in 0..10 {
        let a = i as f64 * 0.63;
        n += compare(
            &Rpr3::default(),
            "3rpr",
            [0.12 * a.cos(), 0.12 * a.sin(), deg(5.0)],
        );
        n += compare(
            &Prr3::default(),
            "3prr",
            [0.08 * a.cos(), 0.06 * a.sin(), deg(-5.0)],
        );
        n += compare(
            &ae,
            "agile-eye",
            [deg(36.0 * i as f64), deg(30.0), deg(40.0)],
        );
    }
    assert!(n >= 25, "only {n} poses compared");
}
