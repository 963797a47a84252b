//! Shared helpers of the integration tests: exact inputs, requests, and the *independent*
//! samplers of the input-error box.
//!
//! The samplers use only `kin` (plain-f64 kinematics written separately from
//! the generic models: branch selection and a first solution) and the constraint equations
//! and inverse kinematics written here from the README ("The robots and their conventions") (Newton polish in
//! double-double, nominal joints in double-double); they never call the library's solver.
//! Their values are estimates accurate to about 1e-16 relative (checked against 50-digit
//! mpmath computations for the three robots).
#![allow(dead_code)]
// Negated comparisons are deliberate throughout the tests: a NaN must fail every check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use std::f64::consts::PI;

use robacc_verify::certify::{MeasureReport, Method, PoseReport, Request};
use robacc_verify::solve::bnb::{Options, Status};
pub mod kin;

use kin::{agile_eye as ae, planar};
use robacc_verify::certify::robots::Robot;
use robacc_verify::{Interval, Real};

/// Degrees to radians, for test-side floats.
pub const DEG: f64 = PI / 180.0;

/// The exact value of a decimal literal.
pub fn d(s: &str) -> Real {
    Real::decimal(s).unwrap_or_else(|| panic!("bad decimal literal {s}"))
}

/// The exact angle of a decimal literal in degrees (in radians).
pub fn deg(s: &str) -> Real {
    d(s).scaled(Real::deg())
}

/// A request for one pose, the same ε on every joint, default method (corner fast path,
/// then branch and bound).
pub fn request(pose: [Real; 3], eps: Real, rel_tol: f64) -> Request<3> {
    request_with(pose, eps, rel_tol, Method::Both)
}

/// A request for one pose with a given method.
pub fn request_with(pose: [Real; 3], eps: Real, rel_tol: f64, method: Method) -> Request<3> {
    Request {
        pose,
        eps: [eps; 3],
        options: Options {
            rel_tol,
            max_time: std::time::Duration::from_secs(5),
            ..Options::default()
        },
        method,
        edges: None,
    }
}

/// Certifies one pose; panics (with the input) if the pose cannot even be set up.
pub fn certify(robot: &Robot, pose: [Real; 3], eps: Real, rel_tol: f64) -> PoseReport {
    robot
        .certify(&request(pose, eps, rel_tol))
        .unwrap_or_else(|e| panic!("{} at {:?}: setup failed: {e}", robot.name(), pose_f(&pose)))
}

/// The float estimates of an exact pose.
pub fn pose_f(p: &[Real; 3]) -> [f64; 3] {
    p.map(|r| r.f)
}

/// The report of a measure by key (panics if absent).
pub fn measure<'a>(rep: &'a PoseReport, key: &str) -> &'a MeasureReport {
    rep.measure(key)
        .unwrap_or_else(|| panic!("report of {} has no measure {key}", rep.robot))
}

/// `(lower, upper)` of a certified measure; panics with the report otherwise.
pub fn bounds(rep: &PoseReport, key: &str) -> (f64, f64) {
    let m = measure(rep, key);
    assert_eq!(
        m.status,
        Status::Certified,
        "{} {key} at {:?}: not certified ({:?})",
        rep.robot,
        rep.pose,
        m.reason
    );
    let (Some(l), Some(u)) = (m.lower, m.upper) else {
        panic!("{} {key}: certified without bounds", rep.robot);
    };
    (l, u)
}

/// `"+-+"`: signs of witness offsets relative to ε (`0` when not at a bound).
pub fn signs(offset: &[f64], eps: &[f64]) -> String {
    offset
        .iter()
        .zip(eps)
        .map(|(t, e)| match (t / e).round() as i64 {
            1 => '+',
            -1 => '-',
            _ => '0',
        })
        .collect()
}

/// splitmix64: a tiny seeded generator for sample points.
pub struct Rng(pub u64);

impl Rng {
    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [a, b].
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        (a + (b - a) * self.unit()).clamp(a.min(b), a.max(b))
    }
}

/// The largest double not above the exact ε: points with `|t| ≤` it lie in the exact box.
pub fn eps_inner(e: Real) -> f64 {
    e.iv.inf()
}

/// Sample points of the box `|t_k| ≤ eps_k`: the 8 corners, `edge` evenly spaced points inside
/// each of the 12 edges, `face` random points on each of the 6 faces, `interior` random
/// interior points, and the centre.
pub fn box_points(
    eps: &[f64; 3],
    edge: usize,
    face: usize,
    interior: usize,
    rng: &mut Rng,
) -> Vec<[f64; 3]> {
    let mut pts = Vec::with_capacity(9 + 12 * edge + 6 * face + interior);
    let corner = |m: usize| -> [f64; 3] {
        std::array::from_fn(|k| if m >> k & 1 == 1 { eps[k] } else { -eps[k] })
    };
    for m in 0..8 {
        pts.push(corner(m));
    }
    for k in 0..3 {
        for m in 0..8 {
            if m >> k & 1 == 1 {
                continue;
            }
            let base = corner(m);
            for j in 1..=edge {
                let mut t = base;
                t[k] = -eps[k] + 2.0 * eps[k] * j as f64 / (edge + 1) as f64;
                pts.push(t);
            }
        }
    }
    for k in 0..3 {
        for s in [-1.0, 1.0] {
            for _ in 0..face {
                let mut t: [f64; 3] = std::array::from_fn(|j| rng.range(-eps[j], eps[j]));
                t[k] = s * eps[k];
                pts.push(t);
            }
        }
    }
    for _ in 0..interior {
        pts.push(std::array::from_fn(|j| rng.range(-eps[j], eps[j])));
    }
    pts.push([0.0; 3]);
    pts
}

