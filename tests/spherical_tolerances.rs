//! Geometric tolerances of the general spherical 3-RRR (`spherical-3rrr`, `model::srrr3`):
//!
//! - the perturbed residual `residual_src` equals the constraint `w_i'(q_i0 + t_i)·(F R_S0 r
//!   v̂_i') − cos α2_i'` of the perturbed design computed directly in floats (normalised
//!   perturbed axes, cross products, cosines of the perturbed angles; the rotation of the
//!   Gibbs vector by Rodrigues' formula), for the Agile Eye and random designs;
//! - the bounds of `certify_sources` over the actuator box × tolerances contain the tilt and
//!   torsion of dense samples of perturbed designs, by the independent forward kinematics of
//!   `common/spherical.rs`, for the Agile Eye and for random designs (with independent
//!   near-worst points that make the upper bounds' checks tight).

// Negated comparisons are deliberate: a NaN must fail every check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod common;
#[path = "common/spherical.rs"]
mod sph;

use common::{deg, Rng};
use robacc_verify::model::rotation::tt_rotation;
use robacc_verify::model::srrr3::Srrr3;
use robacc_verify::model::srrr3_params::{Srrr3Leg, Srrr3Params};
use robacc_verify::model::Model;
use robacc_verify::solve::bnb::Status;
use robacc_verify::solve::sources::{certify_sources, SourceOptions, Sources};
use robacc_verify::Real;
use sph::{FDesign, FLeg, M3, V3};

const TAU: f64 = 2.0 * std::f64::consts::PI;

fn add(a: &V3, b: &V3, s: f64) -> V3 {
    std::array::from_fn(|j| a[j] + s * b[j])
}

/// The float design of exact parameters (their estimates).
fn float_design(p: &Srrr3Params) -> FDesign {
    let f3 = |v: &[Real; 3]| v.map(|r| r.f);
    FDesign {
        frame: p.frame.each_ref().map(f3),
        legs: p.legs.each_ref().map(|l| FLeg {
            u: f3(&l.base_axis),
            x: f3(&l.zero),
            a1: l.proximal.f,
            a2: l.distal.f,
            v: f3(&l.platform_axis),
            mode: f64::from(l.mode),
        }),
    }
}

/// The orthonormal frame of a leg's base axis: `û`, `x̂ = unit(x − (x·û)û)`, `ŷ = û × x̂`.
fn base_frame(u: &V3, x: &V3) -> (V3, V3, V3) {
    let u = sph::unit(u);
    let x = sph::unit(&add(x, &u, -sph::dot(x, &u)));
    let y = sph::cross(&u, &x);
    (u, x, y)
}

/// The tangent directions of a platform axis (the module docs' rule): `e = (1, 0, 0)` unless
/// `|v̂_x| > 0.9`, then `(0, 1, 0)`; `e1 = unit(e − (e·v̂)v̂)`, `e2 = v̂ × e1`.
fn tangents(v: &V3) -> (V3, V3, V3) {
    let v = sph::unit(v);
    let e = if v[0].abs() > 0.9 {
        [0.0, 1.0, 0.0]
    } else {
        [1.0, 0.0, 0.0]
    };
    let e1 = sph::unit(&add(&e, &v, -sph::dot(&e, &v)));
    (v, e1, sph::cross(&v, &e1))
}

/// The design perturbed by `g` (per leg: base axis `(a, b)`, proximal, distal, platform axis
/// `(a, b)`), as an independent float design: `u' = û + a x̂ + b ŷ`, the zero direction `x̂`
/// (its component orthogonal to `u'` is used: the rule of the module docs), `α + Δ`,
/// `v' = unit(v̂ + a e1 + b e2)`.
fn perturbed(fd: &FDesign, g: &[f64]) -> FDesign {
    let mut out = fd.clone();
    for (i, l) in out.legs.iter_mut().enumerate() {
        let gk = &g[6 * i..6 * i + 6];
        let (u, x, y) = base_frame(&l.u, &l.x);
        l.u = sph::unit(&add(&add(&u, &x, gk[0]), &y, gk[1]));
        l.x = x;
        l.a1 += gk[2];
        l.a2 += gk[3];
        let (v, e1, e2) = tangents(&l.v);
        l.v = sph::unit(&add(&add(&v, &e1, gk[4]), &e2, gk[5]));
    }
    out
}

