//! The `3rrr` family: planar 3-RRR robots with actuated base revolutes
//! (the README, "Your own robot: design files"). Leg `i`: base joint `A_i`, proximal link `l1_i`,
//! elbow `M_i = A_i + l1_i (cos q_i, sin q_i)`, distal link `l2_i` to the platform joint
//! `B_i = P + Rot(φ) b_i`; `q_i` is the angle of the proximal link (rad). Inverse kinematics
//! with elbow mode `s_i = ±1`: `q_i = atan2(d_i) + s_i·acos((‖d_i‖² + l1_i² − l2_i²) /
//! (2 l1_i ‖d_i‖))`, `d_i = B_i − A_i`, reported in `(−π, π]`.
//!
//! Validity: no Type 1 singularity and the elbow mode kept: `−s_i·(u(q_i) × (B_i − M_i)) > 0`
//! (the cross product vanishes exactly when the distal link is aligned with the proximal
//! one, stretched or folded, and its sign is `−s_i` in mode `s_i`); the optional stroke
//! `[min, max]` bounds `q_i` (in the same `(−π, π]` determination as the nominal value).
//!
//! Pose increment `δ = (x − x0, y − y0, tan((φ − φ0)/2))`. With the nominal distal vector
//! `E_i0 = B_i0 − M_i0` (`‖E_i0‖ = l2_i` exactly) and its increment
//! `ΔE_i = ΔB_i − l1_i (u(q_i) − u(q_i0))`, the residual `‖E_i‖² − l2_i²` is written
//! `ΔE_i·(2 E_i0 + ΔE_i)`: no cancellation. `u(q_i0)` is computed without trigonometric
//! functions: `d̂_i` rotated by the elbow angle, whose cosine is the acos argument above.

use crate::interval::Interval;
use crate::measure::Measure;
use crate::model::{
    check_pose, half_angle_rotation, lift2, planar_actual_pose, platform_increment, rotate, Model,
    PoseError, PLANAR_LABELS,
};
use crate::scalar::{Base, Real, Scalar};

/// One leg of a planar 3-RRR.
#[derive(Clone, Debug, PartialEq)]
pub struct Rrr3Leg {
    /// Base joint `A_i` (base frame, m).
    pub base: [Real; 2],
    /// Proximal link length `l1_i` (m).
    pub proximal: Real,
    /// Distal link length `l2_i` (m).
    pub distal: Real,
    /// Platform joint `b_i` (platform frame, m).
    pub platform: [Real; 2],
    /// Elbow mode `s_i`: `+1` or `−1`.
    pub mode: i8,
    /// Optional range `[min, max]` of `q_i` (rad).
    pub stroke: Option<[Real; 2]>,
}

/// A planar 3-RRR robot.
#[derive(Clone, Debug, PartialEq)]
pub struct Rrr3 {
    /// The three legs, in joint order.
    pub legs: [Rrr3Leg; 3],
    /// Default input error bound of each joint (rad).
    pub eps: [Real; 3],
}

impl Rrr3 {
    fn stroke_conditions(&self) -> impl Iterator<Item = (usize, bool)> + '_ {
        (0..3)
            .filter(|&i| self.legs[i].stroke.is_some())
            .flat_map(|i| [(i, false), (i, true)])
    }
}

/// Nominal data of the 3-RRR.
#[derive(Clone, Debug)]
pub struct Rrr3Nominal<B> {
    /// Platform vectors `Rot(φ0) b_i`.
    rb: [[B; 2]; 3],
    /// `u(q_i0) = (cos q_i0, sin q_i0)`.
    u0: [[B; 2]; 3],
    /// Nominal distal vectors `E_i0`.
    e0: [[B; 2]; 3],
    /// Proximal lengths.
    l1: [B; 3],
    /// Nominal joint angles (in `(−π, π]`; in intervals only for legs with a stroke, zero
    /// otherwise: the intervals' nominal data never reports joints).
    q0: [B; 3],
    stroke: [Option<[B; 2]>; 3],
    pose: [f64; 3],
}

impl Model<3> for Rrr3 {
    type Nominal<B: Base> = Rrr3Nominal<B>;

