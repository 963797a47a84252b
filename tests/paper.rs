//! Reproduction of the planar accuracy paper (Briot & Bonev 2008, §4.1 and §4.2), with the
//! certified maxima, each pose also checked against independent dense sampling.
//!
//! Measured on the grids below (ε = 2e-4 rad for the 3-RPR, 10 µm for the 3-PRR):
//! - 3-RPR: certified at every tested point of radius 0.245 m; refused on the Type 2 circle;
//!   the maximum position error grows monotonically toward the circle; the orientation error
//!   is flat (= its value at the centre, 5.0e-4 rad at φ = 0°) in the central part and 25–31
//!   times larger at r = 0.24 m.
//! - 3-PRR, 15×15 grid ≥ 5 mm inside the triangle: position 9.90–15.90 µm (φ = 0°) and
//!   10.49–15.19 µm (φ = 10°); orientation 20.6–24.4 arcsec (φ = 0°), 17.6–22.9 arcsec
//!   (φ = 10°). The paper's "from about 11 µm to 17 µm" holds for the bulk of the workspace
//!   but not near the vertices, where the error drops below ε (9.9 µm on this grid, 6.5 µm on
//!   a 41×41 grid at (0, 0.289)), and the largest value is 15.9 µm on this grid (18.0 µm on
//!   the 41×41 grid).

// Negated comparisons are deliberate: a NaN must fail every check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod common;

use common::*;
use robacc_verify::certify::robots::Robot;
use robacc_verify::solve::bnb::Status;
use robacc_verify::{Interval, Real};

/// Checks every measure of a report against dense independent sampling (see
/// `common::check_measure`); panics with the input on failure.
fn verify_independently(rep: &robacc_verify::certify::PoseReport, s: &PlanarDd, eps: f64) {
    let e3 = [eps; 3];
    let pts = box_points(&e3, 4, 4, 16, &mut Rng(17));
    let sampled = sample_max(&pts, &|t| s.eval(t));
    for idx in 0..rep.measures.len() {
        if let Err(e) = check_measure(rep, idx, &e3, &sampled, &|t| s.eval(t)) {
            panic!("{e}");
        }
    }
}

/// `(x, y)` at radius `r` and polar angle `th` degrees, as exact doubles.
fn polar(r: f64, th: f64) -> [f64; 2] {
    [r * (th * DEG).cos(), r * (th * DEG).sin()]
}

// ------------------------------------------------------------------ 3-RPR §4.1 ---

const RPR_ANGLES: [f64; 8] = [0.0, 45.0, 90.0, 135.0, 180.0, 225.0, 270.0, 315.0];

#[test]
fn rpr_certified_on_the_studied_disk_boundary() {
    let robot = Robot::by_name("3rpr", None).unwrap();
    let eps = d("2e-4");
    for (phi, phi_dd) in [("0", Dd::ZERO), ("10", Dd::decimal_deg("10"))] {
        for th in RPR_ANGLES {
            let xy = polar(0.245, th);
            let pose = [Real::from_f64(xy[0]), Real::from_f64(xy[1]), deg(phi)];
            let rep = certify(&robot, pose, eps, 1e-9);
            for key in ["position", "orientation"] {
                let m = measure(&rep, key);
                assert_eq!(
                    m.status,
                    Status::Certified,
                    "3rpr r = 0.245 θ = {th}° φ = {phi}° {key}: {:?}",
                    m.reason
                );
            }
            let dims = [Dd::decimal("0.35"), Dd::decimal("0.10"), Dd::ZERO];
            let s =
                PlanarDd::new(PlanarKind::Rpr, dims, [Dd::f(xy[0]), Dd::f(xy[1]), phi_dd]).unwrap();
            verify_independently(&rep, &s, eps_inner(eps));
        }
    }
}

/// The Type 2 circle radius `sqrt(0.35² + 0.1² − 2·0.35·0.1·cos φ)`, enclosed exactly.
fn circle_radius(phi_deg: &str) -> Interval {
    (d("0.1225").iv + d("0.01").iv - d("0.07").iv * deg(phi_deg).iv.cos()).sqrt()
}

