//! The general spherical 3-RRR (`spherical-3rrr`, `model::srrr3`):
//!
//! - the Agile Eye as a design reproduces every certificate of the hand-written `agile-eye`
//!   model (status, bounds, fast-path verdicts), over a grid of poses in several working
//!   modes, the reference poses and near-singular poses;
//! - IK and DK of random designs agree with an independent float implementation
//!   (`common/spherical.rs`: rotation matrices, the IK formula, Newton on Rodrigues vectors);
//! - soundness over random designs and poses (proptest): every sampled tilt and torsion error
//!   (corners, edges, faces, interior, by the independent DK) is below the certified upper
//!   bound, and the lower bound is the independent value at its witness; poses near a leg's
//!   Type 1 singularity are refused or sound.

// Negated comparisons are deliberate: a NaN must fail every check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod common;
#[path = "common/spherical.rs"]
mod sph;

use common::{box_points, d, deg, request_with, Rng};
use proptest::prelude::*;
use robacc_verify::certify::{certify_pose, Method, PoseReport};
use robacc_verify::model::agile_eye::AgileEye;
use robacc_verify::model::srrr3::Srrr3;
use robacc_verify::model::srrr3_params::{Srrr3Leg, Srrr3Params};
use robacc_verify::model::Model;
use robacc_verify::solve::bnb::Status;
use robacc_verify::solve::problem::Problem;
use robacc_verify::Real;
use sph::{FDesign, FLeg, M3, V3};

const TAU: f64 = 2.0 * std::f64::consts::PI;

/// Relative difference, 0 for two zeros.
fn rel(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else {
        (a - b).abs() / a.abs().max(b.abs())
    }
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

fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(TAU);
    if d > TAU / 2.0 {
        d - TAU
    } else {
        d
    }
}

// ------------------------------------------------------------ the Agile Eye ---

/// The check value of MODELS.md through the independent float implementation of the
/// general family on the Agile Eye design, and the library's IK equal to it.
#[test]
fn agile_eye_design_check_value_independently() {
    let p = Srrr3Params::agile_eye();
    let fd = float_design(&p);
    let rs = sph::tt(&[
        30.0f64.to_radians(),
        20.0f64.to_radians(),
        60.0f64.to_radians(),
    ]);
    let q = fd.ik(&rs).unwrap();
    for (qi, want) in q.iter().zip([14.0019, -14.4328, -1.7808]) {
        assert!((qi.to_degrees() - want).abs() < 1e-4, "{q:?}");
    }
    let q_ref = fd.ik(&sph::tt(&[0.0, 0.0, 60.0f64.to_radians()])).unwrap();
    assert!(q_ref.iter().all(|x| x.abs() < 1e-14), "{q_ref:?}");
    let m = Srrr3::new(p).unwrap();
    let ql = m.nominal_joints(
        &m.nominal::<f64>(&[deg("30"), deg("20"), deg("60")])
            .unwrap(),
    );
    assert!(
        (0..3).all(|k| angle_diff(ql[k], q[k]).abs() < 1e-13),
        "{ql:?} {q:?}"
    );
}

/// Both reports agree: status, branch proof, nominal joints, and per measure status, lower,
/// upper and the fast-path verdict (bounds to `tol` relative).
fn same_certificate(a: &PoseReport, b: &PoseReport, what: &str, tol: f64) -> Result<f64, String> {
    let mut worst = 0.0f64;
    if a.status != b.status || a.branch_proved != b.branch_proved {
        return Err(format!(
            "{what}: status {:?}/{:?}, branch {}/{} ({:?} / {:?})",
            a.status, b.status, a.branch_proved, b.branch_proved, a.branch_reason, b.branch_reason
        ));
    }
    // The nominal joints are float estimates; within 1e-6 of the singularity curves the IK
    // is ill-conditioned (`atan2` of a vector of length ~1e-6), so 1e-9 there.
    if a.q0.len() != b.q0.len() {
        return Err(format!("{what}: q0 {:?} vs {:?}", a.q0, b.q0));
    }
    // A pose on a singularity is a not-certified report without nominal joints.
    for k in 0..a.q0.len() {
        if !(angle_diff(a.q0[k], b.q0[k]).abs() <= 1e-9) {
            return Err(format!("{what}: q0 {:?} vs {:?}", a.q0, b.q0));
        }
    }
    for (ma, mb) in a.measures.iter().zip(&b.measures) {
        if ma.status != mb.status || ma.fast_path.verdict != mb.fast_path.verdict {
            return Err(format!(
                "{what} {}: status {:?}/{:?}, verdict {:?}/{:?} ({:?} / {:?})",
                ma.key,
                ma.status,
                mb.status,
                ma.fast_path.verdict,
                mb.fast_path.verdict,
                ma.reason,
                mb.reason
            ));
        }
        for (x, y, name) in [(ma.lower, mb.lower, "lower"), (ma.upper, mb.upper, "upper")] {
            match (x, y) {
                (None, None) => {}
                (Some(x), Some(y)) => {
                    let r = rel(x, y);
                    worst = worst.max(r);
                    if !(r <= tol) {
                        return Err(format!(
                            "{what} {}: {name} {x:e} vs {y:e} (relative {r:e})",
                            ma.key
                        ));
                    }
                }
                _ => return Err(format!("{what} {}: {name} {x:?} vs {y:?}", ma.key)),
            }
        }
    }
    Ok(worst)
}

