//! Soundness properties: random nominal poses (and random designs) across the studied
//! workspaces, random ε (0.2× to 5× the reference), random tolerance and method. For every
//! measure of every case:
//! - (a) no point of a dense independent sampling of the joint box (corners, edge points,
//!   face and interior points; `kin` DKs following the nominal assembly mode, polished in
//!   double-double) exceeds the certified `upper` (1e-12 relative slack);
//! - (b) `lower` is attained: the independent value at the witness matches it to 1e-9;
//! - (c) `lower ≤ upper`, and `upper − lower ≤ tol·upper` when certified;
//! - not certified: no bound is claimed.
//!
//! Plus a planted-answer property: the maximum found by an independent local optimisation
//! (golden-section coordinate search from the best sampled points) lies in `[lower, upper]`.
//!
//! Run with `--nocapture` to see how many cases each property ran and what they found.

// Negated comparisons are deliberate: a NaN must fail every check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod common;

use std::cell::RefCell;

use common::kin::agile_eye::{self as ae, WorkingMode};
use common::*;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestCaseError, TestRunner};
use robacc_verify::certify::robots::{Kinematics, Robot};
use robacc_verify::certify::{Method, PoseReport};
use robacc_verify::model::{prr3::Prr3, rpr3::Rpr3};
use robacc_verify::solve::bnb::Status;
use robacc_verify::Real;

/// A runner with a fixed seed unless `PROPTEST_RNG_SEED` is set, and no regression files.
fn runner(cases: u32) -> TestRunner {
    let mut config = Config::with_cases(cases);
    config.failure_persistence = None;
    if config.rng_seed == RngSeed::Random {
        config.rng_seed = RngSeed::Fixed(0x0bac_c5ee_d001);
    }
    TestRunner::new(config)
}

/// Counters of one property.
#[derive(Default, Debug)]
struct Tally {
    cases: usize,
    setup_refused: usize,
    measures: usize,
    certified: usize,
    budget: usize,
    not_certified: usize,
    interior_witness: usize,
    samples: usize,
    max_ratio: f64,
    reasons: Vec<String>,
}

impl Tally {
    fn print(&self, name: &str) {
        eprintln!(
            "[{name}] cases {} (setup refused {}), measures {}: certified {}, budget {}, \
             not certified {}; witnesses not at a corner {}; independent samples {}; \
             max sampled/upper {:.15}",
            self.cases,
            self.setup_refused,
            self.measures,
            self.certified,
            self.budget,
            self.not_certified,
            self.interior_witness,
            self.samples,
            self.max_ratio
        );
        for r in self.reasons.iter().take(3) {
            eprintln!("[{name}]   not certified: {r}");
        }
    }
}

const METHODS: [Method; 4] = [Method::Both, Method::Both, Method::Certify, Method::Corners];
const TOLS: [f64; 3] = [1e-9, 1e-6, 1e-3];

/// ε = reference × 0.2 × 25^u (log-uniform in [0.2, 5] × reference), an exact double.
fn eps_of(reference: f64, u: f64) -> f64 {
    reference * 0.2 * 25f64.powf(u)
}

/// Certifies one case and checks every measure against the independent sampler.
#[allow(clippy::too_many_arguments)]
fn check_case(
    robot: &Robot,
    pose: [Real; 3],
    eps: f64,
    tol: f64,
    method: Method,
    q0: ([f64; 3], f64),
    sampler: &dyn Fn(&[f64; 3]) -> Option<[f64; 2]>,
    seed: u64,
    tally: &RefCell<Tally>,
) -> Result<(), TestCaseError> {
    let eps_r = Real::from_f64(eps);
    let rep: PoseReport = match robot.certify(&request_with(pose, eps_r, tol, method)) {
        Ok(r) => r,
        Err(e) => {
            tally.borrow_mut().setup_refused += 1;
            return Err(TestCaseError::reject(format!("setup: {e}")));
        }
    };
    check_q0(&rep, &q0.0, robot.joint_is_angle()[0], q0.1).map_err(TestCaseError::fail)?;
    let e3 = [eps; 3];
    let pts = box_points(&e3, 6, 6, 40, &mut Rng(seed));
    let sampled = sample_max(&pts, sampler);
    let mut t = tally.borrow_mut();
    t.cases += 1;
    t.samples += pts.len();
    for idx in 0..rep.measures.len() {
        let c = check_measure(&rep, idx, &e3, &sampled, sampler).map_err(TestCaseError::fail)?;
        t.measures += 1;
        match c.status {
            Status::Certified => t.certified += 1,
            Status::BudgetExhausted => t.budget += 1,
            Status::NotCertified => {
                t.not_certified += 1;
                let m = &rep.measures[idx];
                t.reasons.push(format!(
                    "{} {:?} eps {eps:e} {:?}: {:?}",
                    m.key, rep.pose, method, m.reason
                ));
            }
        }
        if let Some((_, u)) = c.bounds {
            t.max_ratio = t.max_ratio.max(c.sampled / u);
            let w = rep.measures[idx].witness.as_ref().expect("witness");
            if signs(&w.offset, &e3).contains('0') {
                t.interior_witness += 1;
            }
        }
    }
    Ok(())
}

