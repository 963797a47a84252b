//! Floating-point (f64) kinematics of two planar parallel robots:
//!
//! * **3-RPR** with actuated base revolute joints (closed-form DK, two solutions);
//! * **3-PRR** with actuated prismatic joints (Newton–Raphson DK).
//!
//! Poses are `[x, y, φ]` in metres / radians, joints are `[f64; 3]`
//! (radians for the 3-RPR, metres for the 3-PRR). Leg indices in errors are
//! 0-based. No function allocates or panics on bad input.

use std::f64::consts::PI;
use std::fmt;

/// √3 / 2 (exactly rounded).
const H: f64 = 0.866_025_403_784_438_6;
/// Unit radial directions (cos a_i, sin a_i) for a_i = 90°, 210°, 330°.
const N: [[f64; 2]; 3] = [[0.0, 1.0], [-H, -0.5], [H, -0.5]];

/// 3-RPR base radius (m): A_i = 0.35 (cos a_i, sin a_i).
pub const RPR_BASE_RADIUS: f64 = 0.35;
/// 3-RPR platform radius (m): b_i = 0.10 (cos a_i, sin a_i) in the platform frame.
pub const RPR_PLATFORM_RADIUS: f64 = 0.10;
/// 3-PRR guide-point radius (m): A_i = 0.35 n_i.
pub const PRR_GUIDE_RADIUS: f64 = 0.35;
/// 3-PRR platform radius (m): C_i = P + Rot(φ) 0.10 n_i.
pub const PRR_PLATFORM_RADIUS: f64 = 0.10;
/// 3-PRR link length |B_i C_i| (m).
pub const PRR_LINK_LENGTH: f64 = 0.40;
/// 3-PRR actuator stroke `[min, max]` (m).
pub const PRR_STROKE: [f64; 2] = [-0.26, 0.50];

/// Errors of the kinematic functions.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KinError {
    /// An input contains NaN or an infinity.
    NonFinite,
    /// Type 1 (serial) singularity at the given leg (0-based).
    Type1Singularity(usize),
    /// The pose cannot be reached by the given leg (0-based).
    Unreachable(usize),
    /// The actuator of the given leg (0-based) is outside its stroke.
    StrokeExceeded(usize),
    /// Degenerate joint input (e.g. all 3-RPR leg lines parallel): DK undefined.
    Degenerate,
    /// 3-RPR Type 2 singularity with self-motion: K1 = K2 = K3 = 0, every φ
    /// admits an (x, y), so the DK has a continuum of solutions.
    Type2SelfMotion,
}

impl fmt::Display for KinError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            KinError::NonFinite => write!(f, "non-finite input"),
            KinError::Type1Singularity(leg) => write!(f, "type 1 singularity at leg {leg}"),
            KinError::Unreachable(leg) => write!(f, "pose unreachable by leg {leg}"),
            KinError::StrokeExceeded(leg) => write!(f, "stroke exceeded at leg {leg}"),
            KinError::Degenerate => write!(f, "degenerate configuration"),
            KinError::Type2SelfMotion => write!(f, "type 2 singularity with self-motion"),
        }
    }
}

impl std::error::Error for KinError {}

fn all_finite(v: &[f64; 3]) -> bool {
    v.iter().all(|c| c.is_finite())
}

