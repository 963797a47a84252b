//! The `3rpr-prismatic` family: planar 3-RPR robots with actuated leg lengths and passive
//! revolutes at the base points `A_i` and the platform points `B_i = P + Rot(φ) b_i`
//! (the README, "Your own robot: design files"). `q_i = ‖B_i − A_i‖` (m); the direct kinematics
//! has up to six assembly modes, and the one certified is the branch through the nominal
//! pose (proved by [`crate::solve::problem`]). Validity: every leg length stays positive (the leg
//! direction is defined), and within its optional stroke.
//!
//! Pose increment `δ = (x − x0, y − y0, tan((φ − φ0)/2))`. With the nominal leg vector
//! `L_i0 = B_i0 − A_i` (`‖L_i0‖ = q_i0` exactly) and its increment `ΔL_i`, the residual
//! `‖L_i‖² − q_i²` is written `ΔL_i·(2 L_i0 + ΔL_i) − t_i (2 q_i0 + t_i)`: no cancellation.

use crate::arith::scalar::{Base, Real, Scalar};
use crate::model::stroke::{self, LEG_LENGTH};
use crate::model::{
    half_angle_rotation, lift2, pair, planar_joints, planar_points, platform_increment,
    platform_increment_src, ClearanceJoint, GeoParam, Model, PlanarFrame, PoseError,
};

/// A 3-RPR robot with actuated leg lengths.
#[derive(Clone, Debug, PartialEq)]
pub struct Rpr3Prismatic {
    /// Base points `A_i` (base frame, m).
    pub base: [[Real; 2]; 3],
    /// Platform points `b_i` (platform frame, m).
    pub platform: [[Real; 2]; 3],
    /// Optional stroke `[min, max]` of each actuated leg length (m).
    pub stroke: [Option<[Real; 2]>; 3],
    /// Default input error bound of each joint (m).
    pub eps: [Real; 3],
}

/// Nominal data of the prismatic 3-RPR.
#[derive(Clone, Debug)]
pub struct Rpr3PrismaticNominal<B> {
    /// Platform vectors `Rot(φ0) b_i`.
    rb: [[B; 2]; 3],
    /// Nominal leg vectors `L_i0`.
    l0: [[B; 2]; 3],
    /// Nominal leg lengths `q_i0 = ‖L_i0‖`.
    q0: [B; 3],
    stroke: [Option<[B; 2]>; 3],
    pose: [f64; 3],
    /// `(sin φ0, cos φ0)`.
    rot: [B; 2],
}

impl Model<3> for Rpr3Prismatic {
    type Nominal<B: Base> = Rpr3PrismaticNominal<B>;

    planar_model_common!();

    fn name(&self) -> &'static str {
        "3rpr-prismatic"
    }
    fn joint_is_angle(&self) -> [bool; 3] {
        [false; 3]
    }

    fn nominal<B: Base>(&self, pose: &[Real; 3]) -> Result<Rpr3PrismaticNominal<B>, PoseError> {
        let frame = PlanarFrame::<B>::new(pose)?;
        let zero = B::cst(0.0);
        let mut nom = Rpr3PrismaticNominal {
            rb: [[zero; 2]; 3],
            l0: [[zero; 2]; 3],
            q0: [zero; 3],
            stroke: [None; 3],
            pose: frame.pose,
            rot: [frame.s, frame.c],
        };
        for i in 0..3 {
            let (rb, l0) = frame.leg(self.base[i], self.platform[i]);
            let q = (l0[0].sqr() + l0[1].sqr()).sqrt();
            if q.maybe_zero(1e-12) {
                return Err(PoseError::Singular(format!(
                    "leg {} has length zero: platform point B{} coincides with base point A{}",
                    i + 1,
                    i + 1,
                    i + 1
                )));
            }
            nom.stroke[i] = LEG_LENGTH.check_nominal(i, q, self.stroke[i])?;
            nom.rb[i] = rb;
            nom.l0[i] = l0;
            nom.q0[i] = q;
        }
        Ok(nom)
    }

    fn nominal_joints(&self, nom: &Rpr3PrismaticNominal<f64>) -> [f64; 3] {
        nom.q0
    }

    #[inline]
    fn residual<S: Scalar>(
        &self,
        nom: &Rpr3PrismaticNominal<S::Base>,
        d: &[S; 3],
        t: &[S; 3],
    ) -> [S; 3] {
        let (cm1, sn) = half_angle_rotation(d[2]);
        std::array::from_fn(|i| {
            let dl = platform_increment(d, cm1, sn, lift2(nom.rb[i]));
            let l0: [S; 2] = lift2(nom.l0[i]);
            let q0 = S::lift(nom.q0[i]);
            // `x + x` is `2·x` exactly (a sum instead of a product).
            dl[0] * (l0[0] + l0[0] + dl[0]) + dl[1] * (l0[1] + l0[1] + dl[1])
                - t[i] * (q0 + q0 + t[i])
        })
    }

    fn geometric_parameters(&self) -> Vec<GeoParam> {
        planar_points(&["base", "platform"])
    }

    fn clearance_joints(&self) -> Vec<ClearanceJoint> {
        planar_joints(&["base", "platform"])
    }

    /// `g = (ΔA_1, Δb_1, …, ΔA_3, Δb_3)` then the clearance displacements of the revolutes
    /// at `A_1, B_1, …, A_3, B_3` (the conditions do not depend on `g`: the default).
    fn residual_src<S: Scalar>(
        &self,
        nom: &Rpr3PrismaticNominal<S::Base>,
        d: &[S; 3],
        t: &[S; 3],
        g: &[S],
    ) -> [S; 3] {
        if g.is_empty() {
            return self.residual(nom, d, t);
        }
        let (cm1, sn) = half_angle_rotation(d[2]);
        std::array::from_fn(|i| {
            let db = platform_increment_src(d, cm1, sn, nom.rot, nom.rb[i], pair(g, 4 * i + 2));
            let (da, ca, cb) = (pair(g, 4 * i), pair(g, 12 + 4 * i), pair(g, 14 + 4 * i));
            let dl = [db[0] - da[0] + cb[0] - ca[0], db[1] - da[1] + cb[1] - ca[1]];
            let l0: [S; 2] = lift2(nom.l0[i]);
            let q0 = S::lift(nom.q0[i]);
            dl[0] * (l0[0] + l0[0] + dl[0]) + dl[1] * (l0[1] + l0[1] + dl[1])
                - t[i] * (q0 + q0 + t[i])
        })
    }

    fn conditions<S: Scalar>(
        &self,
        nom: &Rpr3PrismaticNominal<S::Base>,
        _d: &[S; 3],
        t: &[S; 3],
    ) -> Vec<S> {
        stroke::leg_length_conditions(&nom.q0, &nom.stroke, t)
    }

    fn condition_name(&self, k: usize) -> String {
        stroke::leg_length_condition_name(&self.stroke, k)
    }
}
