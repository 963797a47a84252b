//! The certified worst case over a region and along a path (`study::worst`):
//! - the wide-pose argument: a cell certificate's upper bound is ≥ the error at dense samples
//!   of (nominal pose in the cell) × (joint offsets: corners, edges, faces, interior), errors
//!   from the independent float kinematics of `tests/common` (3-RPR, 3-PRR, a random 3-RRR
//!   design, the Agile Eye);
//! - regions: upper ≥ every map node's lower bound and every dense sample; the lower bound is
//!   attained by the witness (re-certified as a point pose) and the witness lies in the set;
//! - refusal where the region touches a singularity;
//! - paths: the bound contains a fine sampling along the path; the witness's `along` is
//!   consistent with its pose;
//! - the command line: JSON, exit codes, a bad option named;
//! - the pose derivatives (`solve::pose_slope`, `solve::pose_cell`) against finite differences,
//!   the monotonicity test's sign, cells set aside and faces against dense samples.
//!
//! Mutations checked by hand (2026-12-22), each fails a test here: the first-order cell made at
//! its centre pose instead of the whole cell (`wide_pose_cells_bound_dense_samples_*`); in the
//! second-order bound, the linear term dropped (`second_order_cells_bound_dense_samples`), the
//! Hessian terms of `∂D/∂a` or `∂a/∂s` dropped, or the Krawczyk test of the joint offsets made
//! at the centre (`second_order_slopes_contain_finite_differences`); the monotonicity test's
//! sign flipped (`monotonicity_proves_true_directions_only`); the side of a polygon edge's face
//! flipped (`edge_faces_keep_the_maximum_on_a_polygon_edge`).

// Negated comparisons are deliberate: a NaN must fail every check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod common;
#[path = "common/families.rs"]
mod families;

use std::process::Command;

use common::{ae_mode, box_points, scaled, AeDd, Dd, Rng};
use families::planar_of;
use robacc_verify::certify::robots::Robot;
use robacc_verify::certify::{Method, Request};
use robacc_verify::design::{Design, Geometry};
use robacc_verify::sets::{PoseSet, Region};
use robacc_verify::solve::bnb::{Options, Status};
use robacc_verify::study::map::{self, Domain, MapSpec, RunOptions};
use robacc_verify::study::worst::{
    cell_upper, cell_upper_second_order, certify_worst, parse_path_csv, path_pose, path_pose_exact,
    WorstReport, WorstSpec,
};
use robacc_verify::Real;

/// Relative slack for the rounding of the independent float kinematics.
const SLACK: f64 = 1e-9;

/// Independent errors (measure order of the robot) at nominal pose `p` and offsets `t`.
type Errors = Box<dyn Fn(&[f64; 3], &[f64; 3]) -> Option<[f64; 2]>>;

fn independent(robot: &Robot) -> Errors {
    let d = robot.design().expect("a design").clone();
    if let Geometry::Spherical3rrr(_) = d.geometry {
        let mode = ae_mode(&robot.working_mode().expect("a working mode"));
        return Box::new(move |p, t| AeDd::new(p.map(Dd::f), mode).ok()?.eval(t));
    }
    let pl = planar_of(&d);
    Box::new(move |p, t| {
        let q0 = pl.ik(p)?;
        pl.errors(p, &q0, t)
    })
}

fn eps_f(robot: &Robot) -> [f64; 3] {
    robot.default_eps_n::<3>().unwrap().map(|e| e.iv.inf())
}

/// A random 3-RRR design (dimensions within ±10% of the example's).
fn random_rrr(rng: &mut Rng) -> Robot {
    let mut legs = String::new();
    let (base, prox, dist, plat) = (
        0.4 * rng.range(0.95, 1.05),
        0.25 * rng.range(0.9, 1.1),
        0.25 * rng.range(0.9, 1.1),
        0.1 * rng.range(0.9, 1.1),
    );
    for a in [90, 210, 330] {
        legs.push_str(&format!(
            "[[leg]]\nbase = {{ radius = \"{base:.6}\", angle = \"{a}deg\" }}\nproximal = \
             \"{prox:.6}\"\ndistal = \"{dist:.6}\"\nplatform = {{ radius = \"{plat:.6}\", angle \
             = \"{a}deg\" }}\nmode = \"+\"\n\n"
        ));
    }
    let text = format!("family = \"3rrr\"\nname = \"random 3-RRR\"\neps = \"2e-4\"\n\n{legs}");
    Robot::from_design(Design::from_toml_str(&text).expect("design")).expect("robot")
}

/// Checks a cell certificate against dense samples; returns the number of samples, or
/// `None` if the cell was not proved.
fn check_cell(robot: &Robot, lo: [f64; 3], hi: [f64; 3], rng: &mut Rng) -> Option<usize> {
    let upper = cell_upper(robot, lo, hi, &robot.default_eps_n::<3>().unwrap(), 1e-4).ok()?;
    check_upper(robot, lo, hi, &upper, rng)
}

/// [`check_cell`] for the second-order bound.
fn check_cell_second(robot: &Robot, lo: [f64; 3], hi: [f64; 3], rng: &mut Rng) -> Option<usize> {
    let eps = robot.default_eps_n::<3>().unwrap();
    let upper = cell_upper_second_order(robot, lo, hi, &eps).ok()?;
    check_upper(robot, lo, hi, &upper, rng)
}

/// Checks upper bounds of a cell against dense independent samples (every vertex of the cell
/// and random poses inside, times the corners, edges, faces and interior of the error box).
fn check_upper(
    robot: &Robot,
    lo: [f64; 3],
    hi: [f64; 3],
    upper: &[f64],
    rng: &mut Rng,
) -> Option<usize> {
    let errors = independent(robot);
    let eps = eps_f(robot);
    let mut poses: Vec<[f64; 3]> = (0..8)
        .map(|m| std::array::from_fn(|k| if m >> k & 1 == 1 { hi[k] } else { lo[k] }))
        .collect();
    for _ in 0..4 {
        poses.push(std::array::from_fn(|k| rng.range(lo[k], hi[k])));
    }
    let mut n = 0;
    for p in &poses {
        for t in box_points(&eps, 2, 2, 4, rng) {
            let Some(e) = errors(p, &t) else {
                panic!(
                    "{}: independent DK failed at pose {p:?}, t {t:?} of a proved cell",
                    robot.name()
                )
            };
            for i in 0..2 {
                assert!(
                    e[i] <= upper[i] * (1.0 + SLACK),
                    "{}: measure {i} at pose {p:?}, t {t:?}: {:e} > cell upper {:e} (cell {lo:?}..{hi:?})",
                    robot.name(),
                    e[i],
                    upper[i]
                );
            }
            n += 1;
        }
    }
    Some(n)
}