fn max_abs(v: [f64; 3]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// `r` · Rot(angle with cosine `c`, sine `s`) · `v`.
fn rot(c: f64, s: f64, r: f64, v: [f64; 2]) -> [f64; 2] {
    [r * (c * v[0] - s * v[1]), r * (s * v[0] + c * v[1])]
}

/// Points (x, y) + Rot(φ) r n_i.
fn attached(pose: [f64; 3], r: f64) -> [[f64; 2]; 3] {
    let (s, c) = pose[2].sin_cos();
    N.map(|n| {
        let e = rot(c, s, r, n);
        [pose[0] + e[0], pose[1] + e[1]]
    })
}

/// Wraps an angle to (−π, π].
pub fn wrap_angle(a: f64) -> f64 {
    let w = a - 2.0 * PI * ((a + PI) / (2.0 * PI)).floor();
    // w is in [−π, π); map −π to π.
    if w <= -PI {
        w + 2.0 * PI
    } else {
        w
    }
}

/// Determinant of a 3×3 matrix (row major).
pub fn det3(m: &[[f64; 3]; 3]) -> f64 {
    m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
        - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
}

/// Solves `m · x = r` by Cramer's rule; `None` if `m` is (numerically) singular.
fn solve3(m: &[[f64; 3]; 3], r: &[f64; 3]) -> Option<[f64; 3]> {
    let d = det3(m);
    let scale: f64 = m
        .iter()
        .map(|row| row.iter().map(|v| v * v).sum::<f64>().sqrt())
        .product();
    if !d.is_finite() || d.abs() <= 1e-14 * scale {
        return None;
    }
    let mut x = [0.0; 3];
    for (k, xk) in x.iter_mut().enumerate() {
        let mut mk = *m;
        for (row, rv) in mk.iter_mut().zip(r) {
            row[k] = *rv;
        }
        *xk = det3(&mk) / d;
    }
    Some(x)
}

// ---------------------------------------------------------------- 3-RPR ---

/// One 3-RPR direct-kinematics solution.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RprDkSolution {
    /// Platform pose `[x, y, φ]`, φ wrapped to (−π, π].
    pub pose: [f64; 3],
    /// Signed leg lengths ρ_i = (B_i − A_i)·(cos q_i, sin q_i) (m).
    pub rho: [f64; 3],
    /// `true` iff all ρ_i > 0 (the working mode: B_i ahead of A_i).
    pub working_mode: bool,
}

/// Result of the 3-RPR DK: up to two solutions, the first `count` are valid.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RprDk {
    /// Number of valid entries in `solutions` (0, 1 or 2).
    pub count: usize,
    /// Solutions; entries at index ≥ `count` are meaningless (zeroed).
    pub solutions: [RprDkSolution; 2],
}

impl RprDk {
    /// The valid solutions as a slice.
    pub fn as_slice(&self) -> &[RprDkSolution] {
        self.solutions.get(..self.count).unwrap_or(&[])
    }
}

/// 3-RPR base points A_i (m).
pub fn rpr_base_points() -> [[f64; 2]; 3] {
    N.map(|n| [RPR_BASE_RADIUS * n[0], RPR_BASE_RADIUS * n[1]])
}

/// 3-RPR platform points B_i = (x, y) + Rot(φ) b_i in the base frame (m).
pub fn rpr_platform_points(pose: [f64; 3]) -> [[f64; 2]; 3] {
    attached(pose, RPR_PLATFORM_RADIUS)
}

/// 3-RPR constraint residuals (B_ix − A_ix) sin q_i − (B_iy − A_iy) cos q_i (m).
pub fn rpr_constraints(pose: [f64; 3], q: [f64; 3]) -> [f64; 3] {
    let (a, b) = (rpr_base_points(), rpr_platform_points(pose));
    [0, 1, 2].map(|i| (b[i][0] - a[i][0]) * q[i].sin() - (b[i][1] - a[i][1]) * q[i].cos())
}

/// 3-RPR inverse kinematics (working mode ρ_i > 0): q_i = atan2(B_iy − A_iy, B_ix − A_ix).
///
/// Errors: [`KinError::NonFinite`], or [`KinError::Type1Singularity`] when some
/// |B_i − A_i| < 1e-12 (leg direction undefined).
pub fn rpr_ik(pose: [f64; 3]) -> Result<[f64; 3], KinError> {
    if !all_finite(&pose) {
        return Err(KinError::NonFinite);
    }
    let (a, b) = (rpr_base_points(), rpr_platform_points(pose));
    let mut q = [0.0; 3];
    for i in 0..3 {
        let (dx, dy) = (b[i][0] - a[i][0], b[i][1] - a[i][1]);
        if dx.hypot(dy) < 1e-12 {
            return Err(KinError::Type1Singularity(i));
        }
        q[i] = dy.atan2(dx);
    }
    Ok(q)
}

/// Jacobian of [`rpr_constraints`] with respect to the pose `[x, y, φ]` at fixed `q`.
pub fn rpr_pose_jacobian(pose: [f64; 3], q: [f64; 3]) -> [[f64; 3]; 3] {
    let (sp, cp) = pose[2].sin_cos();
    // dB_i/dφ = (−e_y, e_x) with e = Rot(φ) b_i; row = [s, −c, dB_i/dφ · (s, −c)].
    [0, 1, 2].map(|i| {
        let ((s, c), e) = (q[i].sin_cos(), rot(cp, sp, RPR_PLATFORM_RADIUS, N[i]));
        [s, -c, -e[1] * s - e[0] * c]
    })
}

