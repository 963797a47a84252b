//! The sets of the region study as written (issue 19): the cells cover the exact set (every
//! limit enclosed from its decimal), and every lower bound comes from a pose proved inside the
//! exact set.
//! - the issue's reproduction: a triangle whose vertex `V` lies 1e-13 m inside a cell midpoint;
//!   the region's `lower` must not exceed a `pose` certificate's upper bound at `V` (the
//!   maximiser, as the issue shows);
//! - properties (fixed seed): random triangles whose vertex sits within a few ulps of a cell
//!   midpoint, disks, boxes, orientation ranges and paths whose limits are decimals that are
//!   not doubles. Every witness is inside the exact set, decided here in exact rational
//!   arithmetic from the decimal texts, and every `lower` is at most the independent float
//!   kinematics of `tests/common` at the witness (relative slack [`SLACK`] for their rounding);
//! - a set with no pose provably inside (a disk thinner than the doubles) claims no lower
//!   bound; region enclosures hold the exact limits.

// Negated comparisons are deliberate: a NaN must fail every check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod common;
#[path = "common/families.rs"]
mod families;

use families::planar_of;
use num_bigint::BigInt;
use num_rational::BigRational;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestCaseError, TestRunner};
use robacc_verify::certify::robots::Robot;
use robacc_verify::certify::Request;
use robacc_verify::sets::{PoseSet, Region};
use robacc_verify::solve::bnb::{Options, Status};
use robacc_verify::study::worst::{
    certify_worst, PathPosition, WorstReport, WorstSpec, WorstWitness,
};
use robacc_verify::{Interval, Real};

/// Relative slack for the rounding of the independent float kinematics.
const SLACK: f64 = 1e-9;

/// A runner with a fixed seed unless `PROPTEST_RNG_SEED` is set, and no regression files.
fn runner(cases: u32) -> TestRunner {
    let mut config = Config::with_cases(cases);
    config.failure_persistence = None;
    if config.rng_seed == RngSeed::Random {
        config.rng_seed = RngSeed::Fixed(0x5e75_0019);
    }
    TestRunner::new(config)
}

/// The exact value of a decimal text (`-0.0125`, `1234e-5`).
fn rat(text: &str) -> BigRational {
    let t = text.trim();
    let (mant, exp) = match t.find(['e', 'E']) {
        Some(i) => (&t[..i], t[i + 1..].parse::<i64>().expect("exponent")),
        None => (t, 0),
    };
    let neg = mant.starts_with('-');
    let mant = mant.trim_start_matches(['+', '-']);
    let (ip, fp) = mant.split_once('.').unwrap_or((mant, ""));
    let digits: BigInt = format!("0{ip}{fp}").parse().expect("digits");
    let e = exp - fp.len() as i64;
    let p = BigInt::from(10).pow(e.unsigned_abs() as u32);
    let r = if e >= 0 {
        BigRational::from_integer(digits * p)
    } else {
        BigRational::new(digits, p)
    };
    if neg {
        -r
    } else {
        r
    }
}

/// The exact value of a double.
fn ratf(x: f64) -> BigRational {
    BigRational::from_float(x).expect("finite")
}

/// The exact decimal expansion of a double (`m·5^k e−k`).
fn exact_text(x: f64) -> String {
    let r = ratf(x);
    let (n, d) = (r.numer().clone(), r.denom().clone());
    // d = 2^k: x = n·5^k / 10^k.
    let k = d.bits() - 1;
    assert_eq!(BigInt::from(1) << k, d);
    format!("{}e-{k}", n * BigInt::from(5).pow(k as u32))
}

/// A decimal strictly between `x` and the next double (when `tail`), else `x` exactly.
fn text_near(x: f64, tail: bool) -> String {
    let t = exact_text(x);
    if !tail {
        return t;
    }
    let (m, e) = t.split_once("e-").unwrap();
    let e: u64 = e.parse().unwrap();
    let s = format!("{m}3e-{}", e + 1);
    assert!(rat(&s) > ratf(x) && rat(&s) < ratf(x.next_up()));
    s
}