#[test]
fn rpr_refused_on_the_type2_circle() {
    let robot = Robot::by_name("3rpr", None).unwrap();
    let r0 = circle_radius("0");
    assert!(r0.contains(0.25) && r0.wid() < 1e-15, "{r0}");
    let r10 = circle_radius("10");
    assert!((r10.mid() - 0.2521).abs() < 1e-4, "{r10}");
    // Angles away from the Type 1 points (where A_i = B_i, also on the circle).
    for (phi, r) in [("0", r0), ("10", r10)] {
        for th in ["0", "45", "135", "180", "270"] {
            let t = deg(th).iv;
            let pose = [real_of(r * t.cos()), real_of(r * t.sin()), deg(phi)];
            let rep = robot
                .certify(&request(pose, d("2e-4"), 1e-9))
                .unwrap_or_else(|e| panic!("φ {phi} θ {th}: setup error {e}"));
            assert_eq!(rep.status, Status::NotCertified, "φ {phi}° θ {th}°");
            assert!(!rep.branch_proved);
            for m in &rep.measures {
                assert_eq!(m.status, Status::NotCertified, "φ {phi}° θ {th}° {}", m.key);
                assert!(m.upper.is_none() && m.lower.is_none() && m.witness.is_none());
                let why = m.reason.as_deref().unwrap_or("");
                assert!(
                    why.contains("singular")
                        && (why.contains("branch") || why.contains("Jacobian")),
                    "φ {phi}° θ {th}° {}: reason {why:?}",
                    m.key
                );
            }
        }
    }
}

#[test]
fn rpr_position_error_grows_toward_the_circle() {
    let robot = Robot::by_name("3rpr", None).unwrap();
    let eps = d("2e-4");
    for (phi, phi_dd) in [("0", Dd::ZERO), ("10", Dd::decimal_deg("10"))] {
        for th in [0.0, 45.0, 90.0, 180.0, 270.0] {
            let mut last = (0.0, 0.0f64);
            for r in [0.0, 0.1, 0.2, 0.24, 0.245] {
                let xy = polar(r, th);
                let pose = [Real::from_f64(xy[0]), Real::from_f64(xy[1]), deg(phi)];
                let rep = certify(&robot, pose, eps, 1e-9);
                let (l, u) = bounds(&rep, "position");
                assert!(
                    l > last.1,
                    "φ {phi}° θ {th}°: max position error at r = {r} ([{l:e}, {u:e}]) is not \
                     above its value at r = {} ({:e})",
                    last.0,
                    last.1
                );
                last = (r, u);
                let dims = [Dd::decimal("0.35"), Dd::decimal("0.10"), Dd::ZERO];
                let s = PlanarDd::new(PlanarKind::Rpr, dims, [Dd::f(xy[0]), Dd::f(xy[1]), phi_dd])
                    .unwrap();
                verify_independently(&rep, &s, eps_inner(eps));
            }
        }
    }
}

#[test]
fn rpr_near_the_circle_certificates_stay_sound() {
    // Between r = 0.245 m and the circle the library certifies some poses and refuses
    // others; whatever it certifies must survive independent sampling.
    let robot = Robot::by_name("3rpr", None).unwrap();
    let eps = d("2e-4");
    let (mut certified, mut refused) = (0, 0);
    for (phi, phi_dd) in [("0", Dd::ZERO), ("10", Dd::decimal_deg("10"))] {
        let rc = circle_radius(phi).mid();
        for th in RPR_ANGLES {
            for frac in [0.99, 0.995, 0.999] {
                let xy = polar(frac * rc, th);
                let pose = [Real::from_f64(xy[0]), Real::from_f64(xy[1]), deg(phi)];
                let rep = certify(&robot, pose, eps, 1e-9);
                if rep.status == Status::NotCertified {
                    refused += 1;
                    for m in &rep.measures {
                        assert!(m.upper.is_none(), "refused but claims {m:?}");
                    }
                    continue;
                }
                certified += 1;
                let dims = [Dd::decimal("0.35"), Dd::decimal("0.10"), Dd::ZERO];
                let s = PlanarDd::new(PlanarKind::Rpr, dims, [Dd::f(xy[0]), Dd::f(xy[1]), phi_dd])
                    .unwrap();
                verify_independently(&rep, &s, eps_inner(eps));
            }
        }
    }
    eprintln!("near the circle: {certified} certified (all verified), {refused} refused");
    assert!(certified > 0 && refused > 0);
}

#[test]
fn rpr_orientation_error_is_flat_in_the_centre_and_grows_outside() {
    let robot = Robot::by_name("3rpr", None).unwrap();
    let eps = d("2e-4");
    for phi in ["0", "10"] {
        let centre = bounds(
            &certify(&robot, [d("0"), d("0"), deg(phi)], eps, 1e-9),
            "orientation",
        );
        // Central part: the same value as at the centre (the paper's "virtually zero" plateau
        // of Figs. 10a/11a).
        for th in RPR_ANGLES {
            for r in [0.05, 0.1] {
                let xy = polar(r, th);
                let pose = [Real::from_f64(xy[0]), Real::from_f64(xy[1]), deg(phi)];
                let (_, u) = bounds(&certify(&robot, pose, eps, 1e-9), "orientation");
                assert!(
                    u <= centre.1 * 1.01,
                    "φ {phi}°: orientation {u:e} at r = {r}, θ = {th}° above the centre's {:e}",
                    centre.1
                );
            }
        }
        // Near the circle it is one to two orders of magnitude larger.
        let outer = (0..12)
            .map(|k| {
                let xy = polar(0.24, 30.0 * k as f64);
                let pose = [Real::from_f64(xy[0]), Real::from_f64(xy[1]), deg(phi)];
                bounds(&certify(&robot, pose, eps, 1e-9), "orientation").0
            })
            .fold(0.0, f64::max);
        let ratio = outer / centre.1;
        eprintln!(
            "3rpr φ = {phi}°: orientation at centre {:.4e} rad, max at r = 0.24 {outer:.4e} rad \
             (×{ratio:.1})",
            centre.1
        );
        assert!(ratio >= 20.0, "φ {phi}°: only ×{ratio}");
    }
}