    fn name(&self) -> &'static str {
        "3rrr"
    }
    fn pose_labels(&self) -> [&'static str; 3] {
        PLANAR_LABELS
    }
    fn pose_is_angle(&self) -> [bool; 3] {
        [false, false, true]
    }
    fn joint_is_angle(&self) -> [bool; 3] {
        [true; 3]
    }
    fn measures(&self) -> &'static [Measure] {
        &[Measure::PLANAR_POSITION, Measure::PLANAR_ORIENTATION]
    }
    fn reference_eps(&self) -> Real {
        self.eps[0]
    }

    fn nominal<B: Base>(&self, pose: &[Real; 3]) -> Result<Rrr3Nominal<B>, PoseError> {
        check_pose(pose, self.pose_labels(), self.pose_is_angle())?;
        let (x0, y0) = (B::real(pose[0]), B::real(pose[1]));
        let (s, c) = B::real(pose[2]).sin_cos();
        let zero = B::cst(0.0);
        let one = B::cst(1.0);
        let mut nom = Rrr3Nominal {
            rb: [[zero; 2]; 3],
            u0: [[zero; 2]; 3],
            e0: [[zero; 2]; 3],
            l1: [zero; 3],
            q0: [zero; 3],
            stroke: [None; 3],
            pose: [pose[0].f, pose[1].f, pose[2].f],
        };
        for (i, leg) in self.legs.iter().enumerate() {
            let a = leg.base.map(B::real);
            let (l1, l2) = (B::real(leg.proximal), B::real(leg.distal));
            let rb = rotate(s, c, leg.platform.map(B::real));
            let d = [x0 + rb[0] - a[0], y0 + rb[1] - a[1]];
            let dn = (d[0].sqr() + d[1].sqr()).sqrt();
            if dn.maybe_zero(1e-12) {
                return Err(PoseError::Singular(format!(
                    "platform joint B{} coincides with base joint A{}: the proximal angle is undefined",
                    i + 1,
                    i + 1
                )));
            }
            // cosine of the elbow angle between d_i and the proximal link
            let cg = (dn.sqr() + l1.sqr() - l2.sqr()) / (B::cst(2.0) * l1 * dn);
            let sg2 = (one - cg) * (one + cg);
            if !sg2.certainly_positive() {
                if (-sg2).certainly_positive() {
                    return Err(PoseError::Unreachable(format!(
                        "leg {} cannot reach: B{} is {:.6} m from A{}, the links reach [{}, {}] m",
                        i + 1,
                        i + 1,
                        dn.estimate(),
                        i + 1,
                        (leg.proximal.f - leg.distal.f).abs(),
                        leg.proximal.f + leg.distal.f
                    )));
                }
                return Err(PoseError::Singular(format!(
                    "Type 1 singularity: leg {} is fully stretched or folded",
                    i + 1
                )));
            }
            let sg = if leg.mode >= 0 {
                sg2.sqrt()
            } else {
                -sg2.sqrt()
            };
            // u0 = Rot(s_i γ_i) d̂_i
            let u0 = [(cg * d[0] - sg * d[1]) / dn, (sg * d[0] + cg * d[1]) / dn];
            let e0 = [d[0] - l1 * u0[0], d[1] - l1 * u0[1]];
            // q_i0 itself: an estimate for reports, and an enclosure only where a stroke needs
            // it (the interval atan2 is the costliest step of the set-up otherwise).
            if B::RIGOROUS && leg.stroke.is_none() {
                nom.rb[i] = rb;
                nom.u0[i] = u0;
                nom.e0[i] = e0;
                nom.l1[i] = l1;
                continue;
            }
            let mut q = d[1].atan2(d[0]) + sg.atan2(cg);
            // into (−π, π]
            let turns = (q.estimate() / std::f64::consts::TAU).round();
            if turns != 0.0 {
                let tau = B::real(Real {
                    iv: Interval::PI * Interval::point(2.0),
                    f: std::f64::consts::TAU,
                });
                q = q - B::cst(turns) * tau;
            }
            if let Some([lo, hi]) = leg.stroke {
                let (lo_b, hi_b) = (B::real(lo), B::real(hi));
                if !(q - lo_b).certainly_positive() || !(hi_b - q).certainly_positive() {
                    return Err(PoseError::Unreachable(format!(
                        "joint {} would be at q = {:.6} rad, outside its stroke [{}, {}] rad",
                        i + 1,
                        q.estimate(),
                        lo.f,
                        hi.f
                    )));
                }
                nom.stroke[i] = Some([lo_b, hi_b]);
            }
            nom.rb[i] = rb;
            nom.u0[i] = u0;
            nom.e0[i] = e0;
            nom.l1[i] = l1;
            nom.q0[i] = q;
        }
        Ok(nom)
    }

    fn nominal_joints(&self, nom: &Rrr3Nominal<f64>) -> [f64; 3] {
        nom.q0
    }

    #[inline]
    fn residual<S: Scalar>(&self, nom: &Rrr3Nominal<S::Base>, d: &[S; 3], t: &[S; 3]) -> [S; 3] {
        let (cm1, sn) = half_angle_rotation(d[2]);
        let two = S::cst(2.0);
        std::array::from_fn(|i| {
            let de = distal_increment(nom, d, t, i, cm1, sn);
            let e0: [S; 2] = lift2(nom.e0[i]);
            de[0] * (two * e0[0] + de[0]) + de[1] * (two * e0[1] + de[1])
        })
    }

    fn conditions<S: Scalar>(&self, nom: &Rrr3Nominal<S::Base>, d: &[S; 3], t: &[S; 3]) -> Vec<S> {
        let (cm1, sn) = half_angle_rotation(d[2]);
        let mut out = Vec::with_capacity(9);
        for i in 0..3 {
            let de = distal_increment(nom, d, t, i, cm1, sn);
            let e = [S::lift(nom.e0[i][0]) + de[0], S::lift(nom.e0[i][1]) + de[1]];
            let u0: [S; 2] = lift2(nom.u0[i]);
            let (st, vt) = t[i].sin_vers_small();
            let u = [
                u0[0] + u0[0] * vt - u0[1] * st,
                u0[1] + u0[1] * vt + u0[0] * st,
            ];
            let cross = u[0] * e[1] - u[1] * e[0];
            out.push(if self.legs[i].mode >= 0 {
                -cross
            } else {
                cross
            });
        }
        for (i, upper) in self.stroke_conditions() {
            if let Some([lo, hi]) = nom.stroke[i] {
                let q = S::lift(nom.q0[i]) + t[i];
                out.push(if upper {
                    S::lift(hi) - q
                } else {
                    q - S::lift(lo)
                });
            }
        }
        out
    }

    fn condition_name(&self, k: usize) -> String {
        if k < 3 {
            let sign = if self.legs[k].mode >= 0 { '+' } else { '-' };
            return format!(
                "leg {} stays in elbow mode \"{sign}\" (Type 1 singularity, distal link aligned with the proximal one, excluded)",
                k + 1
            );
        }
        match self.stroke_conditions().nth(k - 3) {
            Some((i, false)) => format!("joint {} stays above its lower stroke limit", i + 1),
            Some((i, true)) => format!("joint {} stays below its upper stroke limit", i + 1),
            None => format!("condition {k}"),
        }
    }

    fn actual_pose(&self, nom: &Rrr3Nominal<f64>, d: &[f64; 3]) -> [f64; 3] {
        planar_actual_pose(&nom.pose, d)
    }
}

/// `ΔE_i = ΔB_i − l1_i (u(q_i0 + t_i) − u(q_i0))`.
#[inline]
fn distal_increment<S: Scalar>(
    nom: &Rrr3Nominal<S::Base>,
    d: &[S; 3],
    t: &[S; 3],
    i: usize,
    cm1: S,
    sn: S,
) -> [S; 2] {
    let db = platform_increment(d, cm1, sn, lift2(nom.rb[i]));
    let u0: [S; 2] = lift2(nom.u0[i]);
    let l1 = S::lift(nom.l1[i]);
    let (st, vt) = t[i].sin_vers_small();
    [
        db[0] - l1 * (u0[0] * vt - u0[1] * st),
        db[1] - l1 * (u0[1] * vt + u0[0] * st),
    ]
}
