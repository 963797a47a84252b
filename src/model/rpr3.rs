//! The `3rpr` family: planar 3-RPR robots with actuated base revolute joints, any base points
//! `A_i` and platform points `b_i` (the README, "Your own robot: design files"). `q_i` is the
//! direction angle of the line `A_i → B_i`, `B_i = P + Rot(φ) b_i`; passive prismatic joint
//! along the line, passive revolute at `B_i`; working mode: leg length `ρ_i > 0`; optional
//! stroke: the range of the passive leg length `ρ_i`. The built-in `3rpr` of the planar
//! accuracy paper is the design `A_i = 0.35 (cos a_i, sin a_i)`, `b_i = 0.10 (cos a_i, sin a_i)`,
//! `a_i = 90°, 210°, 330°` ([`Rpr3::default`]).
//!
//! Pose increment `δ = (x − x0, y − y0, tan((φ − φ0)/2))`. With `L_i = B_i − A_i` and
//! `u(q) = (cos q, sin q)`, the residual is `G_i = L_i × u(q_i)`, written as
//! `L_i0 × (u(q_i) − u(q_i0)) + ΔL_i × u(q_i)` (using `L_i0 × u(q_i0) = 0`), which has no
//! cancellation at the tiny increments of accuracy analysis.

use crate::arith::scalar::{Base, Real, Scalar};
use crate::model::stroke::{self, Words};
use crate::model::{
    half_angle_rotation, lift2, planar_joints, planar_points, platform_increment, polar_point,
    rotated_unit, unit_increment, ClearanceJoint, GeoParam, Model, PlanarFrame, PoseError,
};

/// The words of the passive leg lengths' strokes.
const STROKE: Words = Words {
    joint: "leg",
    quantity: " length",
    nominal: "would have length",
    unit: "m",
    limits_as_checked: true,
};

/// A 3-RPR robot with actuated base revolutes.
#[derive(Clone, Debug, PartialEq)]
pub struct Rpr3 {
    /// Base points `A_i` (base frame, m).
    pub base: [[Real; 2]; 3],
    /// Platform points `b_i` (platform frame, m).
    pub platform: [[Real; 2]; 3],
    /// Optional range `[min, max]` of each passive leg length `ρ_i` (m).
    pub stroke: [Option<[Real; 2]>; 3],
    /// Default input error bound of each joint (rad).
    pub eps: [Real; 3],
}

impl Default for Rpr3 {
    /// The robot of the planar accuracy paper.
    fn default() -> Self {
        let d = |s| Real::decimal(s).expect("literal");
        Rpr3::radial(d("0.35"), d("0.10"))
    }
}

impl Rpr3 {
    /// The symmetric design with base points at radius `base` and platform points at radius
    /// `platform`, both at the polar angles 90°, 210°, 330° (exactly), no stroke, ε = 2e-4 rad.
    pub fn radial(base: Real, platform: Real) -> Rpr3 {
        let pt = |r, a| polar_point(r, a).expect("multiple of 30 degrees");
        Rpr3 {
            base: [90, 210, 330].map(|a| pt(base, a)),
            platform: [90, 210, 330].map(|a| pt(platform, a)),
            stroke: [None; 3],
            eps: [Real::decimal("2e-4").expect("literal"); 3],
        }
    }
}

/// Nominal data of the 3-RPR.
#[derive(Clone, Debug)]
pub struct Rpr3Nominal<B> {
    /// Platform vectors `Rot(φ0) b_i`.
    rb: [[B; 2]; 3],
    /// Nominal leg vectors `L_i0 = B_i0 − A_i`.
    l0: [[B; 2]; 3],
    /// `(cos q_i0, sin q_i0)`.
    u0: [[B; 2]; 3],
    /// Stroke limits of the legs that have one (`[min, max]`), else `None`.
    stroke: [Option<[B; 2]>; 3],
    /// Nominal pose (estimates, for reports).
    pose: [f64; 3],
    /// Nominal joint angles (estimates, for reports).
    q0: [f64; 3],
    /// `(sin φ0, cos φ0)`: rotates perturbations of the platform points.
    rot: [B; 2],
}

impl Model<3> for Rpr3 {
    type Nominal<B: Base> = Rpr3Nominal<B>;

    planar_model_common!();