/// Whether the exact rational lies in the interval.
fn in_iv(x: &BigRational, iv: Interval) -> bool {
    ratf(iv.inf()) <= *x && *x <= ratf(iv.sup())
}

/// Independent `(position, orientation)` errors of a planar robot at nominal pose `p` and
/// offsets `t`.
fn independent(robot: &Robot, p: &[f64; 3], t: &[f64; 3]) -> [f64; 2] {
    let pl = planar_of(robot.design().expect("a design"));
    let q0 = pl.ik(p).expect("independent IK");
    pl.errors(p, &q0, t).expect("independent DK")
}

fn study(robot: &Robot, set: PoseSet, gap: f64, cells: usize) -> WorstReport {
    let spec = WorstSpec {
        set,
        eps: robot.default_eps(),
        gap,
        options: Options {
            max_boxes: cells,
            max_time: std::time::Duration::from_secs(600),
            ..Options::default()
        },
        measures: None,
        threshold: None,
        sources: None,
    };
    certify_worst(robot, &spec).expect("a study")
}

/// Every measure: a witness whose value is `lower`, inside the exact set (`inside`), and
/// `lower` at most the independent error at the witness. Returns an error message.
fn check(
    robot: &Robot,
    r: &WorstReport,
    inside: &dyn Fn(&WorstWitness) -> Result<(), String>,
) -> Result<(), String> {
    let eps = robot.default_eps_n::<3>().unwrap().map(|e| e.iv.inf());
    for (i, m) in r.measures.iter().enumerate() {
        let Some(w) = &m.witness else {
            if m.lower.is_some() {
                return Err(format!("{}: a lower bound without a witness", m.key));
            }
            continue;
        };
        if m.lower != Some(w.value) {
            return Err(format!("{}: lower {:?} is not the witness", m.key, m.lower));
        }
        inside(w).map_err(|e| format!("{}: witness {w:?} outside the set: {e}", m.key))?;
        if !(0..3).all(|k| w.offsets[k].abs() <= eps[k]) {
            return Err(format!("{}: offsets outside the box {w:?}", m.key));
        }
        let pose: [f64; 3] = w.pose.as_slice().try_into().unwrap();
        let offsets: [f64; 3] = w.offsets.as_slice().try_into().unwrap();
        let e = independent(robot, &pose, &offsets)[i];
        if !(w.value <= e * (1.0 + SLACK)) {
            return Err(format!(
                "{}: lower {:e} above the independent error {e:e} at the witness",
                m.key, w.value
            ));
        }
        if let Some(u) = m.upper {
            if !(w.value <= u) {
                return Err(format!("{}: lower above upper", m.key));
            }
        }
    }
    Ok(())
}

/// The witness's orientation lies in the exact range `[a, b]` (decimal texts, `a ≤ b`): a
/// double inside it, or an enclosure of one of its ends.
fn phi_inside(w: &WorstWitness, a: &str, b: &str) -> Result<(), String> {
    let x = w.exact[2];
    if x.iv.inf() == x.iv.sup() {
        let v = ratf(x.f);
        if !(rat(a) <= v && v <= rat(b)) {
            return Err(format!("phi {} not in [{a}, {b}]", x.f));
        }
        if w.pose[2] != x.f {
            return Err("pose and exact pose differ".into());
        }
    } else if !(in_iv(&rat(a), x.iv) || in_iv(&rat(b), x.iv)) {
        return Err(format!("phi enclosure {:?} holds neither end", x.iv));
    }
    Ok(())
}