fn finish(name: &str, runner_result: Result<(), String>, tally: &RefCell<Tally>, min_cert: f64) {
    let t = tally.borrow();
    t.print(name);
    if let Err(e) = runner_result {
        panic!("[{name}] {e}");
    }
    assert!(
        t.certified as f64 >= min_cert * t.measures as f64,
        "[{name}] only {} of {} measures certified: the property is nearly vacuous",
        t.certified,
        t.measures
    );
}

/// Tolerance on the library's float `q0` estimates: the IK is ill-conditioned near an
/// Agile Eye leg singularity (`q_i` from `atan2` of arguments of size `|m_i|`).
trait Q0Tol {
    fn tol(&self) -> f64;
}
impl Q0Tol for PlanarDd {
    fn tol(&self) -> f64 {
        1e-12
    }
}
impl Q0Tol for AeDd {
    fn tol(&self) -> f64 {
        let m = self.m0.iter().fold(f64::INFINITY, |a, b| a.min(b.abs()));
        1e-12f64.max(1e-15 / m)
    }
}
fn q0_tol(s: &dyn Q0Tol) -> f64 {
    s.tol()
}

fn unit() -> std::ops::Range<f64> {
    0.0..1.0
}

// ------------------------------------------------------------------------ 3-RPR ---

fn rpr_case(
    p: [f64; 3],
    phi: (Real, Dd),
    eps: f64,
    tol: f64,
    method: Method,
    seed: u64,
    tally: &RefCell<Tally>,
) -> Result<(), TestCaseError> {
    let robot = Robot::by_name("3rpr", None).unwrap();
    let dims = [Dd::decimal("0.35"), Dd::decimal("0.10"), Dd::ZERO];
    let s = PlanarDd::new(PlanarKind::Rpr, dims, [Dd::f(p[0]), Dd::f(p[1]), phi.1])
        .map_err(TestCaseError::reject)?;
    let pose = [Real::from_f64(p[0]), Real::from_f64(p[1]), phi.0];
    check_case(
        &robot,
        pose,
        eps,
        tol,
        method,
        (s.q0f(), q0_tol(&s)),
        &|t| s.eval(t),
        seed,
        tally,
    )
}

#[test]
fn rpr_disk_at_0_and_10_degrees() {
    let tally = RefCell::new(Tally::default());
    let strat = (
        unit(),
        unit(),
        any::<bool>(),
        unit(),
        0..3usize,
        0..4usize,
        any::<u64>(),
    );
    let res = runner(160).run(&strat, |(u, v, ten, ue, it, im, seed)| {
        let r = 0.245 * u.sqrt();
        let th = 2.0 * std::f64::consts::PI * v;
        let phi = if ten {
            (deg("10"), Dd::decimal_deg("10"))
        } else {
            (d("0"), Dd::ZERO)
        };
        let p = [r * th.cos(), r * th.sin(), phi.0.f];
        rpr_case(
            p,
            phi,
            eps_of(2e-4, ue),
            TOLS[it],
            METHODS[im],
            seed,
            &tally,
        )
    });
    finish(
        "3rpr disk r<=0.245, phi 0/10",
        res.map_err(|e| e.to_string()),
        &tally,
        0.9,
    );
}

