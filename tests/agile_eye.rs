//! The Agile Eye (rotational-error paper): certified tilt and torsion.
//!
//! - certified at the reference configuration and at the reference poses;
//! - refused on singularity curves (`v_i = ±u_i`) and 1e-6 rad away from them;
//! - sound in every working mode against dense independent sampling
//!   (`kin::agile_eye::dk_nearest`, polished in double-double);
//! - on a coarse (φ, θ, σ) grid every certified maximum is attained at a corner of the box,
//!   checked independently (the paper reports maxima *inside* the box "most of the time").

// Negated comparisons are deliberate: a NaN must fail every check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod common;

use common::kin::agile_eye::{self as ae, Mat3, WorkingMode};
use common::*;
use robacc_verify::certify::robots::Robot;
use robacc_verify::solve::bnb::Status;
use robacc_verify::Real;

fn agile(mode: Option<&str>) -> Robot {
    Robot::by_name("agile-eye", mode).unwrap()
}

/// Dense independent check of every measure; panics with the input on failure.
fn verify(rep: &robacc_verify::certify::PoseReport, s: &AeDd, eps: f64, seed: u64) {
    let e3 = [eps; 3];
    let pts = box_points(&e3, 6, 6, 40, &mut Rng(seed));
    let sampled = sample_max(&pts, &|t| s.eval(t));
    for idx in 0..rep.measures.len() {
        if let Err(e) = check_measure(rep, idx, &e3, &sampled, &|t| s.eval(t)) {
            panic!("{e}");
        }
    }
}

#[test]
fn certified_at_the_reference_configuration() {
    let robot = agile(None);
    let eps = deg("0.01");
    let rep = certify(&robot, [deg("0"), deg("0"), deg("60")], eps, 1e-9);
    assert_eq!(rep.status, Status::Certified, "{:?}", rep.measures);
    for q in &rep.q0 {
        assert!(
            q.abs() < 1e-15,
            "q0 = {:?} at the reference configuration",
            rep.q0
        );
    }
    let s = AeDd::decimal(["0", "0", "60"], "+,+,+").unwrap();
    verify(&rep, &s, eps_inner(eps), 1);
    // First order at the isotropic reference configuration: torsion ≈ √3 ε at (±,±,±),
    // tilt ≈ √(8/3) ε at a corner with one sign flipped.
    let e = eps.f;
    let (lt, _) = bounds(&rep, "tilt");
    let (lb, _) = bounds(&rep, "torsion");
    assert!(
        (lt / (e * (8.0f64 / 3.0).sqrt()) - 1.0).abs() < 1e-3,
        "tilt {lt:e}"
    );
    assert!(
        (lb / (e * 3f64.sqrt()) - 1.0).abs() < 1e-3,
        "torsion {lb:e}"
    );
}

#[test]
fn certified_at_the_reference_poses_in_every_working_mode() {
    let eps = deg("0.01");
    let poses = [["60", "25", "45"], ["200", "45", "110"], ["30", "20", "60"]];
    for mode in WorkingMode::ALL {
        let robot = agile(Some(&mode.to_string()));
        for tt in poses {
            let s = AeDd::decimal(tt, &mode.to_string()).unwrap();
            if s.m0.iter().any(|m| m.abs() < 0.05) {
                continue;
            }
            let rep = certify(&robot, tt.map(deg), eps, 1e-9);
            assert_eq!(
                rep.status,
                Status::Certified,
                "mode {mode} T&T {tt:?}: {:?}",
                rep.measures.iter().map(|m| &m.reason).collect::<Vec<_>>()
            );
            check_q0(&rep, &s.q0f(), true, 1e-12).unwrap();
            verify(&rep, &s, eps_inner(eps), 2);
        }
    }
}

/// Rotation by `a` about base axis `axis` (0: x, 1: y, 2: z).
fn rot_axis(axis: usize, a: f64) -> Mat3 {
    let (sn, c) = a.sin_cos();
    match axis {
        0 => [[1.0, 0.0, 0.0], [0.0, c, -sn], [0.0, sn, c]],
        1 => ae::ry(a),
        _ => ae::rz(a),
    }
}

