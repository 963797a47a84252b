//! Floating-point kinematics of the Agile Eye spherical parallel wrist.
//!
//! Internal frame A (origin at the centre of rotation): base axes `u_i = e_i`,
//! intermediate axes `w_i = cos q_i u_(i-1) - sin q_i u_(i+1)` (indices mod 3),
//! platform axes `v_i = R_A v_i'` with `v_1' = e2`, `v_2' = e3`, `v_3' = e1`,
//! and constraints `w_i . v_i = 0`. User orientations are Tilt-and-Torsion
//! angles in the symmetric frame S, `R_A = Q R_S Rz(-60 deg) Q^T`.
//!
//! Direct kinematics in closed form: every solution `v_i` lies on the circle
//! `v_i = cos b u_i + sin b n_i` with `n_i = w_i x u_i`, and the existence of an
//! orthonormal completion reduces to `sin b [(ad + bg) cos b - (ag - bd) sin b] = 0`
//! with `a + ib = -sin q_(i-1) + i cos q_(i-1) cos q_i` and
//! `g + id = cos q_(i+1) - i sin q_(i+1) sin q_i`. The root `sin b = 0` is the
//! lock-up family, the other root is `b = arg((a + ib)(g + id))` (mod pi).

use std::f64::consts::PI;
use std::fmt;
use std::str::FromStr;

/// 3x3 matrix, row-major: `m[i][j]` is row `i`, column `j`.
pub type Mat3 = [[f64; 3]; 3];
/// 3-vector.
pub type Vec3 = [f64; 3];

/// The identity matrix.
pub const IDENTITY: Mat3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

/// Column sign patterns `diag(d)` relating the four assembly modes: `R`,
/// `R diag(1,-1,-1)`, `R diag(-1,1,-1)`, `R diag(-1,-1,1)`.
pub const ASSEMBLY_SIGNS: [Vec3; 4] = [
    [1.0, 1.0, 1.0],
    [1.0, -1.0, -1.0],
    [-1.0, 1.0, -1.0],
    [-1.0, -1.0, 1.0],
];

/// The four trivial (lock-up) solutions of the direct kinematics, valid for
/// every `q`: `L diag(d)` for `d` in [`ASSEMBLY_SIGNS`], with `L = [e3 e1 e2]`
/// (by columns). They are exactly the rotations with `v_i = +-u_i` for all
/// three legs, i.e. every platform axis lies on its own base axis, so every leg
/// is simultaneously at a serial singularity and the constraints hold whatever
/// the actuated angles are.
pub const LOCKUP: [Mat3; 4] = [
    [[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]],
    [[0.0, -1.0, 0.0], [0.0, 0.0, -1.0], [1.0, 0.0, 0.0]],
    [[0.0, 1.0, 0.0], [0.0, 0.0, -1.0], [-1.0, 0.0, 0.0]],
    [[0.0, -1.0, 0.0], [0.0, 0.0, 1.0], [-1.0, 0.0, 0.0]],
];

/// Threshold below which a leg is treated as singular in [`ik`] (distance of
/// `v_i` from `+-u_i`).
pub const IK_SINGULAR_TOL: f64 = 1e-12;

/// Threshold on `|(a + ib)(g + id)|` below which [`dk`] reports a self-motion.
pub const DK_SINGULAR_TOL: f64 = 1e-12;