#[test]
fn rpr_rotated_platform() {
    let tally = RefCell::new(Tally::default());
    let strat = (
        unit(),
        unit(),
        -20.0..20.0f64,
        unit(),
        0..3usize,
        0..4usize,
        any::<u64>(),
    );
    let res = runner(120).run(&strat, |(u, v, phi_deg, ue, it, im, seed)| {
        let r = 0.2 * u.sqrt();
        let th = 2.0 * std::f64::consts::PI * v;
        let phi = phi_deg * DEG;
        let p = [r * th.cos(), r * th.sin(), phi];
        rpr_case(
            p,
            (Real::from_f64(phi), Dd::f(phi)),
            eps_of(2e-4, ue),
            TOLS[it],
            METHODS[im],
            seed,
            &tally,
        )
    });
    finish(
        "3rpr r<=0.2, phi in [-20,20]",
        res.map_err(|e| e.to_string()),
        &tally,
        0.9,
    );
}

#[test]
fn rpr_random_designs() {
    let tally = RefCell::new(Tally::default());
    let strat = (
        (0.8..1.2f64, 0.8..1.2f64),
        unit(),
        unit(),
        -20.0..20.0f64,
        unit(),
        0..3usize,
        0..4usize,
        any::<u64>(),
    );
    let res = runner(100).run(&strat, |((fb, fp), u, v, phi_deg, ue, it, im, seed)| {
        let (base, plat) = (0.35 * fb, 0.10 * fp);
        let phi = phi_deg * DEG;
        // Inside the Type 2 circle of this design, as the paper's 0.245 m is inside 0.25 m.
        let circle = (base * base + plat * plat - 2.0 * base * plat * phi.cos()).sqrt();
        let r = 0.97 * circle * u.sqrt();
        let th = 2.0 * std::f64::consts::PI * v;
        let p = [r * th.cos(), r * th.sin(), phi];
        let model = Rpr3::radial(Real::from_f64(base), Real::from_f64(plat));
        let robot = Robot::from_kinematics(Kinematics::Rpr3(model), "3rpr");
        let dims = [Dd::f(base), Dd::f(plat), Dd::ZERO];
        let s =
            PlanarDd::new(PlanarKind::Rpr, dims, p.map(Dd::f)).map_err(TestCaseError::reject)?;
        let pose = p.map(Real::from_f64);
        check_case(
            &robot,
            pose,
            eps_of(2e-4, ue),
            TOLS[it],
            METHODS[im],
            (s.q0f(), q0_tol(&s)),
            &|t| s.eval(t),
            seed,
            &tally,
        )
    });
    finish(
        "3rpr random designs",
        res.map_err(|e| e.to_string()),
        &tally,
        0.8,
    );
}

// ------------------------------------------------------------------------ 3-PRR ---

/// A uniform point of the triangle with vertices `R (cos a_i, sin a_i)`.
fn in_triangle(circumradius: f64, u: f64, v: f64) -> [f64; 2] {
    let (mut u, mut v) = (u, v);
    if u + v > 1.0 {
        (u, v) = (1.0 - u, 1.0 - v);
    }
    let w = 1.0 - u - v;
    let n = radial();
    [0, 1].map(|k| circumradius * (w * n[0][k] + u * n[1][k] + v * n[2][k]))
}

#[test]
fn prr_triangle_at_0_and_10_degrees() {
    let tally = RefCell::new(Tally::default());
    let strat = (
        unit(),
        unit(),
        any::<bool>(),
        unit(),
        0..3usize,
        0..4usize,
        any::<u64>(),
    );
    let res = runner(160).run(&strat, |(u, v, ten, ue, it, im, seed)| {
        // The triangle of the paper shrunk by 3 mm from every edge (inradius 0.15 − 0.003):
        // its edges are Type 1 singular at φ = 0.
        let xy = in_triangle(2.0 * 0.147, u, v);
        let phi = if ten {
            (deg("10"), Dd::decimal_deg("10"))
        } else {
            (d("0"), Dd::ZERO)
        };
        let robot = Robot::by_name("3prr", None).unwrap();
        let dims = [
            Dd::decimal("0.35"),
            Dd::decimal("0.10"),
            Dd::decimal("0.40"),
        ];
        let s = PlanarDd::new(PlanarKind::Prr, dims, [Dd::f(xy[0]), Dd::f(xy[1]), phi.1])
            .map_err(TestCaseError::reject)?;
        let pose = [Real::from_f64(xy[0]), Real::from_f64(xy[1]), phi.0];
        check_case(
            &robot,
            pose,
            eps_of(1e-5, ue),
            TOLS[it],
            METHODS[im],
            (s.q0f(), q0_tol(&s)),
            &|t| s.eval(t),
            seed,
            &tally,
        )
    });
    finish(
        "3prr triangle, phi 0/10",
        res.map_err(|e| e.to_string()),
        &tally,
        0.9,
    );
}