/// The largest sampled values of two measures.
#[derive(Clone, Debug)]
pub struct Sampled {
    /// Largest value per measure.
    pub max: [f64; 2],
    /// Where (joint offsets).
    pub at: [[f64; 3]; 2],
    /// Points evaluated successfully.
    pub points: usize,
    /// Points where the independent direct kinematics failed.
    pub failures: usize,
}

/// Evaluates `f` (both measures at joint offsets `t`) at every point.
pub fn sample_max(pts: &[[f64; 3]], f: &dyn Fn(&[f64; 3]) -> Option<[f64; 2]>) -> Sampled {
    let mut s = Sampled {
        max: [f64::NEG_INFINITY; 2],
        at: [[0.0; 3]; 2],
        points: 0,
        failures: 0,
    };
    for t in pts {
        let Some(v) = f(t) else {
            s.failures += 1;
            continue;
        };
        s.points += 1;
        for (k, &vk) in v.iter().enumerate() {
            if vk > s.max[k] {
                s.max[k] = vk;
                s.at[k] = *t;
            }
        }
    }
    s
}

/// Local maximisation of `f` over the box `|t_k| ≤ eps_k` from `start`: cyclic coordinate
/// golden-section searches (each also comparing both ends of the segment), then pattern
/// moves along the last improvement, until nothing improves. An independent estimate of the
/// maximum near `start` (attained, so a lower bound of the true maximum up to rounding).
pub fn refine_max(
    f: &dyn Fn(&[f64; 3]) -> Option<f64>,
    eps: &[f64; 3],
    start: [f64; 3],
) -> (f64, [f64; 3]) {
    let val = |t: &[f64; 3]| f(t).unwrap_or(f64::NEG_INFINITY);
    let mut t = start;
    let mut best = val(&t);
    let g = (5f64.sqrt() - 1.0) / 2.0;
    for _sweep in 0..12 {
        let before = (best, t);
        for k in 0..3 {
            let base = t;
            let line = |x: f64| {
                let mut s = base;
                s[k] = x;
                val(&s)
            };
            let (mut a, mut b) = (-eps[k], eps[k]);
            let mut c = b - g * (b - a);
            let mut dd = a + g * (b - a);
            let (mut fc, mut fd) = (line(c), line(dd));
            for _ in 0..80 {
                if fc >= fd {
                    b = dd;
                    dd = c;
                    fd = fc;
                    c = b - g * (b - a);
                    fc = line(c);
                } else {
                    a = c;
                    c = dd;
                    fc = fd;
                    dd = a + g * (b - a);
                    fd = line(dd);
                }
                if b - a <= 1e-15 * eps[k] {
                    break;
                }
            }
            for x in [c, dd, -eps[k], eps[k]] {
                let v = line(x);
                if v > best {
                    best = v;
                    t[k] = x;
                }
            }
        }
        // Pattern move along the sweep's displacement (helps on diagonal ridges).
        let dir: [f64; 3] = std::array::from_fn(|k| t[k] - before.1[k]);
        for s in [1.0, 0.5, 0.25] {
            let cand: [f64; 3] =
                std::array::from_fn(|k| (t[k] + s * dir[k]).clamp(-eps[k], eps[k]));
            let v = val(&cand);
            if v > best {
                best = v;
                t = cand;
                break;
            }
        }
        if best <= before.0 * (1.0 + 1e-15) {
            break;
        }
    }
    (best, t)
}

// ------------------------------------------------------------------ evaluators ---

/// Parses a working mode such as `"+,-,+"` for the independent kinematics.
pub fn ae_mode(text: &str) -> ae::WorkingMode {
    text.parse()
        .unwrap_or_else(|_| panic!("bad working mode {text}"))
}

// ------------------------------------------ planar robots of any design (Newton) ---

/// Radial unit vectors `(cos a_i, sin a_i)`, `a_i = 90°, 210°, 330°`.
pub fn radial() -> [[f64; 2]; 3] {
    let h = 3f64.sqrt() / 2.0;
    [[0.0, 1.0], [-h, -0.5], [h, -0.5]]
}

/// Which planar architecture.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PlanarKind {
    /// 3-RPR, actuated base revolute joints.
    Rpr,
    /// 3-PRR, actuated prismatic joints.
    Prr,
}

/// A planar robot of MODELS.md with free dimensions, for the independent DK of random
/// designs: the constraint equations and their pose Jacobian, solved by Newton from the
/// nominal pose.
#[derive(Clone, Copy, Debug)]
pub struct PlanarDesign {
    /// Architecture.
    pub kind: PlanarKind,
    /// `|OA_i|`.
    pub base: f64,
    /// `|PB_i|` (3-RPR) or `|PC_i|` (3-PRR).
    pub platform: f64,
    /// `|B_i C_i|` (3-PRR only).
    pub link: f64,
}