/// Dot product.
pub fn dot(a: &Vec3, b: &Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Cross product `a x b`.
pub fn cross(a: &Vec3, b: &Vec3) -> Vec3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Matrix product `a b`.
pub fn mat_mul(a: &Mat3, b: &Mat3) -> Mat3 {
    let bt = transpose(b);
    a.map(|row| bt.map(|col| dot(&row, &col)))
}

/// Matrix-vector product `m v`.
pub fn mat_vec(m: &Mat3, v: &Vec3) -> Vec3 {
    m.map(|row| dot(&row, v))
}

/// Transpose.
pub fn transpose(m: &Mat3) -> Mat3 {
    [column(m, 0), column(m, 1), column(m, 2)]
}

/// Determinant.
pub fn det(m: &Mat3) -> f64 {
    dot(&m[0], &cross(&m[1], &m[2]))
}

/// Column `j` (0-based) of `m`.
pub fn column(m: &Mat3, j: usize) -> Vec3 {
    [m[0][j], m[1][j], m[2][j]]
}

/// Frobenius norm of `a - b`.
pub fn frobenius_distance(a: &Mat3, b: &Mat3) -> f64 {
    let diff = a
        .iter()
        .flatten()
        .zip(b.iter().flatten())
        .map(|(x, y)| x - y);
    diff.map(|e| e * e).sum::<f64>().sqrt()
}

/// `m diag(d)`: column `j` of `m` multiplied by `d[j]`.
pub fn scale_columns(m: &Mat3, d: &Vec3) -> Mat3 {
    m.map(|row| [row[0] * d[0], row[1] * d[1], row[2] * d[2]])
}

/// Elementary right-handed rotation about the z axis.
pub fn rz(angle: f64) -> Mat3 {
    let (s, c) = angle.sin_cos();
    [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
}

/// Elementary right-handed rotation about the y axis.
pub fn ry(angle: f64) -> Mat3 {
    let (s, c) = angle.sin_cos();
    [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]]
}

/// Wraps an angle to `(-pi, pi]`.
pub fn wrap_angle(a: f64) -> f64 {
    PI - (PI - a).rem_euclid(2.0 * PI)
}

/// `R_S = Rz(phi) Ry(theta) Rz(sigma - phi)` from Tilt-and-Torsion angles (rad).
pub fn tt_to_rs(phi: f64, theta: f64, sigma: f64) -> Mat3 {
    mat_mul(&mat_mul(&rz(phi), &ry(theta)), &rz(sigma - phi))
}

/// Tilt-and-Torsion angles `(phi, theta, sigma)` of a rotation `R_S`, with
/// `theta` in `[0, pi]` and `phi`, `sigma` in `(-pi, pi]`. At `theta = 0`
/// (within 1e-12 in `sin theta`) and `theta = pi` the azimuth is undefined and
/// `phi = 0` is returned.
pub fn rs_to_tt(r: &Mat3) -> (f64, f64, f64) {
    let st = r[0][2].hypot(r[1][2]);
    let theta = st.atan2(r[2][2]);
    if st < 1e-12 {
        // R = Rz(sigma) (theta = 0) or Ry(pi) Rz(sigma) (theta = pi).
        let sigma = if r[2][2] > 0.0 {
            r[1][0].atan2(r[0][0])
        } else {
            r[1][0].atan2(r[1][1])
        };
        return (0.0, theta, wrap_angle(sigma));
    }
    let phi = r[1][2].atan2(r[0][2]);
    let psi = r[2][1].atan2(-r[2][0]);
    (phi, theta, wrap_angle(phi + psi))
}

/// The matrix `Q = [x_S y_S z_S]` (columns) of the symmetric frame S in frame A.
pub fn q_sym() -> Mat3 {
    let a = 1.0 / 2f64.sqrt();
    let b = 1.0 / 6f64.sqrt();
    let c = 1.0 / 3f64.sqrt();
    [[0.0, 2.0 * b, -c], [a, -b, -c], [-a, -b, -c]]
}

/// `R_A = Q R_S Rz(-60 deg) Q^T`.
pub fn rs_to_ra(r_s: &Mat3) -> Mat3 {
    let q = q_sym();
    mat_mul(&mat_mul(&q, &mat_mul(r_s, &rz(-PI / 3.0))), &transpose(&q))
}

/// `R_S = Q^T R_A Q Rz(60 deg)` (inverse of [`rs_to_ra`]).
pub fn ra_to_rs(r_a: &Mat3) -> Mat3 {
    let q = q_sym();
    mat_mul(&mat_mul(&transpose(&q), &mat_mul(r_a, &q)), &rz(PI / 3.0))
}

/// `R_A` from Tilt-and-Torsion angles (rad) in frame S.
pub fn tt_to_ra(phi: f64, theta: f64, sigma: f64) -> Mat3 {
    rs_to_ra(&tt_to_rs(phi, theta, sigma))
}

/// Tilt-and-Torsion angles (rad) in frame S of an orientation `R_A`.
pub fn ra_to_tt(r_a: &Mat3) -> (f64, f64, f64) {
    rs_to_tt(&ra_to_rs(r_a))
}

/// Intermediate axes `[w_1, w_2, w_3]` for actuated angles `q` (rad).
pub fn intermediate_axes(q: Vec3) -> [Vec3; 3] {
    let [(s1, c1), (s2, c2), (s3, c3)] = q.map(f64::sin_cos);
    [[0.0, -s1, c1], [c2, 0.0, -s2], [-s3, c3, 0.0]]
}

/// Platform axes `[v_1, v_2, v_3] = [R_A e2, R_A e3, R_A e1]`.
pub fn platform_axes(r_a: &Mat3) -> [Vec3; 3] {
    [column(r_a, 1), column(r_a, 2), column(r_a, 0)]
}

/// The three constraint values `w_i . v_i` (all zero on a valid configuration).
pub fn constraints(q: Vec3, r_a: &Mat3) -> Vec3 {
    let w = intermediate_axes(q);
    let v = platform_axes(r_a);
    [dot(&w[0], &v[0]), dot(&w[1], &v[1]), dot(&w[2], &v[2])]
}

/// Working-mode indicators `m_i = sin q_i (v_i . u_(i-1)) + cos q_i (v_i . u_(i+1))`:
/// `> 0` in mode `+`, `< 0` in mode `-`, zero exactly when `v_i = +-u_i`
/// (on a configuration satisfying the constraints).
pub fn working_mode_indicators(q: Vec3, r_a: &Mat3) -> Vec3 {
    let v = platform_axes(r_a);
    let mut m = [0.0; 3];
    for (i, mi) in m.iter_mut().enumerate() {
        let (s, c) = q[i].sin_cos();
        *mi = s * v[i][(i + 2) % 3] + c * v[i][(i + 1) % 3];
    }
    m
}

/// Sign of one leg's working mode.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Sign {
    /// Mode `+`.
    Plus,
    /// Mode `-`.
    Minus,
}