/// The witness's position lies in the exact region: the double `pose` itself (point
/// enclosures) with `inside` true there, exactly; or enclosures of one of the region's exact
/// `vertices`.
fn xy_inside(
    w: &WorstWitness,
    inside: &dyn Fn(&BigRational, &BigRational) -> bool,
    vertices: &[[BigRational; 2]],
) -> Result<(), String> {
    let e = &w.exact;
    let point = (0..2).all(|k| e[k].iv.inf() == e[k].iv.sup() && e[k].iv.inf() == w.pose[k]);
    if point {
        if !inside(&ratf(w.pose[0]), &ratf(w.pose[1])) {
            return Err("the point is outside the region".into());
        }
    } else if !vertices
        .iter()
        .any(|v| in_iv(&v[0], e[0].iv) && in_iv(&v[1], e[1].iv))
    {
        return Err("the enclosure holds no vertex of the region".into());
    }
    Ok(())
}

/// Inside the closed triangle with vertices `p`, exactly.
fn in_triangle(p: &[[BigRational; 2]], x: &BigRational, y: &BigRational) -> bool {
    let cross = |a: &[BigRational; 2], b: &[BigRational; 2]| {
        (&b[0] - &a[0]) * (y - &a[1]) - (x - &a[0]) * (&b[1] - &a[1])
    };
    let c: Vec<BigRational> = (0..3).map(|k| cross(&p[k], &p[(k + 1) % 3])).collect();
    let zero = BigRational::from_integer(0.into());
    c.iter().all(|c| *c >= zero) || c.iter().all(|c| *c <= zero)
}

/// The exact vertices of decimal texts.
fn rats(v: &[[&str; 2]]) -> Vec<[BigRational; 2]> {
    v.iter().map(|[x, y]| [rat(x), rat(y)]).collect()
}

fn rpr() -> Robot {
    Robot::by_name("3rpr", None).unwrap()
}

#[test]
fn issue_19_polygon_vertex_just_inside_a_cell_midpoint() {
    let robot = rpr();
    let v = "0.13124999999989997";
    let text = format!("polygon:{v},{v};0.15,0;0,0.15");
    let set = PoseSet::from_texts(&robot, Some(&text), Some("0"), None, None).unwrap();
    let r = study(&robot, set, 1e-2, 400);
    // The independent reference: the maximum over the triangle is at V (the issue checks it
    // with 50-digit arithmetic); a `pose` certificate's upper bound at V bounds it.
    let mut req = Request::new(
        [
            Real::decimal(v).unwrap(),
            Real::decimal(v).unwrap(),
            Real::from_f64(0.0),
        ],
        robot.default_eps_n::<3>().unwrap(),
    );
    req.options.rel_tol = 1e-6;
    let at_v = robot.certify(&req).unwrap();
    let pos = &r.measures[0];
    assert_eq!(pos.key, "position");
    let lower = pos.lower.expect("a lower bound");
    assert!(lower <= 2.3245140707043316e-4, "position lower {lower:e}");
    for (m, p) in r.measures.iter().zip(&at_v.measures) {
        let (l, u) = (m.lower.unwrap(), p.upper.unwrap());
        assert!(
            l <= u,
            "{}: region lower {l:e} above the upper {u:e} at V",
            m.key
        );
    }
    let tri = rats(&[[v, v], ["0.15", "0"], ["0", "0.15"]]);
    check(&robot, &r, &|w| {
        xy_inside(w, &|x, y| in_triangle(&tri, x, y), &tri)?;
        phi_inside(w, "0", "0")
    })
    .unwrap();
}

/// `x` written as a plain decimal with 19 digits after the point (`-0.0123...`), plus a
/// trailing `7`: a decimal that is not a double.
fn long_decimal(x: f64) -> String {
    format!("{x:.19}7")
}