impl PlanarDesign {
    /// Constraint residuals and their Jacobian with respect to the pose.
    pub fn residual(&self, p: &[f64; 3], q: &[f64; 3]) -> ([f64; 3], [[f64; 3]; 3]) {
        let n = radial();
        let (s, c) = p[2].sin_cos();
        let mut g = [0.0; 3];
        let mut j = [[0.0; 3]; 3];
        for i in 0..3 {
            let e = [
                self.platform * (c * n[i][0] - s * n[i][1]),
                self.platform * (s * n[i][0] + c * n[i][1]),
            ];
            let de = [-e[1], e[0]];
            match self.kind {
                PlanarKind::Rpr => {
                    let a = [self.base * n[i][0], self.base * n[i][1]];
                    let l = [p[0] + e[0] - a[0], p[1] + e[1] - a[1]];
                    let (sq, cq) = q[i].sin_cos();
                    g[i] = l[0] * sq - l[1] * cq;
                    j[i] = [sq, -cq, de[0] * sq - de[1] * cq];
                }
                PlanarKind::Prr => {
                    let tg = [n[i][1], -n[i][0]];
                    let b = [
                        self.base * n[i][0] + q[i] * tg[0],
                        self.base * n[i][1] + q[i] * tg[1],
                    ];
                    let u = [p[0] + e[0] - b[0], p[1] + e[1] - b[1]];
                    g[i] = u[0] * u[0] + u[1] * u[1] - self.link * self.link;
                    j[i] = [2.0 * u[0], 2.0 * u[1], 2.0 * (u[0] * de[0] + u[1] * de[1])];
                }
            }
        }
        (g, j)
    }

    /// Whether `(p, q)` is in the working mode of MODELS.md (3-RPR: every leg length
    /// `ρ_i > 0`; 3-PRR mode "+": `t_i · (C_i − B_i) < 0`).
    pub fn in_working_mode(&self, p: &[f64; 3], q: &[f64; 3]) -> bool {
        let n = radial();
        let (s, c) = p[2].sin_cos();
        (0..3).all(|i| {
            let e = [
                self.platform * (c * n[i][0] - s * n[i][1]),
                self.platform * (s * n[i][0] + c * n[i][1]),
            ];
            match self.kind {
                PlanarKind::Rpr => {
                    let l = [
                        p[0] + e[0] - self.base * n[i][0],
                        p[1] + e[1] - self.base * n[i][1],
                    ];
                    l[0] * q[i].cos() + l[1] * q[i].sin() > 0.0
                }
                PlanarKind::Prr => {
                    let tg = [n[i][1], -n[i][0]];
                    let b = [
                        self.base * n[i][0] + q[i] * tg[0],
                        self.base * n[i][1] + q[i] * tg[1],
                    ];
                    tg[0] * (p[0] + e[0] - b[0]) + tg[1] * (p[1] + e[1] - b[1]) < 0.0
                }
            }
        })
    }

    /// Direct kinematics by Newton from `start`; `None` if it does not converge or leaves
    /// the working mode.
    pub fn dk(&self, q: &[f64; 3], start: &[f64; 3]) -> Option<[f64; 3]> {
        let mut p = *start;
        for _ in 0..40 {
            let (g, j) = self.residual(&p, q);
            let step = solve3(&j, &g)?;
            let mut size = 0.0f64;
            for k in 0..3 {
                p[k] -= step[k];
                size = size.max(step[k].abs());
            }
            if !size.is_finite() {
                return None;
            }
            // Converged to ~1e-12 (the double-double polish does the rest; f64 steps
            // oscillate at the rounding floor).
            if size < 1e-12 {
                let (g, _) = self.residual(&p, q);
                let ok = g.iter().all(|v| v.abs() < 1e-12);
                return (ok && self.in_working_mode(&p, q)).then_some(p);
            }
        }
        None
    }
}

/// Solves `m x = r` by Gaussian elimination with partial pivoting.
/// Newton polish in double-double from a float solution `first`: `step(x)` gives the residual
/// (rounded to f64) and a float Jacobian at `x`. At most 4 steps; `None` if a step fails or the
/// polish moves by more than 1e-9 (it must stay on the branch of the float solution).
pub fn polish_dd(
    first: [f64; 3],
    step: impl Fn(&[Dd; 3]) -> ([f64; 3], [[f64; 3]; 3]),
) -> Option<[Dd; 3]> {
    let mut x = first.map(Dd::f);
    for _ in 0..4 {
        let (r, j) = step(&x);
        let d = solve3(&j, &r)?;
        for k in 0..3 {
            x[k] = x[k] - Dd::f(d[k]);
        }
        if d.iter().all(|s| s.abs() < 1e-31) {
            break;
        }
    }
    let moved = (0..3)
        .map(|k| (x[k].to_f64() - first[k]).abs())
        .fold(0.0, f64::max);
    (moved < 1e-9).then_some(x)
}