    fn name(&self) -> &'static str {
        "3rpr"
    }
    fn joint_is_angle(&self) -> [bool; 3] {
        [true; 3]
    }

    fn nominal<B: Base>(&self, pose: &[Real; 3]) -> Result<Rpr3Nominal<B>, PoseError> {
        let frame = PlanarFrame::<B>::new(pose)?;
        let mut rb = [[B::cst(0.0); 2]; 3];
        let mut l0 = rb;
        let mut u0 = rb;
        let mut stroke = [None; 3];
        let mut q0 = [0.0; 3];
        for i in 0..3 {
            (rb[i], l0[i]) = frame.leg(self.base[i], self.platform[i]);
            let rho = (l0[i][0].sqr() + l0[i][1].sqr()).sqrt();
            if rho.maybe_zero(1e-12) {
                return Err(PoseError::Singular(format!(
                    "Type 1 singularity: platform point B{} coincides with base point A{}",
                    i + 1,
                    i + 1
                )));
            }
            stroke[i] = STROKE.check_nominal(i, rho, self.stroke[i])?;
            u0[i] = [l0[i][0] / rho, l0[i][1] / rho];
            q0[i] = l0[i][1].estimate().atan2(l0[i][0].estimate());
        }
        Ok(Rpr3Nominal {
            rb,
            l0,
            u0,
            stroke,
            pose: frame.pose,
            q0,
            rot: [frame.s, frame.c],
        })
    }

    fn nominal_joints(&self, nom: &Rpr3Nominal<f64>) -> [f64; 3] {
        nom.q0
    }

    #[inline]
    fn residual<S: Scalar>(&self, nom: &Rpr3Nominal<S::Base>, d: &[S; 3], t: &[S; 3]) -> [S; 3] {
        let (cm1, sn) = half_angle_rotation(d[2]);
        std::array::from_fn(|i| {
            let l0: [S; 2] = lift2(nom.l0[i]);
            let u0: [S; 2] = lift2(nom.u0[i]);
            // ΔL = (dx, dy) + (Rot(Δφ) − I) Rot(φ0) b_i
            let dl = platform_increment(d, cm1, sn, lift2(nom.rb[i]));
            let du = unit_increment(u0, t[i]);
            let u = [u0[0] + du[0], u0[1] + du[1]];
            (l0[0] * du[1] - l0[1] * du[0]) + (dl[0] * u[1] - dl[1] * u[0])
        })
    }

    fn conditions<S: Scalar>(&self, nom: &Rpr3Nominal<S::Base>, d: &[S; 3], t: &[S; 3]) -> Vec<S> {
        let (cm1, sn) = half_angle_rotation(d[2]);
        let rho: [S; 3] = std::array::from_fn(|i| {
            let rb: [S; 2] = lift2(nom.rb[i]);
            let l = [
                S::lift(nom.l0[i][0]) + d[0] + cm1 * rb[0] - sn * rb[1],
                S::lift(nom.l0[i][1]) + d[1] + sn * rb[0] + cm1 * rb[1],
            ];
            let u = rotated_unit(lift2(nom.u0[i]), t[i]);
            // leg length ρ_i = L_i · u(q_i) > 0 (working mode, no Type 1 singularity)
            l[0] * u[0] + l[1] * u[1]
        });
        let mut out = rho.to_vec();
        stroke::push_conditions(&mut out, &nom.stroke, |i| rho[i]);
        out
    }

    fn geometric_parameters(&self) -> Vec<GeoParam> {
        planar_points(&["base", "platform"])
    }

    fn clearance_joints(&self) -> Vec<ClearanceJoint> {
        planar_joints(&["platform"])
    }

    fn residual_src<S: Scalar>(
        &self,
        nom: &Rpr3Nominal<S::Base>,
        d: &[S; 3],
        t: &[S; 3],
        g: &[S],
    ) -> [S; 3] {
        if g.is_empty() {
            return self.residual(nom, d, t);
        }
        let (cm1, sn) = half_angle_rotation(d[2]);
        std::array::from_fn(|i| {
            let l0: [S; 2] = lift2(nom.l0[i]);
            let u0: [S; 2] = lift2(nom.u0[i]);
            let dl = leg_increment_src(nom, d, g, i, cm1, sn);
            let du = unit_increment(u0, t[i]);
            let u = [u0[0] + du[0], u0[1] + du[1]];
            (l0[0] * du[1] - l0[1] * du[0]) + (dl[0] * u[1] - dl[1] * u[0])
        })
    }

    fn conditions_src<S: Scalar>(
        &self,
        nom: &Rpr3Nominal<S::Base>,
        d: &[S; 3],
        t: &[S; 3],
        g: &[S],
    ) -> Vec<S> {
        if g.is_empty() {
            return self.conditions(nom, d, t);
        }
        let (cm1, sn) = half_angle_rotation(d[2]);
        let rho: [S; 3] = std::array::from_fn(|i| {
            let dl = leg_increment_src(nom, d, g, i, cm1, sn);
            let l = [S::lift(nom.l0[i][0]) + dl[0], S::lift(nom.l0[i][1]) + dl[1]];
            let u = rotated_unit(lift2(nom.u0[i]), t[i]);
            l[0] * u[0] + l[1] * u[1]
        });
        let mut out = rho.to_vec();
        stroke::push_conditions(&mut out, &nom.stroke, |i| rho[i]);
        out
    }

    fn condition_name(&self, k: usize) -> String {
        if k < 3 {
            return format!(
                "leg {} length stays positive (working mode; Type 1 singularity A{0} = B{0} excluded)",
                k + 1
            );
        }
        STROKE.condition_name(self.stroke.iter().map(Option::is_some), 3, k)
    }
}

/// `ΔL_i` with the geometry perturbed: `g = (ΔA_1, Δb_1, ΔA_2, Δb_2, ΔA_3, Δb_3, c_1, c_2,
/// c_3)` (2 components each; `Δb_i` in the platform frame, the clearance displacements `c_i`
/// of the platform revolutes in the base frame):
/// `ΔL_i = (dx, dy) + (Rot(Δφ) − I)·(R0 b_i + R0 Δb_i) + R0 Δb_i − ΔA_i + c_i`.
#[inline]
fn leg_increment_src<S: Scalar>(
    nom: &Rpr3Nominal<S::Base>,
    d: &[S; 3],
    g: &[S],
    i: usize,
    cm1: S,
    sn: S,
) -> [S; 2] {
    let (sr, cr) = (S::lift(nom.rot[0]), S::lift(nom.rot[1]));
    let (da, db, c) = (
        [g[4 * i], g[4 * i + 1]],
        [g[4 * i + 2], g[4 * i + 3]],
        [g[12 + 2 * i], g[12 + 2 * i + 1]],
    );
    let w = [cr * db[0] - sr * db[1], sr * db[0] + cr * db[1]];
    let rb: [S; 2] = lift2(nom.rb[i]);
    let b = [rb[0] + w[0], rb[1] + w[1]];
    let dl = platform_increment(d, cm1, sn, b);
    [dl[0] + w[0] - da[0] + c[0], dl[1] + w[1] - da[1] + c[1]]
}