impl Sign {
    /// `+1.0` or `-1.0`.
    pub fn value(self) -> f64 {
        match self {
            Sign::Plus => 1.0,
            Sign::Minus => -1.0,
        }
    }
}

/// Working mode of the three legs, e.g. `(+,+,+)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct WorkingMode(pub [Sign; 3]);

impl WorkingMode {
    /// The nominal working mode `(+,+,+)`.
    pub const PPP: WorkingMode = WorkingMode([Sign::Plus; 3]);

    /// All eight working modes.
    #[rustfmt::skip]
    pub const ALL: [WorkingMode; 8] = {
        use Sign::{Minus as M, Plus as P};
        [WorkingMode([P, P, P]), WorkingMode([P, P, M]), WorkingMode([P, M, P]), WorkingMode([P, M, M]),
         WorkingMode([M, P, P]), WorkingMode([M, P, M]), WorkingMode([M, M, P]), WorkingMode([M, M, M])]
    };

    /// Working mode of a configuration from the signs of
    /// [`working_mode_indicators`]; `None` if some `|m_i| <= tol` or is NaN.
    pub fn of(q: Vec3, r_a: &Mat3, tol: f64) -> Option<WorkingMode> {
        let m = working_mode_indicators(q, r_a);
        let sign =
            |x: f64| (x.abs() > tol).then_some(if x > 0.0 { Sign::Plus } else { Sign::Minus });
        Some(WorkingMode([sign(m[0])?, sign(m[1])?, sign(m[2])?]))
    }
}

impl fmt::Display for WorkingMode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let c = |s: Sign| if s == Sign::Plus { '+' } else { '-' };
        write!(f, "{},{},{}", c(self.0[0]), c(self.0[1]), c(self.0[2]))
    }
}

/// Error returned when parsing a [`WorkingMode`] from a string fails.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParseWorkingModeError;

impl fmt::Display for ParseWorkingModeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("working mode must be three comma-separated signs, e.g. \"+,-,+\"")
    }
}

impl std::error::Error for ParseWorkingModeError {}