fn random_cells(robot: &Robot, centre: impl Fn(&mut Rng) -> [f64; 3], half: [f64; 3], seed: u64) {
    random_cells_with(robot, centre, half, seed, check_cell)
}

type CellCheck = fn(&Robot, [f64; 3], [f64; 3], &mut Rng) -> Option<usize>;

fn random_cells_with(
    robot: &Robot,
    centre: impl Fn(&mut Rng) -> [f64; 3],
    half: [f64; 3],
    seed: u64,
    check_cell: CellCheck,
) {
    let mut rng = Rng(seed);
    let (mut proved, mut samples) = (0, 0);
    let cases = 12;
    for _ in 0..cases {
        let c = centre(&mut rng);
        let h: [f64; 3] = std::array::from_fn(|k| half[k] * rng.range(0.1, 1.0));
        let lo = std::array::from_fn(|k| c[k] - h[k]);
        let hi = std::array::from_fn(|k| c[k] + h[k]);
        if let Some(n) = check_cell(robot, lo, hi, &mut rng) {
            proved += 1;
            samples += n;
        }
    }
    eprintln!(
        "{}: {proved}/{cases} cells proved, {samples} samples",
        robot.name()
    );
    assert!(samples > 0);
    assert!(
        proved * 2 >= cases,
        "{}: too few cells proved",
        robot.name()
    );
}

/// Merits (the solver's smooth functions of the measures) of the independent errors: `e²` for
/// positions, `tan²(e/2)` for planar orientation and torsion, `sin²(e/2)` for tilt.
fn merits_of(robot: &Robot, e: [f64; 2]) -> [f64; 2] {
    if robot.name() == "agile-eye" || robot.pose_is_angle() == [true, true, true] {
        [(e[0] / 2.0).sin().powi(2), (e[1] / 2.0).tan().powi(2)]
    } else {
        [e[0] * e[0], (e[1] / 2.0).tan().powi(2)]
    }
}

/// `PoseSlope::merit_gradient` (the merit's derivative in the nominal pose, implicit-function
/// theorem over the nominal data in `PoseDual` numbers) against central differences of the
/// independent errors in the nominal pose at fixed joint offsets: at a point pose (tight
/// enclosures, compared to 1e-5 of the gradient) and over a cell (each sampled pose's
/// difference quotient inside the cell's enclosure).
fn check_pose_gradient(
    robot: &Robot,
    pose: [f64; 3],
    half: [f64; 3],
    step: [f64; 3],
    rng: &mut Rng,
) {
    use robacc_verify::certify::robots::Kinematics;
    use robacc_verify::model::Model;
    use robacc_verify::solve::pose_slope::PoseSlope;
    use robacc_verify::solve::problem::Problem;
    use robacc_verify::Interval;

    fn go<M: Model<3>>(
        m: &M,
        robot: &Robot,
        pose: [f64; 3],
        half: [f64; 3],
        step: [f64; 3],
        rng: &mut Rng,
    ) {
        let errors = independent(robot);
        let merit = |p: &[f64; 3], t: &[f64; 3]| errors(p, t).map(|e| merits_of(robot, e));
        let eps = robot.default_eps_n::<3>().unwrap();
        let eps_f = eps_f(robot);
        let fd = |p: &[f64; 3], t: &[f64; 3], k: usize| -> [f64; 2] {
            let (mut a, mut b) = (*p, *p);
            a[k] += step[k];
            b[k] -= step[k];
            let (fa, fb) = (merit(&a, t).unwrap(), merit(&b, t).unwrap());
            std::array::from_fn(|i| (fa[i] - fb[i]) / (2.0 * step[k]))
        };
        let corners: Vec<[f64; 3]> = (0..8)
            .map(|c| std::array::from_fn(|k| if c >> k & 1 == 1 { eps_f[k] } else { -eps_f[k] }))
            .collect();
        // Where a merit is near zero its difference quotient is the independent kinematics'
        // rounding (orientation errors of 1e-11 rad and less): such corners are skipped.
        let top: Vec<f64> = (0..2)
            .map(|i| {
                corners
                    .iter()
                    .map(|t| merit(&pose, t).unwrap()[i])
                    .fold(0.0, f64::max)
            })
            .collect();
        let tiny = |t: &[f64; 3], i: usize| merit(&pose, t).unwrap()[i] < 1e-4 * top[i];
        // At the point pose.
        let pr = pose.map(Real::from_f64);
        let p = Problem::new(m, &pr, &eps).unwrap();
        let root = *p.root.as_ref().unwrap();
        let slope = PoseSlope::new(&p, &pr).unwrap();
        for t in &corners {
            let ti = t.map(Interval::point);
            let x = p.enclose_point(&ti, &root).unwrap();
            for (i, meas) in m.measures().iter().enumerate() {
                if tiny(t, i) {
                    continue;
                }
                let g = slope.merit_gradient(meas, &x, &ti).unwrap();
                let scale = g.iter().map(|v| v.mag()).fold(0.0, f64::max);
                for k in 0..3 {
                    let d = fd(&pose, t, k)[i];
                    // The quotient's rounding: errors good to about 1e-16 of the pose.
                    let noise = 1e-14 * merit(&pose, t).unwrap()[i].sqrt() / step[k];
                    assert!(
                        (d - g[k].mid()).abs() <= 0.5 * g[k].wid() + 1e-5 * scale + noise,
                        "{}: d merit {i} / d p{k} at {pose:?}, t {t:?}: difference {d:e}, \
                         enclosure {:?}",
                        robot.name(),
                        g[k]
                    );
                }
            }
        }
        // Over a cell around the pose.
        let cell: [Real; 3] = std::array::from_fn(|k| Real {
            iv: Interval::new(pose[k] - half[k], pose[k] + half[k]).unwrap(),
            f: pose[k],
        });
        let pc = Problem::new(m, &cell, &eps).unwrap();
        let root = *pc.root.as_ref().unwrap();
        let slope = PoseSlope::new(&pc, &cell).unwrap();
        for t in &corners {
            let ti = t.map(Interval::point);
            let x = pc.enclose_point(&ti, &root).unwrap();
            for (i, meas) in m.measures().iter().enumerate() {
                if tiny(t, i) {
                    continue;
                }
                let g = slope.merit_gradient(meas, &x, &ti).unwrap();
                let scale = g.iter().map(|v| v.mag()).fold(0.0, f64::max);
                for _ in 0..3 {
                    let q: [f64; 3] =
                        std::array::from_fn(|k| pose[k] + half[k] * rng.range(-0.9, 0.9));
                    for k in 0..3 {
                        let d = fd(&q, t, k)[i];
                        let noise = 1e-14 * merit(&q, t).unwrap()[i].sqrt() / step[k];
                        assert!(
                            g[k].inflate(1e-6 * scale + noise).contains(d),
                            "{}: d merit {i} / d p{k} at {q:?} in the cell around {pose:?}, \
                             t {t:?}: difference {d:e} outside the cell's enclosure {:?}",
                            robot.name(),
                            g[k]
                        );
                    }
                }
            }
        }
    }
    match robot.kinematics() {
        Kinematics::Rpr3(m) => go(m, robot, pose, half, step, rng),
        Kinematics::Rpr3Prismatic(m) => go(m, robot, pose, half, step, rng),
        Kinematics::Prr3(m) => go(m, robot, pose, half, step, rng),
        Kinematics::Rrr3(m) => go(m, robot, pose, half, step, rng),
        Kinematics::Srrr3(m) => go(m, robot, pose, half, step, rng),
        Kinematics::GoughStewart(_) => unreachable!("three joints"),
    }
}

