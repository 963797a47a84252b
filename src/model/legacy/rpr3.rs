//! 3-RPR planar robot with actuated base revolute joints (`3rpr`), as in
//! the README ("The robots and their conventions"): base points `A_i = 0.35 (cos a_i, sin a_i)`, platform points
//! `b_i = 0.10 (cos a_i, sin a_i)`, `a_i = 90°, 210°, 330°`; `q_i` is the direction angle
//! of the line `A_i → B_i`; working mode: leg length `ρ_i > 0`.
//!
//! Pose increment `δ = (x − x0, y − y0, tan((φ − φ0)/2))`. With `L_i = B_i − A_i` and
//! `u(q) = (cos q, sin q)`, the residual is `G_i = L_i × u(q_i)`, written as
//! `L_i0 × (u(q_i) − u(q_i0)) + ΔL_i × u(q_i)` (using `L_i0 × u(q_i0) = 0`), which has no
//! cancellation at the tiny increments of accuracy analysis.

use crate::arith::scalar::{Base, Real, Scalar};
use crate::model::measure::Measure;
use crate::model::{check_pose, half_angle_rotation, planar_directions, Model, PoseError};

/// The 3-RPR robot of the planar accuracy paper.
#[derive(Clone, Debug)]
pub struct Rpr3 {
    /// Base radius `|OA_i|` (m).
    pub base_radius: Real,
    /// Platform radius `|PB_i|` (m).
    pub platform_radius: Real,
}

impl Default for Rpr3 {
    fn default() -> Self {
        Rpr3 {
            base_radius: Real::decimal("0.35").expect("literal"),
            platform_radius: Real::decimal("0.10").expect("literal"),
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
    /// Nominal pose (estimates, for reports).
    pose: [f64; 3],
    /// Nominal joint angles (estimates, for reports).
    q0: [f64; 3],
}

impl Model<3> for Rpr3 {
    type Nominal<B: Base> = Rpr3Nominal<B>;

    fn name(&self) -> &'static str {
        "3rpr"
    }
    fn pose_labels(&self) -> [&'static str; 3] {
        ["x", "y", "phi"]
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
        Real::decimal("2e-4").expect("literal")
    }

    fn nominal<B: Base>(&self, pose: &[Real; 3]) -> Result<Rpr3Nominal<B>, PoseError> {
        check_pose(pose, self.pose_labels(), self.pose_is_angle())?;
        let dirs = planar_directions::<B>();
        let ra = B::real(self.base_radius);
        let rp = B::real(self.platform_radius);
        let (x0, y0) = (B::real(pose[0]), B::real(pose[1]));
        let (s, c) = B::real(pose[2]).sin_cos();
        let mut rb = [[B::cst(0.0); 2]; 3];
        let mut l0 = rb;
        let mut u0 = rb;
        let mut q0 = [0.0; 3];
        for i in 0..3 {
            let [dc, ds] = dirs[i];
            let b = [rp * dc, rp * ds];
            rb[i] = [c * b[0] - s * b[1], s * b[0] + c * b[1]];
            l0[i] = [x0 + rb[i][0] - ra * dc, y0 + rb[i][1] - ra * ds];
            let rho = (l0[i][0].sqr() + l0[i][1].sqr()).sqrt();
            if rho.maybe_zero(1e-12) {
                return Err(PoseError::Singular(format!(
                    "Type 1 singularity: platform point B{} coincides with base point A{}",
                    i + 1,
                    i + 1
                )));
            }
            u0[i] = [l0[i][0] / rho, l0[i][1] / rho];
            q0[i] = l0[i][1].estimate().atan2(l0[i][0].estimate());
        }
        Ok(Rpr3Nominal {
            rb,
            l0,
            u0,
            pose: [pose[0].f, pose[1].f, pose[2].f],
            q0,
        })
    }

    fn nominal_joints(&self, nom: &Rpr3Nominal<f64>) -> [f64; 3] {
        nom.q0
    }

    #[inline]
    fn residual<S: Scalar>(&self, nom: &Rpr3Nominal<S::Base>, d: &[S; 3], t: &[S; 3]) -> [S; 3] {
        let (cm1, sn) = half_angle_rotation(d[2]);
        std::array::from_fn(|i| {
            let rb = [S::lift(nom.rb[i][0]), S::lift(nom.rb[i][1])];
            let l0 = [S::lift(nom.l0[i][0]), S::lift(nom.l0[i][1])];
            let u0 = [S::lift(nom.u0[i][0]), S::lift(nom.u0[i][1])];
            // ΔL = (dx, dy) + (Rot(Δφ) − I) Rot(φ0) b_i
            let dl = [
                d[0] + cm1 * rb[0] - sn * rb[1],
                d[1] + sn * rb[0] + cm1 * rb[1],
            ];
            // u(q0 + t) − u(q0) = (c0 (cos t − 1) − s0 sin t, s0 (cos t − 1) + c0 sin t)
            let (st, vt) = t[i].sin_vers_small();
            let du = [u0[0] * vt - u0[1] * st, u0[1] * vt + u0[0] * st];
            let u = [u0[0] + du[0], u0[1] + du[1]];
            (l0[0] * du[1] - l0[1] * du[0]) + (dl[0] * u[1] - dl[1] * u[0])
        })
    }

    fn conditions<S: Scalar>(&self, nom: &Rpr3Nominal<S::Base>, d: &[S; 3], t: &[S; 3]) -> Vec<S> {
        let (cm1, sn) = half_angle_rotation(d[2]);
        (0..3)
            .map(|i| {
                let rb = [S::lift(nom.rb[i][0]), S::lift(nom.rb[i][1])];
                let l = [
                    S::lift(nom.l0[i][0]) + d[0] + cm1 * rb[0] - sn * rb[1],
                    S::lift(nom.l0[i][1]) + d[1] + sn * rb[0] + cm1 * rb[1],
                ];
                let u0 = [S::lift(nom.u0[i][0]), S::lift(nom.u0[i][1])];
                let (st, vt) = t[i].sin_vers_small();
                let u = [
                    u0[0] + u0[0] * vt - u0[1] * st,
                    u0[1] + u0[1] * vt + u0[0] * st,
                ];
                // leg length ρ_i = L_i · u(q_i) > 0 (working mode, no Type 1 singularity)
                l[0] * u[0] + l[1] * u[1]
            })
            .collect()
    }

    fn condition_name(&self, k: usize) -> String {
        format!(
            "leg {} length stays positive (working mode; Type 1 singularity A{0} = B{0} excluded)",
            k + 1
        )
    }

    fn actual_pose(&self, nom: &Rpr3Nominal<f64>, d: &[f64; 3]) -> [f64; 3] {
        [
            nom.pose[0] + d[0],
            nom.pose[1] + d[1],
            nom.pose[2] + 2.0 * d[2].atan(),
        ]
    }
}