#[test]
fn property_triangles_with_a_vertex_ulps_from_a_cell_midpoint() {
    let robot = rpr();
    let strategy = (
        0.10f64..0.20,
        -3i32..=3,
        -3i32..=3,
        any::<bool>(),
        any::<bool>(),
    );
    let mut runner = runner(6);
    runner
        .run(&strategy, |(b, kx, ky, tail, long_b)| {
            let b_text = if long_b {
                long_decimal(b)
            } else {
                format!("{b:?}")
            };
            // The engine's first grid: 4 × 4 cells over [0, hi]², hi the enclosure's top.
            let hi = Interval::from_decimal(&b_text).unwrap().sup();
            let m = 0.5 * (hi * 0.75 + hi);
            let step = |x: f64, k: i32| {
                let mut x = x;
                for _ in 0..k.unsigned_abs() {
                    x = if k > 0 { x.next_up() } else { x.next_down() };
                }
                x
            };
            let v = [text_near(step(m, kx), tail), text_near(step(m, ky), tail)];
            let tri = rats(&[[&v[0], &v[1]], [&b_text, "0"], ["0", &b_text]]);
            let text = format!("polygon:{},{};{b_text},0;0,{b_text}", v[0], v[1]);
            let set = PoseSet::from_texts(&robot, Some(&text), Some("0"), None, None).unwrap();
            let r = study(&robot, set, 1e-2, 40);
            check(&robot, &r, &|w| {
                xy_inside(w, &|x, y| in_triangle(&tri, x, y), &tri)?;
                phi_inside(w, "0", "0")
            })
            .map_err(|e| TestCaseError::fail(format!("{text}: {e}")))
        })
        .unwrap();
}

#[test]
fn property_disks_and_boxes_with_decimal_limits() {
    type Inside = Box<dyn Fn(&BigRational, &BigRational) -> bool>;
    let robot = rpr();
    let strategy = (
        any::<bool>(),
        (
            0.005f64..0.04,
            -0.03f64..0.03,
            -0.03f64..0.03,
            0.002f64..0.03,
        ),
        (-0.1f64..0.1, 0.0f64..0.1, any::<bool>()),
    );
    let mut runner = runner(8);
    runner
        .run(
            &strategy,
            |(disk, (r, cx, cy, w2), (phi0, dphi, single))| {
                let (a, b) = if single {
                    let a = long_decimal(phi0);
                    (a.clone(), a)
                } else {
                    (long_decimal(phi0), long_decimal(phi0 + dphi))
                };
                let phi = if single {
                    a.clone()
                } else {
                    format!("{a}..{b}")
                };
                let (text, inside, corners): (String, Inside, Vec<[BigRational; 2]>) = if disk {
                    let t = [long_decimal(r), long_decimal(cx), long_decimal(cy)];
                    let (rr, x0, y0) = (rat(&t[0]), rat(&t[1]), rat(&t[2]));
                    (
                        format!("disk:{}@{},{}", t[0], t[1], t[2]),
                        Box::new(move |x, y| {
                            (x - &x0) * (x - &x0) + (y - &y0) * (y - &y0) <= &rr * &rr
                        }),
                        Vec::new(),
                    )
                } else {
                    let t = [
                        long_decimal(cx - r),
                        long_decimal(cx + r),
                        long_decimal(cy - w2),
                        long_decimal(cy + w2),
                    ];
                    let q: Vec<BigRational> = t.iter().map(|s| rat(s)).collect();
                    let corners = rats(&[
                        [&t[0], &t[2]],
                        [&t[1], &t[2]],
                        [&t[1], &t[3]],
                        [&t[0], &t[3]],
                    ]);
                    (
                        format!("box:{},{},{},{}", t[0], t[1], t[2], t[3]),
                        Box::new(move |x, y| q[0] <= *x && *x <= q[1] && q[2] <= *y && *y <= q[3]),
                        corners,
                    )
                };
                let set = PoseSet::from_texts(&robot, Some(&text), Some(&phi), None, None).unwrap();
                let rep = study(&robot, set, 1e-2, 30);
                check(&robot, &rep, &|w| {
                    xy_inside(w, &inside, &corners)?;
                    phi_inside(w, &a, &b)
                })
                .map_err(|e| TestCaseError::fail(format!("{text} phi {phi}: {e}")))
            },
        )
        .unwrap();
}