pub fn solve3(m: &[[f64; 3]; 3], r: &[f64; 3]) -> Option<[f64; 3]> {
    let mut a = [[0.0; 4]; 3];
    for i in 0..3 {
        a[i] = [m[i][0], m[i][1], m[i][2], r[i]];
    }
    for col in 0..3 {
        let piv = (col..3).max_by(|&x, &y| a[x][col].abs().total_cmp(&a[y][col].abs()))?;
        if !(a[piv][col].abs() > 1e-300) {
            return None;
        }
        a.swap(col, piv);
        let pivot_row = a[col];
        for row in a.iter_mut().skip(col + 1) {
            let f = row[col] / pivot_row[col];
            for (x, p) in row.iter_mut().zip(pivot_row.iter()).skip(col) {
                *x -= f * p;
            }
        }
    }
    let mut x = [0.0; 3];
    for i in (0..3).rev() {
        let mut s = a[i][3];
        for k in i + 1..3 {
            s -= a[i][k] * x[k];
        }
        x[i] = s / a[i][i];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

// ------------------------------------------------------ the soundness checks ---

/// What a soundness check of one measure found.
#[derive(Clone, Debug)]
pub struct Checked {
    /// The status of the measure.
    pub status: Status,
    /// Sampled maximum (independent).
    pub sampled: f64,
    /// Certified bounds, when claimed.
    pub bounds: Option<(f64, f64)>,
}

/// Relative slack allowed for the float rounding of the independent sampler.
pub const SAMPLER_REL: f64 = 1e-12;

/// Checks one measure of a report against independent samples:
/// (a) no sample exceeds `upper` (up to `SAMPLER_REL`), (b) the witness is in the box and
/// the independent value there matches `lower` to 1e-9 relative, (c) `lower ≤ upper` and,
/// when certified, `upper − lower ≤ tol·upper`; not certified: no bound claimed.
pub fn check_measure(
    rep: &PoseReport,
    idx: usize,
    eps: &[f64; 3],
    sampled: &Sampled,
    f: &dyn Fn(&[f64; 3]) -> Option<[f64; 2]>,
) -> Result<Checked, String> {
    let m = &rep.measures[idx];
    let ctx = || {
        format!(
            "{} ({:?}) {} at pose {:?}, eps {:?}, q0 {:?}",
            rep.robot, rep.working_mode, m.key, rep.pose, rep.eps_per_joint, rep.q0
        )
    };
    let sampled_max = sampled.max[idx];
    if m.status == Status::NotCertified {
        if m.upper.is_some() || m.lower.is_some() || m.witness.is_some() {
            return Err(format!("{}: not certified but claims bounds {m:?}", ctx()));
        }
        return Ok(Checked {
            status: m.status,
            sampled: sampled_max,
            bounds: None,
        });
    }
    let lower = m
        .lower
        .ok_or_else(|| format!("{}: no lower bound", ctx()))?;
    let upper = match (m.status, m.upper) {
        (_, Some(u)) => u,
        (Status::Certified, None) => return Err(format!("{}: certified without upper", ctx())),
        (_, None) => f64::INFINITY,
    };
    if sampled.failures > 0 {
        return Err(format!(
            "{}: the independent DK failed at {} of {} points of a box the library proved \
             free of singularities",
            ctx(),
            sampled.failures,
            sampled.failures + sampled.points
        ));
    }
    // (a)
    if sampled_max > upper * (1.0 + SAMPLER_REL) {
        return Err(format!(
            "{}: sampled {sampled_max:e} at offsets {:?} exceeds certified upper {upper:e} \
             (excess {:e} relative)",
            ctx(),
            sampled.at[idx],
            sampled_max / upper - 1.0
        ));
    }
    // (b)
    let w = m
        .witness
        .as_ref()
        .ok_or_else(|| format!("{}: no witness", ctx()))?;
    let t: [f64; 3] = std::array::from_fn(|k| w.offset[k]);
    for k in 0..3 {
        if !(t[k].abs() <= eps[k]) {
            return Err(format!("{}: witness {t:?} outside the box {eps:?}", ctx()));
        }
    }
    let at_w =
        f(&t).ok_or_else(|| format!("{}: independent DK failed at witness {t:?}", ctx()))?[idx];
    if !((at_w - lower).abs() <= 1e-9 * lower && at_w >= lower * (1.0 - 1e-9)) {
        return Err(format!(
            "{}: independent value {at_w:e} at witness {t:?} does not match lower {lower:e} \
             (relative {:e})",
            ctx(),
            at_w / lower - 1.0
        ));
    }
    // (c)
    if !(lower <= upper) {
        return Err(format!("{}: lower {lower:e} > upper {upper:e}", ctx()));
    }
    if m.status == Status::Certified && !(upper - lower <= rep.rel_tol * upper) {
        return Err(format!(
            "{}: certified gap {:e} exceeds tol {} · upper {upper:e}",
            ctx(),
            upper - lower,
            rep.rel_tol
        ));
    }
    Ok(Checked {
        status: m.status,
        sampled: sampled_max,
        bounds: m.upper.map(|u| (lower, u)),
    })
}

/// Angle difference modulo 2π, in (−π, π].
pub fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(2.0 * PI);
    if d > PI {
        d - 2.0 * PI
    } else {
        d
    }
}

/// Checks that the library's nominal joints (float estimates) equal independent ones to
/// `tol` (angles modulo 2π).
pub fn check_q0(rep: &PoseReport, q0: &[f64; 3], angles: bool, tol: f64) -> Result<(), String> {
    for k in 0..3 {
        let diff = if angles {
            angle_diff(rep.q0[k], q0[k])
        } else {
            rep.q0[k] - q0[k]
        };
        if !(diff.abs() <= tol) {
            return Err(format!(
                "{} at {:?}: library q0 {:?} differs from independent IK {q0:?}",
                rep.robot, rep.pose, rep.q0
            ));
        }
    }
    Ok(())
}

/// An exact real enclosed by `iv` (for poses on curves with irrational coordinates).
pub fn real_of(iv: Interval) -> Real {
    Real::from_interval(iv)
}

// ------------------------------------------------------------ double-double ---

/// Double-double arithmetic (about 32 significant digits) for the high-accuracy samplers:
/// the f64 kinematics of `kin` select the branch and give a first solution, which is then
/// polished by Newton steps whose residuals are evaluated in double-double, from nominal
/// joints also computed in double-double. Without this, the samplers' own rounding (up to
/// ~1e-10 relative for the f64 DKs, and ~1e-12 from rounding `q0` to f64) would exceed the
/// 1e-12 relative slack of the soundness checks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dd {
    /// Leading part.
    pub hi: f64,
    /// Trailing part, `|lo| ≤ ulp(hi)/2`.
    pub lo: f64,
}

fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

fn quick_two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    (s, b - (s - a))
}