/// Orientations `R_A` on the singularity curve of leg `leg` (`v_leg = ±u_leg`): a fixed
/// rotation taking `v_leg'` to `±u_leg`, followed by any rotation about `u_leg`.
fn singular_orientation(leg: usize, sign: f64, about: f64) -> Mat3 {
    let half = std::f64::consts::FRAC_PI_2;
    // v_1' = e2 → ±e1, v_2' = e3 → ±e2, v_3' = e1 → ±e3.
    let base = match leg {
        0 => rot_axis(2, -sign * half),
        1 => rot_axis(0, -sign * half),
        _ => rot_axis(1, -sign * half),
    };
    ae::mat_mul(&rot_axis(leg, about), &base)
}

#[test]
fn singular_orientations_are_built_correctly() {
    for leg in 0..3 {
        for sign in [1.0, -1.0] {
            for about in [0.0, 0.4, -1.1] {
                let ra = singular_orientation(leg, sign, about);
                let v = ae::platform_axes(&ra)[leg];
                let mut u = [0.0; 3];
                u[leg] = sign;
                let err = (0..3).map(|k| (v[k] - u[k]).abs()).fold(0.0, f64::max);
                assert!(err < 1e-15, "leg {leg} sign {sign}: v = {v:?}");
            }
        }
    }
}

#[test]
fn refused_on_and_near_singularity_curves() {
    let eps = deg("0.01");
    let (mut cases, mut at_setup) = (0, 0);
    for leg in 0..3 {
        for sign in [1.0, -1.0] {
            for about in [0.3, 1.2, -0.8] {
                let ra = singular_orientation(leg, sign, about);
                let (phi, theta, sigma) = ae::ra_to_tt(&ra);
                for (k, delta) in [(0, 0.0), (0, 1e-6), (1, -1e-6), (2, 1e-6)] {
                    let mut tt = [phi, theta, sigma];
                    tt[k] += delta;
                    let pose = tt.map(Real::from_f64);
                    for mode in ["+,+,+", "-,+,-"] {
                        cases += 1;
                        let what = format!(
                            "leg {} v = {sign}u, about {about}, T&T {tt:?} (+{delta} on {k}), \
                             mode {mode}",
                            leg + 1
                        );
                        match agile(Some(mode)).certify(&request(pose, eps, 1e-9)) {
                            // Refused already at set-up: the pose is (within rounding) singular.
                            Err(e) => {
                                at_setup += 1;
                                assert!(
                                    e.to_string().contains("singular")
                                        || e.to_string().contains("aligned"),
                                    "{what}: {e}"
                                );
                            }
                            Ok(rep) => {
                                assert_eq!(rep.status, Status::NotCertified, "{what}");
                                for m in &rep.measures {
                                    assert_eq!(m.status, Status::NotCertified, "{what} {}", m.key);
                                    assert!(m.upper.is_none() && m.lower.is_none(), "{what}");
                                    let why = m.reason.as_deref().unwrap_or("");
                                    assert!(
                                        why.contains("singular")
                                            || why.contains("branch")
                                            || why.contains("working mode"),
                                        "{what}: reason {why:?}"
                                    );
                                }
                            }
                        }
                    }
                }
            }
        }
    }
    eprintln!("singular: {cases} cases refused ({at_setup} already at set-up)");
    assert_eq!(cases, 3 * 2 * 3 * 4 * 2);
}

#[test]
fn every_working_mode_is_sound_on_a_grid() {
    let eps = deg("0.01").f;
    let (mut certified, mut skipped, mut refused) = (0, 0, 0);
    for (n, mode) in WorkingMode::ALL.into_iter().enumerate() {
        let robot = agile(Some(&mode.to_string()));
        for phi in [0.0, 70.0, 150.0, 250.0, 320.0] {
            for theta in [10.0, 35.0, 60.0] {
                for sigma in [20.0, 100.0] {
                    let tt = [phi, theta, sigma];
                    let s = AeDd::degrees(tt, mode).unwrap();
                    if s.m0.iter().any(|m| m.abs() < 0.05) {
                        skipped += 1;
                        continue;
                    }
                    let pose = tt.map(Real::degrees);
                    let rep = certify(&robot, pose, Real::from_f64(eps), 1e-9);
                    check_q0(&rep, &s.q0f(), true, 1e-12).unwrap();
                    if rep.status == Status::NotCertified {
                        refused += 1;
                    } else {
                        certified += 1;
                    }
                    verify(&rep, &s, eps, n as u64);
                }
            }
        }
    }
    eprintln!("working modes: {certified} certified, {refused} refused, {skipped} skipped");
    assert!(certified >= 150, "only {certified} certified");
}