/// `PoseSlope::improvable` proves a true direction of increase and refuses a false one: on a
/// 3-RPR cell near its Type 2 circle (below the disk of the study above), the position error
/// grows toward the circle (−y), checked on the independent kinematics at the cell's poses and
/// corners that reach the lower bound, and decreases the other way. Checked by hand
/// (2026-12-22): with the directional derivative's sign flipped in `improvable`, it fails.
#[test]
fn monotonicity_proves_true_directions_only() {
    use robacc_verify::certify::robots::Kinematics;
    use robacc_verify::model::measure::Measure;
    use robacc_verify::solve::pose_slope::PoseSlope;
    use robacc_verify::solve::problem::Problem;
    use robacc_verify::Interval;
    let robot = Robot::by_name("3rpr", None).unwrap();
    let Kinematics::Rpr3(m) = robot.kinematics() else {
        unreachable!()
    };
    let (c, h) = ([0.0, -0.205, 0.0], [2e-4, 2e-4, 1e-3]);
    let errors = independent(&robot);
    let eps = eps_f(&robot);
    let mut rng = Rng(0xa11);
    // The sampled maximum of the position error over the cell, and the independent check of
    // the direction: wherever the error is within 2 % of it, a step toward −y increases it.
    let mut top = 0.0f64;
    let mut pts = Vec::new();
    for _ in 0..30 {
        let p: [f64; 3] = std::array::from_fn(|k| c[k] + h[k] * rng.range(-1.0, 1.0));
        for t in box_points(&eps, 0, 0, 0, &mut rng) {
            let e = errors(&p, &t).unwrap()[0];
            top = top.max(e);
            pts.push((p, t, e));
        }
    }
    let lower = 0.98 * top;
    for (p, t, e) in &pts {
        if *e >= lower {
            let q = [p[0], p[1] - 1e-6, p[2]];
            assert!(
                errors(&q, t).unwrap()[0] > *e,
                "the error does not grow toward −y"
            );
        }
    }
    let cell: [Real; 3] = std::array::from_fn(|k| Real {
        iv: Interval::new(c[k] - h[k], c[k] + h[k]).unwrap(),
        f: c[k],
    });
    let p = Problem::new(m, &cell, &robot.default_eps_n::<3>().unwrap()).unwrap();
    let slope = PoseSlope::new(&p, &cell).unwrap();
    let y = |s: f64| [Interval::ZERO, Interval::point(s), Interval::ZERO];
    let pos = Measure::PLANAR_POSITION;
    assert!(slope.improvable(&pos, lower, &[y(-1.0)], 256).is_ok());
    assert!(slope.improvable(&pos, lower, &[y(1.0)], 256).is_err());
    assert!(slope
        .improvable(&pos, lower, &[y(1.0), y(-1.0)], 256)
        .is_ok());
}

/// The pose gradients of the monotonicity test against finite differences, every family with
/// three joints, near the 3-RPR's Type 2 circle too.
#[test]
fn pose_gradients_contain_finite_differences() {
    let mut rng = Rng(0x5107e);
    let rpr = Robot::by_name("3rpr", None).unwrap();
    let (h, a) = (1e-5, 1e-5);
    for pose in [[0.05, -0.03, 0.17], [0.0, -0.2, 0.0], [0.12, 0.08, -0.1]] {
        check_pose_gradient(&rpr, pose, [2e-4, 2e-4, 2e-3], [h, h, a], &mut rng);
    }
    let prr = Robot::by_name("3prr", None).unwrap();
    for pose in [[0.0, 0.0, 0.0], [0.05, -0.04, 0.1]] {
        check_pose_gradient(&prr, pose, [1e-4, 1e-4, 1e-3], [h, h, a], &mut rng);
    }
    let rrr = random_rrr(&mut rng);
    check_pose_gradient(
        &rrr,
        [0.02, 0.01, 0.05],
        [1e-4, 1e-4, 1e-3],
        [h, h, a],
        &mut rng,
    );
    let pri = Robot::resolve("examples/designs/3rpr-prismatic.toml", None).unwrap();
    check_pose_gradient(
        &pri,
        [0.03, -0.02, 0.1],
        [1e-4, 1e-4, 1e-3],
        [h, h, a],
        &mut rng,
    );
    let ae = Robot::by_name("agile-eye", None).unwrap();
    for pose in [[0.5, 0.4, 0.3], [2.0, 0.8, -0.5]] {
        check_pose_gradient(&ae, pose, [2e-3, 2e-3, 2e-3], [a, a, a], &mut rng);
    }
}