impl Dd {
    /// Zero.
    pub const ZERO: Dd = Dd { hi: 0.0, lo: 0.0 };
    /// π.
    pub const PI: Dd = Dd {
        hi: std::f64::consts::PI,
        lo: 1.224_646_799_147_353_2e-16,
    };
    /// π/2.
    pub const HALF_PI: Dd = Dd {
        hi: std::f64::consts::FRAC_PI_2,
        lo: 6.123_233_995_736_766e-17,
    };

    /// The exact double `x`.
    pub fn f(x: f64) -> Dd {
        Dd { hi: x, lo: 0.0 }
    }
    /// Rounded to a double.
    pub fn to_f64(self) -> f64 {
        self.hi + self.lo
    }
    /// A decimal literal such as `"0.35"`, `"-0.05"`, `"2e-4"` (to ~1e-32 relative).
    pub fn decimal(s: &str) -> Dd {
        let s = s.trim();
        let (mant, exp) = match s.find(['e', 'E']) {
            Some(i) => (&s[..i], s[i + 1..].parse::<i32>().expect("exponent")),
            None => (s, 0),
        };
        let (neg, mant) = match mant.strip_prefix('-') {
            Some(m) => (true, m),
            None => (false, mant.strip_prefix('+').unwrap_or(mant)),
        };
        let (int, frac) = mant.split_once('.').unwrap_or((mant, ""));
        let digits = format!("{int}{frac}");
        assert!(digits.len() <= 15, "decimal {s} has too many digits");
        let n: u64 = if digits.is_empty() {
            0
        } else {
            digits.parse().expect("digits")
        };
        let e10 = exp - frac.len() as i32;
        let mut p = Dd::f(1.0);
        for _ in 0..e10.unsigned_abs() {
            p = p * 10.0;
        }
        let v = if e10 >= 0 {
            Dd::f(n as f64) * p
        } else {
            Dd::f(n as f64) / p
        };
        if neg {
            -v
        } else {
            v
        }
    }
    /// A decimal literal in degrees, in radians (as `Real::decimal(s).scaled(Real::deg())`).
    pub fn decimal_deg(s: &str) -> Dd {
        Dd::decimal(s) * Dd::PI / 180.0
    }
    /// `x²`.
    pub fn sqr(self) -> Dd {
        self * self
    }
    /// `√x` (one Newton correction of the f64 root).
    pub fn sqrt(self) -> Dd {
        if self.hi <= 0.0 {
            return Dd::ZERO;
        }
        let s = self.hi.sqrt();
        let r = (self - Dd::f(s) * s) / (2.0 * s);
        let (h, l) = two_sum(s, r.hi);
        Dd { hi: h, lo: l }.renorm(r.lo)
    }
    fn renorm(self, extra: f64) -> Dd {
        let (h, l) = quick_two_sum(self.hi, self.lo + extra);
        Dd { hi: h, lo: l }
    }
    /// `(sin x, cos x)`, reduced by multiples of π/2 (valid for |x| up to ~1e3).
    pub fn sin_cos(self) -> (Dd, Dd) {
        let k = (self.hi / std::f64::consts::FRAC_PI_2).round();
        let r = self - Dd::HALF_PI * k;
        // Taylor series; |r| ≤ π/4 + tiny.
        let r2 = r.sqr();
        let mut term = r;
        let mut s = r;
        let mut n = 1.0;
        for _ in 0..14 {
            term = -(term * r2) / ((n + 1.0) * (n + 2.0));
            n += 2.0;
            s = s + term;
        }
        let mut term = Dd::f(1.0);
        let mut c = Dd::f(1.0);
        let mut n = 0.0;
        for _ in 0..14 {
            term = -(term * r2) / ((n + 1.0) * (n + 2.0));
            n += 2.0;
            c = c + term;
        }
        match (k as i64).rem_euclid(4) {
            0 => (s, c),
            1 => (c, -s),
            2 => (-s, -c),
            _ => (-c, s),
        }
    }
    /// `atan2(y, x)` (one correction of the f64 value).
    pub fn atan2(y: Dd, x: Dd) -> Dd {
        let t0 = Dd::f(y.hi.atan2(x.hi));
        let (s, c) = t0.sin_cos();
        let num = y * c - x * s;
        let den = x * c + y * s;
        let d = num / den;
        // atan(d) = d − d³/3 + …, |d| ~ 1e-16.
        t0 + d - d * d.sqr() / 3.0
    }
}

impl std::ops::Add for Dd {
    type Output = Dd;
    fn add(self, b: Dd) -> Dd {
        let (s, e) = two_sum(self.hi, b.hi);
        let (t, f) = two_sum(self.lo, b.lo);
        let (s, e) = quick_two_sum(s, e + t);
        let (h, l) = quick_two_sum(s, e + f);
        Dd { hi: h, lo: l }
    }
}
impl std::ops::Neg for Dd {
    type Output = Dd;
    fn neg(self) -> Dd {
        Dd {
            hi: -self.hi,
            lo: -self.lo,
        }
    }
}
impl std::ops::Sub for Dd {
    type Output = Dd;
    fn sub(self, b: Dd) -> Dd {
        self + (-b)
    }
}
impl std::ops::Mul for Dd {
    type Output = Dd;
    fn mul(self, b: Dd) -> Dd {
        let p = self.hi * b.hi;
        let e = self.hi.mul_add(b.hi, -p);
        let e = e + (self.hi * b.lo + self.lo * b.hi);
        let (h, l) = quick_two_sum(p, e);
        Dd { hi: h, lo: l }
    }
}
impl std::ops::Mul<f64> for Dd {
    type Output = Dd;
    fn mul(self, b: f64) -> Dd {
        self * Dd::f(b)
    }
}
impl std::ops::Div for Dd {
    type Output = Dd;
    fn div(self, b: Dd) -> Dd {
        let q1 = self.hi / b.hi;
        let r = self - b * q1;
        let q2 = r.hi / b.hi;
        let r = r - b * q2;
        let q3 = r.hi / b.hi;
        let (h, l) = quick_two_sum(q1, q2);
        Dd { hi: h, lo: l } + Dd::f(q3)
    }
}
impl std::ops::Div<f64> for Dd {
    type Output = Dd;
    fn div(self, b: f64) -> Dd {
        self / Dd::f(b)
    }
}
impl std::ops::Add<f64> for Dd {
    type Output = Dd;
    fn add(self, b: f64) -> Dd {
        self + Dd::f(b)
    }
}

