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

use crate::arith::interval::Interval;
use crate::arith::scalar::{Base, Real, Scalar};
use crate::model::stroke::{self, Words};
use crate::model::{
    half_angle_rotation, leg_params, lift2, pair, planar_joints, platform_increment,
    platform_increment_src, rotated_unit, unit_increment, ClearanceJoint, GeoParam, Model,
    PlanarFrame, PoseError, ONE, XY,
};

/// The words of the base joints' strokes.
const STROKE: Words = Words {
    joint: "joint",
    quantity: "",
    nominal: "would be at q =",
    unit: "rad",
    limits_as_checked: false,
};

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
    /// Distal lengths `l2_i`.
    l2: [B; 3],
    /// `(sin φ0, cos φ0)`.
    rot: [B; 2],
}

impl Model<3> for Rrr3 {
    type Nominal<B: Base> = Rrr3Nominal<B>;

    planar_model_common!();

    fn name(&self) -> &'static str {
        "3rrr"
    }
    fn joint_is_angle(&self) -> [bool; 3] {
        [true; 3]
    }

    fn nominal<B: Base>(&self, pose: &[Real; 3]) -> Result<Rrr3Nominal<B>, PoseError> {
        let frame = PlanarFrame::<B>::new(pose)?;
        let zero = B::cst(0.0);
        let one = B::cst(1.0);
        let mut nom = Rrr3Nominal {
            rb: [[zero; 2]; 3],
            u0: [[zero; 2]; 3],
            e0: [[zero; 2]; 3],
            l1: [zero; 3],
            q0: [zero; 3],
            stroke: [None; 3],
            pose: frame.pose,
            l2: [zero; 3],
            rot: [frame.s, frame.c],
        };
        for (i, leg) in self.legs.iter().enumerate() {
            let (l1, l2) = (B::real(leg.proximal), B::real(leg.distal));
            nom.l2[i] = l2;
            let (rb, d) = frame.leg(leg.base, leg.platform);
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
                        "leg {} cannot reach: B{} is {} from A{}, the links reach {} to {}",
                        i + 1,
                        i + 1,
                        super::mm(dn.estimate()),
                        i + 1,
                        super::mm((leg.proximal.f - leg.distal.f).abs()),
                        super::mm(leg.proximal.f + leg.distal.f)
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
            nom.stroke[i] = STROKE.check_nominal(i, q, leg.stroke)?;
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
        std::array::from_fn(|i| {
            let de = distal_increment(nom, d, t, i, cm1, sn);
            let e0: [S; 2] = lift2(nom.e0[i]);
            // `e0 + e0` is `2·e0` exactly (a sum instead of a product).
            de[0] * (e0[0] + e0[0] + de[0]) + de[1] * (e0[1] + e0[1] + de[1])
        })
    }

    fn conditions<S: Scalar>(&self, nom: &Rrr3Nominal<S::Base>, d: &[S; 3], t: &[S; 3]) -> Vec<S> {
        let (cm1, sn) = half_angle_rotation(d[2]);
        let mut out = Vec::with_capacity(9);
        for i in 0..3 {
            let de = distal_increment(nom, d, t, i, cm1, sn);
            let e = [S::lift(nom.e0[i][0]) + de[0], S::lift(nom.e0[i][1]) + de[1]];
            let u = rotated_unit(lift2(nom.u0[i]), t[i]);
            let cross = u[0] * e[1] - u[1] * e[0];
            out.push(if self.legs[i].mode >= 0 {
                -cross
            } else {
                cross
            });
        }
        stroke::push_conditions(&mut out, &nom.stroke, |i| S::lift(nom.q0[i]) + t[i]);
        out
    }

    fn geometric_parameters(&self) -> Vec<GeoParam> {
        leg_params(&[
            ("base", XY, false),
            ("proximal", ONE, false),
            ("distal", ONE, false),
            ("platform", XY, false),
        ])
    }

    fn clearance_joints(&self) -> Vec<ClearanceJoint> {
        planar_joints(&["elbow", "platform"])
    }

    /// `g` per leg: `ΔA_i` (2), `Δl1_i`, `Δl2_i`, `Δb_i` (2); then the clearance
    /// displacements of the elbow `M_i` and the platform joint `B_i` of each leg.
    fn residual_src<S: Scalar>(
        &self,
        nom: &Rrr3Nominal<S::Base>,
        d: &[S; 3],
        t: &[S; 3],
        g: &[S],
    ) -> [S; 3] {
        if g.is_empty() {
            return self.residual(nom, d, t);
        }
        let (cm1, sn) = half_angle_rotation(d[2]);
        std::array::from_fn(|i| {
            let de = distal_increment_src(nom, d, t, g, i, cm1, sn);
            let e0: [S; 2] = lift2(nom.e0[i]);
            let (l2, dl2) = (S::lift(nom.l2[i]), g[6 * i + 3]);
            de[0] * (e0[0] + e0[0] + de[0]) + de[1] * (e0[1] + e0[1] + de[1])
                - dl2 * (l2 + l2 + dl2)
        })
    }

    fn conditions_src<S: Scalar>(
        &self,
        nom: &Rrr3Nominal<S::Base>,
        d: &[S; 3],
        t: &[S; 3],
        g: &[S],
    ) -> Vec<S> {
        if g.is_empty() {
            return self.conditions(nom, d, t);
        }
        let (cm1, sn) = half_angle_rotation(d[2]);
        let mut out = Vec::with_capacity(9);
        for i in 0..3 {
            let de = distal_increment_src(nom, d, t, g, i, cm1, sn);
            let e = [S::lift(nom.e0[i][0]) + de[0], S::lift(nom.e0[i][1]) + de[1]];
            let u = rotated_unit(lift2(nom.u0[i]), t[i]);
            let cross = u[0] * e[1] - u[1] * e[0];
            out.push(if self.legs[i].mode >= 0 {
                -cross
            } else {
                cross
            });
        }
        stroke::push_conditions(&mut out, &nom.stroke, |i| S::lift(nom.q0[i]) + t[i]);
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
        STROKE.condition_name(self.legs.iter().map(|l| l.stroke.is_some()), 3, k)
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
    let du = unit_increment(u0, t[i]);
    [db[0] - l1 * du[0], db[1] - l1 * du[1]]
}

/// The distal increment with the geometry perturbed: `ΔB_i − ΔA_i − (l1 + Δl1)·Δu − Δl1·u0
/// + c_B − c_M`.
#[inline]
fn distal_increment_src<S: Scalar>(
    nom: &Rrr3Nominal<S::Base>,
    d: &[S; 3],
    t: &[S; 3],
    g: &[S],
    i: usize,
    cm1: S,
    sn: S,
) -> [S; 2] {
    let k = 6 * i;
    let db = platform_increment_src(d, cm1, sn, nom.rot, nom.rb[i], pair(g, k + 4));
    let (da, dl1) = (pair(g, k), g[k + 2]);
    let (cm, cb) = (pair(g, 18 + 4 * i), pair(g, 20 + 4 * i));
    let u0: [S; 2] = lift2(nom.u0[i]);
    let l1 = S::lift(nom.l1[i]) + dl1;
    let du = unit_increment(u0, t[i]);
    [
        db[0] - da[0] - l1 * du[0] - dl1 * u0[0] + cb[0] - cm[0],
        db[1] - da[1] - l1 * du[1] - dl1 * u0[1] + cb[1] - cm[1],
    ]
}
