//! The second-order bound of the worst error over a cell of nominal poses
//! (`solve::pose_cell`) for the spherical family (the Agile Eye): its two model hooks against
//! independent float rotations (`tests/common/spherical.rs`: plain products of elementary
//! rotations, Gibbs vectors read off the matrices), and the bound over random small cells of
//! Tilt-and-Torsion poses against the independent double-double kinematics of the Agile Eye
//! (`tests/common`, `AeDd`: never the crate's solver) at the cell's vertices and random poses
//! inside, times the corners, edges, faces and interior of the joint-error box.
//!
//! The same for the hexapod (`gough-stewart`, module `hexapod`), against the independent
//! kinematics of `tests/common/hexapod.rs`.
//!
//! Mutations checked by hand (2026-12-22): the `u×d` term of the relative increment dropped
//! (fails `spherical_hooks_match_independent_rotations`); the relative increment replaced by
//! `d` (fails `spherical_hooks_match_independent_rotations`); the `τ' − τ` term of the pose
//! offset dropped (fails `spherical_hooks_match_independent_rotations` and
//! `spherical_pose_offset_encloses_sampled_increments`, and the dense samples of
//! `spherical_second_order_cells_bound_dense_samples`); the hexapod's orientation offset
//! replaced by `s/2` (fails `hexapod_hooks_match_independent_rotations`). The dense-sample
//! tests do not see the first two nor the last: those errors move the bound by less than what
//! the samples resolve (the largest sample is within 1e-4 to 1e-6 of the bound).

// Negated comparisons are deliberate: a NaN must fail every check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod common;
#[path = "common/hexapod.rs"]
mod hx;
#[path = "common/spherical.rs"]
mod sph;

use common::{ae_mode, box_points, AeDd, Dd, Rng};
use robacc_verify::certify::robots::{Kinematics, Robot};
use robacc_verify::model::srrr3::Srrr3;
use robacc_verify::model::Model;
use robacc_verify::study::worst::{cell_upper, cell_upper_second_order};
use robacc_verify::{Interval, Real};
use sph::{mul, tr, tt, M3, V3};

/// Relative slack for the rounding of the independent float kinematics.
const SLACK: f64 = 1e-9;

const DEG: f64 = std::f64::consts::PI / 180.0;

fn agile_eye() -> (Robot, Srrr3) {
    let robot = Robot::by_name("agile-eye", None).unwrap();
    let Kinematics::Srrr3(m) = robot.kinematics() else {
        unreachable!("the Agile Eye is a spherical 3-RRR")
    };
    let m = m.clone();
    (robot, m)
}

/// The Gibbs vector of a rotation matrix: `(m32 − m23, m13 − m31, m21 − m12)/(1 + tr M)`.
fn gibbs_of(m: &M3) -> V3 {
    let den = 1.0 + m[0][0] + m[1][1] + m[2][2];
    [
        (m[2][1] - m[1][2]) / den,
        (m[0][2] - m[2][0]) / den,
        (m[1][0] - m[0][1]) / den,
    ]
}

/// The rotation of Gibbs vector `g` by Rodrigues' formula (angle `2·atan|g|` about `g`).
fn rot_of(g: &V3) -> M3 {
    let n = sph::dot(g, g).sqrt();
    if n == 0.0 {
        return sph::rodrigues(&[0.0; 3]);
    }
    let a = 2.0 * n.atan();
    sph::rodrigues(&g.map(|x| x / n * a))
}

/// `R_S(p0)ᵀ R_S(p0 + s)` as a Gibbs vector, from the independent products.
fn offset_of(p0: &V3, s: &V3) -> V3 {
    let p1: V3 = std::array::from_fn(|k| p0[k] + s[k]);
    gibbs_of(&mul(&tr(&tt(p0)), &tt(&p1)))
}

fn pose_of(p: &V3) -> [Real; 3] {
    p.map(Real::from_f64)
}

/// A reachable Agile Eye pose at moderate tilt (θ in 10°..50°).
fn random_pose(rng: &mut Rng) -> V3 {
    [
        rng.range(0.0, 360.0) * DEG,
        rng.range(10.0, 50.0) * DEG,
        rng.range(-180.0, 180.0) * DEG,
    ]
}