/// Radial unit vectors in double-double.
pub fn radial_dd() -> [[Dd; 2]; 3] {
    let h = Dd::f(3.0).sqrt() / 2.0;
    let half = Dd::f(0.5);
    [[Dd::ZERO, Dd::f(1.0)], [-h, -half], [h, -half]]
}

/// A planar robot of MODELS.md in double-double, with nominal pose and joints (the IK of
/// MODELS.md evaluated in double-double), for high-accuracy independent sampling.
#[derive(Clone, Debug)]
pub struct PlanarDd {
    /// Architecture.
    pub kind: PlanarKind,
    /// `|OA_i|`.
    pub base: Dd,
    /// `|PB_i|` or `|PC_i|`.
    pub platform: Dd,
    /// `|B_i C_i|` (3-PRR).
    pub link: Dd,
    /// Nominal pose.
    pub p0: [Dd; 3],
    /// Nominal joints.
    pub q0: [Dd; 3],
    /// The same design in f64 (Jacobians, first DK of random designs).
    pub design: PlanarDesign,
}

impl PlanarDd {
    /// The design and nominal pose; `Err` when the IK has no solution.
    pub fn new(kind: PlanarKind, dims: [Dd; 3], p0: [Dd; 3]) -> Result<Self, String> {
        let [base, platform, link] = dims;
        let n = radial_dd();
        let (s, c) = p0[2].sin_cos();
        let mut q0 = [Dd::ZERO; 3];
        for i in 0..3 {
            let e = [
                platform * (c * n[i][0] - s * n[i][1]),
                platform * (s * n[i][0] + c * n[i][1]),
            ];
            let d = [p0[0] + e[0] - base * n[i][0], p0[1] + e[1] - base * n[i][1]];
            q0[i] = match kind {
                PlanarKind::Rpr => {
                    if d[0].hi.hypot(d[1].hi) < 1e-9 {
                        return Err(format!("Type 1 singularity at leg {}", i + 1));
                    }
                    Dd::atan2(d[1], d[0])
                }
                PlanarKind::Prr => {
                    let nd = n[i][0] * d[0] + n[i][1] * d[1];
                    let disc = link.sqr() - nd.sqr();
                    if disc.hi <= 0.0 {
                        return Err(format!("leg {} cannot reach", i + 1));
                    }
                    n[i][1] * d[0] - n[i][0] * d[1] + disc.sqrt()
                }
            };
        }
        let design = PlanarDesign {
            kind,
            base: base.to_f64(),
            platform: platform.to_f64(),
            link: link.to_f64(),
        };
        Ok(PlanarDd {
            kind,
            base,
            platform,
            link,
            p0,
            q0,
            design,
        })
    }

    /// The default 3-RPR of MODELS.md at an exact decimal pose (`φ` in degrees).
    pub fn rpr_decimal(x: &str, y: &str, phi_deg: &str) -> Self {
        let dims = [Dd::decimal("0.35"), Dd::decimal("0.10"), Dd::ZERO];
        let p0 = [Dd::decimal(x), Dd::decimal(y), Dd::decimal_deg(phi_deg)];
        PlanarDd::new(PlanarKind::Rpr, dims, p0).expect("reachable")
    }

    /// The default 3-PRR of MODELS.md at an exact decimal pose (`φ` in degrees).
    pub fn prr_decimal(x: &str, y: &str, phi_deg: &str) -> Self {
        let dims = [
            Dd::decimal("0.35"),
            Dd::decimal("0.10"),
            Dd::decimal("0.40"),
        ];
        let p0 = [Dd::decimal(x), Dd::decimal(y), Dd::decimal_deg(phi_deg)];
        PlanarDd::new(PlanarKind::Prr, dims, p0).expect("reachable")
    }

    /// The default design of `kind` at a pose of exact doubles.
    pub fn default_at(kind: PlanarKind, p0: [f64; 3]) -> Result<Self, String> {
        let dims = [
            Dd::decimal("0.35"),
            Dd::decimal("0.10"),
            Dd::decimal("0.40"),
        ];
        PlanarDd::new(kind, dims, p0.map(Dd::f))
    }

    /// Nominal pose and joints rounded to f64.
    pub fn p0f(&self) -> [f64; 3] {
        self.p0.map(Dd::to_f64)
    }
    /// Nominal joints rounded to f64.
    pub fn q0f(&self) -> [f64; 3] {
        self.q0.map(Dd::to_f64)
    }