#[test]
fn maxima_are_at_corners_on_a_coarse_grid() {
    // The paper (§3.1): "most of the time, the maximal output errors occur when the
    // active-joint variables are inside their error intervals". Checked independently: the
    // largest error over the 8 corners (double-double DK) reaches the certified upper bound
    // to 1e-9 at every certified pose of this grid.
    let robot = agile(None);
    let eps = deg("0.01");
    let e = eps_inner(eps);
    let (mut at_corner, mut total) = (0, 0);
    for sigma in ["0", "60", "120"] {
        for phi in ["0", "45", "90", "135", "180", "225", "270", "315"] {
            for theta in ["15", "45", "75"] {
                let tt = [phi, theta, sigma];
                let Ok(s) = AeDd::decimal(tt, "+,+,+") else {
                    continue;
                };
                if s.m0.iter().any(|m| m.abs() < 0.05) {
                    continue;
                }
                let rep = certify(&robot, tt.map(deg), eps, 1e-9);
                let corners: Vec<[f64; 2]> = (0..8)
                    .map(|m| {
                        let t: [f64; 3] =
                            std::array::from_fn(|k| if m >> k & 1 == 1 { e } else { -e });
                        s.eval(&t).expect("independent DK at a corner")
                    })
                    .collect();
                for (idx, m) in rep.measures.iter().enumerate() {
                    if m.status != Status::Certified {
                        continue;
                    }
                    total += 1;
                    let best = corners.iter().map(|c| c[idx]).fold(0.0, f64::max);
                    let (l, u) = (m.lower.unwrap(), m.upper.unwrap());
                    assert!(
                        best <= u * (1.0 + SAMPLER_REL),
                        "T&T {tt:?} {}: corner value {best:e} above upper {u:e}",
                        m.key
                    );
                    if best >= u * (1.0 - 1e-9) {
                        at_corner += 1;
                    } else {
                        eprintln!(
                            "T&T {tt:?} {}: maximum inside the box: [{l:e}, {u:e}] > corners \
                             {best:e}",
                            m.key
                        );
                    }
                }
            }
        }
    }
    eprintln!("maxima at a corner: {at_corner} of {total} certified measures");
    assert!(total >= 100, "only {total} certified");
    assert_eq!(at_corner, total, "some maxima are inside the box");
}

/// Where the branch proof succeeds close to the singularity curves (high tilt, the poses of the
/// README's study at θ ≥ 65°, where the refusals are), the certificates are still sound
/// against the independent sampler: no pose is skipped here for being near a singularity.
#[test]
fn near_singular_certificates_are_sound() {
    let eps = deg("0.01").f;
    let mode = WorkingMode::ALL[0];
    let robot = agile(Some(&mode.to_string()));
    let (mut certified, mut refused) = (0, 0);
    for sigma in [0.0, 120.0] {
        for theta in [65.0, 70.0, 75.0, 80.0, 85.0] {
            for i in 0..24 {
                let tt = [15.0 * i as f64, theta, sigma];
                let Ok(s) = AeDd::degrees(tt, mode) else {
                    continue;
                };
                let rep = certify(&robot, tt.map(Real::degrees), Real::from_f64(eps), 1e-9);
                if rep.status == Status::NotCertified {
                    refused += 1;
                    continue;
                }
                certified += 1;
                verify(&rep, &s, eps, i as u64);
            }
        }
    }
    eprintln!("near-singular poses: {certified} certified, {refused} refused");
    assert!(certified >= 200, "only {certified} certified");
}
