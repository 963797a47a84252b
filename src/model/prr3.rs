//! The `3prr` family: planar 3-PRR robots with actuated sliders on fixed guides
//! (the README, "Your own robot: design files"): guide origins `G_i`, guide directions `t_i`
//! (normalised here, in intervals), sliders `P_i = G_i + q_i t̂_i` (`q_i` in metres), platform
//! joints `C_i = P + Rot(φ) c_i`, links `|P_i C_i| = L_i`, working mode `s_i = ±1` per leg,
//! optional stroke per slider. The built-in `3prr` of the planar accuracy paper is the design
//! `G_i = 0.35 n_i`, `t̂_i = (sin a_i, −cos a_i)`, `L_i = 0.40`, `c_i = 0.10 n_i`, mode `+`,
//! stroke `[−0.26, 0.50]` m ([`Prr3::default`]).
//!
//! Inverse kinematics: `q_i = t̂_i·d_i + s_i·sqrt(L_i² − (n̂_i·d_i)²)`, `d_i = C_i − G_i`,
//! `n̂_i = Rot(90°) t̂_i`. Working mode: `s_i·(t̂_i·(P_i − C_i)) > 0`, i.e. the sign of the
//! square root is kept; it vanishes exactly at the Type 1 singularity (link perpendicular to
//! its guide).
//!
//! Pose increment `δ = (x − x0, y − y0, tan((φ − φ0)/2))`. With the nominal leg vector
//! `D_i0 = C_i0 − P_i0` (`|D_i0| = L_i` exactly) and its increment `Δ_i`, the residual
//! `|D_i|² − L_i²` is written `Δ_i · (2 D_i0 + Δ_i)`: no cancellation.

use crate::arith::scalar::{Base, Real, Scalar};
use crate::model::stroke::{self, Words};
use crate::model::{
    half_angle_rotation, leg_params, lift2, pair, planar_joints, platform_increment_src,
    polar_point, ClearanceJoint, GeoParam, Model, PlanarFrame, PoseError, ONE, XY,
};

/// The words of the sliders' strokes.
const STROKE: Words = Words {
    joint: "slider",
    quantity: "",
    nominal: "would be at q =",
    unit: "m",
    limits_as_checked: false,
};

/// One leg of a 3-PRR.
#[derive(Clone, Debug, PartialEq)]
pub struct Prr3Leg {
    /// Guide origin `G_i` (base frame, m): the slider is there at `q_i = 0`.
    pub guide_origin: [Real; 2],
    /// Guide direction `t_i` (any non-zero length; normalised by the model).
    pub guide_direction: [Real; 2],
    /// Whether `guide_direction` is *exactly* a unit vector (given by a polar angle with exact
    /// `cos`/`sin`), so that it is used as it is instead of being normalised in intervals
    /// (which would widen the built-in's enclosures). Set it only for exactly unit vectors;
    /// one whose squared length certainly differs from 1 is normalised anyway.
    pub direction_is_unit: bool,
    /// Link length `L_i` (m).
    pub length: Real,
    /// Platform joint `c_i` (platform frame, m).
    pub platform: [Real; 2],
    /// Working mode `s_i`: `+1` or `−1`.
    pub mode: i8,
    /// Optional stroke `[min, max]` of the slider (m).
    pub stroke: Option<[Real; 2]>,
}

/// A 3-PRR robot.
#[derive(Clone, Debug, PartialEq)]
pub struct Prr3 {
    /// The three legs, in joint order.
    pub legs: [Prr3Leg; 3],
    /// Default input error bound of each joint (m).
    pub eps: [Real; 3],
}

impl Default for Prr3 {
    /// The robot of the planar accuracy paper.
    fn default() -> Self {
        let d = |s| Real::decimal(s).expect("literal");
        Prr3::radial(
            d("0.35"),
            d("0.10"),
            d("0.40"),
            Some([d("-0.26"), d("0.50")]),
        )
    }
}

impl Prr3 {
    /// The symmetric design: guide origins at radius `base` and platform joints at radius
    /// `platform` at the polar angles `a_i` = 90°, 210°, 330°, clockwise tangent guides
    /// `(sin a_i, −cos a_i)` (polar angle `a_i − 90°`), links `link`, mode `+`, the same stroke
    /// on every slider, ε = 10 µm.
    pub fn radial(base: Real, platform: Real, link: Real, stroke: Option<[Real; 2]>) -> Prr3 {
        let one = Real::from_f64(1.0);
        let pt = |r, a| polar_point(r, a).expect("multiple of 30 degrees");
        let leg = |a: i64| Prr3Leg {
            guide_origin: pt(base, a),
            guide_direction: pt(one, a - 90),
            direction_is_unit: true,
            length: link,
            platform: pt(platform, a),
            mode: 1,
            stroke,
        };
        Prr3 {
            legs: [leg(90), leg(210), leg(330)],
            eps: [Real::decimal("1e-5").expect("literal"); 3],
        }
    }
}