    /// Constraint residuals of MODELS.md in double-double.
    pub fn residual(&self, p: &[Dd; 3], q: &[Dd; 3]) -> [Dd; 3] {
        let n = radial_dd();
        let (s, c) = p[2].sin_cos();
        std::array::from_fn(|i| {
            let e = [
                self.platform * (c * n[i][0] - s * n[i][1]),
                self.platform * (s * n[i][0] + c * n[i][1]),
            ];
            match self.kind {
                PlanarKind::Rpr => {
                    let l = [
                        p[0] + e[0] - self.base * n[i][0],
                        p[1] + e[1] - self.base * n[i][1],
                    ];
                    let (sq, cq) = q[i].sin_cos();
                    l[0] * sq - l[1] * cq
                }
                PlanarKind::Prr => {
                    let tg = [n[i][1], -n[i][0]];
                    let u = [
                        p[0] + e[0] - self.base * n[i][0] - q[i] * tg[0],
                        p[1] + e[1] - self.base * n[i][1] - q[i] * tg[1],
                    ];
                    u[0].sqr() + u[1].sqr() - self.link.sqr()
                }
            }
        })
    }

    /// The f64 first solution: `kin::planar` for the default designs, Newton otherwise.
    fn first_dk(&self, q: &[f64; 3]) -> Option<[f64; 3]> {
        let p0 = self.p0f();
        let default = (self.design.base - 0.35).abs() < 1e-15
            && (self.design.platform - 0.10).abs() < 1e-15
            && (self.kind == PlanarKind::Rpr || (self.design.link - 0.40).abs() < 1e-15);
        match (self.kind, default) {
            (PlanarKind::Rpr, true) => planar::rpr_dk_nearest(*q, p0),
            (PlanarKind::Prr, true) => planar::prr_dk(*q, p0),
            _ => self.design.dk(q, &p0),
        }
    }

    /// The pose at joint offsets `t` (nominal assembly mode), polished in double-double.
    pub fn pose_at(&self, t: &[f64; 3]) -> Option<[Dd; 3]> {
        let q: [Dd; 3] = std::array::from_fn(|k| self.q0[k] + t[k]);
        let qf = q.map(Dd::to_f64);
        let first = self.first_dk(&qf)?;
        polish_dd(first, |p| {
            let g = self.residual(p, &q).map(Dd::to_f64);
            let (_, j) = self.design.residual(&p.map(Dd::to_f64), &qf);
            (g, j)
        })
    }

    /// Position and orientation errors at joint offsets `t`.
    pub fn eval(&self, t: &[f64; 3]) -> Option<[f64; 2]> {
        let p = self.pose_at(t)?;
        let dx = p[0] - self.p0[0];
        let dy = p[1] - self.p0[1];
        let pos = (dx.sqr() + dy.sqr()).sqrt().to_f64();
        let ori = (p[2] - self.p0[2]).to_f64().abs();
        Some([pos, ori])
    }
}

type M3 = [[Dd; 3]; 3];

fn mm(a: &M3, b: &M3) -> M3 {
    std::array::from_fn(|i| {
        std::array::from_fn(|j| a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j])
    })
}

fn tr(a: &M3) -> M3 {
    std::array::from_fn(|i| std::array::from_fn(|j| a[j][i]))
}

fn rz_dd(s: Dd, c: Dd) -> M3 {
    let (o, l) = (Dd::ZERO, Dd::f(1.0));
    [[c, -s, o], [s, c, o], [o, o, l]]
}

fn ry_dd(s: Dd, c: Dd) -> M3 {
    let (o, l) = (Dd::ZERO, Dd::f(1.0));
    [[c, o, s], [o, l, o], [-s, o, c]]
}

/// Cayley map `I + 2([g]× + [g]×²)/(1 + |g|²)`: the rotation of Gibbs vector `g`.
fn cayley_dd(g: &[Dd; 3]) -> M3 {
    let n2 = g[0].sqr() + g[1].sqr() + g[2].sqr();
    let k = Dd::f(2.0) / (Dd::f(1.0) + n2);
    let gx = [
        [Dd::ZERO, -g[2], g[1]],
        [g[2], Dd::ZERO, -g[0]],
        [-g[1], g[0], Dd::ZERO],
    ];
    std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            // [g]×² = g gᵀ − |g|² I
            let sq = g[i] * g[j] - if i == j { n2 } else { Dd::ZERO };
            let id = if i == j { Dd::f(1.0) } else { Dd::ZERO };
            id + k * (gx[i][j] + sq)
        })
    })
}

/// Double-double Agile Eye at a T&T nominal orientation, in one working mode.
#[derive(Clone, Debug)]
pub struct AeDd {
    /// `R_A0`.
    pub ra0: M3,
    /// `M = Rz(−60°) Qᵀ` (relative rotations: `r_S = M r_A Mᵀ`).
    pub m: M3,
    /// Nominal joints.
    pub q0: [Dd; 3],
    /// `R_A0` in f64 (assembly-mode selection).
    pub ra0f: ae::Mat3,
    /// Working-mode indicators at the nominal configuration (f64).
    pub m0: [f64; 3],
}