/// The slope of the second-order cell bound (`solve::pose_cell`, step 4: each corner's merit
/// gradient with respect to the pose offset, enclosed over the cell through `∂D/∂a`) against
/// central differences of the independent kinematics at poses spread over the cell, corners of
/// the cell included: every difference quotient must lie in the enclosure. Checked by hand
/// (2026-12-22): dropping the Hessian terms of `∂D/∂a` (the enclosure then holds the centre's
/// slope only) fails it, as does dropping `∂a/∂s`.
#[test]
fn second_order_slopes_contain_finite_differences() {
    use robacc_verify::certify::robots::Kinematics;
    use robacc_verify::model::Model;
    use robacc_verify::solve::pose_cell::{corner_cell_bounds_with, PoseCell};
    use robacc_verify::Interval;
    let robot = Robot::by_name("3rpr", None).unwrap();
    let Kinematics::Rpr3(m) = robot.kinematics() else {
        unreachable!()
    };
    let eps = robot.default_eps_n::<3>().unwrap();
    let eps_f = eps_f(&robot);
    let errors = independent(&robot);
    let merit = |p: &[f64; 3], t: &[f64; 3]| errors(p, t).map(|e| merits_of(&robot, e)).unwrap();
    let mut rng = Rng(0x510);
    let mut checked = 0;
    for (centre, half) in [
        ([0.05, -0.03, 0.17], [2e-5, 2e-5, 1e-4]),
        ([0.0, -0.2, 0.0], [1e-5, 1e-5, 5e-5]),
    ] {
        let hull: [Interval; 3] = std::array::from_fn(|k| {
            Interval::new(centre[k] - half[k], centre[k] + half[k]).unwrap()
        });
        let cell = PoseCell {
            centre,
            e: [Interval::ZERO; 3],
            w: (0..3)
                .map(|j| std::array::from_fn(|i| Interval::point(if i == j { 1.0 } else { 0.0 })))
                .collect(),
            xi: (0..3)
                .map(|k| hull[k] - Interval::point(centre[k]))
                .collect(),
            hull,
        };
        let mut slopes = Vec::new();
        corner_cell_bounds_with(m, &cell, &eps, m.measures(), |c, i, g| {
            slopes.push((c, i, *g))
        })
        .unwrap();
        assert_eq!(slopes.len(), 16);
        let step = [2e-7, 2e-7, 2e-7];
        let mut poses: Vec<[f64; 3]> = (0..8)
            .map(|c| {
                std::array::from_fn(|k| {
                    centre[k] + if c >> k & 1 == 1 { 1.0 } else { -1.0 } * 0.99 * half[k]
                })
            })
            .collect();
        for _ in 0..4 {
            poses.push(std::array::from_fn(|k| {
                centre[k] + half[k] * rng.range(-0.99, 0.99)
            }));
        }
        for (c, i, g) in &slopes {
            let t: [f64; 3] =
                std::array::from_fn(|k| if c >> k & 1 == 1 { eps_f[k] } else { -eps_f[k] });
            let scale = g.iter().map(|v| v.mag()).fold(0.0, f64::max);
            for p in &poses {
                let noise = 1e-14 * merit(p, &t)[*i].sqrt() / step[0];
                for k in 0..3 {
                    let (mut a, mut b) = (*p, *p);
                    a[k] += step[k];
                    b[k] -= step[k];
                    let d = (merit(&a, &t)[*i] - merit(&b, &t)[*i]) / (2.0 * step[k]);
                    assert!(
                        g[k].inflate(1e-6 * scale + noise).contains(d),
                        "corner {c} measure {i} at {p:?} (cell around {centre:?}): d/ds{k} = \
                         {d:e} outside {:?}",
                        g[k]
                    );
                    checked += 1;
                }
            }
        }
    }
    assert!(checked > 500, "{checked}");
}

/// The second-order cell bound (`solve::pose_cell`) against dense independent samples, at
/// cells small enough for it (joint offsets within twice ε), for every planar family, near
/// the Type 2 circle of the 3-RPR too. Checked by hand (2026-12-22): dropping the linear term
/// `g·s` fails it; dropping the Hessian terms of `∂D/∂a` does not (a term of the second order
/// in the cell's size, below what the samples resolve; `second_order_slopes_contain_finite_differences`
/// catches it).
#[test]
fn second_order_cells_bound_dense_samples() {
    let r3 = |r: &mut Rng, a: f64, b: f64| [r.range(-a, a), r.range(-a, a), r.range(-b, b)];
    let rpr = Robot::by_name("3rpr", None).unwrap();
    random_cells_with(
        &rpr,
        |r| r3(r, 0.15, 0.2),
        [4e-5, 4e-5, 1e-4],
        11,
        check_cell_second,
    );
    // Near the Type 2 circle (r = 0.25 m): 8 to 15 mm from it.
    random_cells_with(
        &rpr,
        |r| {
            let (rad, th) = (r.range(0.235, 0.242), r.range(0.0, std::f64::consts::TAU));
            [rad * th.cos(), rad * th.sin(), 0.0]
        },
        [5e-6, 5e-6, 1e-5],
        12,
        check_cell_second,
    );
    let prr = Robot::by_name("3prr", None).unwrap();
    random_cells_with(
        &prr,
        |r| r3(r, 0.06, 0.1),
        [4e-6, 4e-6, 1e-5],
        13,
        check_cell_second,
    );
    let mut rng = Rng(14);
    let rrr = random_rrr(&mut rng);
    random_cells_with(
        &rrr,
        |r| r3(r, 0.04, 0.1),
        [2e-5, 2e-5, 1e-4],
        15,
        check_cell_second,
    );
    let prism = Robot::resolve("examples/designs/3rpr-prismatic.toml", None).unwrap();
    random_cells_with(
        &prism,
        |r| r3(r, 0.1, 0.2),
        [4e-6, 4e-6, 1e-5],
        16,
        check_cell_second,
    );
}

/// Once a cell is small against the error box, the second-order bound's excess over the
/// centre's value is less than half the first-order bound's (both sound).
#[test]
fn second_order_cells_are_tighter_than_first_order_ones() {
    let robot = Robot::by_name("3rpr", None).unwrap();
    let eps = robot.default_eps_n::<3>().unwrap();
    for (c, h) in [([0.05, 0.05, 0.08], 1e-5), ([0.0, -0.2, 0.0], 3e-5)] {
        let lo = [c[0] - h, c[1] - h, c[2] - h];
        let hi = [c[0] + h, c[1] + h, c[2] + h];
        let point = cell_upper(&robot, c, c, &eps, 1e-9).unwrap();
        let first = cell_upper(&robot, lo, hi, &eps, 1e-6).unwrap();
        let second = cell_upper_second_order(&robot, lo, hi, &eps).unwrap();
        for i in 0..2 {
            assert!(second[i] >= point[i], "{c:?}: below the centre's value");
            let (e1, e2) = (first[i] - point[i], second[i] - point[i]);
            assert!(
                e2 < 0.5 * e1,
                "{c:?} measure {i}: excess {e2:e} vs first order {e1:e}"
            );
        }
    }
}

#[test]
fn wide_pose_cells_bound_dense_samples_3rpr() {
    let robot = Robot::by_name("3rpr", None).unwrap();
    random_cells(
        &robot,
        |r| {
            [
                r.range(-0.15, 0.15),
                r.range(-0.15, 0.15),
                r.range(-0.2, 0.2),
            ]
        },
        [0.01, 0.01, 0.05],
        1,
    );
}

#[test]
fn wide_pose_cells_bound_dense_samples_3prr() {
    let robot = Robot::by_name("3prr", None).unwrap();
    random_cells(
        &robot,
        |r| {
            [
                r.range(-0.06, 0.06),
                r.range(-0.06, 0.06),
                r.range(-0.1, 0.1),
            ]
        },
        [0.01, 0.01, 0.05],
        2,
    );
}

#[test]
fn wide_pose_cells_bound_dense_samples_random_3rrr() {
    let mut rng = Rng(3);
    let robot = random_rrr(&mut rng);
    random_cells(
        &robot,
        |r| {
            [
                r.range(-0.04, 0.04),
                r.range(-0.04, 0.04),
                r.range(-0.1, 0.1),
            ]
        },
        [0.002, 0.002, 0.01],
        4,
    );
}