/// The hooks `pose_offset` and `relative_increment` of the spherical model against the
/// independent rotations (elementary products, Rodrigues' formula, Gibbs vectors read off the
/// matrices), at random reachable poses and offsets of every size up to 0.1 rad, to 1e-12.
#[test]
fn spherical_hooks_match_independent_rotations() {
    let (_, m) = agile_eye();
    let mut rng = Rng(0x5050);
    let mut n = 0;
    for _ in 0..200 {
        let p0 = random_pose(&mut rng);
        let Ok(nom) = m.nominal::<f64>(&pose_of(&p0)) else {
            continue;
        };
        for _ in 0..10 {
            let size = 10f64.powf(rng.range(-7.0, -1.0));
            let s: V3 = std::array::from_fn(|_| rng.range(-size, size));
            let want = offset_of(&p0, &s);
            let got = m.pose_offset(&nom, &s).unwrap();
            for i in 0..3 {
                assert!(
                    (got[i] - want[i]).abs() < 1e-12,
                    "pose {p0:?} offset {s:?}: u = {got:?}, want {want:?}"
                );
            }
            let u: V3 = std::array::from_fn(|_| rng.range(-0.1, 0.1));
            let dsize = 10f64.powf(rng.range(-6.0, -2.0));
            let d: V3 = std::array::from_fn(|_| rng.range(-dsize, dsize));
            let ud: V3 = std::array::from_fn(|i| u[i] + d[i]);
            let want = gibbs_of(&mul(&tr(&rot_of(&u)), &rot_of(&ud)));
            let got = m.relative_increment(&nom, &u, &d).unwrap();
            for i in 0..3 {
                assert!(
                    (got[i] - want[i]).abs() < 1e-12,
                    "u {u:?} d {d:?}: {got:?}, want {want:?}"
                );
            }
            n += 1;
        }
    }
    assert!(n > 1000, "{n}");
}

/// Over an interval offset `s`, `pose_offset` (intervals, the nominal data in intervals)
/// encloses the independent increment at the vertices and random points of the box, for boxes
/// of 1e-7 to 1e-2 rad.
#[test]
fn spherical_pose_offset_encloses_sampled_increments() {
    let (_, m) = agile_eye();
    let mut rng = Rng(0x5051);
    let mut n = 0;
    for _ in 0..100 {
        let p0 = random_pose(&mut rng);
        let Ok(nom) = m.nominal::<Interval>(&pose_of(&p0)) else {
            continue;
        };
        for _ in 0..5 {
            let w = 10f64.powf(rng.range(-7.0, -2.0));
            let c: V3 = std::array::from_fn(|_| rng.range(-2.0 * w, 2.0 * w));
            let lo: V3 = std::array::from_fn(|k| c[k] - w * rng.range(0.0, 1.0));
            let hi: V3 = std::array::from_fn(|k| c[k] + w * rng.range(0.0, 1.0));
            let sbox: [Interval; 3] = std::array::from_fn(|k| Interval::new(lo[k], hi[k]).unwrap());
            let enc = m.pose_offset(&nom, &sbox).unwrap();
            let mut pts: Vec<V3> = (0..8)
                .map(|v| std::array::from_fn(|k| if v >> k & 1 == 1 { hi[k] } else { lo[k] }))
                .collect();
            for _ in 0..8 {
                pts.push(std::array::from_fn(|k| rng.range(lo[k], hi[k])));
            }
            for s in &pts {
                let want = offset_of(&p0, s);
                for i in 0..3 {
                    // The independent value's own rounding: about 1e-16 absolute.
                    assert!(
                        enc[i].inflate(1e-14).contains(want[i]),
                        "pose {p0:?} offset {s:?}: {} not in {}",
                        want[i],
                        enc[i]
                    );
                }
                n += 1;
            }
            // Tight: of the size of the box.
            assert!(enc.iter().all(|v| v.wid() < 10.0 * w + 1e-14), "{enc:?}");
        }
    }
    assert!(n > 4000, "{n}");
}