impl FromStr for WorkingMode {
    type Err = ParseWorkingModeError;

    /// Parses exactly three comma-separated `+`/`-` tokens (whitespace around
    /// tokens is ignored), e.g. `"+,-,+"`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let mut signs = [Sign::Plus; 3];
        let mut parts = s.split(',');
        for sign in signs.iter_mut() {
            *sign = match parts.next().map(str::trim) {
                Some("+") => Sign::Plus,
                Some("-") => Sign::Minus,
                _ => return Err(ParseWorkingModeError),
            };
        }
        match parts.next() {
            None => Ok(WorkingMode(signs)),
            Some(_) => Err(ParseWorkingModeError),
        }
    }
}

/// Error of the inverse kinematics.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum IkError {
    /// `v_leg` is within [`IK_SINGULAR_TOL`] of `+-u_leg` (leg 1-based): the
    /// leg angle is undefined (serial singularity).
    Singular {
        /// Leg index, 1-based.
        leg: usize,
    },
    /// The orientation contains non-finite entries.
    NonFinite,
}

impl fmt::Display for IkError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            IkError::Singular { leg } => write!(f, "leg {leg} is singular (v_i = +-u_i)"),
            IkError::NonFinite => f.write_str("orientation has non-finite entries"),
        }
    }
}

impl std::error::Error for IkError {}

/// Inverse kinematics: actuated angles (rad, in `(-pi, pi]`) of orientation
/// `R_A` in the given working mode, `q_i = atan2(s v_i.u_(i-1), s v_i.u_(i+1))`
/// with `s = +-1` the sign of leg `i`.
pub fn ik(r_a: &Mat3, mode: WorkingMode) -> Result<Vec3, IkError> {
    if r_a.iter().flatten().any(|x| !x.is_finite()) {
        return Err(IkError::NonFinite);
    }
    let v = platform_axes(r_a);
    let mut q = [0.0; 3];
    for (i, qi) in q.iter_mut().enumerate() {
        let y = v[i][(i + 2) % 3];
        let x = v[i][(i + 1) % 3];
        if y.hypot(x) <= IK_SINGULAR_TOL {
            return Err(IkError::Singular { leg: i + 1 });
        }
        let s = mode.0[i].value();
        *qi = (s * y).atan2(s * x);
    }
    Ok(q)
}

/// Error of the direct kinematics.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DkError {
    /// The actuated angles are at (within [`DK_SINGULAR_TOL`] of) a
    /// self-motion, where two intermediate axes coincide and the platform can
    /// rotate freely: the solution set is a continuum. Also returned for
    /// non-finite input.
    SelfMotion {
        /// Leg (1-based) whose platform axis is undetermined.
        leg: usize,
    },
}

impl fmt::Display for DkError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let DkError::SelfMotion { leg } = self;
        write!(f, "self-motion: platform axis of leg {leg} undetermined")
    }
}

impl std::error::Error for DkError {}

/// All solutions of the direct kinematics for one set of actuated angles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AgileEyeDk {
    /// Non-trivial assembly modes `R diag(d)` for `d` in [`ASSEMBLY_SIGNS`]
    /// (in that order), for one consistent `R`.
    pub assembly: [Mat3; 4],
    /// Trivial lock-up solutions (always equal to [`LOCKUP`]).
    pub lockup: [Mat3; 4],
}

impl AgileEyeDk {
    /// The assembly mode closest in Frobenius norm to `reference`.
    pub fn nearest(&self, reference: &Mat3) -> &Mat3 {
        let d = |m: &Mat3| frobenius_distance(m, reference);
        let mut best = &self.assembly[0];
        for r in &self.assembly[1..] {
            if d(r) < d(best) {
                best = r;
            }
        }
        best
    }
}