#[test]
fn prr_random_designs() {
    let tally = RefCell::new(Tally::default());
    let strat = (
        (0.8..1.2f64, 0.8..1.2f64, 0.8..1.2f64),
        unit(),
        unit(),
        -10.0..10.0f64,
        unit(),
        0..3usize,
        0..4usize,
        any::<u64>(),
    );
    let res = runner(100).run(&strat, |((fb, fp, fl), u, v, phi_deg, ue, it, im, seed)| {
        let (base, plat, link) = (0.35 * fb, 0.10 * fp, 0.40 * fl);
        // At φ = 0 the reachable set is the triangle n_i·P > base − plat − link.
        let inradius = link + plat - base;
        if inradius < 0.05 {
            return Err(TestCaseError::reject("design without a usable workspace"));
        }
        let xy = in_triangle(2.0 * (inradius - 0.003), u, v);
        let phi = phi_deg * DEG;
        let p = [xy[0], xy[1], phi];
        let s = PlanarDd::new(PlanarKind::Prr, [base, plat, link].map(Dd::f), p.map(Dd::f))
            .map_err(TestCaseError::reject)?;
        let stroke = [-0.26, 0.50];
        if s.q0f()
            .iter()
            .any(|&q| !(q > stroke[0] + 0.01 && q < stroke[1] - 0.01))
        {
            return Err(TestCaseError::reject("outside the stroke"));
        }
        let model = Prr3::radial(
            Real::from_f64(base),
            Real::from_f64(plat),
            Real::from_f64(link),
            Prr3::default().legs[0].stroke,
        );
        let robot = Robot::from_kinematics(Kinematics::Prr3(model), "3prr");
        check_case(
            &robot,
            p.map(Real::from_f64),
            eps_of(1e-5, ue),
            TOLS[it],
            METHODS[im],
            (s.q0f(), q0_tol(&s)),
            &|t| s.eval(t),
            seed,
            &tally,
        )
    });
    finish(
        "3prr random designs",
        res.map_err(|e| e.to_string()),
        &tally,
        0.8,
    );
}

// ------------------------------------------------------------------- Agile Eye ---

#[test]
fn agile_eye_random_orientations_and_modes() {
    let tally = RefCell::new(Tally::default());
    let strat = (
        0.0..360.0f64,
        0.0..60.0f64,
        0.0..360.0f64,
        0..8usize,
        unit(),
        0..3usize,
        0..4usize,
        any::<u64>(),
    );
    let res = runner(150).run(&strat, |(phi, theta, sigma, mode, ue, it, im, seed)| {
        let mode: WorkingMode = WorkingMode::ALL[mode];
        let tt = [phi, theta, sigma];
        let s = AeDd::degrees(tt, mode).map_err(TestCaseError::reject)?;
        if s.m0.iter().any(|m| m.abs() < 0.05) {
            return Err(TestCaseError::reject("too close to a singularity"));
        }
        let robot = Robot::by_name("agile-eye", Some(&mode.to_string())).unwrap();
        check_case(
            &robot,
            tt.map(Real::degrees),
            eps_of(0.01 * DEG, ue),
            TOLS[it],
            METHODS[im],
            (s.q0f(), q0_tol(&s)),
            &|t| s.eval(t),
            seed,
            &tally,
        )
    });
    finish(
        "agile-eye random T&T and modes",
        res.map_err(|e| e.to_string()),
        &tally,
        0.8,
    );
}

