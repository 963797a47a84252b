//! The Agile Eye (3-RRR spherical wrist, all adjacent axes orthogonal) — `agile-eye` — as in
//! the README ("The robots and their conventions").
//!
//! Frame A: base axes `u_i = e_i`; intermediate axes
//! `w_i = cos q_i u_(i−1) − sin q_i u_(i+1)`; platform axes `v_i = R_A v_i'` with
//! `v_1' = e2, v_2' = e3, v_3' = e1`; constraints `w_i · v_i = 0`. User-facing orientation:
//! Tilt-and-Torsion angles `(φ, θ, σ)` of the symmetric frame S,
//! `R_S = Rz(φ) Ry(θ) Rz(σ − φ)`, `R_A = Q R_S Rz(−60°) Qᵀ`.
//!
//! Pose increment: the Gibbs vector `g` of the relative rotation `r = R_S0ᵀ R_S1`
//! (`r = I + 2([g]× + [g]×²)/(1 + |g|²)`, rational: no transcendental in the hot loop).
//! With `M0 = Q R_S0` and `v_i'' = Rz(−60°) Qᵀ v_i'`, the actual platform axis is
//! `v_i = M0 r v_i''` and the residual is `G_i = (M0ᵀ w_i) · (r v_i'')`, written as
//! `a_i0 · Δv_i + (M0ᵀ Δw_i) · (v_i'' + Δv_i)` using `a_i0 · v_i'' = w_i0 · v_i0 = 0`.

use crate::arith::interval::Interval;
use crate::arith::scalar::{Base, Real, Scalar};
use crate::model::measure::Measure;
use crate::model::rotation::{
    dot, gibbs_increment, gibbs_increment_matrix, lift3, mat_mul, rz, tt_actual_pose,
};
pub use crate::model::rotation::{tt_angles, tt_rotation};
use crate::model::{check_pose, Model, PoseError};

/// Sign of one leg's working mode.
pub type LegMode = i8;

/// The Agile Eye in one of its 8 working modes.
#[derive(Clone, Debug)]
pub struct AgileEye {
    /// Working mode signs per leg (`+1` or `−1`); `(+,+,+)` is the default.
    pub mode: [LegMode; 3],
}

impl Default for AgileEye {
    fn default() -> Self {
        AgileEye { mode: [1; 3] }
    }
}

impl AgileEye {
    /// Parses a working mode written `+,+,+`, `+,-,+`, … (also without commas: `+-+`).
    pub fn parse_mode(text: &str) -> Option<[LegMode; 3]> {
        let signs: Vec<LegMode> = text
            .chars()
            .filter(|c| !c.is_whitespace() && *c != ',' && *c != '(' && *c != ')')
            .map(|c| match c {
                '+' => Some(1),
                '-' | '−' => Some(-1),
                _ => None,
            })
            .collect::<Option<Vec<_>>>()?;
        if signs.len() == 3 {
            Some([signs[0], signs[1], signs[2]])
        } else {
            None
        }
    }
}

/// Nominal data of the Agile Eye.
#[derive(Clone, Debug)]
pub struct AgileEyeNominal<B> {
    /// `v_i''`, the platform axes in the nominal S frame.
    vpp: [[B; 3]; 3],
    /// `M0ᵀ u_(i−1)` and `M0ᵀ u_(i+1)` per leg.
    prev: [[B; 3]; 3],
    next: [[B; 3]; 3],
    /// `(cos q_i0, sin q_i0)`.
    cs0: [[B; 2]; 3],
    /// `a_i0 = M0ᵀ w_i0`.
    a0: [[B; 3]; 3],
    sign: [B; 3],
    /// Nominal `R_S0` (estimate, for reports).
    rs0: [[f64; 3]; 3],
    q0: [f64; 3],
}

fn transpose<S: Copy>(a: &[[S; 3]; 3]) -> [[S; 3]; 3] {
    std::array::from_fn(|i| std::array::from_fn(|j| a[j][i]))
}

/// `Q = [x_S y_S z_S]` (columns), exactly enclosed.
fn q_matrix_of<B: Base>() -> [[B; 3]; 3] {
    let i2 = B::cst(2.0).sqrt().recip();
    let i6 = B::cst(6.0).sqrt().recip();
    let i3 = B::cst(3.0).sqrt().recip();
    let o = B::cst(0.0);
    let two = B::cst(2.0);
    [[o, two * i6, -i3], [i2, -i6, -i3], [-i2, -i6, -i3]]
}