/// Determinant of the 3-RPR pose Jacobian at `pose` with `q = rpr_ik(pose)`;
/// it vanishes at Type 2 (parallel) singularities.
pub fn rpr_type2_det(pose: [f64; 3]) -> Result<f64, KinError> {
    let q = rpr_ik(pose)?;
    Ok(det3(&rpr_pose_jacobian(pose, q)))
}

/// Radius (m) of the circle about O on which P lies at a 3-RPR Type 2
/// singularity for orientation φ: sqrt(0.35² + 0.1² − 2·0.35·0.1·cos φ).
pub fn rpr_type2_radius(phi: f64) -> f64 {
    let (rb, rp) = (RPR_BASE_RADIUS, RPR_PLATFORM_RADIUS);
    (rb * rb + rp * rp - 2.0 * rb * rp * phi.cos()).sqrt()
}

/// 3-RPR direct kinematics in closed form (both assembly modes).
///
/// The constraints are linear in (x, y, cos φ, sin φ); eliminating x, y gives
/// K1 cos φ + K2 sin φ = K3, φ = atan2(K2, K1) ± acos(K3/√(K1²+K2²)).
/// `count == 0` if no real solution exists. Solutions whose ρ_i are not all
/// positive are returned with `working_mode == false`.
///
/// Errors: [`KinError::NonFinite`]; [`KinError::Degenerate`] (all leg lines
/// parallel); [`KinError::Type2SelfMotion`] when K1 = K2 = K3 = 0 (|·| < 1e-12),
/// which happens for every P on the Type 2 circle ([`rpr_type2_radius`]).
/// K1 = K2 = 0 with K3 ≠ 0 gives `count == 0`. Accuracy degrades like
/// eps / √(K1²+K2²) close to that circle.
pub fn rpr_dk(q: [f64; 3]) -> Result<RprDk, KinError> {
    if !all_finite(&q) {
        return Err(KinError::NonFinite);
    }
    let (a, rp) = (rpr_base_points(), RPR_PLATFORM_RADIUS);
    let sc = q.map(|v| [v.sin(), v.cos()]);
    // Row k: s_k x − c_k y + col3_k cos φ + col4_k sin φ = r_k, with v·(s_k, −c_k):
    let f = |k: usize, v: [f64; 2]| v[0] * sc[k][0] - v[1] * sc[k][1];
    let col3 = [0, 1, 2].map(|k| f(k, [rp * N[k][0], rp * N[k][1]]));
    let col4 = [0, 1, 2].map(|k| f(k, [-rp * N[k][1], rp * N[k][0]]));
    let r = [0, 1, 2].map(|k| f(k, a[k]));
    // w = left null vector of the 3×2 block [s_i, −c_i]: w_i = sin(q_k − q_j).
    let w = [0, 1, 2].map(|i| {
        let (j, k) = ((i + 1) % 3, (i + 2) % 3);
        sc[k][0] * sc[j][1] - sc[j][0] * sc[k][1]
    });
    let dot = |u: &[f64; 3], v: &[f64; 3]| u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
    if dot(&w, &w).sqrt() < 1e-12 {
        return Err(KinError::Degenerate);
    }
    let (k1, k2, k3) = (dot(&w, &col3), dot(&w, &col4), dot(&w, &r));
    let k = k1.hypot(k2);
    if k < 1e-12 && k3.abs() < 1e-12 {
        return Err(KinError::Type2SelfMotion);
    }
    let mut out = RprDk::default();
    let ratio = k3 / k;
    if k < 1e-12 || ratio.abs() > 1.0 + 1e-12 {
        return Ok(out);
    }
    let base = k2.atan2(k1);
    let delta = ratio.clamp(-1.0, 1.0).acos();
    // Pair of equations best conditioned for (x, y): |det| = |sin(q_j − q_i)|.
    let pairs = [(0, 1), (1, 2), (2, 0)].map(|(i, j)| (i, j, f(j, [sc[i][1], sc[i][0]])));
    let by_abs = |p: &(usize, usize, f64), q: &(usize, usize, f64)| p.2.abs().total_cmp(&q.2.abs());
    let (i, j, det) = pairs.into_iter().max_by(by_abs).unwrap_or((0, 1, 1.0));
    let n_sol = if delta == 0.0 { 1 } else { 2 };
    for (slot, sign) in out.solutions.iter_mut().zip([1.0, -1.0]).take(n_sol) {
        let phi = wrap_angle(base + sign * delta);
        let (sp, cp) = phi.sin_cos();
        let hi = r[i] - col3[i] * cp - col4[i] * sp;
        let hj = r[j] - col3[j] * cp - col4[j] * sp;
        let x = (sc[i][1] * hj - sc[j][1] * hi) / det;
        let y = (sc[i][0] * hj - sc[j][0] * hi) / det;
        let pose = [x, y, phi];
        let b = rpr_platform_points(pose);
        let rho =
            [0, 1, 2].map(|m| (b[m][0] - a[m][0]) * sc[m][1] + (b[m][1] - a[m][1]) * sc[m][0]);
        *slot = RprDkSolution {
            pose,
            rho,
            working_mode: rho.iter().all(|&v| v > 0.0),
        };
    }
    out.count = n_sol;
    Ok(out)
}