/// Direct kinematics in closed form (no iteration, no allocation).
///
/// Each platform axis is computed independently on its circle `w_i^perp`, so
/// all constraints hold to rounding; the columns are mutually orthogonal up to
/// rounding amplified near self-motions.
pub fn dk(q: Vec3) -> Result<AgileEyeDk, DkError> {
    let sc = q.map(f64::sin_cos);
    let (s, c) = (sc.map(|x| x.0), sc.map(|x| x.1));
    let mut v = [[0.0; 3]; 3];
    for (i, vi) in v.iter_mut().enumerate() {
        let (im, ip) = ((i + 2) % 3, (i + 1) % 3);
        // (a + ib)(g + id) with a = w_(i-1).u_i, b = w_(i-1).n_i,
        // g = w_(i+1).u_i, d = w_(i+1).n_i and n_i = s_i u_(i-1) + c_i u_(i+1).
        let (a, b) = (-s[im], c[im] * c[i]);
        let (g, d) = (c[ip], -s[ip] * s[i]);
        let (re, img) = (a * g - b * d, a * d + b * g);
        let n = re.hypot(img);
        if n.is_nan() || n <= DK_SINGULAR_TOL {
            return Err(DkError::SelfMotion { leg: i + 1 });
        }
        let (cb, sb) = (re / n, img / n);
        vi[i] = cb;
        vi[im] = sb * s[i];
        vi[ip] = sb * c[i];
    }
    // det [v3 v1 v2] = v1 . (v2 x v3) is +1: it is continuous and +-1-valued on
    // the connected set of non-self-motion q, and +1 at q = 0 (tested).
    let r = transpose(&[v[2], v[0], v[1]]);
    let assembly = ASSEMBLY_SIGNS.map(|d| scale_columns(&r, &d));
    Ok(AgileEyeDk {
        assembly,
        lockup: LOCKUP,
    })
}

/// The non-trivial DK solution closest (Frobenius norm) to `reference`, i.e.
/// the assembly mode followed from a nominal pose; `None` at a self-motion.
pub fn dk_nearest(q: Vec3, reference: &Mat3) -> Option<Mat3> {
    dk(q).ok().map(|sol| *sol.nearest(reference))
}

#[cfg(test)]
mod tests {
    use super::*;

    const DEG: f64 = PI / 180.0;

    /// xorshift64* pseudo-random generator.
    struct Rng(u64);

    impl Rng {
        /// Uniform in [lo, hi).
        fn range(&mut self, lo: f64, hi: f64) -> f64 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            let u = (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64;
            lo + (hi - lo) * u
        }
        fn angles(&mut self) -> Vec3 {
            [(); 3].map(|_| self.range(-PI, PI))
        }
        /// Uniformly distributed rotation (ZYZ Euler angles, uniform cos of the middle one).
        fn rotation(&mut self) -> Mat3 {
            let [a, b, c] = self.angles();
            mat_mul(&mat_mul(&rz(a), &ry((b / PI).acos())), &rz(c))
        }
    }

    fn assert_rotation(r: &Mat3, tol: f64) {
        let e = frobenius_distance(&mat_mul(&transpose(r), r), &IDENTITY);
        assert!(e <= tol, "R^T R - I = {e:e}");
        assert!((det(r) - 1.0).abs() <= tol, "det = {}", det(r));
    }

    fn max_abs(v: Vec3) -> f64 {
        v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
    }

    fn angle_diff(a: f64, b: f64) -> f64 {
        wrap_angle(a - b).abs()
    }

    #[test]
    fn check_values() {
        let r = tt_to_ra(30.0 * DEG, 20.0 * DEG, 60.0 * DEG);
        let q = ik(&r, "+,+,+".parse().unwrap()).unwrap();
        let expect = [14.0019, -14.4328, -1.7808];
        for (qi, e) in q.iter().zip(expect) {
            assert!((qi / DEG - e).abs() < 1e-4, "{} vs {e}", qi / DEG);
        }
        assert!(max_abs(constraints(q, &r)) < 1e-14);
        assert!(frobenius_distance(&dk_nearest(q, &r).unwrap(), &r) < 1e-12);
        // Reference configuration T&T (0, 0, 60 deg): R_A = I, q = 0.
        let r = tt_to_ra(0.0, 0.0, 60.0 * DEG);
        assert!(frobenius_distance(&r, &IDENTITY) < 1e-15);
        let q = ik(&r, WorkingMode::PPP).unwrap();
        assert!(max_abs(q) < 1e-15);
        let sol = dk([0.0; 3]).unwrap();
        assert!(frobenius_distance(&sol.assembly[0], &IDENTITY) < 1e-15);
        assert_eq!(dk_nearest([0.0; 3], &IDENTITY), Some(IDENTITY));
        let (phi, theta, sigma) = ra_to_tt(&IDENTITY);
        assert!(phi.abs() < 1e-12 && theta.abs() < 1e-12 && (sigma - 60.0 * DEG).abs() < 1e-12);
    }