#[test]
fn rpr_between_the_studied_disk_and_the_type2_circle() {
    // Where certificates are hardest: the branch proof must fail before the singularity is
    // reached, and whatever is certified must survive the independent sampling.
    let tally = RefCell::new(Tally::default());
    let strat = (
        unit(),
        unit(),
        any::<bool>(),
        unit(),
        0..4usize,
        any::<u64>(),
    );
    let res = runner(120).run(&strat, |(u, v, ten, ue, im, seed)| {
        let (phi, phi_dd) = if ten {
            (deg("10"), Dd::decimal_deg("10"))
        } else {
            (d("0"), Dd::ZERO)
        };
        let circle = (0.1225f64 + 0.01 - 0.07 * phi.f.cos()).sqrt();
        let r = 0.245 + (circle - 0.245) * (1.0 - 10f64.powf(-4.0 * u));
        let th = 2.0 * std::f64::consts::PI * v;
        let p = [r * th.cos(), r * th.sin(), phi.f];
        rpr_case(
            p,
            (phi, phi_dd),
            eps_of(2e-4, ue),
            1e-9,
            METHODS[im],
            seed,
            &tally,
        )
    });
    finish(
        "3rpr near the Type 2 circle",
        res.map_err(|e| e.to_string()),
        &tally,
        0.0,
    );
}

/// The map's hardest nodes (issue 12): 4–6 mm inside the Type 2 circle at the map's ε
/// (2e-4 rad) and tolerance (1e-6), where the fast path proves the corners with its
/// cell-by-cell tests over many branch pieces. With `--method corners` nothing but the fast
/// path can certify, so every certified upper bound there is the fast path's own.
#[test]
fn rpr_within_6mm_of_the_circle_at_the_maps_eps() {
    let tally = RefCell::new(Tally::default());
    let exact = RefCell::new(0usize);
    let strat = (unit(), unit(), any::<bool>(), any::<bool>(), any::<u64>());
    let robot = Robot::by_name("3rpr", None).unwrap();
    let res = runner(100).run(&strat, |(u, v, ten, corners, seed)| {
        let (phi, phi_dd) = if ten {
            (deg("10"), Dd::decimal_deg("10"))
        } else {
            (d("0"), Dd::ZERO)
        };
        let circle = (0.1225f64 + 0.01 - 0.07 * phi.f.cos()).sqrt();
        let r = circle - 4e-3 - 2e-3 * u;
        let th = 2.0 * std::f64::consts::PI * v;
        let p = [r * th.cos(), r * th.sin(), phi.f];
        let method = if corners {
            Method::Corners
        } else {
            Method::Both
        };
        rpr_case(p, (phi, phi_dd), 2e-4, 1e-6, method, seed, &tally)?;
        let pose = [Real::from_f64(p[0]), Real::from_f64(p[1]), phi];
        let req = request_with(pose, Real::from_f64(2e-4), 1e-6, method);
        let rep = robot.certify(&req).unwrap();
        *exact.borrow_mut() += rep
            .measures
            .iter()
            .filter(|m| m.fast_path.verdict == robacc_verify::Agreement::CornersExact)
            .count();
        Ok(())
    });
    finish(
        "3rpr 4-6 mm inside the Type 2 circle",
        res.map_err(|e| e.to_string()),
        &tally,
        0.9,
    );
    // Most measures there are proved by the fast path (the property is about it).
    let t = tally.borrow();
    assert!(
        *exact.borrow() as f64 >= 0.8 * t.measures as f64,
        "{} of {} corners_exact",
        exact.borrow(),
        t.measures
    );
}