impl AeDd {
    /// At exact T&T angles (radians, double-double) in a working mode.
    pub fn new(tt: [Dd; 3], mode: ae::WorkingMode) -> Result<Self, String> {
        let (sp, cp) = tt[0].sin_cos();
        let (st, ct) = tt[1].sin_cos();
        let (ss, cs) = (tt[2] - tt[0]).sin_cos();
        let rs0 = mm(&mm(&rz_dd(sp, cp), &ry_dd(st, ct)), &rz_dd(ss, cs));
        let one = Dd::f(1.0);
        let i2 = one / Dd::f(2.0).sqrt();
        let i6 = one / Dd::f(6.0).sqrt();
        let i3 = one / Dd::f(3.0).sqrt();
        let q = [[Dd::ZERO, i6 * 2.0, -i3], [i2, -i6, -i3], [-i2, -i6, -i3]];
        let r3h = Dd::f(3.0).sqrt() / 2.0;
        let m = mm(&rz_dd(-r3h, Dd::f(0.5)), &tr(&q));
        let ra0 = mm(&mm(&q, &rs0), &m);
        let mut q0 = [Dd::ZERO; 3];
        for (i, qi) in q0.iter_mut().enumerate() {
            let col = (i + 1) % 3;
            let v: [Dd; 3] = std::array::from_fn(|r| ra0[r][col]);
            let (y, x) = (v[(i + 2) % 3], v[(i + 1) % 3]);
            if y.hi.hypot(x.hi) < 1e-12 {
                return Err(format!("leg {} singular (v_i = ±u_i)", i + 1));
            }
            let s = mode.0[i].value();
            *qi = Dd::atan2(y * s, x * s);
        }
        let ra0f = ra0.map(|r| r.map(Dd::to_f64));
        let m0 = ae::working_mode_indicators(q0.map(Dd::to_f64), &ra0f);
        Ok(AeDd {
            ra0,
            m,
            q0,
            ra0f,
            m0,
        })
    }

    /// At exact decimal T&T angles in degrees.
    pub fn decimal(tt_deg: [&str; 3], mode: &str) -> Result<Self, String> {
        AeDd::new(tt_deg.map(Dd::decimal_deg), ae_mode(mode))
    }

    /// At T&T angles given as exact doubles in degrees (`Real::degrees(x)` = x·π/180).
    pub fn degrees(tt_deg: [f64; 3], mode: ae::WorkingMode) -> Result<Self, String> {
        AeDd::new(tt_deg.map(|x| Dd::f(x) * Dd::PI / 180.0), mode)
    }

    /// Nominal joints rounded to f64.
    pub fn q0f(&self) -> [f64; 3] {
        self.q0.map(Dd::to_f64)
    }

    /// Constraints `w_i · v_i` at joints `(sin q_i, cos q_i)` and `R_A = R_A0 Cay(g)`.
    fn residual(&self, sc: &[(Dd, Dd); 3], g: &[Dd; 3]) -> [Dd; 3] {
        let r = mm(&self.ra0, &cayley_dd(g));
        std::array::from_fn(|i| {
            let col = (i + 1) % 3;
            let (s, c) = sc[i];
            c * r[(i + 2) % 3][col] - s * r[(i + 1) % 3][col]
        })
    }

    /// Gibbs vector (relative to `R_A0`) of the actual orientation at joint offsets `t`:
    /// `kin::agile_eye::dk_nearest`, then Newton in double-double.
    pub fn gibbs_at(&self, t: &[f64; 3]) -> Option<[Dd; 3]> {
        let q: [Dd; 3] = std::array::from_fn(|k| self.q0[k] + t[k]);
        let ra1 = ae::dk_nearest(q.map(Dd::to_f64), &self.ra0f)?;
        let r = ae::mat_mul(&ae::transpose(&self.ra0f), &ra1);
        let den = 1.0 + r[0][0] + r[1][1] + r[2][2];
        if !(den > 0.5) {
            return None;
        }
        let g0 = [
            (r[2][1] - r[1][2]) / den,
            (r[0][2] - r[2][0]) / den,
            (r[1][0] - r[0][1]) / den,
        ];
        let sc = q.map(Dd::sin_cos);
        polish_dd(g0, |g| {
            let f = self.residual(&sc, g).map(Dd::to_f64);
            let h = 1e-7;
            let mut j = [[0.0; 3]; 3];
            for k in 0..3 {
                let mut gp = *g;
                let mut gm = *g;
                gp[k] = gp[k] + h;
                gm[k] = gm[k] + (-h);
                let (fp, fm) = (self.residual(&sc, &gp), self.residual(&sc, &gm));
                for i in 0..3 {
                    j[i][k] = (fp[i] - fm[i]).to_f64() / (2.0 * h);
                }
            }
            (f, j)
        })
    }

    /// Tilt and torsion at joint offsets `t`, from `r = R_S0ᵀ R_S1 = M Cay(g) Mᵀ` with the
    /// formulas of MODELS.md.
    pub fn eval(&self, t: &[f64; 3]) -> Option<[f64; 2]> {
        let g = self.gibbs_at(t)?;
        let r = mm(&mm(&self.m, &cayley_dd(&g)), &tr(&self.m));
        let tilt = (r[0][2].sqr() + r[1][2].sqr())
            .sqrt()
            .to_f64()
            .min(1.0)
            .asin();
        let y = (r[1][0] - r[0][1]).to_f64();
        let x = (r[0][0] + r[1][1]).to_f64();
        Some([tilt, y.atan2(x).abs()])
    }
}

/// The size of the heavy property runs: `ROBACC_TEST_SCALE` (a positive number, default 1)
/// times `cases`, at least 1. `cargo test` runs the default size, chosen so that the whole
/// suite stays under 10 CPU-minutes on a 2-core CPU without AVX-512; CI (`.ci/run`) runs the
/// heavy binaries again at `ROBACC_TEST_SCALE=4`, the former full size.
pub fn scaled(cases: u32) -> u32 {
    let scale = std::env::var("ROBACC_TEST_SCALE")
        .ok()
        .and_then(|s| s.trim().parse::<f64>().ok())
        .filter(|s| s.is_finite() && *s > 0.0)
        .unwrap_or(1.0);
    ((f64::from(cases) * scale).round() as u32).max(1)
}