/// `F = [x̂_S ŷ_S ẑ_S]` (columns), the Gram–Schmidt rotation of the given frame.
fn frame_rotation(fd: &FDesign) -> M3 {
    let z = sph::unit(&fd.frame[2]);
    let x = sph::unit(&add(&fd.frame[0], &z, -sph::dot(&fd.frame[0], &z)));
    let y = sph::cross(&z, &x);
    std::array::from_fn(|i| [x[i], y[i], z[i]])
}

/// The rotation of a Gibbs vector `d`: angle `2 atan |d|` about `d/|d|` (Rodrigues).
fn gibbs_rotation(d: &V3) -> M3 {
    let n = sph::dot(d, d).sqrt();
    if n == 0.0 {
        return sph::rodrigues(&[0.0; 3]);
    }
    let th = 2.0 * n.atan();
    sph::rodrigues(&d.map(|x| x * th / n))
}

/// `w_i'(q_i0 + t_i)·(F R_S0 r v̂_i') − cos α2_i'` of the design perturbed by `g`, computed
/// directly from the perturbed vectors.
fn independent_residual(fd: &FDesign, rs0: &M3, q0: &V3, d: &V3, t: &V3, g: &[f64]) -> V3 {
    let f = frame_rotation(fd);
    let r1 = sph::mul(&sph::mul(&f, rs0), &gibbs_rotation(d));
    std::array::from_fn(|i| {
        let l = &fd.legs[i];
        let gk = &g[6 * i..6 * i + 6];
        let (u, x, y) = base_frame(&l.u, &l.x);
        let u1 = sph::unit(&add(&add(&u, &x, gk[0]), &y, gk[1]));
        let x1 = sph::unit(&add(&x, &u1, -sph::dot(&x, &u1)));
        let y1 = sph::cross(&u1, &x1);
        let (a1, a2) = (l.a1 + gk[2], l.a2 + gk[3]);
        let q = q0[i] + t[i];
        let w: V3 = std::array::from_fn(|j| {
            a1.cos() * u1[j] + a1.sin() * (q.cos() * x1[j] + q.sin() * y1[j])
        });
        let (v, e1, e2) = tangents(&l.v);
        let v1 = sph::unit(&add(&add(&v, &e1, gk[4]), &e2, gk[5]));
        sph::dot(&w, &sph::mv(&r1, &v1)) - a2.cos()
    })
}

/// A uniformly random unit vector.
fn rand_unit(rng: &mut Rng) -> V3 {
    loop {
        let v: V3 = std::array::from_fn(|_| rng.range(-1.0, 1.0));
        let n2 = sph::dot(&v, &v);
        if n2 > 0.01 && n2 <= 1.0 {
            return sph::unit(&v);
        }
    }
}