#[test]
fn wide_pose_cells_bound_dense_samples_agile_eye() {
    let robot = Robot::by_name("agile-eye", None).unwrap();
    random_cells(
        &robot,
        |r| {
            [
                r.range(0.0, std::f64::consts::TAU),
                r.range(0.0, 1.0),
                r.range(-1.0, 1.0),
            ]
        },
        [0.01, 0.01, 0.01],
        5,
    );
}

fn spec(set: PoseSet, robot: &Robot, gap: f64, cells: usize) -> WorstSpec {
    WorstSpec {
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
    }
}

/// Whether a certified coordinate lies in the range `[r0, r1]`: a double certainly inside, or
/// the range's single value itself.
fn in_range(r: &[Real; 2], x: Real) -> bool {
    let point = x.iv.inf() == x.iv.sup();
    (point && r[0].iv.sup() <= x.f && x.f <= r[1].iv.inf()) || (r[0] == r[1] && x == r[0])
}

/// The witness of every measure: inside the set, and its value reproduced by a point
/// certificate at its pose (the same verified lower bound).
fn check_witnesses(robot: &Robot, s: &WorstSpec, r: &WorstReport) {
    for (i, m) in r.measures.iter().enumerate() {
        let w = m.witness.as_ref().expect("a witness");
        assert_eq!(Some(w.value), m.lower, "{}", m.key);
        match &s.set {
            PoseSet::Planar { region, phi } => {
                assert!(region.certainly_contains(w.pose[0], w.pose[1]), "{w:?}");
                assert!(in_range(phi, w.exact[2]), "{w:?}");
            }
            PoseSet::Polar { theta_max, sigma } => {
                assert!(w.pose[1] >= 0.0 && w.pose[1] <= theta_max.iv.inf(), "{w:?}");
                assert!(in_range(sigma, w.exact[2]), "{w:?}");
            }
            PoseSet::Path { vertices } => {
                let at = w.along.as_ref().expect("along");
                assert_eq!(path_pose(vertices, at), Some(w.pose.clone()), "{w:?}");
                assert_eq!(
                    path_pose_exact(vertices, at),
                    Some(w.exact.clone()),
                    "{w:?}"
                );
            }
            PoseSet::Spatial { .. } => unreachable!("three-coordinate robots only"),
        }
        let exact: [Real; 3] = w.exact.as_slice().try_into().unwrap();
        let eps3: [Real; 3] = s.eps.as_slice().try_into().unwrap();
        let (pose, offsets): ([f64; 3], [f64; 3]) = (
            w.pose.as_slice().try_into().unwrap(),
            w.offsets.as_slice().try_into().unwrap(),
        );
        let eps = eps_f(robot);
        assert!((0..3).all(|k| w.offsets[k].abs() <= eps[k]), "{w:?}");
        // Re-certified as a point pose: the witness value is reproduced...
        let mut req = Request::new(exact, eps3);
        req.options.rel_tol = s.gap / 8.0;
        req.options.max_boxes = 20_000;
        req.options.direction_diagnostic = false;
        req.method = Method::Both;
        let rep = robot.certify(&req).unwrap();
        let pm = &rep.measures[i];
        assert_eq!(pm.lower, Some(w.value), "{}", m.key);
        // ... and the independent error at the witness (pose, offsets) matches it.
        let e = independent(robot)(&pose, &offsets).expect("independent DK")[i];
        assert!(
            (e - w.value).abs() <= 1e-8 * w.value,
            "{}: independent {e:e} vs witness {:e}",
            m.key,
            w.value
        );
    }
}

#[test]
fn region_bounds_the_map_and_dense_samples_and_its_witness_is_reproduced() {
    let robot = Robot::by_name("3rpr", None).unwrap();
    let region = Region::parse("disk:0.03@0.02,-0.01").unwrap();
    let s = spec(
        PoseSet::Planar {
            region: region.clone(),
            phi: [Real::from_f64(0.0); 2],
        },
        &robot,
        5e-3,
        3000,
    );
    let r = certify_worst(&robot, &s).unwrap();
    assert!(r.failed.is_empty(), "{:?}", r.failed);
    // A map over the region: every node's lower bound is below the region's upper.
    let m = map::run(
        &robot,
        &MapSpec {
            domain: Domain::Planar {
                region: region.clone(),
                phi: vec![0.0],
            },
            grid: 9,
            eps: robot.default_eps_n::<3>().unwrap(),
            options: Options::default(),
            method: Method::Both,
            command: String::new(),
        },
        &RunOptions::default(),
    )
    .unwrap();
    let mut nodes = 0;
    for n in &m.nodes {
        for (i, c) in n.measures.iter().enumerate() {
            let (Some(l), Some(u)) = (c.lower, r.measures[i].upper) else {
                continue;
            };
            assert!(
                l <= u,
                "node {:?} measure {i}: {l:e} > region upper {u:e}",
                n.node.pose
            );
            nodes += 1;
        }
    }
    assert!(nodes > 80, "{nodes}");
    // Dense samples of the region (independent kinematics).
    let errors = independent(&robot);
    let mut rng = Rng(11);
    let eps = eps_f(&robot);
    for _ in 0..60 {
        let p = loop {
            let p = [rng.range(-0.01, 0.05), rng.range(-0.04, 0.02), 0.0];
            if region.contains(p[0], p[1]) {
                break p;
            }
        };
        for t in box_points(&eps, 1, 1, 2, &mut rng) {
            let e = errors(&p, &t).unwrap();
            for i in 0..2 {
                let u = r.measures[i].upper.unwrap();
                assert!(e[i] <= u * (1.0 + SLACK), "{p:?} {t:?}: {:e} > {u:e}", e[i]);
            }
        }
    }
    for m in &r.measures {
        assert_ne!(m.status, Status::NotCertified, "{m:?}");
        let (l, u) = (m.lower.unwrap(), m.upper.unwrap());
        assert!(l <= u);
        if m.status == Status::Certified {
            assert!(u - l <= s.gap * u, "{m:?}");
        }
    }
    check_witnesses(&robot, &s, &r);
}