/// Among the working-mode 3-RPR DK solutions, the one closest to `reference`
/// (metric dx² + dy² + (0.1 m · Δφ)², Δφ taken modulo 2π). The returned φ is
/// shifted by a multiple of 2π to lie within π of `reference[2]`.
/// `None` if there is no such solution or an input is not finite.
pub fn rpr_dk_nearest(q: [f64; 3], reference: [f64; 3]) -> Option<[f64; 3]> {
    if !all_finite(&reference) {
        return None;
    }
    let dk = rpr_dk(q).ok()?;
    let mut best: Option<([f64; 3], f64)> = None;
    for sol in dk.as_slice().iter().filter(|s| s.working_mode) {
        let dphi = wrap_angle(sol.pose[2] - reference[2]);
        let (dx, dy) = (sol.pose[0] - reference[0], sol.pose[1] - reference[1]);
        let d = dx * dx + dy * dy + (RPR_PLATFORM_RADIUS * dphi).powi(2);
        let pose = [sol.pose[0], sol.pose[1], reference[2] + dphi];
        if best.is_none_or(|(_, bd)| d < bd) {
            best = Some((pose, d));
        }
    }
    best.map(|(p, _)| p)
}

// ---------------------------------------------------------------- 3-PRR ---

/// Clockwise tangent t_i = (sin a_i, −cos a_i) of guide i.
fn tangent(i: usize) -> [f64; 2] {
    [N[i][1], -N[i][0]]
}

/// 3-PRR platform joints C_i = (x, y) + Rot(φ) 0.10 n_i (m).
pub fn prr_platform_points(pose: [f64; 3]) -> [[f64; 2]; 3] {
    attached(pose, PRR_PLATFORM_RADIUS)
}

/// 3-PRR slider positions B_i = A_i + q_i t_i (m).
pub fn prr_slider_points(q: [f64; 3]) -> [[f64; 2]; 3] {
    let (n, r) = (N, PRR_GUIDE_RADIUS);
    [0, 1, 2].map(|i| [r * n[i][0] + q[i] * n[i][1], r * n[i][1] - q[i] * n[i][0]])
}

/// 3-PRR constraint residuals |C_i − B_i|² − 0.40² (m²).
pub fn prr_constraints(pose: [f64; 3], q: [f64; 3]) -> [f64; 3] {
    prr_residual_jacobian(pose, q).0
}

/// Residuals and their analytic Jacobian with respect to the pose.
fn prr_residual_jacobian(pose: [f64; 3], q: [f64; 3]) -> ([f64; 3], [[f64; 3]; 3]) {
    let (s, c) = pose[2].sin_cos();
    let b = prr_slider_points(q);
    let (mut f, mut j) = ([0.0; 3], [[0.0; 3]; 3]);
    for i in 0..3 {
        let e = rot(c, s, PRR_PLATFORM_RADIUS, N[i]);
        let u = [pose[0] + e[0] - b[i][0], pose[1] + e[1] - b[i][1]];
        f[i] = u[0] * u[0] + u[1] * u[1] - PRR_LINK_LENGTH * PRR_LINK_LENGTH;
        j[i] = [2.0 * u[0], 2.0 * u[1], 2.0 * (u[1] * e[0] - u[0] * e[1])];
    }
    (f, j)
}

/// `true` iff the 3-PRR is in working mode "+" at (pose, q): t_i·(C_i − B_i) < 0 for all legs.
pub fn prr_is_mode_plus(pose: [f64; 3], q: [f64; 3]) -> bool {
    let (c, b) = (prr_platform_points(pose), prr_slider_points(q));
    (0..3).all(|i| {
        let t = tangent(i);
        t[0] * (c[i][0] - b[i][0]) + t[1] * (c[i][1] - b[i][1]) < 0.0
    })
}