    #[test]
    fn elementary_rotations_and_q() {
        let mut rng = Rng(0x1234_5678_9ABC_DEF1);
        for _ in 0..100 {
            let a = rng.range(-10.0, 10.0);
            assert_rotation(&rz(a), 1e-14);
            assert_rotation(&ry(a), 1e-14);
            let e = mat_vec(&rz(a), &[1.0, 0.0, 0.0]);
            assert!((e[0] - a.cos()).abs() < 1e-15 && (e[1] - a.sin()).abs() < 1e-15);
            let e = mat_vec(&ry(a), &[0.0, 0.0, 1.0]);
            assert!((e[0] - a.sin()).abs() < 1e-15 && (e[2] - a.cos()).abs() < 1e-15);
        }
        assert_rotation(&q_sym(), 1e-15);
    }

    #[test]
    fn tt_round_trip() {
        let mut rng = Rng(42);
        for _ in 0..1000 {
            let [phi, theta, sigma] = rng.angles();
            let theta = theta.abs().clamp(1e-6, PI - 1e-6);
            let (p, t, s) = rs_to_tt(&tt_to_rs(phi, theta, sigma));
            assert!(angle_diff(p, phi) < 1e-8 && (t - theta).abs() < 1e-9);
            assert!(angle_diff(s, sigma) < 1e-8, "{s} {sigma}");
            let ra = tt_to_ra(phi, theta, sigma);
            let (p, t, s) = ra_to_tt(&ra);
            assert!(frobenius_distance(&tt_to_ra(p, t, s), &ra) < 1e-12);
            assert!(frobenius_distance(&ra_to_rs(&ra), &tt_to_rs(phi, theta, sigma)) < 1e-14);
        }
        // Degenerate tilts: phi = 0, torsion kept.
        for theta in [0.0, PI] {
            let r = tt_to_rs(0.7, theta, 0.3);
            let (p, t, s) = rs_to_tt(&r);
            assert_eq!(p, 0.0);
            assert!(
                (t - theta).abs() < 1e-15 && frobenius_distance(&tt_to_rs(p, t, s), &r) < 1e-14
            );
        }
    }

    #[test]
    fn ik_dk_round_trip_all_modes() {
        let mut rng = Rng(0xDEAD_BEEF);
        let (mut tested, mut worst) = (0, 0.0f64);
        for _ in 0..1000 {
            let r = rng.rotation();
            for mode in WorkingMode::ALL {
                let q = ik(&r, mode).unwrap();
                let m = working_mode_indicators(q, &r);
                if m.iter().any(|x| x.abs() < 1e-3) {
                    continue;
                }
                tested += 1;
                assert_eq!(WorkingMode::of(q, &r, 0.0), Some(mode));
                assert!(max_abs(constraints(q, &r)) < 1e-14);
                let sol = dk(q).unwrap();
                let d = sol.assembly.iter().map(|a| frobenius_distance(a, &r));
                let d = d.fold(f64::INFINITY, f64::min);
                worst = worst.max(d);
                assert!(d < 1e-9, "R not among assembly modes: {d:e}");
                for s in sol.assembly.iter().chain(&sol.lockup) {
                    assert!(max_abs(constraints(q, s)) < 1e-12);
                    assert_rotation(s, 1e-12);
                }
                let near = dk_nearest(q, &r).unwrap();
                assert!(frobenius_distance(&near, &r) < 1e-9);
            }
        }
        assert!(tested > 7000, "only {tested} samples tested");
        assert!(worst < 1e-11, "worst {worst:e}");
    }