fn independent_errors(robot: &Robot) -> impl Fn(&V3, &V3) -> Option<[f64; 2]> {
    let mode = ae_mode(&robot.working_mode().expect("a working mode"));
    move |p, t| AeDd::new(p.map(Dd::f), mode).ok()?.eval(t)
}

/// Checks upper bounds of a cell against dense independent samples (every vertex of the cell
/// and random poses inside, times the corners, edges, faces and interior of the error box);
/// returns the number of samples and the largest sampled error over the bound, per measure.
fn check_upper(robot: &Robot, lo: V3, hi: V3, upper: &[f64], rng: &mut Rng) -> (usize, [f64; 2]) {
    let errors = independent_errors(robot);
    let eps = robot.default_eps_n::<3>().unwrap().map(|e| e.iv.inf());
    let mut poses: Vec<V3> = (0..8)
        .map(|m| std::array::from_fn(|k| if m >> k & 1 == 1 { hi[k] } else { lo[k] }))
        .collect();
    for _ in 0..4 {
        poses.push(std::array::from_fn(|k| rng.range(lo[k], hi[k])));
    }
    let mut n = 0;
    let mut ratio = [0.0f64; 2];
    for p in &poses {
        for t in box_points(&eps, 2, 2, 4, rng) {
            let Some(e) = errors(p, &t) else {
                panic!("independent DK failed at pose {p:?}, t {t:?} of a proved cell")
            };
            for i in 0..2 {
                assert!(
                    e[i] <= upper[i] * (1.0 + SLACK),
                    "measure {i} at pose {p:?}, t {t:?}: {:e} > second-order upper {:e} \
                     (cell {lo:?}..{hi:?})",
                    e[i],
                    upper[i]
                );
                ratio[i] = ratio[i].max(e[i] / upper[i]);
            }
            n += 1;
        }
    }
    (n, ratio)
}

/// The essential soundness test: over random small cells of Agile Eye poses (θ in 10°..50°,
/// half-widths 1e-5..1e-4 rad, where the joint offsets stay within `MAX_SPAN·ε`), the
/// second-order upper bound of tilt and torsion is ≥ the independent error at every sample;
/// at least half the cells are proved.
#[test]
fn spherical_second_order_cells_bound_dense_samples() {
    let (robot, _) = agile_eye();
    let eps = robot.default_eps_n::<3>().unwrap();
    let mut rng = Rng(0x5052);
    let (mut proved, mut samples) = (0, 0);
    let cases = 16;
    for _ in 0..cases {
        let c = random_pose(&mut rng);
        let half = rng.range(1e-5, 1e-4);
        let h: V3 = std::array::from_fn(|_| half * rng.range(0.3, 1.0));
        let lo: V3 = std::array::from_fn(|k| c[k] - h[k]);
        let hi: V3 = std::array::from_fn(|k| c[k] + h[k]);
        match cell_upper_second_order(&robot, lo, hi, &eps) {
            Ok(upper) => {
                proved += 1;
                let (n, ratio) = check_upper(&robot, lo, hi, &upper, &mut rng);
                samples += n;
                eprintln!(
                    "cell around {c:?} (half {half:.1e}): largest sample / bound {:.8} (tilt), \
                     {:.8} (torsion)",
                    ratio[0], ratio[1]
                );
            }
            Err(why) => eprintln!("cell around {c:?} (half {half:e}) not proved: {why}"),
        }
    }
    eprintln!("agile-eye: {proved}/{cases} cells proved, {samples} samples");
    assert!(
        proved * 2 >= cases,
        "too few cells proved: {proved}/{cases}"
    );
}