/// 3-PRR inverse kinematics, working mode "+":
/// q_i = t_i·d_i + sqrt(0.40² − (n_i·d_i)²) with d_i = C_i − A_i.
///
/// Errors: [`KinError::NonFinite`]; [`KinError::Unreachable`] when the sqrt
/// argument is negative; [`KinError::Type1Singularity`] when it is < 1e-14.
/// The stroke is not checked (see [`prr_check_stroke`]).
pub fn prr_ik(pose: [f64; 3]) -> Result<[f64; 3], KinError> {
    if !all_finite(&pose) {
        return Err(KinError::NonFinite);
    }
    let c = prr_platform_points(pose);
    let mut q = [0.0; 3];
    for i in 0..3 {
        let (t, n, r) = (tangent(i), N[i], PRR_GUIDE_RADIUS);
        let d = [c[i][0] - r * n[0], c[i][1] - r * n[1]];
        let nd = n[0] * d[0] + n[1] * d[1];
        let arg = PRR_LINK_LENGTH * PRR_LINK_LENGTH - nd * nd;
        if arg < 0.0 {
            return Err(KinError::Unreachable(i));
        }
        if arg < 1e-14 {
            return Err(KinError::Type1Singularity(i));
        }
        q[i] = t[0] * d[0] + t[1] * d[1] + arg.sqrt();
    }
    Ok(q)
}

/// Checks q_i ∈ [−0.26, 0.50] m; [`KinError::StrokeExceeded`] names the first
/// offending leg (NaN counts as out of stroke).
pub fn prr_check_stroke(q: [f64; 3]) -> Result<(), KinError> {
    let bad = |v: &f64| !(PRR_STROKE[0]..=PRR_STROKE[1]).contains(v);
    q.iter()
        .position(bad)
        .map_or(Ok(()), |leg| Err(KinError::StrokeExceeded(leg)))
}