    #[test]
    fn assembly_and_lockup_structure() {
        let mut rng = Rng(7);
        for _ in 0..1000 {
            let q = rng.angles();
            let sol = dk(q).unwrap();
            let r = sol.assembly[0];
            // Assembly modes flip the working modes of two legs: same parity.
            let parity = |m: WorkingMode| m.0.iter().map(|s| s.value()).product::<f64>();
            let m0 = WorkingMode::of(q, &r, 0.0);
            for (a, d) in sol.assembly.iter().zip(&ASSEMBLY_SIGNS) {
                assert_eq!(*a, scale_columns(&r, d));
                let m = WorkingMode::of(q, a, 0.0);
                assert_eq!(m.map(parity), m0.map(parity));
                assert!(m.is_none() || a == &r || m != m0);
            }
            for l in &sol.lockup {
                assert_rotation(l, 0.0);
                assert!(max_abs(constraints(q, l)) == 0.0);
                assert!(max_abs(working_mode_indicators(q, l)) == 0.0);
                // v_i = +-u_i for every leg, so each column lies on a base axis.
                for (i, vi) in platform_axes(l).iter().enumerate() {
                    assert_eq!(vi[i].abs(), 1.0);
                }
                assert!(matches!(
                    ik(l, WorkingMode::PPP),
                    Err(IkError::Singular { leg: 1 })
                ));
                // Lock-ups are not assembly modes (generic q).
                for a in &sol.assembly {
                    assert!(frobenius_distance(a, l) > 1e-6);
                }
            }
        }
    }

    #[test]
    fn ik_of_assembly_modes_returns_q() {
        let mut rng = Rng(99);
        let mut tested = 0;
        for _ in 0..1000 {
            let q = rng.angles();
            for a in &dk(q).unwrap().assembly {
                let Some(mode) = WorkingMode::of(q, a, 1e-3) else {
                    continue;
                };
                tested += 1;
                let qq = ik(a, mode).unwrap();
                for (x, y) in qq.iter().zip(q) {
                    assert!(angle_diff(*x, y) < 1e-10, "{x} vs {y}");
                }
            }
        }
        assert!(tested > 3500);
    }

    #[test]
    fn singular_cases() {
        // Serial singularity: v_1 = u_1.
        let r = [[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]];
        assert_eq!(ik(&r, WorkingMode::PPP), Err(IkError::Singular { leg: 1 }));
        let mut bad = IDENTITY;
        bad[1][1] = f64::NAN;
        assert_eq!(ik(&bad, WorkingMode::PPP), Err(IkError::NonFinite));
        // Self-motion: q1 = 0, q2 = 90 deg gives w1 = -w2 = e3.
        assert!(matches!(
            dk([0.0, PI / 2.0, 0.4]),
            Err(DkError::SelfMotion { .. })
        ));
        assert_eq!(dk_nearest([0.0, PI / 2.0, 0.4], &IDENTITY), None);
        assert!(dk([f64::NAN, 0.0, 0.0]).is_err());
        // Degenerate w1 || r3 of the textbook construction (q2 = 0) is fine.
        let sol = dk([0.5, 0.0, -0.7]).unwrap();
        let w1 = intermediate_axes([0.5, 0.0, -0.7])[0];
        assert!(max_abs(cross(&w1, &column(&sol.assembly[0], 2))) < 1e-15);
        for a in &sol.assembly {
            assert!(max_abs(constraints([0.5, 0.0, -0.7], a)) < 1e-15);
            assert_rotation(a, 1e-14);
        }
    }

    #[test]
    fn working_mode_parsing() {
        for m in WorkingMode::ALL {
            assert_eq!(m.to_string().parse::<WorkingMode>(), Ok(m));
        }
        let m: WorkingMode = " + , - ,+".parse().unwrap();
        assert_eq!(m, WorkingMode([Sign::Plus, Sign::Minus, Sign::Plus]));
        for bad in [
            "", "+,+", "+,+,+,", "+,+,+,+", "+;+;+", "(+,+,+)", "1,1,1", "++,+,+",
        ] {
            assert!(bad.parse::<WorkingMode>().is_err(), "{bad}");
        }
        let distinct: std::collections::HashSet<_> = WorkingMode::ALL.iter().collect();
        assert_eq!(distinct.len(), 8);
    }
}