/// Once a cell is small against the error box, the second-order bound's excess over the
/// centre's value is less than half the first-order bound's (both sound), for the Agile Eye.
#[test]
fn spherical_second_order_cells_are_tighter_than_first_order_ones() {
    let (robot, _) = agile_eye();
    let eps = robot.default_eps_n::<3>().unwrap();
    for (c, h) in [
        ([30.0 * DEG, 20.0 * DEG, 60.0 * DEG], 1e-5),
        ([200.0 * DEG, 45.0 * DEG, -30.0 * DEG], 3e-5),
        ([1.0, 0.3, 0.5], 5e-5),
    ] {
        let lo: V3 = std::array::from_fn(|k| c[k] - h);
        let hi: V3 = std::array::from_fn(|k| c[k] + h);
        let point = cell_upper(&robot, c, c, &eps, 1e-9).unwrap();
        let first = cell_upper(&robot, lo, hi, &eps, 1e-6).unwrap();
        let second = cell_upper_second_order(&robot, lo, hi, &eps).unwrap();
        for i in 0..2 {
            assert!(second[i] >= point[i], "{c:?}: below the centre's value");
            let (e1, e2) = (first[i] - point[i], second[i] - point[i]);
            eprintln!("{c:?} measure {i}: excess {e2:e} (second) vs {e1:e} (first)");
            assert!(
                e2 < 0.5 * e1,
                "{c:?} measure {i}: excess {e2:e} vs first order {e1:e}"
            );
        }
    }
}

// ------------------------------------------------------------------------ the hexapod ---

mod hexapod {
    //! The same for the six-joint hexapod (`gough-stewart`): pose `(x, y, z, φ, θ, σ)`,
    //! increment (position increment in the base frame, Gibbs vector of `R0ᵀR1`), cells as
    //! boxes in the six coordinates (orientation fixed: width zero), against the independent
    //! kinematics of `tests/common/hexapod.rs` (Newton on `(p, R)`).

    use super::{gibbs_of, hx, rot_of, V3};
    use robacc_verify::certify::robots::{Kinematics, Robot};
    use robacc_verify::certify::{Method, Request};
    use robacc_verify::model::gough_stewart::GoughStewart;
    use robacc_verify::model::Model;
    use robacc_verify::solve::bnb::Options;
    use robacc_verify::solve::pose_cell::{corner_cell_bounds, PoseCell};
    use robacc_verify::{Interval, Real};

    const SLACK: f64 = super::SLACK;

    fn hexapod() -> (Robot, GoughStewart) {
        let robot = Robot::by_name("hexapod", None).unwrap();
        let Kinematics::GoughStewart(m) = robot.kinematics() else {
            unreachable!("the hexapod is a Gough–Stewart platform")
        };
        let m = m.clone();
        (robot, m)
    }