#[test]
fn property_paths_between_decimal_vertices() {
    let robot = rpr();
    let vertex = (-0.03f64..0.03, -0.03f64..0.03, -0.1f64..0.1);
    let strategy = proptest::collection::vec(vertex, 2..=3);
    let mut runner = runner(6);
    runner
        .run(&strategy, |vs| {
            let texts: Vec<[String; 3]> = vs
                .iter()
                .map(|&(x, y, p)| [long_decimal(x), long_decimal(y), long_decimal(p)])
                .collect();
            let vertices: Vec<[Real; 3]> = texts
                .iter()
                .map(|t| t.clone().map(|s| Real::decimal(&s).unwrap()))
                .collect();
            let vertices = vertices.iter().map(|v| v.to_vec()).collect();
            let rep = study(&robot, PoseSet::Path { vertices }, 1e-2, 30);
            check(&robot, &rep, &|w| {
                let Some(PathPosition { segment, fraction }) = w.along.clone() else {
                    return Err("no path position".into());
                };
                if !(segment + 1 < texts.len() && (0.0..=1.0).contains(&fraction)) {
                    return Err("position off the path".into());
                }
                // The exact point at the fraction, inside the certified enclosures.
                let f = ratf(fraction);
                for k in 0..3 {
                    let (a, b) = (rat(&texts[segment][k]), rat(&texts[segment + 1][k]));
                    let p = &a + &f * (&b - &a);
                    if !in_iv(&p, w.exact[k].iv) {
                        return Err(format!("coordinate {k}: the exact point is not enclosed"));
                    }
                    if !(w.exact[k].iv.inf() <= w.pose[k] && w.pose[k] <= w.exact[k].iv.sup()) {
                        return Err(format!("coordinate {k}: pose outside the enclosure"));
                    }
                }
                Ok(())
            })
            .map_err(|e| TestCaseError::fail(format!("{texts:?}: {e}")))
        })
        .unwrap();
}

#[test]
fn a_set_with_no_pose_proved_inside_claims_no_lower_bound() {
    let robot = rpr();
    // No double lies within 1e-30 of (0.05, 0.05) (not a double): no candidate is proved
    // inside, and a disk has no vertices.
    let set =
        PoseSet::from_texts(&robot, Some("disk:1e-30@0.05,0.05"), Some("0"), None, None).unwrap();
    let r = study(&robot, set, 1e-2, 20);
    for m in &r.measures {
        assert_eq!(m.lower, None, "{}", m.key);
        assert!(m.witness.is_none(), "{}", m.key);
        assert_eq!(m.status, Status::BudgetExhausted, "{}", m.key);
        let why = m.reason.as_deref().unwrap_or("");
        assert!(why.contains("no pose was proved"), "{why}");
        assert!(m.upper.is_some_and(|u| u > 0.0), "{}", m.key);
    }
}

#[test]
fn region_enclosures_hold_the_exact_limits() {
    for (text, lo, hi) in [
        ("disk:0.07@0.11,0", ["0.04", "-0.07"], ["0.18", "0.07"]),
        ("disk:70mm@0.11,-0.3", ["0.04", "-0.37"], ["0.18", "-0.23"]),
        ("box:0.1,0.3,-0.2,0.7", ["0.1", "-0.2"], ["0.3", "0.7"]),
        (
            "polygon:0.1,0.2;0.3,0.1;0.2,0.35",
            ["0.1", "0.1"],
            ["0.3", "0.35"],
        ),
    ] {
        let r = Region::parse(text).unwrap();
        let (l, h) = r.enclosure();
        for k in 0..2 {
            assert!(ratf(l[k]) <= rat(lo[k]), "{text}: {l:?}");
            assert!(rat(hi[k]) <= ratf(h[k]), "{text}: {h:?}");
        }
    }
}