/// Poses on and near the singularity curves of the Agile Eye (`v_i = ±u_i` in frame A),
/// as T&T angles (the library's float helpers of `kin::agile_eye`).
fn near_singular_poses() -> Vec<[f64; 3]> {
    use common::kin::agile_eye as ae;
    let half = std::f64::consts::FRAC_PI_2;
    let rot = |axis: usize, a: f64| -> ae::Mat3 {
        let (sn, c) = a.sin_cos();
        match axis {
            0 => [[1.0, 0.0, 0.0], [0.0, c, -sn], [0.0, sn, c]],
            1 => ae::ry(a),
            _ => ae::rz(a),
        }
    };
    let mut out = Vec::new();
    for leg in 0..3 {
        for sign in [1.0, -1.0] {
            for about in [0.3, -0.8] {
                let base = match leg {
                    0 => rot(2, -sign * half),
                    1 => rot(0, -sign * half),
                    _ => rot(1, -sign * half),
                };
                let ra = ae::mat_mul(&rot(leg, about), &base);
                let (phi, theta, sigma) = ae::ra_to_tt(&ra);
                for (k, delta) in [(0, 0.0), (0, 1e-6), (1, -1e-4), (2, 1e-3), (1, 2e-2)] {
                    let mut tt = [phi, theta, sigma];
                    tt[k] += delta;
                    out.push(tt);
                }
            }
        }
    }
    out
}