/// The pose-independent matrices `Q` and `Rz(−60°) Qᵀ`, computed once in both number types
/// (each entry a [`Real`]: the float estimate and the enclosure, by the same formulas).
struct Constants {
    q: [[Real; 3]; 3],
    rz_m60_qt: [[Real; 3]; 3],
}

static CONSTANTS: std::sync::LazyLock<Constants> = std::sync::LazyLock::new(|| {
    fn pair(f: [[f64; 3]; 3], iv: [[Interval; 3]; 3]) -> [[Real; 3]; 3] {
        std::array::from_fn(|i| {
            std::array::from_fn(|j| Real {
                iv: iv[i][j],
                f: f[i][j],
            })
        })
    }
    Constants {
        q: pair(q_matrix_of::<f64>(), q_matrix_of::<Interval>()),
        rz_m60_qt: pair(rz_m60_qt_of::<f64>(), rz_m60_qt_of::<Interval>()),
    }
});

/// `Q`, from [`CONSTANTS`].
fn q_matrix<B: Base>() -> [[B; 3]; 3] {
    CONSTANTS.q.map(|row| row.map(B::real))
}

/// `R_A = Q R_S Rz(−60°) Qᵀ`.
pub fn frame_a_rotation<B: Base>(rs: &[[B; 3]; 3]) -> [[B; 3]; 3] {
    let q = q_matrix::<B>();
    mat_mul(&mat_mul(&q, rs), &rz_m60_qt::<B>())
}

/// `Rz(−60°) Qᵀ`, from [`CONSTANTS`].
fn rz_m60_qt<B: Base>() -> [[B; 3]; 3] {
    CONSTANTS.rz_m60_qt.map(|row| row.map(B::real))
}

/// `Rz(−60°) Qᵀ`, computed.
fn rz_m60_qt_of<B: Base>() -> [[B; 3]; 3] {
    let h = B::cst(0.5);
    let r3h = B::cst(3.0).sqrt() * h;
    mat_mul(&rz(-r3h, h), &transpose(&q_matrix_of::<B>()))
}

/// `(r − I)v` for the matrix of [`gibbs_increment_matrix`].
#[inline]
fn apply<S: Scalar>(a: &[[S; 3]; 3], v: &[S; 3]) -> [S; 3] {
    std::array::from_fn(|i| a[i][0] * v[0] + a[i][1] * v[1] + a[i][2] * v[2])
}

/// `(r − I)·vpp_k` for the three platform axes: over intervals through the shared matrix of
/// [`gibbs_increment_matrix`] (fewer interval products), in floating point leg by leg.
#[inline]
fn axis_increments<S: Scalar>(nom: &AgileEyeNominal<S::Base>, g: &[S; 3]) -> [[S; 3]; 3] {
    if <S::Base as Base>::RIGOROUS {
        let rm = gibbs_increment_matrix(g);
        std::array::from_fn(|k| apply(&rm, &lift3::<S>(&nom.vpp[k])))
    } else {
        std::array::from_fn(|k| gibbs_increment(g, &lift3::<S>(&nom.vpp[k])))
    }
}

impl Model<3> for AgileEye {
    type Nominal<B: Base> = AgileEyeNominal<B>;

