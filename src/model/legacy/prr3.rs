//! 3-PRR planar robot with actuated prismatic joints (`3prr`), as in
//! the README ("The robots and their conventions"): guide points `A_i = 0.35 n_i`, clockwise guide directions
//! `t_i = (sin a_i, −cos a_i)`, sliders `B_i = A_i + q_i t_i`, platform joints
//! `C_i = P + Rot(φ) 0.10 n_i`, links `|B_i C_i| = 0.40`, working mode "+", stroke
//! `q_i ∈ [−0.26, 0.50]` m.
//!
//! Pose increment `δ = (x − x0, y − y0, tan((φ − φ0)/2))`. With the nominal leg vector
//! `D_i0 = C_i0 − B_i0` (`|D_i0| = 0.40` exactly) and its increment `Δ_i`, the residual
//! `|D_i|² − 0.40²` is written `Δ_i · (2 D_i0 + Δ_i)`: no cancellation.

use crate::arith::scalar::{Base, Real, Scalar};
use crate::model::measure::Measure;
use crate::model::{check_pose, half_angle_rotation, planar_directions, Model, PoseError};

/// The 3-PRR robot of the planar accuracy paper.
#[derive(Clone, Debug)]
pub struct Prr3 {
    /// `|OA_i|` (m).
    pub base_radius: Real,
    /// `|PC_i|` (m).
    pub platform_radius: Real,
    /// `|B_i C_i|` (m).
    pub link: Real,
    /// Stroke limits of every slider `[min, max]` (m).
    pub stroke: [Real; 2],
}

impl Default for Prr3 {
    fn default() -> Self {
        let d = |s| Real::decimal(s).expect("literal");
        Prr3 {
            base_radius: d("0.35"),
            platform_radius: d("0.10"),
            link: d("0.40"),
            stroke: [d("-0.26"), d("0.50")],
        }
    }
}

/// Nominal data of the 3-PRR.
#[derive(Clone, Debug)]
pub struct Prr3Nominal<B> {
    /// Platform vectors `Rot(φ0) 0.1 n_i`.
    rc: [[B; 2]; 3],
    /// Guide directions `t_i`.
    tg: [[B; 2]; 3],
    /// Nominal leg vectors `D_i0 = C_i0 − B_i0`.
    d0: [[B; 2]; 3],
    /// Nominal slider positions.
    q0: [B; 3],
    stroke: [B; 2],
    pose: [f64; 3],
}

impl Model<3> for Prr3 {
    type Nominal<B: Base> = Prr3Nominal<B>;

