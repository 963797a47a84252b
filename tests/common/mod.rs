//! Shared helpers of the integration tests: exact inputs, requests, and the *independent*
//! samplers of the input-error box.
//!
//! The samplers use only `robacc_verify::kin` (plain-f64 kinematics written separately from
//! the generic models) or constraint equations written here from `../shared/MODELS.md`;
//! they never call the library's own solver. Values they return are float estimates.
#![allow(dead_code)]

use std::f64::consts::PI;

use robacc_verify::bnb::{Options, Status};
use robacc_verify::certify::{MeasureReport, Method, PoseReport, Request};
use robacc_verify::kin::{agile_eye as ae, planar};
use robacc_verify::robots::Robot;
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

/// A branch-and-bound request for one pose, the same ε on every joint.
pub fn request(pose: [Real; 3], eps: Real, rel_tol: f64) -> Request<3> {
    Request {
        pose,
        eps: [eps; 3],
        options: Options {
            rel_tol,
            max_time: std::time::Duration::from_secs(5),
            ..Options::default()
        },
        method: Method::Certify,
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
        for k in 0..2 {
            if v[k] > s.max[k] {
                s.max[k] = v[k];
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
            let cand: [f64; 3] = std::array::from_fn(|k| (t[k] + s * dir[k]).clamp(-eps[k], eps[k]));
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

/// Position and orientation errors of a planar pose relative to the nominal one.
pub fn planar_errors(p: &[f64; 3], p0: &[f64; 3]) -> [f64; 2] {
    [(p[0] - p0[0]).hypot(p[1] - p0[1]), (p[2] - p0[2]).abs()]
}

/// Independent 3-RPR sampler (default design): closed-form DK, nominal assembly mode.
pub struct RprSampler {
    /// Nominal pose (floats of the exact pose).
    pub p0: [f64; 3],
    /// Nominal joints by the independent IK.
    pub q0: [f64; 3],
}

impl RprSampler {
    /// At a nominal pose.
    pub fn new(p0: [f64; 3]) -> Self {
        let q0 = planar::rpr_ik(p0).unwrap_or_else(|e| panic!("3rpr IK at {p0:?}: {e}"));
        RprSampler { p0, q0 }
    }
    /// Both errors at joint offsets `t`.
    pub fn eval(&self, t: &[f64; 3]) -> Option<[f64; 2]> {
        let q = std::array::from_fn(|k| self.q0[k] + t[k]);
        planar::rpr_dk_nearest(q, self.p0).map(|p| planar_errors(&p, &self.p0))
    }
}

/// Independent 3-PRR sampler (default design): Newton DK from the nominal pose.
pub struct PrrSampler {
    /// Nominal pose.
    pub p0: [f64; 3],
    /// Nominal joints by the independent IK.
    pub q0: [f64; 3],
}

impl PrrSampler {
    /// At a nominal pose.
    pub fn new(p0: [f64; 3]) -> Self {
        let q0 = planar::prr_ik(p0).unwrap_or_else(|e| panic!("3prr IK at {p0:?}: {e}"));
        PrrSampler { p0, q0 }
    }
    /// Both errors at joint offsets `t`.
    pub fn eval(&self, t: &[f64; 3]) -> Option<[f64; 2]> {
        let q = std::array::from_fn(|k| self.q0[k] + t[k]);
        planar::prr_dk(q, self.p0).map(|p| planar_errors(&p, &self.p0))
    }
}

/// Tilt and torsion of `r = R_S0ᵀ R_S1` (MODELS.md; tilt by the stable arcsine form).
pub fn tilt_torsion(rs0: &ae::Mat3, rs1: &ae::Mat3) -> [f64; 2] {
    let r = ae::mat_mul(&ae::transpose(rs0), rs1);
    let tilt = r[0][2].hypot(r[1][2]).min(1.0).asin();
    let torsion = (r[1][0] - r[0][1]).atan2(r[0][0] + r[1][1]).abs();
    [tilt, torsion]
}

/// Parses a working mode such as `"+,-,+"` for the independent kinematics.
pub fn ae_mode(text: &str) -> ae::WorkingMode {
    text.parse()
        .unwrap_or_else(|_| panic!("bad working mode {text}"))
}

/// Independent Agile Eye sampler: closed-form DK, assembly mode nearest to the nominal.
pub struct AeSampler {
    /// Nominal `R_S0`.
    pub rs0: ae::Mat3,
    /// Nominal `R_A0`.
    pub ra0: ae::Mat3,
    /// Nominal joints by the independent IK in the working mode.
    pub q0: [f64; 3],
    /// Working-mode indicators at the nominal configuration.
    pub m0: [f64; 3],
}

impl AeSampler {
    /// At T&T angles (radians) in a working mode.
    pub fn new(tt: [f64; 3], mode: ae::WorkingMode) -> Result<Self, ae::IkError> {
        let rs0 = ae::tt_to_rs(tt[0], tt[1], tt[2]);
        let ra0 = ae::rs_to_ra(&rs0);
        let q0 = ae::ik(&ra0, mode)?;
        let m0 = ae::working_mode_indicators(q0, &ra0);
        Ok(AeSampler { rs0, ra0, q0, m0 })
    }
    /// Tilt and torsion at joint offsets `t`.
    pub fn eval(&self, t: &[f64; 3]) -> Option<[f64; 2]> {
        let q = std::array::from_fn(|k| self.q0[k] + t[k]);
        let ra = ae::dk_nearest(q, &self.ra0)?;
        Some(tilt_torsion(&self.rs0, &ae::ra_to_rs(&ra)))
    }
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
        for it in 0..40 {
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
            if size < 1e-17 || (it > 3 && size < 1e-15) {
                let (g, _) = self.residual(&p, q);
                let ok = g.iter().all(|v| v.abs() < 1e-13);
                return (ok && self.in_working_mode(&p, q)).then_some(p);
            }
        }
        None
    }
}

/// Solves `m x = r` by Gaussian elimination with partial pivoting.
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
        for row in col + 1..3 {
            let f = a[row][col] / a[col][col];
            for k in col..4 {
                a[row][k] -= f * a[col][k];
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

/// Independent sampler of a planar design: Newton DK from the nominal pose at
/// `q = q0 + t`, with `q0` supplied (the library's IK, checked against the constraints).
pub struct DesignSampler {
    /// The design.
    pub design: PlanarDesign,
    /// Nominal pose.
    pub p0: [f64; 3],
    /// Nominal joints.
    pub q0: [f64; 3],
}

impl DesignSampler {
    /// Both errors at joint offsets `t`.
    pub fn eval(&self, t: &[f64; 3]) -> Option<[f64; 2]> {
        let q = std::array::from_fn(|k| self.q0[k] + t[k]);
        self.design
            .dk(&q, &self.p0)
            .map(|p| planar_errors(&p, &self.p0))
    }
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
    let lower = m.lower.ok_or_else(|| format!("{}: no lower bound", ctx()))?;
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
    let at_w = f(&t).ok_or_else(|| format!("{}: independent DK failed at witness {t:?}", ctx()))?[idx];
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

/// Checks that the library's nominal joints equal independent ones (angles modulo 2π).
pub fn check_q0(rep: &PoseReport, q0: &[f64; 3], angles: bool) -> Result<(), String> {
    for k in 0..3 {
        let diff = if angles {
            angle_diff(rep.q0[k], q0[k])
        } else {
            rep.q0[k] - q0[k]
        };
        if !(diff.abs() <= 1e-12) {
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