    fn name(&self) -> &'static str {
        "agile-eye"
    }
    fn pose_labels(&self) -> [&'static str; 3] {
        ["phi", "theta", "sigma"]
    }
    fn pose_is_angle(&self) -> [bool; 3] {
        [true; 3]
    }
    fn joint_is_angle(&self) -> [bool; 3] {
        [true; 3]
    }
    fn measures(&self) -> &'static [Measure] {
        &[Measure::TILT, Measure::TORSION]
    }
    fn reference_eps(&self) -> Real {
        Real::decimal("0.01").expect("literal").scaled(Real::deg())
    }

    fn nominal<B: Base>(&self, pose: &[Real; 3]) -> Result<AgileEyeNominal<B>, PoseError> {
        check_pose(pose, self.pose_labels(), self.pose_is_angle())?;
        let rs0 = tt_rotation::<B>(pose);
        let m0 = mat_mul(&q_matrix::<B>(), &rs0);
        let p = rz_m60_qt::<B>();
        let col = |j: usize| [p[0][j], p[1][j], p[2][j]];
        let vpp = [col(1), col(2), col(0)];
        let zero = B::cst(0.0);
        let mut nom = AgileEyeNominal {
            vpp,
            prev: [[zero; 3]; 3],
            next: [[zero; 3]; 3],
            cs0: [[zero; 2]; 3],
            a0: [[zero; 3]; 3],
            sign: [zero; 3],
            rs0: std::array::from_fn(|i| std::array::from_fn(|j| rs0[i][j].estimate())),
            q0: [0.0; 3],
        };
        for k in 0..3 {
            let (ip, inx) = ((k + 2) % 3, (k + 1) % 3);
            // M0ᵀ e_j is row j of M0.
            nom.prev[k] = m0[ip];
            nom.next[k] = m0[inx];
            let sign = B::cst(f64::from(self.mode[k].signum()));
            let a = sign * dot(&vpp[k], &m0[ip]);
            let b = sign * dot(&vpp[k], &m0[inx]);
            let n = (a.sqr() + b.sqr()).sqrt();
            if n.maybe_zero(1e-12) {
                return Err(PoseError::Singular(format!(
                    "platform axis v{} is aligned with base axis u{} (singularity curve)",
                    k + 1,
                    k + 1
                )));
            }
            let (s0, c0) = (a / n, b / n);
            nom.cs0[k] = [c0, s0];
            nom.a0[k] = std::array::from_fn(|j| c0 * nom.prev[k][j] - s0 * nom.next[k][j]);
            nom.sign[k] = sign;
            nom.q0[k] = a.estimate().atan2(b.estimate());
        }
        Ok(nom)
    }

    fn nominal_joints(&self, nom: &AgileEyeNominal<f64>) -> [f64; 3] {
        nom.q0
    }

    #[inline]
    fn residual<S: Scalar>(
        &self,
        nom: &AgileEyeNominal<S::Base>,
        d: &[S; 3],
        t: &[S; 3],
    ) -> [S; 3] {
        let dvs = axis_increments(nom, d);
        std::array::from_fn(|k| {
            let vpp = lift3::<S>(&nom.vpp[k]);
            let dv = dvs[k];
            let (c0, s0) = (S::lift(nom.cs0[k][0]), S::lift(nom.cs0[k][1]));
            let (st, vt) = t[k].sin_vers_small();
            let dc = c0 * vt - s0 * st;
            let ds = s0 * vt + c0 * st;
            let prev = lift3::<S>(&nom.prev[k]);
            let next = lift3::<S>(&nom.next[k]);
            let da: [S; 3] = std::array::from_fn(|j| dc * prev[j] - ds * next[j]);
            let v: [S; 3] = std::array::from_fn(|j| vpp[j] + dv[j]);
            dot(&lift3::<S>(&nom.a0[k]), &dv) + dot(&da, &v)
        })
    }

    fn conditions<S: Scalar>(
        &self,
        nom: &AgileEyeNominal<S::Base>,
        d: &[S; 3],
        t: &[S; 3],
    ) -> Vec<S> {
        let dvs = axis_increments(nom, d);
        (0..3)
            .map(|k| {
                let vpp = lift3::<S>(&nom.vpp[k]);
                let dv = dvs[k];
                let v: [S; 3] = std::array::from_fn(|j| vpp[j] + dv[j]);
                let (c0, s0) = (S::lift(nom.cs0[k][0]), S::lift(nom.cs0[k][1]));
                let (st, vt) = t[k].sin_vers_small();
                let c = c0 + c0 * vt - s0 * st;
                let s = s0 + s0 * vt + c0 * st;
                let a = dot(&v, &lift3::<S>(&nom.prev[k]));
                let b = dot(&v, &lift3::<S>(&nom.next[k]));
                S::lift(nom.sign[k]) * (s * a + c * b)
            })
            .collect()
    }

    fn condition_name(&self, k: usize) -> String {
        format!(
            "leg {} stays in its working mode (v{} = ±u{}, a singularity curve, excluded)",
            k + 1,
            k + 1,
            k + 1
        )
    }

    fn actual_pose(&self, nom: &AgileEyeNominal<f64>, d: &[f64; 3]) -> [f64; 3] {
        tt_actual_pose(&nom.rs0, d)
    }
}