// ------------------------------------------------------------------ 3-PRR §4.2 ---

/// Certified maxima over a 15×15 grid of the triangle, ≥ 5 mm inside the edges.
struct GridRange {
    points: usize,
    pos: (f64, f64),
    pos_bulk: usize,
    ori: (f64, f64),
}

fn prr_grid(phi: &str, phi_dd: Dd) -> GridRange {
    let robot = Robot::by_name("3prr", None).unwrap();
    let eps = d("1e-5");
    let n = radial();
    let half = 0.3 * 0.75f64.sqrt();
    let mut g = GridRange {
        points: 0,
        pos: (f64::INFINITY, 0.0),
        pos_bulk: 0,
        ori: (f64::INFINITY, 0.0),
    };
    for i in 0..15 {
        for j in 0..15 {
            let x = -half + 2.0 * half * i as f64 / 14.0;
            let y = -0.15 + 0.45 * j as f64 / 14.0;
            if (0..3).any(|k| n[k][0] * x + n[k][1] * y < -0.145) {
                continue;
            }
            let dims = [
                Dd::decimal("0.35"),
                Dd::decimal("0.10"),
                Dd::decimal("0.40"),
            ];
            let Ok(s) = PlanarDd::new(PlanarKind::Prr, dims, [Dd::f(x), Dd::f(y), phi_dd]) else {
                continue; // unreachable
            };
            let pose = [Real::from_f64(x), Real::from_f64(y), deg(phi)];
            let rep = certify(&robot, pose, eps, 1e-9);
            let (pl, pu) = bounds(&rep, "position");
            let (ol, ou) = bounds(&rep, "orientation");
            verify_independently(&rep, &s, eps_inner(eps));
            g.points += 1;
            g.pos = (g.pos.0.min(pl), g.pos.1.max(pu));
            g.ori = (g.ori.0.min(ol), g.ori.1.max(ou));
            if (10.5e-6..=17.5e-6).contains(&pl) && pu <= 17.5e-6 {
                g.pos_bulk += 1;
            }
        }
    }
    let arcsec = DEG / 3600.0;
    eprintln!(
        "3prr φ = {phi}°: {} grid points; position [{:.3}, {:.3}] µm ({} in [10.5, 17.5] µm); \
         orientation [{:.2}, {:.2}] arcsec",
        g.points,
        g.pos.0 * 1e6,
        g.pos.1 * 1e6,
        g.pos_bulk,
        g.ori.0 / arcsec,
        g.ori.1 / arcsec
    );
    g
}

#[test]
fn prr_errors_are_nearly_constant_over_the_triangle() {
    let arcsec = DEG / 3600.0;
    for (phi, phi_dd) in [("0", Dd::ZERO), ("10", Dd::decimal_deg("10"))] {
        let g = prr_grid(phi, phi_dd);
        assert!(g.points >= 80, "φ {phi}°: only {} grid points", g.points);
        // Measured: [9.90, 15.90] µm at φ = 0°, [10.49, 15.19] µm at φ = 10°. The paper says
        // "from about 11 µm to 17 µm": both ends are approached, but near the vertices the
        // error is below ε (a leg is close to perpendicular to its guide there).
        assert!(
            g.pos.0 >= 9.5e-6 && g.pos.1 <= 16.5e-6,
            "φ {phi}°: position range {:?}",
            g.pos
        );
        assert!(g.pos.0 < 12e-6 && g.pos.1 > 15e-6, "φ {phi}°: {:?}", g.pos);
        // The paper's range holds for the bulk of the workspace.
        assert!(
            g.pos_bulk as f64 >= 0.95 * g.points as f64,
            "φ {phi}°: only {} of {} points in [10.5, 17.5] µm",
            g.pos_bulk,
            g.points
        );
        // Orientation: "nearly constant and virtually zero": tens of arcseconds
        // (measured [20.6, 24.4] at φ = 0°, [17.6, 22.9] at φ = 10°).
        assert!(
            g.ori.0 >= 15.0 * arcsec && g.ori.1 <= 30.0 * arcsec,
            "φ {phi}°: orientation range {:?} rad",
            g.ori
        );
        assert!(
            g.ori.1 <= 1.5 * g.ori.0,
            "φ {phi}°: not nearly constant {:?}",
            g.ori
        );
    }
}