/// The 3-RPR study of the disk of 10 mm around (0, −0.2 m) with `phi` (rad) against dense
/// independent samples: poses on its circle at the ends and middle of the φ range and at
/// random inside, joint offsets at the box's corners and one inside. Every sample below the
/// upper bound; the bounds near the sampled maximum (within 5 %: a loose bound would hide a
/// cell wrongly left out). Returns the report.
fn near_circle_disk_against_samples(phi: [f64; 2], gap: f64) -> WorstReport {
    let robot = Robot::by_name("3rpr", None).unwrap();
    let region = Region::parse("disk:0.01@0,-0.2").unwrap();
    let s = spec(
        PoseSet::Planar {
            region: region.clone(),
            phi: phi.map(Real::from_f64),
        },
        &robot,
        gap,
        3000,
    );
    let r = certify_worst(&robot, &s).unwrap();
    assert!(r.failed.is_empty(), "{:?}", r.failed);
    let errors = independent(&robot);
    let eps = eps_f(&robot);
    let mut rng = Rng(0xd15c);
    let mut poses = Vec::new();
    for j in 0..120 {
        let a = j as f64 * std::f64::consts::TAU / 120.0;
        let rr = 0.01 * (1.0 - 1e-9);
        for f in [phi[0], 0.5 * (phi[0] + phi[1]), phi[1]] {
            poses.push([rr * a.cos(), -0.2 + rr * a.sin(), f]);
        }
    }
    while poses.len() < 400 {
        let p = [
            rng.range(-0.01, 0.01),
            rng.range(-0.21, -0.19),
            rng.range(phi[0], phi[1]),
        ];
        if region.contains(p[0], p[1]) {
            poses.push(p);
        }
    }
    let mut top = [0.0f64; 2];
    for p in &poses {
        for t in box_points(&eps, 0, 0, 1, &mut rng) {
            let e = errors(p, &t).unwrap();
            for i in 0..2 {
                top[i] = top[i].max(e[i]);
                let u = r.measures[i].upper.unwrap();
                assert!(e[i] <= u * (1.0 + SLACK), "{p:?} {t:?}: {:e} > {u:e}", e[i]);
            }
        }
    }
    for (i, m) in r.measures.iter().enumerate() {
        let (l, u) = (m.lower.unwrap(), m.upper.unwrap());
        assert!(
            l <= top[i] * (1.0 + SLACK) && u <= top[i] * 1.05,
            "{m:?} vs {:e}",
            top[i]
        );
    }
    r
}

/// The monotonicity test in the pose: on a disk near the 3-RPR's Type 2 circle, where the
/// error grows steeply toward it, cells are set aside as holding no maximiser, and the set's
/// upper bound still holds every dense independent sample, those on the boundary arc (where
/// the maximum is) and at both ends of the φ range included (the test of the sign itself is
/// `monotonicity_proves_true_directions_only`).
#[test]
fn monotonicity_sets_aside_cells_without_the_maximum() {
    let r = near_circle_disk_against_samples([0.0, 2f64.to_radians()], 1e-3);
    assert!(r.discarded > 0, "no cell set aside");
}

/// Faces: on a disk near the 3-RPR's Type 2 circle with φ ∈ [2°, 4°] the maximum is on the
/// boundary arc at φ = 2° (the error falls with φ there); cells whose maximiser is proved to
/// lie on the face φ = 2° are replaced by that face, and the upper bound still holds dense
/// independent samples, on the arc at both ends of the φ range included, and stays near their
/// maximum (the faces' geometry itself: the unit test `faces_lie_on_the_limits_and_point_to_them`
/// in `study/worst/cells.rs`).
#[test]
fn faces_of_the_set_keep_the_maximum() {
    let r = near_circle_disk_against_samples([2f64.to_radians(), 4f64.to_radians()], 1e-2);
    assert!(r.faces > 0, "no cell reduced to a face");
}

/// Polar cells: with φ fixed (no φ face), the only faces on the disk near the Type 2 circle
/// are arcs of the circle, where the maximum is; the bounds still hold every dense sample.
#[test]
fn polar_faces_keep_the_maximum_on_the_circle() {
    let r = near_circle_disk_against_samples([1f64.to_radians(), 1f64.to_radians()], 1e-3);
    assert!(r.faces > 5, "{} faces", r.faces);
}