    fn mul(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
        std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| a[i][k] * b[k][j]).sum()))
    }

    fn tr(a: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
        std::array::from_fn(|i| std::array::from_fn(|j| a[j][i]))
    }

    fn random_pose(rng: &mut hx::Rng) -> [f64; 6] {
        [
            rng.range(-0.03, 0.03),
            rng.range(-0.03, 0.03),
            rng.range(0.45, 0.55),
            rng.range(0.0, std::f64::consts::TAU),
            rng.range(0.0, 15f64.to_radians()),
            rng.range(-15f64.to_radians(), 15f64.to_radians()),
        ]
    }

    /// The box cell `centre ± half` (parameters: the six coordinates, `W = I`).
    fn box_cell(centre: [f64; 6], half: [f64; 6]) -> PoseCell<6> {
        let hull: [Interval; 6] = std::array::from_fn(|k| {
            Interval::new(centre[k] - half[k], centre[k] + half[k]).unwrap()
        });
        PoseCell {
            centre,
            e: [Interval::ZERO; 6],
            w: (0..6)
                .map(|j| std::array::from_fn(|i| Interval::point(if i == j { 1.0 } else { 0.0 })))
                .collect(),
            xi: (0..6)
                .map(|k| hull[k] - Interval::point(centre[k]))
                .collect(),
            hull,
        }
    }

    /// The hooks of the hexapod against the independent rotations (`hx::tt`, Rodrigues), to
    /// 1e-12: the position parts are the offsets themselves.
    #[test]
    fn hexapod_hooks_match_independent_rotations() {
        let (_, m) = hexapod();
        let mut rng = hx::Rng(0x5053);
        let mut n = 0;
        for _ in 0..200 {
            let p0 = random_pose(&mut rng);
            let Ok(nom) = m.nominal::<f64>(&p0.map(Real::from_f64)) else {
                continue;
            };
            let size = 10f64.powf(rng.range(-7.0, -1.0));
            let s: [f64; 6] = std::array::from_fn(|_| rng.range(-size, size));
            let r0 = hx::tt(p0[3], p0[4], p0[5]);
            let r1 = hx::tt(p0[3] + s[3], p0[4] + s[4], p0[5] + s[5]);
            let g = gibbs_of(&mul(&tr(&r0), &r1));
            let want = [s[0], s[1], s[2], g[0], g[1], g[2]];
            let got = m.pose_offset(&nom, &s).unwrap();
            assert!(
                (0..6).all(|i| (got[i] - want[i]).abs() < 1e-12),
                "{p0:?} {s:?}: {got:?} vs {want:?}"
            );
            // Over an interval offset: encloses the vertices' values.
            let sbox: [Interval; 6] =
                std::array::from_fn(|k| Interval::new(s[k].min(0.0), s[k].max(0.0)).unwrap());
            let nom_i = m.nominal::<Interval>(&p0.map(Real::from_f64)).unwrap();
            let enc = m.pose_offset(&nom_i, &sbox).unwrap();
            for v in 0..64usize {
                let sv: [f64; 6] =
                    std::array::from_fn(|k| if v >> k & 1 == 1 { s[k] } else { 0.0 });
                let r1 = hx::tt(p0[3] + sv[3], p0[4] + sv[4], p0[5] + sv[5]);
                let g = gibbs_of(&mul(&tr(&r0), &r1));
                let want = [sv[0], sv[1], sv[2], g[0], g[1], g[2]];
                assert!((0..6).all(|i| enc[i].inflate(1e-14).contains(want[i])));
            }
            let u: [f64; 6] = std::array::from_fn(|_| rng.range(-0.1, 0.1));
            let d: [f64; 6] = std::array::from_fn(|_| rng.range(-1e-3, 1e-3));
            let (ug, dg): (V3, V3) = ([u[3], u[4], u[5]], [d[3], d[4], d[5]]);
            let udg: V3 = std::array::from_fn(|i| ug[i] + dg[i]);
            let g = gibbs_of(&mul(&tr(&rot_of(&ug)), &rot_of(&udg)));
            let want = [d[0], d[1], d[2], g[0], g[1], g[2]];
            let got = m.relative_increment(&nom, &u, &d).unwrap();
            assert!((0..6).all(|i| (got[i] - want[i]).abs() < 1e-12));
            n += 1;
        }
        assert!(n > 150, "{n}");
    }

    /// The independent errors (position, tilt, torsion) at nominal pose `p` and offsets `t`.
    fn errors(h: &hx::Hexa, p: &[f64; 6], t: &[f64; 6]) -> Option<[f64; 3]> {
        let x0 = hx::pose(*p);
        let q0 = h.ik(&x0);
        let q: [f64; 6] = std::array::from_fn(|i| q0[i] + t[i]);
        Some(hx::errors(&x0, &h.dk(&q, &x0)?))
    }

    /// The second-order bound over random small cells of hexapod poses (half-widths 1e-6 to
    /// 3e-5 m and rad; positions and orientations free, or the orientation fixed: width zero)
    /// against the independent errors
    /// at 16 random vertices and 4 interior poses of the cell × the 64 corners, points on the
    /// edges and interior points of the joint box; at least half the cells proved.
    #[test]
    fn hexapod_second_order_cells_bound_dense_samples() {
        let (robot, m) = hexapod();
        let eps = robot.default_eps_n::<6>().unwrap();
        let eps_f = eps[0].iv.inf();
        let h = hx::reference();
        let mut rng = hx::Rng(0x5054);
        let pts = hx::box_points(eps_f, 1, 8, &mut rng);
        let (mut proved, mut samples) = (0, 0);
        let cases = 12;
        for case in 0..cases {
            let c = random_pose(&mut rng);
            let hp = 10f64.powf(rng.range(-6.0, -4.5));
            let ho = if case % 3 == 0 {
                0.0
            } else {
                10f64.powf(rng.range(-6.0, -4.5))
            };
            let half: [f64; 6] =
                std::array::from_fn(|k| (if k < 3 { hp } else { ho }) * rng.range(0.3, 1.0));
            let cell = box_cell(c, half);
            let b = match corner_cell_bounds(&m, &cell, &eps, m.measures()) {
                Ok(b) => b,
                Err(why) => {
                    eprintln!("cell around {c:?} (half {hp:.1e} m, {ho:.1e} rad): {why}");
                    continue;
                }
            };
            proved += 1;
            let upper: Vec<f64> = b.iter().map(|b| b.upper).collect();
            let mut poses: Vec<[f64; 6]> = (0..16)
                .map(|_| {
                    let v = (rng.unit() * 64.0) as usize;
                    std::array::from_fn(|k| c[k] + if v >> k & 1 == 1 { half[k] } else { -half[k] })
                })
                .collect();
            for _ in 0..4 {
                poses.push(std::array::from_fn(|k| {
                    c[k] + half[k] * rng.range(-1.0, 1.0)
                }));
            }
            let mut ratio = [0.0f64; 3];
            for p in &poses {
                for t in &pts {
                    let e = errors(&h, p, t).expect("independent DK in a proved cell");
                    for i in 0..3 {
                        assert!(
                            e[i] <= upper[i] * (1.0 + SLACK),
                            "measure {i} at {p:?}, t {t:?}: {:e} > second-order upper {:e}",
                            e[i],
                            upper[i]
                        );
                        ratio[i] = ratio[i].max(e[i] / upper[i]);
                    }
                    samples += 1;
                }
            }
            eprintln!(
                "cell around {c:?} (half {hp:.1e} m, {ho:.1e} rad): largest sample / bound \
                 {:.8} {:.8} {:.8}",
                ratio[0], ratio[1], ratio[2]
            );
        }
        eprintln!("hexapod: {proved}/{cases} cells proved, {samples} samples");
        assert!(
            proved * 2 >= cases,
            "too few cells proved: {proved}/{cases}"
        );
    }

    /// The second-order bound against the first-order one (the branch and bound over the cell
    /// as an interval pose) on small cells: its excess over the centre's value is less than
    /// half.
    #[test]
    fn hexapod_second_order_cells_are_tighter_than_first_order_ones() {
        let (robot, m) = hexapod();
        let eps = robot.default_eps_n::<6>().unwrap();
        let upper_of = |pose: [Real; 6]| -> Vec<f64> {
            let req = Request {
                pose,
                eps,
                options: Options {
                    rel_tol: 1e-7,
                    max_time: std::time::Duration::from_secs(60),
                    ..Options::default()
                },
                method: Method::Certify,
                edges: None,
            };
            let rep = robot.certify(&req).unwrap();
            rep.measures.iter().map(|r| r.upper.unwrap()).collect()
        };
        for (c, h) in [
            (
                [0.01, -0.02, 0.5, 0.3, 0.1, 0.05],
                [2e-6, 2e-6, 2e-6, 2e-6, 2e-6, 2e-6],
            ),
            (
                [-0.02, 0.01, 0.48, 2.0, 0.2, -0.1],
                [3e-6, 3e-6, 3e-6, 0.0, 0.0, 0.0],
            ),
        ] {
            let point = upper_of(c.map(Real::from_f64));
            let cell_pose: [Real; 6] = std::array::from_fn(|k| {
                Real::from_interval(Interval::new(c[k] - h[k], c[k] + h[k]).unwrap())
            });
            let first = upper_of(cell_pose);
            let second: Vec<f64> = corner_cell_bounds(&m, &box_cell(c, h), &eps, m.measures())
                .unwrap()
                .iter()
                .map(|b| b.upper)
                .collect();
            for i in 0..3 {
                assert!(second[i] >= point[i], "{c:?}: below the centre's value");
                let (e1, e2) = (first[i] - point[i], second[i] - point[i]);
                eprintln!("{c:?} measure {i}: excess {e2:e} (second) vs {e1:e} (first)");
                assert!(
                    e2 < 0.5 * e1,
                    "{c:?} measure {i}: excess {e2:e} vs first order {e1:e}"
                );
            }
        }
    }
}