/// A random design with a reachable pose (as in `tests/spherical.rs`): random frame, axes,
/// link angles in [40°, 140°]; each platform axis is built from a random joint value at the
/// pose, the mode is the IK root that gives it.
fn random_design(rng: &mut Rng) -> (Srrr3Params, [f64; 3]) {
    let a = rand_unit(rng);
    let th = rng.range(0.0, TAU);
    let f = sph::rodrigues(&a.map(|x| x * th));
    let frame: [V3; 3] = std::array::from_fn(|j| [f[0][j], f[1][j], f[2][j]]);
    let pose = [
        rng.range(0.0, TAU),
        rng.range(0.0, 80f64.to_radians()),
        rng.range(0.0, TAU),
    ];
    let rs = sph::tt(&pose);
    let fr = sph::mul(&f, &rs);
    let mut legs: Vec<FLeg> = Vec::new();
    for _ in 0..3 {
        let mut leg = FLeg {
            u: rand_unit(rng),
            x: rand_unit(rng),
            a1: rng.range(40f64, 140.0).to_radians(),
            a2: rng.range(40f64, 140.0).to_radians(),
            v: [0.0, 0.0, 1.0],
            mode: 1.0,
        };
        let qi = rng.range(-3.0, 3.0);
        let one = |leg: &FLeg| FDesign {
            frame,
            legs: [leg.clone(), leg.clone(), leg.clone()],
        };
        let w = one(&leg).w(0, qi);
        let n = sph::unit(&sph::cross(&w, &rand_unit(rng)));
        let vb: V3 = std::array::from_fn(|j| leg.a2.cos() * w[j] + leg.a2.sin() * n[j]);
        leg.v = sph::mv(&sph::tr(&fr), &vb);
        let mut best = (f64::INFINITY, 1.0);
        for s in [1.0, -1.0] {
            leg.mode = s;
            if let Some(q) = one(&leg).ik(&rs) {
                let e = (q[0] - qi).rem_euclid(TAU);
                let e = e.min(TAU - e);
                if e < best.0 {
                    best = (e, s);
                }
            }
        }
        leg.mode = best.1;
        legs.push(leg);
    }
    let r3 = |v: &V3| v.map(Real::from_f64);
    let params = Srrr3Params {
        frame: frame.each_ref().map(r3),
        legs: std::array::from_fn(|i| {
            let l = &legs[i];
            Srrr3Leg {
                base_axis: r3(&l.u),
                zero: r3(&l.x),
                proximal: Real::from_f64(l.a1),
                distal: Real::from_f64(l.a2),
                platform_axis: r3(&l.v),
                mode: l.mode as i8,
            }
        }),
    };
    (params, pose)
}

fn vec_of<const K: usize>(rng: &mut Rng, r: f64) -> [f64; K] {
    std::array::from_fn(|_| rng.range(-r, r))
}

/// `residual_src::<f64>` equals the independent perturbed constraint within 1e-12, for the
/// Agile Eye (two poses and modes; no platform axis with `|v̂_x| > 0.9`) and random designs
/// (which cover both tangent rules); `g = 0` gives the nominal
/// constraint (near zero at `d = t = 0`).
#[test]
fn residual_src_matches_the_independent_perturbed_constraint() {
    let mut rng = Rng(0x5eed_0001);
    let mut cases: Vec<(Srrr3Params, [Real; 3])> = vec![
        (Srrr3Params::agile_eye(), [deg("30"), deg("20"), deg("60")]),
        (
            Srrr3Params::agile_eye_in_mode([1, -1, -1]),
            [deg("-40"), deg("35"), deg("10")],
        ),
    ];
    while cases.len() < 14 {
        let (p, pose) = random_design(&mut rng);
        cases.push((p, pose.map(Real::from_f64)));
    }
    let mut checked = 0;
    let mut both_rules = [false; 2];
    for (p, pose) in cases {
        let Ok(m) = Srrr3::new(p.clone()) else {
            continue;
        };
        let Ok(nom) = m.nominal::<f64>(&pose) else {
            continue;
        };
        let fd = float_design(&p);
        for l in &fd.legs {
            both_rules[usize::from(sph::unit(&l.v)[0].abs() > 0.9)] = true;
        }
        let rs0: M3 = tt_rotation::<f64>(&pose);
        let q0 = m.nominal_joints(&nom);
        let z = independent_residual(&fd, &rs0, &q0, &[0.0; 3], &[0.0; 3], &[0.0; 18]);
        assert!(z.iter().all(|v| v.abs() < 1e-13), "{z:?}");
        for trial in 0..60 {
            let scale = if trial < 30 { 1e-3 } else { 1e-5 };
            let g: [f64; 18] = vec_of(&mut rng, scale);
            let d: V3 = vec_of(&mut rng, scale);
            let t: V3 = vec_of(&mut rng, scale);
            let got = m.residual_src(&nom, &d, &t, &g);
            let want = independent_residual(&fd, &rs0, &q0, &d, &t, &g);
            for k in 0..3 {
                assert!(
                    (got[k] - want[k]).abs() < 1e-12,
                    "leg {k}: {} vs {} (g = {g:?})",
                    got[k],
                    want[k]
                );
            }
            // Each component alone (a wrong sign or axis in one component shows here).
            for j in 0..18 {
                let mut g1 = [0.0; 18];
                g1[j] = g[j];
                let got = m.residual_src(&nom, &[0.0; 3], &[0.0; 3], &g1);
                let want = independent_residual(&fd, &rs0, &q0, &[0.0; 3], &[0.0; 3], &g1);
                for k in 0..3 {
                    assert!((got[k] - want[k]).abs() < 1e-13, "g[{j}], leg {k}");
                }
            }
        }
        checked += 1;
    }
    assert!(checked >= 10, "only {checked} designs checked");
    assert!(both_rules[0], "no platform axis with |v_x| <= 0.9");
    assert!(both_rules[1], "no platform axis with |v_x| > 0.9");
}