/// Nominal data of the 3-PRR.
#[derive(Clone, Debug)]
pub struct Prr3Nominal<B> {
    /// Platform vectors `Rot(φ0) c_i`.
    rc: [[B; 2]; 3],
    /// Unit guide directions `t̂_i`.
    tg: [[B; 2]; 3],
    /// Nominal leg vectors `D_i0 = C_i0 − P_i0`.
    d0: [[B; 2]; 3],
    /// Nominal slider positions.
    q0: [B; 3],
    /// Working modes as `±1`.
    mode: [B; 3],
    /// Strokes of the sliders that have one.
    stroke: [Option<[B; 2]>; 3],
    pose: [f64; 3],
    /// Link lengths `L_i`.
    link: [B; 3],
    /// `(sin φ0, cos φ0)`.
    rot: [B; 2],
}

impl Model<3> for Prr3 {
    type Nominal<B: Base> = Prr3Nominal<B>;

    planar_model_common!();

    fn name(&self) -> &'static str {
        "3prr"
    }
    fn joint_is_angle(&self) -> [bool; 3] {
        [false; 3]
    }

    fn nominal<B: Base>(&self, pose: &[Real; 3]) -> Result<Prr3Nominal<B>, PoseError> {
        let frame = PlanarFrame::<B>::new(pose)?;
        let zero = B::cst(0.0);
        let mut nom = Prr3Nominal {
            rc: [[zero; 2]; 3],
            tg: [[zero; 2]; 3],
            d0: [[zero; 2]; 3],
            q0: [zero; 3],
            mode: [zero; 3],
            stroke: [None; 3],
            pose: frame.pose,
            link: [zero; 3],
            rot: [frame.s, frame.c],
        };
        for (i, leg) in self.legs.iter().enumerate() {
            let raw = leg.guide_direction.map(B::real);
            // A direction flagged unit is used as it is only if its squared length may be 1
            // (a safety net: the flag promises an exactly unit vector, e.g. exact cos/sin).
            let len2 = raw[0].sqr() + raw[1].sqr();
            let tg = if leg.direction_is_unit && (len2 - B::cst(1.0)).maybe_zero(1e-12) {
                raw
            } else {
                let len = (raw[0].sqr() + raw[1].sqr()).sqrt();
                if !len.certainly_positive() {
                    return Err(PoseError::Singular(format!(
                        "guide direction {} has length zero",
                        i + 1
                    )));
                }
                [raw[0] / len, raw[1] / len]
            };
            let n = [-tg[1], tg[0]];
            let link = B::real(leg.length);
            nom.link[i] = link;
            let link2 = link.sqr();
            // d = C_i0 − G_i
            let (rc, d) = frame.leg(leg.guide_origin, leg.platform);
            let nd = n[0] * d[0] + n[1] * d[1];
            let disc = link2 - nd.sqr();
            if !disc.certainly_positive() {
                if (-disc).certainly_positive() {
                    return Err(PoseError::Unreachable(format!(
                        "leg {} is too short (the platform joint C{} is {} from guide {}, link is {})",
                        i + 1,
                        i + 1,
                        super::mm(nd.estimate().abs()),
                        i + 1,
                        super::mm(leg.length.f)
                    )));
                }
                return Err(PoseError::Singular(format!(
                    "Type 1 singularity: leg {} is perpendicular to its guide",
                    i + 1
                )));
            }
            let sign = B::cst(f64::from(leg.mode.signum()));
            let q = if leg.mode >= 0 {
                tg[0] * d[0] + tg[1] * d[1] + disc.sqrt()
            } else {
                tg[0] * d[0] + tg[1] * d[1] - disc.sqrt()
            };
            nom.stroke[i] = STROKE.check_nominal(i, q, leg.stroke)?;
            nom.rc[i] = rc;
            nom.tg[i] = tg;
            nom.q0[i] = q;
            nom.mode[i] = sign;
            // D_i0 = C_i0 − (G_i + q t̂_i) = d − q t̂_i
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
            let d0: [S; 2] = lift2(nom.d0[i]);
            // `d0 + d0` is `2·d0` exactly (a sum instead of a product).
            dd[0] * (d0[0] + d0[0] + dd[0]) + dd[1] * (d0[1] + d0[1] + dd[1])
        })
    }

    fn conditions<S: Scalar>(&self, nom: &Prr3Nominal<S::Base>, d: &[S; 3], t: &[S; 3]) -> Vec<S> {
        let (cm1, sn) = half_angle_rotation(d[2]);
        let mut out = Vec::with_capacity(9);
        for i in 0..3 {
            let dd = leg_increment(nom, d, t, i, cm1, sn);
            let tg: [S; 2] = lift2(nom.tg[i]);
            let dl = [S::lift(nom.d0[i][0]) + dd[0], S::lift(nom.d0[i][1]) + dd[1]];
            // working mode s_i: s_i · t̂_i · (P_i − C_i) > 0
            let along = -(tg[0] * dl[0] + tg[1] * dl[1]);
            out.push(if self.legs[i].mode >= 0 {
                along
            } else {
                -along
            });
        }
        stroke::push_conditions(&mut out, &nom.stroke, |i| S::lift(nom.q0[i]) + t[i]);
        out
    }

    fn geometric_parameters(&self) -> Vec<GeoParam> {
        leg_params(&[
            ("guide_origin", XY, false),
            ("guide_direction", ONE, true),
            ("length", ONE, false),
            ("platform", XY, false),
        ])
    }

    fn clearance_joints(&self) -> Vec<ClearanceJoint> {
        planar_joints(&["slider", "platform"])
    }

    /// `g` per leg: `ΔG_i` (2), the guide's rotation `Δθ_i` (rad), `ΔL_i`, `Δc_i` (2); then
    /// the clearance displacements of the slider joint `P_i` and the platform joint `C_i`
    /// of each leg.
    fn residual_src<S: Scalar>(
        &self,
        nom: &Prr3Nominal<S::Base>,
        d: &[S; 3],
        t: &[S; 3],
        g: &[S],
    ) -> [S; 3] {
        if g.is_empty() {
            return self.residual(nom, d, t);
        }
        let (cm1, sn) = half_angle_rotation(d[2]);
        std::array::from_fn(|i| {
            let (dd, _) = leg_increment_src(nom, d, t, g, i, cm1, sn);
            let d0: [S; 2] = lift2(nom.d0[i]);
            let (l, dl) = (S::lift(nom.link[i]), g[6 * i + 3]);
            dd[0] * (d0[0] + d0[0] + dd[0]) + dd[1] * (d0[1] + d0[1] + dd[1]) - dl * (l + l + dl)
        })
    }

    fn conditions_src<S: Scalar>(
        &self,
        nom: &Prr3Nominal<S::Base>,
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
            let (dd, tg) = leg_increment_src(nom, d, t, g, i, cm1, sn);
            let dl = [S::lift(nom.d0[i][0]) + dd[0], S::lift(nom.d0[i][1]) + dd[1]];
            let along = -(tg[0] * dl[0] + tg[1] * dl[1]);
            out.push(if self.legs[i].mode >= 0 {
                along
            } else {
                -along
            });
        }
        stroke::push_conditions(&mut out, &nom.stroke, |i| S::lift(nom.q0[i]) + t[i]);
        out
    }

    fn condition_name(&self, k: usize) -> String {
        if k < 3 {
            let sign = if self.legs[k].mode >= 0 { '+' } else { '-' };
            return format!(
                "leg {} stays in working mode \"{sign}\" (Type 1 singularity, leg perpendicular to its guide, excluded)",
                k + 1
            );
        }
        STROKE.condition_name(self.legs.iter().map(|l| l.stroke.is_some()), 3, k)
    }
}