/// Polygon edges: a 3-PRR triangle along the edge of its workspace's triangle where the
/// position error peaks inside the edge (not at a vertex); with φ fixed the only faces are
/// pieces of the polygon's edges. The bound holds dense independent samples (on the edges, a
/// hair inside, and inside) and stays within 1e-3 of their maximum; the witness is inside
/// and reproduced.
#[test]
fn edge_faces_keep_the_maximum_on_a_polygon_edge() {
    let robot = Robot::by_name("3prr", None).unwrap();
    let v = [[0.113, 0.0943], [0.1507, 0.029], [0.09, 0.04]];
    let text = format!(
        "polygon:{},{};{},{};{},{}",
        v[0][0], v[0][1], v[1][0], v[1][1], v[2][0], v[2][1]
    );
    let region = Region::parse(&text).unwrap();
    let mut s = spec(
        PoseSet::Planar {
            region: region.clone(),
            phi: [Real::from_f64(0.0); 2],
        },
        &robot,
        1e-3,
        20_000,
    );
    s.measures = Some(vec!["position".into()]);
    let r = certify_worst(&robot, &s).unwrap();
    let m = &r.measures[0];
    assert_eq!(m.status, Status::Certified, "{m:?}");
    assert!(r.faces > 100, "{} faces", r.faces);
    check_witnesses(&robot, &s, &r);
    let errors = independent(&robot);
    let eps = eps_f(&robot);
    let mut rng = Rng(0xed6e);
    let mut poses = Vec::new();
    let centre = [
        (v[0][0] + v[1][0] + v[2][0]) / 3.0,
        (v[0][1] + v[1][1] + v[2][1]) / 3.0,
    ];
    for k in 0..3 {
        let (a, b) = (v[k], v[(k + 1) % 3]);
        for j in 0..=100 {
            let t = j as f64 / 100.0;
            let p = [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
            let q = [
                p[0] + 1e-9 * (centre[0] - p[0]),
                p[1] + 1e-9 * (centre[1] - p[1]),
            ];
            poses.push([q[0], q[1], 0.0]);
        }
    }
    while poses.len() < 600 {
        let (a, b) = (rng.range(0.0, 1.0), rng.range(0.0, 1.0));
        let (a, b) = if a + b > 1.0 {
            (1.0 - a, 1.0 - b)
        } else {
            (a, b)
        };
        poses.push([
            v[0][0] + a * (v[1][0] - v[0][0]) + b * (v[2][0] - v[0][0]),
            v[0][1] + a * (v[1][1] - v[0][1]) + b * (v[2][1] - v[0][1]),
            0.0,
        ]);
    }
    let u = m.upper.unwrap();
    let mut top = 0.0f64;
    for p in &poses {
        for t in box_points(&eps, 0, 0, 1, &mut rng) {
            let e = errors(p, &t).unwrap()[0];
            top = top.max(e);
            assert!(e <= u * (1.0 + SLACK), "{p:?} {t:?}: {e:e} > {u:e}");
        }
    }
    // The lower bound is a verified value at the witness (re-evaluated independently above),
    // which the samples may miss: the bound is near the larger of the two.
    let (l, top) = (m.lower.unwrap(), top.max(m.lower.unwrap()));
    assert!(l <= u && u <= top * (1.0 + 2e-3), "{m:?} vs {top:e}");
}

#[test]
fn a_small_region_is_certified() {
    let robot = Robot::by_name("3rpr", None).unwrap();
    let s = spec(
        PoseSet::from_texts(&robot, Some("disk:0.004"), Some("0deg..0.2deg"), None, None).unwrap(),
        &robot,
        1e-2,
        4000,
    );
    let r = certify_worst(&robot, &s).unwrap();
    for m in &r.measures {
        assert_eq!(m.status, Status::Certified, "{m:?} after {} cells", r.cells);
    }
    check_witnesses(&robot, &s, &r);
}

/// A threshold (the gate's `max`) settles cells as soon as they are decided: far above the
/// maximum, the study stops at coarse cells with `upper ≤ threshold`; below it, as soon as a
/// verified lower bound exceeds it. Checked against a separate run to a 1e-2 gap.
#[test]
fn a_threshold_stops_the_study_once_decided() {
    let robot = Robot::by_name("3rpr", None).unwrap();
    let set =
        PoseSet::from_texts(&robot, Some("disk:0.004"), Some("0deg..0.2deg"), None, None).unwrap();
    let reference = certify_worst(&robot, &spec(set.clone(), &robot, 1e-2, 4000)).unwrap();
    let pos = &reference.measures[0];
    assert_eq!(pos.status, Status::Certified);
    let (l, u) = (pos.lower.unwrap(), pos.upper.unwrap());
    let run = |t: f64| {
        let mut s = spec(set.clone(), &robot, 1e-6, 4000);
        s.measures = Some(vec!["position".into()]);
        s.threshold = Some(robacc_verify::Interval::point(t));
        (certify_worst(&robot, &s).unwrap(), s)
    };
    // Above: proved below the threshold, with fewer cells than the 1e-2 run.
    let (above, s) = run(1.2 * u);
    let m = &above.measures[0];
    assert_eq!(m.status, Status::BudgetExhausted, "{m:?}");
    assert_eq!(
        m.reason.as_deref(),
        Some("stopped once decided against the threshold")
    );
    let (la, ua) = (m.lower.unwrap(), m.upper.unwrap());
    assert!(
        ua <= 1.2 * u && la <= u && l <= ua,
        "{la:e} {ua:e} vs [{l:e}, {u:e}]"
    );
    assert!(
        above.cells < reference.cells,
        "{} vs {}",
        above.cells,
        reference.cells
    );
    check_witnesses(&robot, &s, &above);
    // Below: a verified lower bound above the threshold ends the study at once.
    let (below, s) = run(0.8 * l);
    let m = &below.measures[0];
    assert_eq!(
        m.reason.as_deref(),
        Some("stopped once decided against the threshold")
    );
    assert!(m.lower.unwrap() > 0.8 * l && m.lower.unwrap() <= u);
    assert!(
        below.cells < reference.cells,
        "{} vs {}",
        below.cells,
        reference.cells
    );
    check_witnesses(&robot, &s, &below);
}

/// The Tilt-and-Torsion set of the Agile Eye: wide cells in φ near small tilts are hard for
/// the wide-pose certificate (the rotation `Rz(φ)Ry(θ)Rz(σ − φ)` evaluated over intervals
/// loses the cancellation of φ), so within a small budget parts stay unproved. Checked: the
/// report is honest (unproved parts listed, not certified) and the upper bounds every sample
/// at a pose outside the unproved parts.
#[test]
fn agile_eye_polar_set_has_sound_bounds() {
    let robot = Robot::by_name("agile-eye", None).unwrap();
    let s = spec(
        PoseSet::from_texts(&robot, None, None, Some("5deg"), Some("0deg..2deg")).unwrap(),
        &robot,
        5e-2,
        // 500 cells by default (about 15 CPU-s), 1500 in CI (`ROBACC_TEST_SCALE=3`, 37 CPU-s).
        scaled(500) as usize,
    );
    let r = certify_worst(&robot, &s).unwrap();
    let errors = independent(&robot);
    let mut rng = Rng(21);
    let eps = eps_f(&robot);
    let in_failed = |p: &[f64; 3]| {
        r.failed
            .iter()
            .any(|f| (0..3).all(|k| f.extent[k][0] <= p[k] && p[k] <= f.extent[k][1]))
    };
    let mut checked = 0;
    for _ in 0..60 {
        let p = [
            rng.range(0.0, std::f64::consts::TAU),
            rng.range(0.0, 0.087),
            rng.range(0.0, 0.034),
        ];
        if in_failed(&p) {
            continue;
        }
        for t in box_points(&eps, 1, 1, 1, &mut rng) {
            let e = errors(&p, &t).unwrap();
            for i in 0..2 {
                let u = r.measures[i]
                    .upper_proved_part
                    .expect("an upper where a pose is proved");
                assert!(e[i] <= u * (1.0 + SLACK), "{p:?} {t:?}: {:e} > {u:e}", e[i]);
            }
            checked += 1;
        }
    }
    eprintln!(
        "agile-eye T&T set: {} cells, {} unproved parts, {checked} samples outside them",
        r.cells,
        r.failed.len()
    );
    for m in &r.measures {
        if r.failed.is_empty() {
            assert_ne!(m.status, Status::NotCertified);
        } else {
            assert_eq!(m.status, Status::NotCertified);
            assert!(m.reason.as_deref().unwrap().contains("no bound is claimed"));
        }
        if let (Some(l), Some(u)) = (m.lower, m.upper) {
            assert!(l <= u);
        }
    }
    if r.measures.iter().all(|m| m.witness.is_some()) {
        check_witnesses(&robot, &s, &r);
    }
}

#[test]
fn a_region_touching_the_singular_circle_is_refused_in_part() {
    let robot = Robot::by_name("3rpr", None).unwrap();
    let s = spec(
        PoseSet::from_texts(&robot, Some("disk:0.25"), Some("0deg"), None, None).unwrap(),
        &robot,
        0.5,
        3000,
    );
    let r = certify_worst(&robot, &s).unwrap();
    assert!(
        !r.failed.is_empty(),
        "the 0.25 m disk touches the Type 2 circle"
    );
    for m in &r.measures {
        assert_eq!(m.status, Status::NotCertified, "{m:?}");
        assert!(m.reason.as_deref().unwrap().contains("no bound is claimed"));
        // No bound over the set (issue 22, item 5): the partial one has its own name.
        assert_eq!(m.upper, None, "{m:?}");
        let part = m.upper_proved_part.expect("a bound over the proved part");
        assert!(m.lower.is_some_and(|l| l <= part), "{m:?}");
    }
    // The failed parts lie near the circle (radius 0.25 m, its points at distance ≥ 0.2 m).
    for f in &r.failed {
        let far = [
            f.extent[0][0].abs().max(f.extent[0][1].abs()),
            f.extent[1][0].abs().max(f.extent[1][1].abs()),
        ];
        assert!(far[0].hypot(far[1]) > 0.15, "{f:?}");
    }
}

#[test]
fn path_bound_contains_a_fine_sampling_and_along_matches_the_pose() {
    let robot = Robot::by_name("3rpr", None).unwrap();
    let text = "x,y,phi\n0,0,0\n30mm,10mm,2deg\n# a comment\n\n50mm,-20mm,5deg\n";
    let vertices = parse_path_csv(&robot, text).unwrap();
    assert_eq!(vertices.len(), 3);
    let s = spec(
        PoseSet::Path {
            vertices: vertices.clone(),
        },
        &robot,
        1e-3,
        3000,
    );
    let r = certify_worst(&robot, &s).unwrap();
    assert!(r.failed.is_empty());
    let errors = independent(&robot);
    let eps = eps_f(&robot);
    let corners: Vec<[f64; 3]> = (0..8)
        .map(|m| std::array::from_fn(|k| if m >> k & 1 == 1 { eps[k] } else { -eps[k] }))
        .collect();
    let mut best = [0.0f64; 2];
    for seg in 0..2 {
        for j in 0..=500 {
            let f = j as f64 / 500.0;
            let p: [f64; 3] = std::array::from_fn(|k| {
                vertices[seg][k].f + f * (vertices[seg + 1][k].f - vertices[seg][k].f)
            });
            for t in &corners {
                let e = errors(&p, t).unwrap();
                for i in 0..2 {
                    best[i] = best[i].max(e[i]);
                    let u = r.measures[i].upper.unwrap();
                    assert!(e[i] <= u * (1.0 + SLACK), "{p:?} {t:?}: {:e} > {u:e}", e[i]);
                }
            }
        }
    }
    for (i, m) in r.measures.iter().enumerate() {
        assert_eq!(m.status, Status::Certified, "{m:?}");
        // The corners of the sampled poses are near the maximum: the lower bound is at least
        // the sampled maximum less the gap.
        assert!(
            m.lower.unwrap() >= best[i] * (1.0 - 2e-3),
            "{m:?} vs {}",
            best[i]
        );
    }
    check_witnesses(&robot, &s, &r);
}

#[test]
fn path_files_name_line_and_column() {
    let robot = Robot::by_name("3rpr", None).unwrap();
    let e = parse_path_csv(&robot, "x,y,phi\n0,0,0\n1mm,2xx,0\n").unwrap_err();
    assert!(e.to_string().contains("line 3, column 2"), "{e}");
    let e = parse_path_csv(&robot, "x,y,psi\n0,0,0\n").unwrap_err();
    assert!(e.to_string().contains("column 3"), "{e}");
    let e = parse_path_csv(&robot, "x,y,phi\n0,0,0\n").unwrap_err();
    assert!(e.to_string().contains("at least two"), "{e}");
    // Columns in any order, with units.
    let v = parse_path_csv(&robot, "phi,x,y\n10deg,1mm,2mm\n0,0,0\n").unwrap();
    assert_eq!(v[0][0].f, 0.001);
    assert!((v[0][2].f - 10f64.to_radians()).abs() < 1e-15);
}

fn cli(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_robacc-verify"))
        .args(args)
        .output()
        .expect("run");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn cli_region_and_path_json_and_exit_codes() {
    let (code, out, err) = cli(&[
        "region",
        "--robot",
        "3rpr",
        "--region",
        "disk:0.004",
        "--phi",
        "0deg..0.2deg",
        "--gap",
        "1e-2",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(j["schema"], "robacc-verify/region/1");
    assert_eq!(j["status"], "certified");
    let p = &j["measures"]["position"];
    let (l, u) = (p["lower"].as_f64().unwrap(), p["upper"].as_f64().unwrap());
    assert!(l <= u && u - l <= 1e-2 * u);
    assert!(p["witness"]["pose"]["x"].is_number() && p["witness"]["offset"].is_array());
    assert!(j["cells"].as_u64().unwrap() > 0 && j["failed"].as_array().unwrap().is_empty());
    // A budget too small: exit 3, the report still printed.
    let (code, out, err) = cli(&[
        "region",
        "--robot",
        "3rpr",
        "--region",
        "disk:0.02",
        "--gap",
        "1e-4",
        "--max-cells",
        "20",
    ]);
    assert_eq!(code, 3, "{err}");
    assert!(
        out.contains("budget exhausted") && err.contains("budget"),
        "{out}\n{err}"
    );
    // Refusal: exit 3 with the failed parts.
    let (code, out, _) = cli(&[
        "region",
        "--robot",
        "3rpr",
        "--region",
        "disk:0.25",
        "--gap",
        "0.5",
        "--format",
        "json",
        // Enough cells to find parts that fail (the default budget runs into --max-time).
        "--max-cells",
        "500",
    ]);
    assert_eq!(code, 3);
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(j["status"], "not_certified");
    assert!(!j["failed"].as_array().unwrap().is_empty());
    for key in ["position", "orientation"] {
        let m = &j["measures"][key];
        assert!(
            m["upper"].is_null(),
            "{key}: upper must bound the whole set: {m}"
        );
        // With 500 cells nothing may be proved yet; where something is, it bounds that part.
        let part = &m["upper_proved_part"];
        assert!(
            part.is_null()
                || part
                    .as_f64()
                    .is_some_and(|u| u >= m["lower"].as_f64().unwrap()),
            "{key}: {m}"
        );
    }
    // Bad input: exit 2, the option named.
    let (code, out, err) = cli(&[
        "region",
        "--robot",
        "3rpr",
        "--region",
        "disk:0.1",
        "--phi",
        "10deg..0deg",
    ]);
    assert_eq!(code, 2);
    assert!(out.is_empty() && err.contains("--phi"), "{err}");
    let (code, _, err) = cli(&["region", "--robot", "agile-eye", "--region", "disk:0.1"]);
    assert_eq!(code, 2, "{err}");
    // A path given as a line, with `along`.
    let (code, out, err) = cli(&[
        "path",
        "--robot",
        "3rpr",
        "--line",
        "0,0,0..0.02,0.01,2deg",
        "--gap",
        "1e-3",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(j["measures"]["orientation"]["witness"]["along"]["segment"].is_u64());
    let (code, _, err) = cli(&["path", "--robot", "3rpr", "--line", "0,0,0"]);
    assert_eq!(code, 2);
    assert!(err.contains("--line"), "{err}");
}