/// The working-mode condition of the perturbed design, `−s_i ∂G_i/∂q_i`, by central
/// differences of the independent perturbed constraint.
#[test]
fn conditions_src_match_the_independent_joint_derivative() {
    let mut rng = Rng(0x5eed_0002);
    let mut checked = 0;
    while checked < 6 {
        let (p, pose) = random_design(&mut rng);
        let pose = pose.map(Real::from_f64);
        let Ok(m) = Srrr3::new(p.clone()) else {
            continue;
        };
        let Ok(nom) = m.nominal::<f64>(&pose) else {
            continue;
        };
        let fd = float_design(&p);
        let rs0: M3 = tt_rotation::<f64>(&pose);
        let q0 = m.nominal_joints(&nom);
        for _ in 0..20 {
            let g: [f64; 18] = vec_of(&mut rng, 1e-3);
            let d: V3 = vec_of(&mut rng, 1e-3);
            let t: V3 = vec_of(&mut rng, 1e-3);
            let c = m.conditions_src(&nom, &d, &t, &g);
            let h = 1e-6;
            for k in 0..3 {
                let (mut tp, mut tm) = (t, t);
                tp[k] += h;
                tm[k] -= h;
                let gp = independent_residual(&fd, &rs0, &q0, &d, &tp, &g);
                let gm = independent_residual(&fd, &rs0, &q0, &d, &tm, &g);
                let want = -fd.legs[k].mode * (gp[k] - gm[k]) / (2.0 * h);
                assert!((c[k] - want).abs() < 1e-8, "leg {k}: {} vs {want}", c[k]);
            }
        }
        checked += 1;
    }
}