/// `Δ_i = (dx, dy) + (Rot(Δφ) − I) Rot(φ0) c_i − t̂_i·(q_i − q_i0)`.
#[inline]
fn leg_increment<S: Scalar>(
    nom: &Prr3Nominal<S::Base>,
    d: &[S; 3],
    t: &[S; 3],
    i: usize,
    cm1: S,
    sn: S,
) -> [S; 2] {
    let rc: [S; 2] = lift2(nom.rc[i]);
    let tg: [S; 2] = lift2(nom.tg[i]);
    [
        d[0] + cm1 * rc[0] - sn * rc[1] - tg[0] * t[i],
        d[1] + sn * rc[0] + cm1 * rc[1] - tg[1] * t[i],
    ]
}

/// `Δ_i` with the geometry perturbed, and the perturbed guide direction `t̂_i(Δθ_i)`:
/// `D_i = C_i − P_i` with `C_i = P + Rot(φ)(c_i + Δc_i) + c_C`,
/// `P_i = G_i + ΔG_i + (q_i0 + t_i)·Rot(Δθ_i) t̂_i + c_P`.
#[inline]
fn leg_increment_src<S: Scalar>(
    nom: &Prr3Nominal<S::Base>,
    d: &[S; 3],
    t: &[S; 3],
    g: &[S],
    i: usize,
    cm1: S,
    sn: S,
) -> ([S; 2], [S; 2]) {
    let k = 6 * i;
    let dc = platform_increment_src(d, cm1, sn, nom.rot, nom.rc[i], pair(g, k + 4));
    let (dg, th) = (pair(g, k), g[k + 2]);
    let (cp, cc) = (pair(g, 18 + 4 * i), pair(g, 20 + 4 * i));
    let tg: [S; 2] = lift2(nom.tg[i]);
    let (st, vt) = th.sin_vers_small();
    // (Rot(Δθ) − I) t̂
    let dt = [vt * tg[0] - st * tg[1], st * tg[0] + vt * tg[1]];
    let q = S::lift(nom.q0[i]) + t[i];
    (
        [
            dc[0] - dg[0] - tg[0] * t[i] - q * dt[0] + cc[0] - cp[0],
            dc[1] - dg[1] - tg[1] * t[i] - q * dt[1] + cc[1] - cp[1],
        ],
        [tg[0] + dt[0], tg[1] + dt[1]],
    )
}