#[test]
fn agile_eye_near_singularity_curves() {
    let tally = RefCell::new(Tally::default());
    let strat = (
        0..3usize,
        any::<bool>(),
        -std::f64::consts::PI..std::f64::consts::PI,
        (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64),
        unit(),
        0..8usize,
        0..4usize,
        any::<u64>(),
    );
    // 50 cases by default (about 8 CPU-s), 150 in CI (`ROBACC_TEST_SCALE=3`, 22 CPU-s).
    let res = runner(scaled(50)).run(&strat, |(leg, neg, about, dir, um, mode, im, seed)| {
        // A singular orientation (v_leg = ±u_leg), rotated away by 1e-4 to 3e-2 rad.
        let sign = if neg { -1.0 } else { 1.0 };
        let half = std::f64::consts::FRAC_PI_2;
        let axis_rot = |axis: usize, a: f64| -> ae::Mat3 {
            let (sn, c) = a.sin_cos();
            match axis {
                0 => [[1.0, 0.0, 0.0], [0.0, c, -sn], [0.0, sn, c]],
                1 => ae::ry(a),
                _ => ae::rz(a),
            }
        };
        let base = axis_rot((leg + 2) % 3, -sign * half);
        let sing = ae::mat_mul(&axis_rot(leg, about), &base);
        let mag = 1e-4 * 300f64.powf(um);
        let n = (dir.0 * dir.0 + dir.1 * dir.1 + dir.2 * dir.2)
            .sqrt()
            .max(1e-9);
        let w = [dir.0 / n * mag, dir.1 / n * mag, dir.2 / n * mag];
        let small = ae::mat_mul(
            &axis_rot(0, w[0]),
            &ae::mat_mul(&axis_rot(1, w[1]), &axis_rot(2, w[2])),
        );
        let (phi, theta, sigma) = ae::ra_to_tt(&ae::mat_mul(&small, &sing));
        let tt = [phi, theta, sigma].map(|a| a / DEG);
        let mode = WorkingMode::ALL[mode];
        let s = AeDd::degrees(tt, mode).map_err(TestCaseError::reject)?;
        if s.m0.iter().any(|m| m.abs() < 1e-6) {
            return Err(TestCaseError::reject("on the curve"));
        }
        let robot = Robot::by_name("agile-eye", Some(&mode.to_string())).unwrap();
        check_case(
            &robot,
            tt.map(Real::degrees),
            0.01 * DEG,
            1e-9,
            METHODS[im],
            (s.q0f(), q0_tol(&s)),
            &|t| s.eval(t),
            seed,
            &tally,
        )
    });
    finish(
        "agile-eye near singularity curves",
        res.map_err(|e| e.to_string()),
        &tally,
        0.0,
    );
}

// ------------------------------------------------------------- planted answer ---

/// The certified interval of every measure contains the maximum found by an independent
/// local optimisation from the best sampled points.
fn planted(
    robot: &Robot,
    pose: [Real; 3],
    eps: f64,
    q0: ([f64; 3], f64),
    sampler: &dyn Fn(&[f64; 3]) -> Option<[f64; 2]>,
    seed: u64,
    tally: &RefCell<Tally>,
) -> Result<(), TestCaseError> {
    let rep = robot
        .certify(&request(pose, Real::from_f64(eps), 1e-9))
        .map_err(|e| TestCaseError::reject(e.to_string()))?;
    check_q0(&rep, &q0.0, robot.joint_is_angle()[0], q0.1).map_err(TestCaseError::fail)?;
    let e3 = [eps; 3];
    let pts = box_points(&e3, 4, 4, 24, &mut Rng(seed));
    let mut t = tally.borrow_mut();
    t.cases += 1;
    for (idx, m) in rep.measures.iter().enumerate() {
        t.measures += 1;
        if m.status != Status::Certified {
            t.not_certified += 1;
            continue;
        }
        t.certified += 1;
        let (l, u) = (m.lower.unwrap(), m.upper.unwrap());
        let f = |x: &[f64; 3]| sampler(x).map(|v| v[idx]);
        // The two best sampled points as starts.
        let mut vals: Vec<(f64, [f64; 3])> =
            pts.iter().filter_map(|x| f(x).map(|v| (v, *x))).collect();
        vals.sort_by(|a, b| b.0.total_cmp(&a.0));
        let mut best = (f64::NEG_INFINITY, [0.0; 3]);
        for (_, start) in vals.iter().take(2) {
            let r = refine_max(&f, &e3, *start);
            if r.0 > best.0 {
                best = r;
            }
        }
        t.samples += 1;
        if signs(&best.1, &e3).contains('0') {
            t.interior_witness += 1;
        }
        t.max_ratio = t.max_ratio.max(best.0 / u);
        if !(best.0 <= u * (1.0 + SAMPLER_REL) && best.0 >= l * (1.0 - 1e-9)) {
            return Err(TestCaseError::fail(format!(
                "{} {:?} {} at {:?} eps {eps:e}: refined independent maximum {:e} at {:?} \
                 not in certified [{l:e}, {u:e}] (witness {:?})",
                rep.robot,
                rep.working_mode,
                m.key,
                rep.pose,
                best.0,
                best.1,
                m.witness.as_ref().map(|w| &w.offset)
            )));
        }
    }
    Ok(())
}