/// Bounds over the actuator box × tolerances against dense independent samples: perturbed
/// designs (tolerance box corners and interior points) at joints `q0 + t` (ε box corners and
/// interior points), tilt and torsion by the independent forward kinematics.
///
/// On the branch that adds the tolerances, the solver does not yet bound tilt and torsion
/// over geometric sources (`upper: None`, "not implemented"): the test then checks only the
/// branch proof and that each missing bound says why. Once the solver's tilt/torsion support
/// (being added on main) is merged, every bound has an `upper`, and this test is expected to
/// exercise it: `upper ≥` every sample, `lower ≤ upper`.
#[test]
fn source_bounds_contain_independent_samples() {
    let model = Srrr3::new(Srrr3Params::agile_eye()).unwrap();
    let pose = [deg("30"), deg("20"), deg("60")];
    let eps_r = Real::decimal("0.0001").unwrap();
    let eps = [eps_r; 3];
    let params = model.geometric_parameters();
    // Tolerances: 2e-4 on the axis tilts, 1e-4 on the link angles; leg 3's distal exact.
    let mut within = Vec::new();
    for p in &params {
        let w = if p.kind.ends_with("axis") {
            "0.0002"
        } else {
            "0.0001"
        };
        for _ in p.components {
            within.push(Real::decimal(w).unwrap());
        }
    }
    within[6 * 2 + 3] = Real::from_f64(0.0);
    let sources = Sources::new(&eps, &params, &within, &[], &[]);
    let rep = certify_sources(&model, &pose, &sources, &SourceOptions::default()).unwrap();
    assert!(rep.branch.is_ok(), "{:?}", rep.branch);
    assert_eq!(rep.bounds.len(), 2);

    // Dense independent samples.
    let fd = float_design(model.params());
    let rs0 = sph::tt(&pose.map(|r| r.f));
    let q0 = fd.ik(&rs0).expect("reachable");
    let e = eps_r.iv.inf();
    let wg: Vec<f64> = within.iter().map(|r| r.iv.inf()).collect();
    let mut rng = Rng(0x5eed_0003);
    let mut max = [0.0f64; 2];
    for s in 0..3000 {
        let corner = s % 3 != 2;
        let pick = |rng: &mut Rng, r: f64| {
            if corner {
                if rng.unit() < 0.5 {
                    -r
                } else {
                    r
                }
            } else {
                rng.range(-r, r)
            }
        };
        let g: Vec<f64> = wg.iter().map(|&r| pick(&mut rng, r)).collect();
        let t: V3 = std::array::from_fn(|_| pick(&mut rng, e));
        let pd = perturbed(&fd, &g);
        let m = pd
            .measures(&q0, &rs0, &t)
            .expect("forward kinematics converges");
        for k in 0..2 {
            max[k] = max[k].max(m[k]);
        }
    }
    // The samples see the tolerances: well above the actuator errors alone. The bounds are
    // certified (tilt: ‖(g1, g2)‖ in the solver; torsion: |g3|).
    assert!(max[0] > 2.0 * e, "{max:?}");
    for (k, b) in rep.bounds.iter().enumerate() {
        let key = b.measure.key();
        assert_eq!(b.status, Status::Certified, "{key}: {:?}", b.reason);
        let (lo, up) = (b.lower.unwrap(), b.upper.unwrap());
        assert!(
            up >= max[k] * (1.0 - 1e-9),
            "{key}: upper {up:e} below sample {:e}",
            max[k]
        );
        assert!(lo <= up && up - lo <= 1e-3 * up, "{key}: [{lo:e}, {up:e}]");
        // The witness `e = (t, g)`, independently: it attains the lower bound.
        let w = b.witness.as_ref().unwrap();
        let t: V3 = [w[0], w[1], w[2]];
        assert!(t.iter().all(|x| x.abs() <= e), "{key}: {t:?}");
        assert!(
            w[3..].iter().zip(&wg).all(|(x, r)| x.abs() <= *r),
            "{key}: {w:?}"
        );
        let at = perturbed(&fd, &w[3..]).measures(&q0, &rs0, &t).unwrap()[k];
        assert!(
            at >= lo * (1.0 - 1e-9) && at <= up,
            "{key}: the witness gives {at:e}, bounds [{lo:e}, {up:e}]"
        );
    }
}

/// The rotation error `ω` (small-angle rotation vector of `r = R_S0ᵀR_S1`) of the design
/// perturbed by `g` at joints `q0 + t`: its `(x, y)` norm is the tilt, `|ω_z|` the torsion.
fn rotation_error(fd: &FDesign, q0: &V3, rs0: &M3, e: &[f64]) -> Option<V3> {
    let q = [q0[0] + e[0], q0[1] + e[1], q0[2] + e[2]];
    let r = perturbed(fd, &e[3..]).dk_relative(&q, rs0)?;
    Some([
        0.5 * (r[2][1] - r[1][2]),
        0.5 * (r[0][2] - r[2][0]),
        0.5 * (r[1][0] - r[0][1]),
    ])
}