/// 3-PRR direct kinematics by Newton–Raphson from `start` (e.g. the nominal
/// pose), with the analytic Jacobian, at most 30 iterations.
///
/// Converged when max |residual| < 1e-15 m² (or, at the rounding floor, the
/// step is < 1e-14 with residual < 1e-13). Returns `None` on non-finite input,
/// singular Jacobian, non-convergence, or if the result is not in working mode
/// "+". φ is not wrapped (it stays near `start[2]`).
pub fn prr_dk(q: [f64; 3], start: [f64; 3]) -> Option<[f64; 3]> {
    if !all_finite(&q) || !all_finite(&start) {
        return None;
    }
    let mut p = start;
    for _ in 0..30 {
        let (f, j) = prr_residual_jacobian(p, q);
        let fmax = max_abs(f);
        if !fmax.is_finite() {
            return None;
        }
        if fmax < 1e-15 {
            return prr_is_mode_plus(p, q).then_some(p);
        }
        let step = solve3(&j, &f)?;
        for (pk, sk) in p.iter_mut().zip(step) {
            *pk -= sk;
        }
        if max_abs(step) < 1e-14 && fmax < 1e-13 {
            return prr_is_mode_plus(p, q).then_some(p);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    const DEG: f64 = PI / 180.0;

    /// xorshift64* generator.
    struct Rng(u64);
    impl Rng {
        fn unit(&mut self) -> f64 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
        }
        fn range(&mut self, a: f64, b: f64) -> f64 {
            a + (b - a) * self.unit()
        }
        /// Uniform in the disk of radius `r` about O.
        fn disk(&mut self, r: f64) -> [f64; 2] {
            let (rad, th) = (r * self.unit().sqrt(), 2.0 * PI * self.unit());
            [rad * th.cos(), rad * th.sin()]
        }
        /// Uniform in the triangle with vertices r n_i.
        fn triangle(&mut self, r: f64) -> [f64; 2] {
            let (mut u, mut v) = (self.unit(), self.unit());
            if u + v > 1.0 {
                (u, v) = (1.0 - u, 1.0 - v);
            }
            let w = 1.0 - u - v;
            [0, 1].map(|k| r * (w * N[0][k] + u * N[1][k] + v * N[2][k]))
        }
    }

    fn pose_err(a: [f64; 3], b: [f64; 3]) -> f64 {
        max_abs([a[0] - b[0], a[1] - b[1], wrap_angle(a[2] - b[2])])
    }

    #[test]
    fn wrap_angle_range() {
        for a in [-7.0, -PI, -1.0, 0.0, 1.0, PI, 3.5, 10.0] {
            let (w, k) = (wrap_angle(a), (a - wrap_angle(a)) / (2.0 * PI));
            assert!(
                w > -PI && w <= PI && (k - k.round()).abs() < 1e-12,
                "{a} -> {w}"
            );
        }
        assert_eq!(wrap_angle(-PI), PI);
    }

    #[test]
    fn rpr_check_value() {
        let q = rpr_ik([0.05, -0.03, 10.0 * DEG]).unwrap();
        for (qi, wi) in q.iter().zip([-83.3875, 16.2744, 145.1532]) {
            assert!((qi / DEG - wi).abs() < 1e-4, "{} vs {wi}", qi / DEG);
        }
    }

    #[test]
    fn rpr_errors() {
        // P = 0.25 n_0, φ = 0 puts B_0 on A_0.
        assert_eq!(rpr_ik([0.0, 0.25, 0.0]), Err(KinError::Type1Singularity(0)));
        assert_eq!(rpr_ik([f64::NAN, 0.0, 0.0]), Err(KinError::NonFinite));
        assert_eq!(rpr_dk([0.0, f64::INFINITY, 0.0]), Err(KinError::NonFinite));
        // All leg lines parallel.
        assert_eq!(rpr_dk([0.3, 0.3, 0.3 + PI]), Err(KinError::Degenerate));
        assert_eq!(rpr_dk_nearest([0.3, 0.3, 0.3], [0.0; 3]), None);
        assert_eq!(rpr_dk_nearest([0.1, 1.0, 2.0], [f64::NAN; 3]), None);
    }

    /// DK(IK(pose)) contains the pose; both solutions satisfy the constraints.
    fn rpr_round_trip(pose: [f64; 3]) {
        let q = rpr_ik(pose).unwrap();
        let dk = rpr_dk(q).unwrap();
        assert_eq!(dk.count, 2, "pose {pose:?}");
        for s in dk.as_slice() {
            assert!(max_abs(rpr_constraints(s.pose, q)) < 1e-12, "{s:?}");
            assert_eq!(s.working_mode, s.rho.iter().all(|&r| r > 0.0));
        }
        let hit = dk
            .as_slice()
            .iter()
            .find(|s| pose_err(s.pose, pose) < 1e-10);
        assert!(hit.is_some_and(|s| s.working_mode), "{pose:?} {dk:?}");
        let near = rpr_dk_nearest(q, pose).unwrap();
        assert!(pose_err(near, pose) < 1e-10, "{pose:?} -> {near:?}");
    }

    #[test]
    fn rpr_round_trips() {
        let mut rng = Rng(0x1234_5678_9abc_def1);
        for phi in [0.0, 10.0 * DEG] {
            for _ in 0..800 {
                let p = rng.disk(0.245);
                rpr_round_trip([p[0], p[1], phi]);
            }
        }
        for _ in 0..800 {
            let p = rng.disk(0.2);
            rpr_round_trip([p[0], p[1], rng.range(-30.0, 30.0) * DEG]);
        }
    }

    #[test]
    fn rpr_nearest_follows_reference() {
        let mut rng = Rng(99);
        for _ in 0..300 {
            let p = rng.disk(0.2);
            let pose = [p[0], p[1], rng.range(-30.0, 30.0) * DEG];
            let q = rpr_ik(pose).unwrap();
            // Reference off by a few mm / degrees, and by 2π in φ.
            let mut r = pose.map(|v| v + rng.range(-0.005, 0.005));
            r[2] += 2.0 * PI;
            let got = rpr_dk_nearest(q, r).unwrap();
            assert!(pose_err(got, pose) < 1e-10, "{pose:?} {got:?}");
            assert!((got[2] - r[2]).abs() < 0.01);
        }
    }

    #[test]
    fn rpr_reversed_leg_is_not_working_mode() {
        let pose = [0.05, -0.03, 10.0 * DEG];
        let mut q = rpr_ik(pose).unwrap();
        q[1] += PI; // same line, opposite direction: ρ_1 < 0 for the same pose
        let dk = rpr_dk(q).unwrap();
        let hit = dk
            .as_slice()
            .iter()
            .find(|s| pose_err(s.pose, pose) < 1e-10);
        let s = hit.unwrap();
        assert!(s.rho[1] < 0.0 && s.rho[0] > 0.0 && s.rho[2] > 0.0 && !s.working_mode);
        assert!(rpr_dk_nearest(q, pose).is_none_or(|p| pose_err(p, pose) > 1e-6));
    }

    /// Pose (x, y, φ) solving the first two 3-RPR constraints at fixed φ and q.
    fn rpr_xy_for_phi(q: [f64; 3], phi: f64) -> [f64; 3] {
        let f0 = rpr_constraints([0.0, 0.0, phi], q); // f_i = s_i x − c_i y + f0_i
        let ((s0, c0), (s1, c1)) = (q[0].sin_cos(), q[1].sin_cos());
        let det = c0 * s1 - s0 * c1;
        [
            (c1 * f0[0] - c0 * f0[1]) / det,
            (s1 * f0[0] - s0 * f0[1]) / det,
            phi,
        ]
    }

    #[test]
    fn rpr_type2_circle() {
        assert!((rpr_type2_radius(0.0) - 0.25).abs() < 1e-15);
        assert!((rpr_type2_radius(10.0 * DEG) - 0.2521).abs() < 1e-4);
        for phi in [0.0, 10.0 * DEG, -20.0 * DEG] {
            let centre = rpr_type2_det([0.0, 0.0, phi]).unwrap();
            assert!(centre.abs() > 0.1, "centre det {centre}");
            let r = rpr_type2_radius(phi);
            for th in [30.0, 75.0, 150.0, 200.0, 260.0, 340.0] {
                let pose = [r * (th * DEG).cos(), r * (th * DEG).sin(), phi];
                let det = rpr_type2_det(pose).unwrap();
                assert!(det.abs() < 1e-12, "phi {phi} th {th}: det {det}");
                // Slightly inside: clearly regular, DK still recovers the pose.
                let inside = [0.95 * pose[0], 0.95 * pose[1], phi];
                assert!(rpr_type2_det(inside).unwrap().abs() > 1e-3);
                let qi = rpr_ik(inside).unwrap();
                assert!(pose_err(rpr_dk_nearest(qi, inside).unwrap(), inside) < 1e-10);
                // On the circle the DK degenerates into a self-motion: with q
                // locked, other orientations also satisfy all constraints ...
                let q = rpr_ik(pose).unwrap();
                assert_eq!(rpr_dk(q), Err(KinError::Type2SelfMotion));
                assert_eq!(rpr_dk_nearest(q, pose), None);
                for dphi in [0.05, -0.2] {
                    let other = rpr_xy_for_phi(q, phi + dphi);
                    assert!(max_abs(rpr_constraints(other, q)) < 1e-14, "{other:?}");
                }
                // ... which is not true off the circle.
                let other = rpr_xy_for_phi(qi, phi + 0.05);
                assert!(max_abs(rpr_constraints(other, qi)) > 1e-4);
            }
        }
    }

    #[test]
    fn rpr_type2_orientation() {
        // φ = ±arccos(0.1/0.35): singular for every P; the two DK branches merge.
        let phi = (RPR_PLATFORM_RADIUS / RPR_BASE_RADIUS).acos();
        for pose in [[0.0, 0.0, phi], [0.03, -0.05, -phi], [-0.08, 0.02, phi]] {
            let det = rpr_type2_det(pose).unwrap();
            assert!(det.abs() < 1e-12, "det {det}");
            let dk = rpr_dk(rpr_ik(pose).unwrap()).unwrap();
            assert!(dk.count >= 1);
            for s in dk.as_slice() {
                assert!(pose_err(s.pose, pose) < 1e-6, "{pose:?} {s:?}");
            }
        }
        // Regular orientation: two distinct branches.
        let dk = rpr_dk(rpr_ik([0.03, -0.05, 0.5]).unwrap()).unwrap();
        let s = dk.as_slice();
        assert!(s.len() == 2 && pose_err(s[0].pose, s[1].pose) > 0.1);
    }

    #[test]
    fn pose_jacobians_match_finite_differences() {
        let pose = [0.03, -0.02, 0.2];
        let (qr, qp) = (rpr_ik(pose).unwrap(), prr_ik(pose).unwrap());
        let (jr, jp) = (
            rpr_pose_jacobian(pose, qr),
            prr_residual_jacobian(pose, qp).1,
        );
        let h = 1e-6;
        for k in 0..3 {
            let (mut pp, mut pm) = (pose, pose);
            pp[k] += h;
            pm[k] -= h;
            let (fr_p, fr_m) = (rpr_constraints(pp, qr), rpr_constraints(pm, qr));
            let (fp_p, fp_m) = (prr_constraints(pp, qp), prr_constraints(pm, qp));
            for i in 0..3 {
                assert!(((fr_p[i] - fr_m[i]) / (2.0 * h) - jr[i][k]).abs() < 1e-8);
                assert!(((fp_p[i] - fp_m[i]) / (2.0 * h) - jp[i][k]).abs() < 1e-8);
            }
        }
    }

    #[test]
    fn prr_check_value() {
        let q = prr_ik([0.0; 3]).unwrap();
        let exact = (PRR_LINK_LENGTH.powi(2) - 0.25_f64.powi(2)).sqrt(); // √0.0975
        for qi in q {
            assert!((qi - 0.31225).abs() < 1e-5 && (qi - exact).abs() < 1e-15);
        }
        assert!(prr_is_mode_plus([0.0; 3], q));
        assert!(max_abs(prr_constraints([0.0; 3], q)) < 1e-15);
    }

    #[test]
    fn prr_errors_and_stroke() {
        use KinError::{StrokeExceeded, Type1Singularity, Unreachable};
        assert_eq!(prr_ik([0.0, -0.2, 0.0]), Err(Unreachable(0)));
        assert_eq!(prr_ik([0.2, 0.2, 0.0]), Err(Unreachable(1)));
        // Just inside the triangle edge n_0·P = −0.15: sqrt argument ≈ 8e-16.
        assert_eq!(prr_ik([0.0, -0.15 + 1e-15, 0.0]), Err(Type1Singularity(0)));
        assert!(prr_ik([0.0, -0.15 + 1e-6, 0.0]).is_ok());
        assert_eq!(prr_ik([0.0, 0.0, f64::NAN]), Err(KinError::NonFinite));
        assert_eq!(prr_check_stroke([0.0, 0.5, -0.26]), Ok(()));
        assert_eq!(prr_check_stroke([0.0, 0.51, 0.0]), Err(StrokeExceeded(1)));
        assert_eq!(prr_check_stroke([0.0, 0.0, -0.27]), Err(StrokeExceeded(2)));
        assert_eq!(
            prr_check_stroke([f64::NAN, 0.0, 0.0]),
            Err(StrokeExceeded(0))
        );
        assert_eq!(prr_dk([0.3; 3], [f64::NAN, 0.0, 0.0]), None);
        assert_eq!(prr_dk([5.0, -5.0, 5.0], [0.0; 3]), None);
    }

    #[test]
    fn prr_mode_minus_is_rejected() {
        // q for mode "−" at a pose: Newton converges there, but it is rejected.
        let pose = [0.02, -0.01, 5.0 * DEG];
        let c = prr_platform_points(pose);
        let q = [0, 1, 2].map(|i| {
            let (t, n) = (tangent(i), N[i]);
            let d = [c[i][0] - 0.35 * n[0], c[i][1] - 0.35 * n[1]];
            let nd = n[0] * d[0] + n[1] * d[1];
            t[0] * d[0] + t[1] * d[1] - (0.16 - nd * nd).sqrt()
        });
        assert!(max_abs(prr_constraints(pose, q)) < 1e-15);
        assert!(!prr_is_mode_plus(pose, q));
        assert_eq!(prr_dk(q, pose), None);
    }

    #[test]
    fn prr_round_trips() {
        let mut rng = Rng(0xdead_beef_cafe_f00d);
        for (phi, max_fail) in [(0.0, 0.01), (10.0 * DEG, 0.05)] {
            let (mut fail, n) = (0, 1000);
            for _ in 0..n {
                let p = rng.triangle(0.3);
                let pose = [p[0], p[1], phi];
                let Some(q) = prr_ik(pose).ok().filter(|&q| prr_check_stroke(q).is_ok()) else {
                    fail += 1;
                    continue;
                };
                assert!(prr_is_mode_plus(pose, q));
                assert!(max_abs(prr_constraints(pose, q)) < 1e-15);
                let start = pose.map(|v| v + rng.range(-1e-3, 1e-3));
                let got = prr_dk(q, start);
                let got = got.unwrap_or_else(|| panic!("{pose:?} from {start:?}"));
                assert!(pose_err(got, pose) < 1e-10, "{pose:?} -> {got:?}");
                assert!(max_abs(prr_constraints(got, q)) < 1e-13);
                assert!(pose_err(prr_dk(q, pose).unwrap(), pose) < 1e-12);
            }
            let frac = f64::from(fail) / f64::from(n);
            assert!(frac <= max_fail, "phi {phi}: {fail}/{n} poses skipped");
        }
    }
}