/// Every certificate of `agile-eye` is reproduced by the Agile Eye design of the general
/// family: the reference poses, the reference configuration, a (φ, θ, σ) grid including high
/// tilts, poses on and near the singularity curves, four working modes, and the fast path
/// alone (`--method corners`) as well as both methods.
///
/// Status, branch proof, fast-path verdicts: equal. Bounds: equal to 1e-12 relative at the
/// reference poses and the grid up to θ = 55°. At high tilt (θ ≥ 70°) and near the
/// singularity curves they differ by up to ~1e-11 relative: the bounds there are ends of
/// enclosures (the lower bound is the lower end of the enclosure of the measure at the same
/// verified corner) whose widths are amplified by the conditioning, and the general model's
/// constants are enclosed through more operations (normalisations, Gram–Schmidt of the frame,
/// `sin α1` factors: a few tens of ulps against a few), so 3e-11 there.
#[test]
fn agile_eye_design_reproduces_every_agile_eye_certificate() {
    let eps = deg("0.01");
    // (pose, well conditioned)
    let mut poses: Vec<([Real; 3], bool)> = [
        ["60", "25", "45"],
        ["200", "45", "110"],
        ["30", "20", "60"],
        ["0", "0", "60"],
        ["0", "0", "0"],
    ]
    .iter()
    .map(|p| (p.map(deg), true))
    .collect();
    for phi in (0..360).step_by(40) {
        for theta in [5, 30, 55, 70, 80] {
            for sigma in [0, 60, 100] {
                let pose = [phi, theta, sigma].map(|x| Real::degrees(f64::from(x)));
                poses.push((pose, theta <= 55));
            }
        }
    }
    let singular = near_singular_poses();
    let (mut n, mut certified, mut refused_setup) = (0, 0, 0);
    let (mut worst_good, mut worst_hard) = (0.0f64, 0.0f64);
    for (m, mode) in [[1, 1, 1], [1, -1, 1], [-1, 1, 1], [-1, -1, -1]]
        .iter()
        .enumerate()
    {
        let ae = AgileEye { mode: *mode };
        let general = Srrr3::new(Srrr3Params::agile_eye_in_mode(*mode))
            .unwrap()
            .with_name("agile-eye");
        // Each mode: the reference poses, a quarter of the grid, a quarter of the poses near
        // the singularity curves (all of them over the four modes).
        let mut todo: Vec<([Real; 3], bool)> = poses[..5].to_vec();
        todo.extend(poses[5..].iter().skip(m).step_by(4).copied());
        todo.extend(
            singular
                .iter()
                .skip(m)
                .step_by(4)
                .map(|p| (p.map(Real::from_f64), false)),
        );
        for (i, (pose, good)) in todo.iter().enumerate() {
            let methods: &[Method] = if i % 3 == 0 {
                &[Method::Both, Method::Corners]
            } else {
                &[Method::Both]
            };
            for &method in methods {
                let req = request_with(*pose, eps, 1e-9, method);
                let what = format!(
                    "mode {mode:?} pose {:?} deg, {method:?}",
                    pose.map(|r| r.f.to_degrees())
                );
                let (a, b) = (certify_pose(&ae, &req), certify_pose(&general, &req));
                match (a, b) {
                    // A pose on a singularity is a not-certified report with no nominal
                    // joints (both models must agree on it: `same_certificate`).
                    (Ok(a), Ok(b)) if a.q0.is_empty() || b.q0.is_empty() => {
                        same_certificate(&a, &b, &what, 0.0).unwrap();
                        refused_setup += 1;
                    }
                    (Ok(a), Ok(b)) => {
                        n += 1;
                        certified += usize::from(a.status == Status::Certified);
                        let tol = if *good { 1e-12 } else { 3e-11 };
                        let w = same_certificate(&a, &b, &what, tol).unwrap();
                        if *good {
                            worst_good = worst_good.max(w);
                        } else {
                            worst_hard = worst_hard.max(w);
                        }
                    }
                    (Err(_), Err(_)) => refused_setup += 1,
                    (a, b) => panic!("{what}: {:?} vs {:?}", a.err(), b.err()),
                }
            }
        }
    }
    eprintln!(
        "agile-eye vs spherical-3rrr: {n} reports equal ({certified} certified; worst relative \
         difference {worst_good:e} well conditioned, {worst_hard:e} high tilt or near \
         singular), {refused_setup} refused at set-up by both"
    );
    assert!(
        n >= 150 && certified >= 100,
        "{n} reports, {certified} certified"
    );
    assert!(
        refused_setup >= 4,
        "the poses on the singularity curves were not refused"
    );
}

// ------------------------------------------------------------ random designs ---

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

/// A random rotation (from a random unit quaternion).
fn rand_rotation(rng: &mut Rng) -> M3 {
    let a = rand_unit(rng);
    let th = rng.range(0.0, TAU);
    sph::rodrigues(&a.map(|x| x * th))
}