    fn name(&self) -> &'static str {
        "3prr"
    }
    fn pose_labels(&self) -> [&'static str; 3] {
        ["x", "y", "phi"]
    }
    fn pose_is_angle(&self) -> [bool; 3] {
        [false, false, true]
    }
    fn joint_is_angle(&self) -> [bool; 3] {
        [false; 3]
    }
    fn measures(&self) -> &'static [Measure] {
        &[Measure::PLANAR_POSITION, Measure::PLANAR_ORIENTATION]
    }
    fn reference_eps(&self) -> Real {
        Real::decimal("1e-5").expect("literal")
    }

    fn nominal<B: Base>(&self, pose: &[Real; 3]) -> Result<Prr3Nominal<B>, PoseError> {
        check_pose(pose, self.pose_labels(), self.pose_is_angle())?;
        let dirs = planar_directions::<B>();
        let ra = B::real(self.base_radius);
        let rp = B::real(self.platform_radius);
        let link2 = B::real(self.link).sqr();
        let stroke = [B::real(self.stroke[0]), B::real(self.stroke[1])];
        let (x0, y0) = (B::real(pose[0]), B::real(pose[1]));
        let (s, c) = B::real(pose[2]).sin_cos();
        let zero = B::cst(0.0);
        let mut nom = Prr3Nominal {
            rc: [[zero; 2]; 3],
            tg: [[zero; 2]; 3],
            d0: [[zero; 2]; 3],
            q0: [zero; 3],
            stroke,
            pose: [pose[0].f, pose[1].f, pose[2].f],
        };
        for i in 0..3 {
            let n = dirs[i];
            let tg = [n[1], -n[0]];
            let b = [rp * n[0], rp * n[1]];
            let rc = [c * b[0] - s * b[1], s * b[0] + c * b[1]];
            // d = C_i0 − A_i
            let d = [x0 + rc[0] - ra * n[0], y0 + rc[1] - ra * n[1]];
            let nd = n[0] * d[0] + n[1] * d[1];
            let disc = link2 - nd.sqr();
            if !disc.certainly_positive() {
                if (-disc).certainly_positive() {
                    return Err(PoseError::Unreachable(format!(
                        "leg {} is too short (the platform joint C{} is {:.6} m from guide {}, link is 0.40 m)",
                        i + 1,
                        i + 1,
                        nd.estimate().abs(),
                        i + 1
                    )));
                }
                return Err(PoseError::Singular(format!(
                    "Type 1 singularity: leg {} is perpendicular to its guide",
                    i + 1
                )));
            }
            let q = tg[0] * d[0] + tg[1] * d[1] + disc.sqrt();
            if !(q - stroke[0]).certainly_positive() || !(stroke[1] - q).certainly_positive() {
                return Err(PoseError::Unreachable(format!(
                    "slider {} would be at q = {:.6} m, outside its stroke [-0.26, 0.50] m",
                    i + 1,
                    q.estimate()
                )));
            }
            nom.rc[i] = rc;
            nom.tg[i] = tg;
            nom.q0[i] = q;
            // D_i0 = C_i0 − (A_i + q t_i) = d − q t_i
            nom.d0[i] = [d[0] - q * tg[0], d[1] - q * tg[1]];
        }
        Ok(nom)
    }

    fn nominal_joints(&self, nom: &Prr3Nominal<f64>) -> [f64; 3] {
        nom.q0
    }

    #[inline]
    fn residual<S: Scalar>(&self, nom: &Prr3Nominal<S::Base>, d: &[S; 3], t: &[S; 3]) -> [S; 3] {
        let (cm1, sn) = half_angle_rotation(d[2]);
        std::array::from_fn(|i| {
            let dd = leg_increment(nom, d, t, i, cm1, sn);
            let d0 = [S::lift(nom.d0[i][0]), S::lift(nom.d0[i][1])];
            let two = S::cst(2.0);
            dd[0] * (two * d0[0] + dd[0]) + dd[1] * (two * d0[1] + dd[1])
        })
    }

    fn conditions<S: Scalar>(&self, nom: &Prr3Nominal<S::Base>, d: &[S; 3], t: &[S; 3]) -> Vec<S> {
        let (cm1, sn) = half_angle_rotation(d[2]);
        let mut out = Vec::with_capacity(9);
        for i in 0..3 {
            let dd = leg_increment(nom, d, t, i, cm1, sn);
            let tg = [S::lift(nom.tg[i][0]), S::lift(nom.tg[i][1])];
            let dl = [S::lift(nom.d0[i][0]) + dd[0], S::lift(nom.d0[i][1]) + dd[1]];
            // working mode "+": t_i · (C_i − B_i) < 0
            out.push(-(tg[0] * dl[0] + tg[1] * dl[1]));
        }
        for i in 0..3 {
            let q = S::lift(nom.q0[i]) + t[i];
            out.push(q - S::lift(nom.stroke[0]));
            out.push(S::lift(nom.stroke[1]) - q);
        }
        out
    }

    fn condition_name(&self, k: usize) -> String {
        match k {
            0..=2 => format!(
                "leg {} stays in working mode \"+\" (Type 1 singularity, leg perpendicular to its guide, excluded)",
                k + 1
            ),
            _ => {
                let leg = (k - 3) / 2 + 1;
                let which = if (k - 3).is_multiple_of(2) { "lower" } else { "upper" };
                format!("slider {leg} stays above its {which} stroke limit")
                    .replace("above its upper", "below its upper")
            }
        }
    }

    fn actual_pose(&self, nom: &Prr3Nominal<f64>, d: &[f64; 3]) -> [f64; 3] {
        [
            nom.pose[0] + d[0],
            nom.pose[1] + d[1],
            nom.pose[2] + 2.0 * d[2].atan(),
        ]
    }
}

/// `Δ_i = (dx, dy) + (Rot(Δφ) − I) Rot(φ0) 0.1 n_i − t_i·(q_i − q_i0)`.
#[inline]
fn leg_increment<S: Scalar>(
    nom: &Prr3Nominal<S::Base>,
    d: &[S; 3],
    t: &[S; 3],
    i: usize,
    cm1: S,
    sn: S,
) -> [S; 2] {
    let rc = [S::lift(nom.rc[i][0]), S::lift(nom.rc[i][1])];
    let tg = [S::lift(nom.tg[i][0]), S::lift(nom.tg[i][1])];
    [
        d[0] + cm1 * rc[0] - sn * rc[1] - tg[0] * t[i],
        d[1] + sn * rc[0] + cm1 * rc[1] - tg[1] * t[i],
    ]
}