#[test]
fn planted_refined_maximum_is_inside_the_certificate() {
    let tally = RefCell::new(Tally::default());
    let strat = (
        0..3usize,
        unit(),
        unit(),
        unit(),
        unit(),
        0..8usize,
        any::<u64>(),
    );
    let res = runner(45).run(&strat, |(kind, u, v, w, ue, mode, seed)| match kind {
        0 => {
            let r = 0.245 * u.sqrt();
            let th = 2.0 * std::f64::consts::PI * v;
            let phi = (w - 0.5) * 20.0 * DEG;
            let p = [r * th.cos(), r * th.sin(), phi];
            let s = PlanarDd::default_at(PlanarKind::Rpr, p).map_err(TestCaseError::reject)?;
            let robot = Robot::by_name("3rpr", None).unwrap();
            let pose = p.map(Real::from_f64);
            planted(
                &robot,
                pose,
                eps_of(2e-4, ue),
                (s.q0f(), q0_tol(&s)),
                &|t| s.eval(t),
                seed,
                &tally,
            )
        }
        1 => {
            let xy = in_triangle(0.294, u, v);
            let p = [xy[0], xy[1], w * 10.0 * DEG];
            let s = PlanarDd::default_at(PlanarKind::Prr, p).map_err(TestCaseError::reject)?;
            let robot = Robot::by_name("3prr", None).unwrap();
            let pose = p.map(Real::from_f64);
            planted(
                &robot,
                pose,
                eps_of(1e-5, ue),
                (s.q0f(), q0_tol(&s)),
                &|t| s.eval(t),
                seed,
                &tally,
            )
        }
        _ => {
            let mode = WorkingMode::ALL[mode];
            let tt = [360.0 * u, 60.0 * v, 360.0 * w];
            let s = AeDd::degrees(tt, mode).map_err(TestCaseError::reject)?;
            if s.m0.iter().any(|m| m.abs() < 0.05) {
                return Err(TestCaseError::reject("too close to a singularity"));
            }
            let robot = Robot::by_name("agile-eye", Some(&mode.to_string())).unwrap();
            let pose = tt.map(Real::degrees);
            let eps = eps_of(0.01 * DEG, ue);
            planted(
                &robot,
                pose,
                eps,
                (s.q0f(), q0_tol(&s)),
                &|t| s.eval(t),
                seed,
                &tally,
            )
        }
    });
    finish(
        "planted refined maximum",
        res.map_err(|e| e.to_string()),
        &tally,
        0.8,
    );
}

// ------------------------------------------------------- the checks can fail ---

#[test]
fn the_checks_reject_doctored_certificates() {
    // A genuine certificate passes; the same certificate with the upper bound lowered by
    // 1e-10 relative, the lower bound raised, the witness moved, or bounds claimed while not
    // certified, is rejected.
    let robot = Robot::by_name("3prr", None).unwrap();
    let pose = [d("0.1"), d("0"), deg("0")];
    let rep = certify(&robot, pose, d("1e-5"), 1e-9);
    let s = PlanarDd::prr_decimal("0.1", "0", "0");
    let e = eps_inner(d("1e-5"));
    let e3 = [e; 3];
    let pts = box_points(&e3, 4, 4, 16, &mut Rng(5));
    let sampled = sample_max(&pts, &|t| s.eval(t));
    let f = |t: &[f64; 3]| s.eval(t);
    for idx in 0..2 {
        check_measure(&rep, idx, &e3, &sampled, &f).unwrap();
        let mut bad = rep.clone();
        let u = bad.measures[idx].upper.as_mut().unwrap();
        *u *= 1.0 - 1e-10;
        assert!(check_measure(&bad, idx, &e3, &sampled, &f).is_err());
        let mut bad = rep.clone();
        *bad.measures[idx].lower.as_mut().unwrap() *= 1.0 + 1e-8;
        assert!(check_measure(&bad, idx, &e3, &sampled, &f).is_err());
        let mut bad = rep.clone();
        bad.measures[idx].witness.as_mut().unwrap().offset[0] *= -1.0;
        assert!(check_measure(&bad, idx, &e3, &sampled, &f).is_err());
        let mut bad = rep.clone();
        bad.measures[idx].status = Status::NotCertified;
        assert!(check_measure(&bad, idx, &e3, &sampled, &f).is_err());
    }
}