/// A random design with a random reachable nominal pose: random frame, axes and link angles
/// in [40°, 140°]; the platform axes are built from random joint values at the pose (so the
/// pose is reachable), the mode of each leg is the IK root that gives those joints. With
/// `type1 = Some((leg, gamma))`, the platform axis of `leg` lies at angle `gamma` from the
/// plane of `u` and `w`: a pose `gamma` from that leg's Type 1 singularity.
fn random_design(rng: &mut Rng, type1: Option<(usize, f64)>) -> (Srrr3Params, [f64; 3]) {
    let f = rand_rotation(rng);
    let frame: [V3; 3] = std::array::from_fn(|j| [f[0][j], f[1][j], f[2][j]]);
    let pose = [
        rng.range(0.0, TAU),
        rng.range(0.0, 80f64.to_radians()),
        rng.range(0.0, TAU),
    ];
    let rs = sph::tt(&pose);
    let fr = sph::mul(&f, &rs);
    let mut legs: Vec<FLeg> = Vec::new();
    for i in 0..3 {
        let u = rand_unit(rng);
        let x = rand_unit(rng);
        let a1 = rng.range(40f64, 140.0).to_radians();
        let a2 = rng.range(40f64, 140.0).to_radians();
        let mut leg = FLeg {
            u,
            x,
            a1,
            a2,
            v: [0.0, 0.0, 1.0],
            mode: 1.0,
        };
        let qi = rng.range(-3.0, 3.0);
        let one = FDesign {
            frame,
            legs: [leg.clone(), leg.clone(), leg.clone()],
        };
        let w = one.w(0, qi);
        // The unit normal n ⊥ w: v = cos α2 w + sin α2 n.
        let n = match type1 {
            Some((l, gamma)) if l == i => {
                // In the plane of u and w, tilted by gamma out of it.
                let inplane = sph::unit(&sph::cross(&sph::cross(&w, &sph::unit(&u)), &w));
                let normal = sph::unit(&sph::cross(&w, &u));
                let side = if rng.unit() < 0.5 { 1.0 } else { -1.0 };
                std::array::from_fn(|j| side * gamma.cos() * inplane[j] + gamma.sin() * normal[j])
            }
            _ => sph::unit(&sph::cross(&w, &rand_unit(rng))),
        };
        let vb: V3 = std::array::from_fn(|j| a2.cos() * w[j] + a2.sin() * n[j]);
        leg.v = sph::mv(&sph::tr(&fr), &vb);
        // The mode whose root is qi.
        let mut best = (f64::INFINITY, 1.0);
        for s in [1.0, -1.0] {
            leg.mode = s;
            let d = FDesign {
                frame,
                legs: [leg.clone(), leg.clone(), leg.clone()],
            };
            if let Some(q) = d.ik(&rs) {
                let e = angle_diff(q[0], qi).abs();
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

/// The Gibbs vector of a rotation matrix (`(r32 − r23, r13 − r31, r21 − r12)/(1 + tr r)`).
fn gibbs(r: &M3) -> V3 {
    let k = 1.0 + r[0][0] + r[1][1] + r[2][2];
    [
        (r[2][1] - r[1][2]) / k,
        (r[0][2] - r[2][0]) / k,
        (r[1][0] - r[0][1]) / k,
    ]
}

/// IK and DK of random designs against the independent implementation: the library's
/// nominal joints equal the IK formula's; the independent DK at those joints returns the
/// nominal pose; at offsets in the box the library's float DK (its branch solver, Gibbs
/// vectors) equals the independent Newton's (Rodrigues vectors); round trips IK(DK(q)) = q.
#[test]
fn random_designs_ik_dk_round_trips() {
    let mut rng = Rng(0x5eed_0001);
    let mut checked = 0;
    for case in 0..60 {
        let (params, pose) = random_design(&mut rng, None);
        let fd = float_design(&params);
        let model = Srrr3::new(params.clone()).unwrap();
        let exact = pose.map(Real::from_f64);
        let rs0 = sph::tt(&pose);
        let what = format!("case {case}: {params:?} pose {pose:?}");
        let q_ind = fd
            .ik(&rs0)
            .unwrap_or_else(|| panic!("{what}: not reachable"));
        let nom = model.nominal::<f64>(&exact).unwrap();
        let q_lib = model.nominal_joints(&nom);
        for k in 0..3 {
            assert!(
                angle_diff(q_lib[k], q_ind[k]).abs() < 1e-11,
                "{what}: {q_lib:?} {q_ind:?}"
            );
        }
        // DK at the nominal joints returns the nominal pose (r = I).
        let r = fd.dk_relative(&q_ind, &rs0).unwrap();
        let g = gibbs(&r);
        assert!(g.iter().all(|x| x.abs() < 1e-12), "{what}: {g:?}");
        // Offsets: both DKs, and the round trip.
        let eps = Real::from_f64(1e-3);
        let Ok(p) = Problem::new(&model, &exact, &[eps; 3]) else {
            panic!("{what}: setup")
        };
        if p.root.is_err() {
            continue;
        }
        checked += 1;
        for j in 0..6 {
            let t: V3 = std::array::from_fn(|_| rng.range(-1e-3, 1e-3));
            let q: V3 = std::array::from_fn(|k| q_ind[k] + t[k]);
            let r = fd
                .dk_relative(&q, &rs0)
                .unwrap_or_else(|| panic!("{what}: DK at {t:?}"));
            let gi = gibbs(&r);
            let gl = p
                .solve_f(&t)
                .unwrap_or_else(|| panic!("{what}: library DK at {t:?}"));
            let scale = gi.iter().fold(0.0f64, |a, x| a.max(x.abs()));
            for k in 0..3 {
                assert!(
                    (gi[k] - gl[k]).abs() <= 1e-9 * scale + 1e-15,
                    "{what}, point {j}: independent {gi:?} vs library {gl:?}"
                );
            }
            // IK of the DK pose gives the joints back.
            let rs1 = sph::mul(&rs0, &r);
            let qb = fd.ik(&rs1).unwrap();
            for k in 0..3 {
                assert!(
                    angle_diff(qb[k], q[k]).abs() < 1e-11,
                    "{what}: {qb:?} vs {q:?}"
                );
            }
            // The library's actual pose (T&T) is the independent DK's.
            let tt = model.actual_pose(&nom, &gl);
            let rs_lib = sph::tt(&tt);
            for a in 0..3 {
                for b in 0..3 {
                    assert!((rs_lib[a][b] - rs1[a][b]).abs() < 1e-10, "{what}: {tt:?}");
                }
            }
        }
    }
    assert!(
        checked >= 40,
        "only {checked} of 60 random designs had a proved branch"
    );
}

/// Relative slack for the float rounding of the independent evaluation.
const SLACK: f64 = 1e-9;

/// Soundness of one certificate against the independent float DK: no sample above the
/// upper bound, the lower bound attained at its witness (independent value there equal to
/// it), not-certified measures claim nothing. Returns whether every measure was certified.
fn check_sound(rep: &PoseReport, fd: &FDesign, rs0: &M3, eps: f64, seed: u64) -> bool {
    let what = format!(
        "{} mode {:?} pose {:?} q0 {:?} eps {eps:e}",
        rep.robot, rep.working_mode, rep.pose, rep.q0
    );
    if rep.q0.is_empty() {
        // On a singularity: a report that claims nothing.
        assert!(
            rep.status == Status::NotCertified && rep.measures.iter().all(|m| m.upper.is_none()),
            "{what}: no nominal joints but a claim"
        );
        return false;
    }
    let q0: V3 = std::array::from_fn(|k| rep.q0[k]);
    let e3 = [eps; 3];
    let pts = box_points(&e3, 3, 4, 24, &mut Rng(seed));
    let f = |t: &V3| fd.measures(&q0, rs0, t);
    let mut all = true;
    for (idx, m) in rep.measures.iter().enumerate() {
        if m.status == Status::NotCertified {
            assert!(m.upper.is_none() && m.lower.is_none(), "{what}: {m:?}");
            all = false;
            continue;
        }
        all &= m.status == Status::Certified;
        let lower = m.lower.expect("lower");
        let upper = m.upper.unwrap_or(f64::INFINITY);
        assert!(lower <= upper, "{what} {}: {lower:e} > {upper:e}", m.key);
        for t in &pts {
            let v = f(t).unwrap_or_else(|| panic!("{what}: independent DK failed at {t:?}"))[idx];
            assert!(
                v <= upper * (1.0 + SLACK),
                "{what} {}: sampled {v:e} at {t:?} above upper {upper:e}",
                m.key
            );
        }
        let w = m.witness.as_ref().expect("witness");
        let t: V3 = std::array::from_fn(|k| w.offset[k]);
        assert!(t.iter().all(|x| x.abs() <= eps), "{what}: witness {t:?}");
        let at = f(&t).expect("DK at the witness")[idx];
        // Attained: the true value at the witness is at least `lower` (to the float rounding
        // of the independent evaluation), and `lower` is the verified value there, so close to
        // it: next to a Type 1 singularity the point enclosure is wider than the rounding
        // (seed 9681017001640374704, leg 1: 1.3e-9 relative), hence the looser second test.
        assert!(
            at >= lower * (1.0 - SLACK) && at - lower <= 1e-7 * lower,
            "{what} {}: independent {at:e} at the witness vs lower {lower:e}",
            m.key
        );
    }
    all
}

fn certify_random(seed: u64, type1: Option<(usize, f64)>, eps: f64) -> Option<bool> {
    let mut rng = Rng(seed);
    let (params, pose) = random_design(&mut rng, type1);
    let fd = float_design(&params);
    let model = Srrr3::new(params).unwrap();
    let req = request_with(
        pose.map(Real::from_f64),
        Real::from_f64(eps),
        1e-9,
        Method::Both,
    );
    // Refused at set-up (singular or unreachable within rounding): nothing claimed.
    let rep = certify_pose(&model, &req).ok()?;
    Some(check_sound(&rep, &fd, &sph::tt(&pose), eps, seed))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    /// Random designs, random reachable poses, ε in [1e-5, 1e-3] rad.
    #[test]
    fn random_designs_are_sound(seed in any::<u64>(), e in -5.0f64..-3.0) {
        certify_random(seed, None, 10f64.powf(e));
    }

    /// Poses 1e-6 to 1e-1 rad from a leg's Type 1 singularity: refused or sound.
    #[test]
    fn near_type1_poses_are_refused_or_sound(
        seed in any::<u64>(),
        leg in 0usize..3,
        g in -6.0f64..-1.0,
    ) {
        certify_random(seed, Some((leg, 10f64.powf(g))), 1.75e-4);
    }
}

/// Most random designs are certified (the property tests above would be vacuous otherwise),
/// and a pose within ε of a leg's Type 1 singularity never is.
#[test]
fn random_designs_mostly_certified_and_type1_refused() {
    let mut certified = 0;
    for seed in 0..40u64 {
        certified += usize::from(certify_random(1000 + seed, None, 1e-4) == Some(true));
    }
    assert!(
        certified >= 28,
        "only {certified} of 40 random designs certified"
    );
    for seed in 0..12u64 {
        let r = certify_random(2000 + seed, Some(((seed % 3) as usize, 1e-7)), 1e-3);
        assert_ne!(
            r,
            Some(true),
            "seed {seed}: certified across a Type 1 singularity"
        );
    }
}

/// The decimal-text frame of a design file (16 digits) gives the same certificate as the
/// exact frame, to rounding.
#[test]
fn decimal_frame_certifies_like_the_exact_frame() {
    let exact = Srrr3::new(Srrr3Params::agile_eye()).unwrap();
    let mut p = Srrr3Params::agile_eye();
    p.frame = p.frame.map(|a| a.map(|r| d(&format!("{:.16}", r.f))));
    let dec = Srrr3::new(p).unwrap();
    let req = request_with(
        [deg("60"), deg("25"), deg("45")],
        deg("0.01"),
        1e-9,
        Method::Both,
    );
    let (a, b) = (
        certify_pose(&exact, &req).unwrap(),
        certify_pose(&dec, &req).unwrap(),
    );
    same_certificate(&a, &b, "decimal frame", 1e-9).unwrap();
}

/// The reference values of the independent reference values (README, "Reference values") (50-digit maxima, computed outside
/// this project) are contained in the general model's certificates of the Agile Eye design.
#[test]
fn agile_eye_design_contains_the_reference_values() {
    let m = Srrr3::new(Srrr3Params::agile_eye()).unwrap();
    let cases = [
        (
            ["60", "25", "45"],
            3.82952832089043e-04,
            2.55722984696150e-04,
        ),
        (
            ["200", "45", "110"],
            5.07642928531927e-04,
            4.83559151195185e-04,
        ),
    ];
    for (pose, tilt, torsion) in cases {
        let req = request_with(pose.map(deg), deg("0.01"), 1e-9, Method::Both);
        let rep = certify_pose(&m, &req).unwrap();
        assert_eq!(rep.status, Status::Certified, "{pose:?}");
        for (key, value) in [("tilt", tilt), ("torsion", torsion)] {
            let r = rep.measure(key).unwrap();
            let (l, u) = (r.lower.unwrap(), r.upper.unwrap());
            assert!(
                l <= value * (1.0 + 1e-14) && u >= value * (1.0 - 1e-14),
                "{pose:?} {key}: [{l:e}, {u:e}] vs {value:e}"
            );
        }
    }
}

/// A case a random run found next to a Type 1 singularity: the verified value at the witness
/// lies 1.3e-9 (relative) below the independent value there.
#[test]
fn near_type1_witness_enclosure_wider_than_rounding() {
    certify_random(
        9681017001640374704,
        Some((1, 10f64.powf(-3.3507309243743872))),
        1.75e-4,
    );
}