/// Near-worst points of the box `|e_c| ≤ radius_c` for tilt and torsion, independently of the
/// library: the Jacobian of `ω` by central differences over each coordinate's full radius,
/// then for tilt the iteration `e ← radius·sign(J_Sᵀu)`, `u ← J_S e/‖J_S e‖` (`S = (x, y)`)
/// from several random starts, for torsion the two sign patterns of `±J_z`.
fn near_worst_box(
    fd: &FDesign,
    q0: &V3,
    rs0: &M3,
    radius: &[f64],
    rng: &mut Rng,
) -> Option<[Vec<Vec<f64>>; 2]> {
    let n = radius.len();
    let mut jac = Vec::with_capacity(n);
    for c in 0..n {
        if radius[c] == 0.0 {
            jac.push([0.0; 3]);
            continue;
        }
        let (mut p, mut m) = (vec![0.0; n], vec![0.0; n]);
        p[c] = radius[c];
        m[c] = -radius[c];
        let (wp, wm) = (
            rotation_error(fd, q0, rs0, &p)?,
            rotation_error(fd, q0, rs0, &m)?,
        );
        jac.push(std::array::from_fn(|j| (wp[j] - wm[j]) / (2.0 * radius[c])));
    }
    let signs = |u: &[f64], sel: &[usize]| -> Vec<f64> {
        (0..n)
            .map(|c| {
                let d: f64 = sel.iter().zip(u).map(|(&s, w)| w * jac[c][s]).sum();
                radius[c] * d.signum()
            })
            .collect()
    };
    let mut tilt = Vec::new();
    for _ in 0..8 {
        let mut u = vec![rng.range(-1.0, 1.0), rng.range(-1.0, 1.0)];
        let mut e = signs(&u, &[0, 1]);
        for _ in 0..30 {
            let v: Vec<f64> = [0, 1]
                .iter()
                .map(|&s| (0..n).map(|c| jac[c][s] * e[c]).sum())
                .collect();
            let nv = v[0].hypot(v[1]);
            u = v.iter().map(|x| x / nv).collect();
            e = signs(&u, &[0, 1]);
        }
        tilt.push(e);
    }
    let torsion = vec![signs(&[1.0], &[2]), signs(&[-1.0], &[2])];
    Some([tilt, torsion])
}

/// Random `spherical-3rrr` designs (random frame, axes and link angles, as for the residual
/// tests) at their random reachable poses, with tolerances on every parameter (each
/// component its own width, 2e-5..1e-4 rad) and ε = 1e-4 rad, through `certify_sources`:
/// where the branch is proved (at least half the cases), every bound is certified or says
/// why; every upper bound contains the tilt and torsion of dense independent samples (box
/// corners and interior points) and of independent near-worst points (which come within
/// the solver's gap of the maximum, so a bound a little too low fails); where certified,
/// `lower ≤ upper`, the gap is met, and the witness `e = (t, g)`, re-evaluated by the
/// independent forward kinematics of the perturbed design, gives the lower bound (within
/// 1e-9 relative: the float kinematics is good to about 1e-12, so it may exceed a tight
/// upper bound by that much).
#[test]
fn random_designs_source_bounds_contain_independent_samples() {
    let mut rng = Rng(0x5eed_0004);
    let eps_r = Real::decimal("0.0001").unwrap();
    let e = eps_r.iv.inf();
    let (mut cases, mut proved, mut certified) = (0, 0, 0);
    while cases < 8 {
        let (p, pose_f) = random_design(&mut rng);
        let pose = pose_f.map(Real::from_f64);
        let Ok(model) = Srrr3::new(p.clone()) else {
            continue;
        };
        if model.nominal::<f64>(&pose).is_err() {
            continue;
        }
        let fd = float_design(&p);
        let rs0 = sph::tt(&pose.map(|r| r.f));
        let Some(q0) = fd.ik(&rs0) else {
            continue;
        };
        cases += 1;
        let params = model.geometric_parameters();
        let mut within = Vec::new();
        for gp in &params {
            for _ in gp.components {
                let w = (rng.range(2e-5, 1e-4) * 1e7).round() / 1e7;
                within.push(Real::from_f64(w));
            }
        }
        assert_eq!(within.len(), 18);
        let sources = Sources::new(&[eps_r; 3], &params, &within, &[], &[]);
        let rep = certify_sources(&model, &pose, &sources, &SourceOptions::default()).unwrap();
        let ctx = format!("case {cases}: pose {pose_f:?}, design {p:?}");
        if let Err(why) = &rep.branch {
            eprintln!("case {cases}: branch not proved: {why}");
            continue;
        }
        proved += 1;
        assert_eq!(rep.bounds.len(), 2, "{ctx}");
        let wg: Vec<f64> = within.iter().map(|r| r.iv.inf()).collect();
        let radius: Vec<f64> = [e; 3].iter().chain(&wg).copied().collect();
        let mut max = [0.0f64; 2];
        let mut take = |m: [f64; 2]| {
            for k in 0..2 {
                max[k] = max[k].max(m[k]);
            }
        };
        for s in 0..1500 {
            let corner = s % 3 != 2;
            let x: Vec<f64> = radius
                .iter()
                .map(|&r| {
                    if corner {
                        if rng.unit() < 0.5 {
                            -r
                        } else {
                            r
                        }
                    } else {
                        rng.range(-r, r)
                    }
                })
                .collect();
            let t: V3 = [x[0], x[1], x[2]];
            let m = perturbed(&fd, &x[3..])
                .measures(&q0, &rs0, &t)
                .unwrap_or_else(|| panic!("{ctx}: forward kinematics at {x:?}"));
            take(m);
        }
        let worst = near_worst_box(&fd, &q0, &rs0, &radius, &mut rng)
            .unwrap_or_else(|| panic!("{ctx}: forward kinematics (Jacobian)"));
        for (k, pts) in worst.iter().enumerate() {
            for x in pts {
                let t: V3 = [x[0], x[1], x[2]];
                let m = perturbed(&fd, &x[3..]).measures(&q0, &rs0, &t).unwrap();
                max[k] = max[k].max(m[k]);
            }
        }
        for (k, b) in rep.bounds.iter().enumerate() {
            let key = b.measure.key();
            assert!(
                b.status == Status::Certified || b.reason.is_some(),
                "{ctx} {key}: {:?} without a reason",
                b.status
            );
            if let Some(up) = b.upper {
                assert!(
                    up >= max[k] * (1.0 - 1e-9),
                    "{ctx} {key}: upper {up:e} below sample {:e}",
                    max[k]
                );
            }
            if b.status != Status::Certified {
                continue;
            }
            certified += 1;
            let (lo, up) = (b.lower.unwrap(), b.upper.unwrap());
            assert!(
                lo <= up && up - lo <= 1e-3 * up,
                "{ctx} {key}: [{lo:e}, {up:e}]"
            );
            let w = b.witness.as_ref().unwrap();
            assert_eq!(w.len(), 21, "{ctx} {key}: {w:?}");
            assert!(
                w.iter().zip(&radius).all(|(x, r)| x.abs() <= *r),
                "{ctx} {key}: {w:?}"
            );
            let t: V3 = [w[0], w[1], w[2]];
            let at = perturbed(&fd, &w[3..]).measures(&q0, &rs0, &t).unwrap()[k];
            assert!(
                (at - lo).abs() <= 1e-9 * lo && at <= up * (1.0 + 1e-9),
                "{ctx} {key}: the witness gives {at:e}, bounds [{lo:e}, {up:e}]"
            );
            // The near-worst samples reach the certified maximum: the check above bites.
            assert!(
                max[k] >= lo * (1.0 - 2e-3),
                "{ctx} {key}: samples reach only {:e} of lower {lo:e}",
                max[k]
            );
        }
    }
    assert!(
        2 * proved >= cases,
        "only {proved} of {cases} branches proved"
    );
    assert!(
        certified >= proved,
        "only {certified} bounds certified in {proved} cases"
    );
}
