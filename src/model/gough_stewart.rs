//! The `gough-stewart` family: 6-UPS Gough–Stewart platforms with actuated leg lengths (the
//! built-in `hexapod` is one of its designs; the README, "The hexapod").
//!
//! # Geometry
//! Leg `i` joins the base joint `A_i` (base frame) and the platform joint
//! `B_i = p + R b_i`; its length `q_i = ‖B_i − A_i‖` (m) is actuated, the universal and
//! spherical joints are passive. The pose is the position `p = (x, y, z)` of the *tool centre
//! point* and the orientation `R = Rz(φ) Ry(θ) Rz(σ − φ)` of the *tool frame* in
//! Tilt-and-Torsion angles `(φ, θ, σ)`; the tool's axis of symmetry is the tool frame's z-axis.
//! A design gives the platform joints in the platform frame, the tool centre point `c` and
//! the tool axis `a` there (defaults: the origin and z). The tool frame is the platform frame
//! moved to `c` and turned so that its z-axis is `â = a/|a|`: `T = [x̂ ŷ â]` with
//! `x̂ = normalised(e − (e·â)â)` (`e = e_x`, or `e_y` when `|â_x| > 0.9`), `ŷ = â × x̂`
//! (`T = I` exactly for the axis z), and the model works with the platform joints in tool
//! coordinates `b_i = Tᵀ(b_i' − c)`, enclosed in intervals. The choice of `x̂` fixes only the
//! meaning of `φ, σ`; the measures (position of the tool centre point, tilt and torsion of the
//! tool axis) do not depend on it.
//!
//! # Residual
//! Pose increment `δ = (Δp, g)`: `Δp = p − p0` and the Gibbs vector `g` of the relative
//! rotation `r = R0ᵀR1` (tool frame), so the measures are [`Measure::SPATIAL_POSITION`] and
//! the spherical robots' tilt and torsion ([`Measure::SPATIAL_TILT`],
//! [`Measure::SPATIAL_TORSION`]). With the nominal leg vector `L_i0 = p0 + R0 b_i − A_i`
//! (`‖L_i0‖ = q_i0`) its increment is `ΔL_i = Δp + R0 (r − I) b_i = Δp + (r_w − I)(R0 b_i)`,
//! `r_w` the rotation of Gibbs vector `g_w = R0 g` (the same rotation seen in the base frame),
//! and the residual `‖L_i‖² − q_i²` is written `ΔL_i·(2 L_i0 + ΔL_i) − t_i (2 q_i0 + t_i)`:
//! exactly zero at `(0, 0)`, rational, with no cancellation of the large terms.
//!
//! # Validity
//! Every leg length stays positive (the leg direction is defined), and within its optional
//! stroke. Type 2 (Gough–Stewart) singularities are where the 6×6 pose Jacobian is singular:
//! the branch proof of [`crate::solve::problem`] fails there, and the certificate is refused.

use thiserror::Error;

use crate::arith::interval::Interval;
use crate::arith::scalar::{Base, Real, Scalar};
use crate::model::measure::Measure;
use crate::model::rotation::{
    cross, dot, gibbs_increment, gibbs_increment_matrix, gibbs_relative_increment, tt_angles,
    tt_pose_offset, tt_rotation_at,
};
use crate::model::stroke::{self, LEG_LENGTH};
use crate::model::{check_pose, ClearanceJoint, GeoParam, Model, PoseError, XYZ};

/// The pose coordinates of a Gough–Stewart platform.
pub const HEXAPOD_LABELS: [&str; 6] = ["x", "y", "z", "phi", "theta", "sigma"];

/// A Gough–Stewart design as written: the joints, the strokes, the tool.
#[derive(Clone, Debug, PartialEq)]
pub struct GoughStewartParams {
    /// Base joints `A_i` (base frame, m).
    pub base: [[Real; 3]; 6],
    /// Platform joints `b_i'` (platform frame, m).
    pub platform: [[Real; 3]; 6],
    /// Optional stroke `[min, max]` of each leg length (m).
    pub stroke: [Option<[Real; 2]>; 6],
    /// Tool centre point `c` (platform frame, m).
    pub tool: [Real; 3],
    /// Tool axis `a` (platform frame; any length but zero).
    pub tool_axis: [Real; 3],
    /// Default input error bound of each leg (m).
    pub eps: [Real; 6],
}

/// Why a Gough–Stewart design is not a valid geometry.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum GeometryError {
    /// A coordinate is not a finite number.
    #[error("a coordinate of {key} is not a finite number")]
    NotFinite {
        /// The design-file key.
        key: &'static str,
    },
    /// The tool axis has length zero.
    #[error("tool_axis: the vector has length zero")]
    ZeroAxis,
}

/// A Gough–Stewart platform with actuated leg lengths.
#[derive(Clone, Debug)]
pub struct GoughStewart {
    params: GoughStewartParams,
    /// Platform joints in the tool frame, `Tᵀ(b_i' − c)`.
    tool_points: [[Real; 3]; 6],
    /// `Tᵀ` (rows: the tool frame's axes in platform coordinates; the identity for the
    /// axis z), to turn a platform-frame tolerance into tool coordinates.
    tool_t: [[Real; 3]; 3],
    name: &'static str,
}

/// Nominal data of a Gough–Stewart platform.
#[derive(Clone, Debug)]
pub struct GoughStewartNominal<B> {
    /// `R0` (rows), to turn the Gibbs vector into base coordinates.
    r0: [[B; 3]; 3],
    /// `R0 b_i`.
    rb: [[B; 3]; 6],
    /// `R0 Tᵀ`: a platform-frame vector in base coordinates (rotation only).
    rt: [[B; 3]; 3],
    /// `L_i0 = p0 + R0 b_i − A_i`.
    l0: [[B; 3]; 6],
    /// `q_i0 = ‖L_i0‖`.
    q0: [B; 6],
    stroke: [Option<[B; 2]>; 6],
    /// `(sin(θ0/2), cos(θ0/2))` and `(sin ψ0, cos ψ0)`, `ψ0 = σ0 − φ0`, of the nominal
    /// orientation (for [`Model::pose_offset`]).
    half_tilt: [B; 2],
    psi: [B; 2],
    /// Nominal position and `R0` (estimates, for reports).
    p0: [f64; 3],
    r0f: [[f64; 3]; 3],
}

/// The platform joints in tool coordinates and `Tᵀ`.
type ToolPoints<B> = ([[B; 3]; 6], [[B; 3]; 3]);

/// The tool-frame platform points and `Tᵀ` in one number type (`None`: the axis has length
/// zero, or the helper direction is not certainly independent of it).
fn tool_points<B: Base>(p: &GoughStewartParams) -> Option<ToolPoints<B>> {
    let a = p.tool_axis.map(B::real);
    let c = p.tool.map(B::real);
    let exact_z = p.tool_axis[0].iv == Interval::ZERO
        && p.tool_axis[1].iv == Interval::ZERO
        && p.tool_axis[2].iv.inf() > 0.0;
    let frame: Option<[[B; 3]; 3]> = if exact_z {
        None
    } else {
        let n2 = dot(&a, &a);
        if !n2.certainly_positive() {
            return None;
        }
        let n = n2.sqrt();
        let z = a.map(|x| x / n);
        let (o, l) = (B::cst(0.0), B::cst(1.0));
        let e = if p.tool_axis[0].f.abs() / n.estimate() > 0.9 {
            [o, l, o]
        } else {
            [l, o, o]
        };
        let ez = dot(&e, &z);
        let xp: [B; 3] = std::array::from_fn(|i| e[i] - ez * z[i]);
        let m2 = dot(&xp, &xp);
        if !m2.certainly_positive() {
            return None;
        }
        let m = m2.sqrt();
        let x = xp.map(|v| v / m);
        let y = cross(&z, &x);
        Some([x, y, z])
    };
    let points = std::array::from_fn(|i| {
        let b = p.platform[i].map(B::real);
        let d: [B; 3] = std::array::from_fn(|k| b[k] - c[k]);
        match &frame {
            // Tᵀ d: the components of d along x̂, ŷ, â.
            Some(f) => [dot(&f[0], &d), dot(&f[1], &d), dot(&f[2], &d)],
            None => d,
        }
    });
    let (o, l) = (B::cst(0.0), B::cst(1.0));
    Some((points, frame.unwrap_or([[l, o, o], [o, l, o], [o, o, l]])))
}

impl GoughStewart {
    /// Validates a design and precomputes the platform joints in the tool frame.
    pub fn new(params: GoughStewartParams) -> Result<GoughStewart, GeometryError> {
        let finite = |v: &[Real], key| {
            if v.iter()
                .all(|x| x.f.is_finite() && x.iv.is_bounded_nonempty())
            {
                Ok(())
            } else {
                Err(GeometryError::NotFinite { key })
            }
        };
        for i in 0..6 {
            finite(&params.base[i], "base")?;
            finite(&params.platform[i], "platform")?;
        }
        finite(&params.tool, "tool")?;
        finite(&params.tool_axis, "tool_axis")?;
        let (fi, ti) = tool_points::<Interval>(&params).ok_or(GeometryError::ZeroAxis)?;
        let (ff, tf) = tool_points::<f64>(&params).ok_or(GeometryError::ZeroAxis)?;
        let tool_points = std::array::from_fn(|i| {
            std::array::from_fn(|k| Real {
                iv: fi[i][k],
                f: ff[i][k],
            })
        });
        let tool_t = std::array::from_fn(|i| {
            std::array::from_fn(|k| Real {
                iv: ti[i][k],
                f: tf[i][k],
            })
        });
        Ok(GoughStewart {
            params,
            tool_points,
            tool_t,
            name: "gough-stewart",
        })
    }

    /// The same robot reported under another name (e.g. `hexapod`).
    pub fn with_name(mut self, name: &'static str) -> GoughStewart {
        self.name = name;
        self
    }

    /// The design as given.
    pub fn params(&self) -> &GoughStewartParams {
        &self.params
    }

    /// The platform joints in tool-frame coordinates (m).
    pub fn tool_points(&self) -> &[[Real; 3]; 6] {
        &self.tool_points
    }
}

/// `ΔL_i` for every leg: `Δp + (r_w − I)(R0 b_i)` with `g_w = R0 g`.
#[inline]
fn leg_increments<S: Scalar>(nom: &GoughStewartNominal<S::Base>, d: &[S; 6]) -> [[S; 3]; 6] {
    let r0 = nom.r0.map(|row| row.map(S::lift));
    let g = [d[3], d[4], d[5]];
    let gw: [S; 3] = std::array::from_fn(|i| r0[i][0] * g[0] + r0[i][1] * g[1] + r0[i][2] * g[2]);
    let rb = |i: usize| nom.rb[i].map(S::lift);
    if <S::Base as Base>::RIGOROUS {
        let m = gibbs_increment_matrix(&gw);
        std::array::from_fn(|i| {
            let b = rb(i);
            std::array::from_fn(|k| d[k] + m[k][0] * b[0] + m[k][1] * b[1] + m[k][2] * b[2])
        })
    } else {
        std::array::from_fn(|i| {
            let inc = gibbs_increment(&gw, &rb(i));
            std::array::from_fn(|k| d[k] + inc[k])
        })
    }
}

/// The residuals `‖L_i‖² − q_i²` written `ΔL_i·(2 L_i0 + ΔL_i) − t_i (2 q_i0 + t_i)` from the
/// leg increments `ΔL_i`.
#[inline]
fn leg_residuals<S: Scalar>(
    nom: &GoughStewartNominal<S::Base>,
    dl: &[[S; 3]; 6],
    t: &[S; 6],
) -> [S; 6] {
    let two = S::cst(2.0);
    std::array::from_fn(|i| {
        let l0 = nom.l0[i].map(S::lift);
        let q0 = S::lift(nom.q0[i]);
        let v = dl[i];
        v[0] * (two * l0[0] + v[0]) + v[1] * (two * l0[1] + v[1]) + v[2] * (two * l0[2] + v[2])
            - t[i] * (two * q0 + t[i])
    })
}

/// `ΔL_i` for every leg with the geometry perturbed: `g = (ΔA_1, Δb_1, …, ΔA_6, Δb_6,
/// c_A1, c_B1, …, c_A6, c_B6)` (3 components each; `Δb_i` in the platform frame, the
/// clearance displacements `c` of the base and platform joints' centres in the base frame):
/// with `w_i = R0 Tᵀ Δb_i`, `ΔL_i = Δp + (r_w − I)(R0 b_i + w_i) + w_i − ΔA_i + c_Bi − c_Ai`.
#[inline]
fn leg_increments_src<S: Scalar>(
    nom: &GoughStewartNominal<S::Base>,
    d: &[S; 6],
    g: &[S],
) -> [[S; 3]; 6] {
    let r0 = nom.r0.map(|row| row.map(S::lift));
    let rt = nom.rt.map(|row| row.map(S::lift));
    let gr = [d[3], d[4], d[5]];
    let gw: [S; 3] =
        std::array::from_fn(|i| r0[i][0] * gr[0] + r0[i][1] * gr[1] + r0[i][2] * gr[2]);
    let m = <S::Base as Base>::RIGOROUS.then(|| gibbs_increment_matrix(&gw));
    std::array::from_fn(|i| {
        let v3 = |k: usize| [g[k], g[k + 1], g[k + 2]];
        let (da, db, ca, cb) = (v3(6 * i), v3(6 * i + 3), v3(36 + 6 * i), v3(39 + 6 * i));
        let w: [S; 3] =
            std::array::from_fn(|k| rt[k][0] * db[0] + rt[k][1] * db[1] + rt[k][2] * db[2]);
        let rb = nom.rb[i].map(S::lift);
        let b: [S; 3] = std::array::from_fn(|k| rb[k] + w[k]);
        let inc = match &m {
            Some(m) => std::array::from_fn(|k| m[k][0] * b[0] + m[k][1] * b[1] + m[k][2] * b[2]),
            None => gibbs_increment(&gw, &b),
        };
        std::array::from_fn(|k| d[k] + inc[k] + w[k] - da[k] + cb[k] - ca[k])
    })
}

/// The geometric parameters of the `gough-stewart` family, leg by leg: the base joint
/// `leg.i.base` (base frame) and the platform joint `leg.i.platform` (platform frame), three
/// length components `x, y, z` each.
pub(crate) fn parameters() -> Vec<GeoParam> {
    (1..=6)
        .flat_map(|i| {
            ["base", "platform"].map(|kind| GeoParam {
                name: format!("leg.{i}.{kind}"),
                kind,
                components: XYZ,
                angle: false,
            })
        })
        .collect()
}

/// The passive joints of the `gough-stewart` family, leg by leg: the base (universal) and
/// platform (spherical) joints, whose centres a clearance moves in a ball.
pub(crate) fn clearance_joints() -> Vec<ClearanceJoint> {
    (1..=6)
        .flat_map(|i| {
            ["base", "platform"].map(|kind| ClearanceJoint {
                name: format!("leg.{i}.{kind}"),
                kind,
                dim: 3,
            })
        })
        .collect()
}

impl Model<6> for GoughStewart {
    type Nominal<B: Base> = GoughStewartNominal<B>;

    fn name(&self) -> &'static str {
        self.name
    }
    fn pose_labels(&self) -> [&'static str; 6] {
        HEXAPOD_LABELS
    }
    fn pose_is_angle(&self) -> [bool; 6] {
        [false, false, false, true, true, true]
    }
    fn joint_is_angle(&self) -> [bool; 6] {
        [false; 6]
    }
    fn measures(&self) -> &'static [Measure] {
        &[
            Measure::SPATIAL_POSITION,
            Measure::SPATIAL_TILT,
            Measure::SPATIAL_TORSION,
        ]
    }
    fn reference_eps(&self) -> Real {
        self.params.eps[0]
    }

    fn nominal<B: Base>(&self, pose: &[Real; 6]) -> Result<GoughStewartNominal<B>, PoseError> {
        check_pose(pose, self.pose_labels(), self.pose_is_angle())?;
        let r0 = tt_rotation_at::<B>(&[pose[3], pose[4], pose[5]], 3);
        let p0: [B; 3] = std::array::from_fn(|k| B::pose_coordinate(pose[k], k));
        let zero = B::cst(0.0);
        let tt = self.tool_t.map(|row| row.map(B::real));
        // (R0 Tᵀ)[k][j] = Σ_m R0[k][m] Tᵀ[m][j].
        let rt = std::array::from_fn(|k| {
            std::array::from_fn(|j| r0[k][0] * tt[0][j] + r0[k][1] * tt[1][j] + r0[k][2] * tt[2][j])
        });
        // θ0/2 exactly (as in `tt_rotation_at`), ψ0 = σ0 − φ0.
        let (sh, ch) = (B::pose_coordinate(pose[4], 4) * B::cst(0.5)).sin_cos();
        let psi = B::pose_coordinate(pose[5], 5) - B::pose_coordinate(pose[3], 3);
        let (sp, cp) = psi.sin_cos();
        let mut nom = GoughStewartNominal {
            r0,
            rt,
            half_tilt: [sh, ch],
            psi: [sp, cp],
            rb: [[zero; 3]; 6],
            l0: [[zero; 3]; 6],
            q0: [zero; 6],
            stroke: [None; 6],
            p0: [pose[0].f, pose[1].f, pose[2].f],
            r0f: r0.map(|row| row.map(|x| x.estimate())),
        };
        for i in 0..6 {
            let b = self.tool_points[i].map(B::real);
            let a = self.params.base[i].map(B::real);
            let rb: [B; 3] = std::array::from_fn(|k| dot(&r0[k], &b));
            let l0: [B; 3] = std::array::from_fn(|k| p0[k] + rb[k] - a[k]);
            let q = dot(&l0, &l0).sqrt();
            if q.maybe_zero(1e-12) || !q.certainly_positive() {
                return Err(PoseError::Singular(format!(
                    "leg {} has length zero: platform joint B{} coincides with base joint A{}",
                    i + 1,
                    i + 1,
                    i + 1
                )));
            }
            nom.stroke[i] = LEG_LENGTH.check_nominal(i, q, self.params.stroke[i])?;
            nom.rb[i] = rb;
            nom.l0[i] = l0;
            nom.q0[i] = q;
        }
        Ok(nom)
    }

    fn nominal_joints(&self, nom: &GoughStewartNominal<f64>) -> [f64; 6] {
        nom.q0
    }

    #[inline]
    fn residual<S: Scalar>(
        &self,
        nom: &GoughStewartNominal<S::Base>,
        d: &[S; 6],
        t: &[S; 6],
    ) -> [S; 6] {
        leg_residuals(nom, &leg_increments(nom, d), t)
    }

    fn geometric_parameters(&self) -> Vec<GeoParam> {
        parameters()
    }

    fn clearance_joints(&self) -> Vec<ClearanceJoint> {
        clearance_joints()
    }

    fn residual_src<S: Scalar>(
        &self,
        nom: &GoughStewartNominal<S::Base>,
        d: &[S; 6],
        t: &[S; 6],
        g: &[S],
    ) -> [S; 6] {
        if g.is_empty() {
            return self.residual(nom, d, t);
        }
        leg_residuals(nom, &leg_increments_src(nom, d, g), t)
    }

    // The validity conditions (leg lengths `q_i0 + t_i` positive and within their strokes)
    // do not depend on the geometry: the default `conditions_src` is `conditions`.

    fn conditions<S: Scalar>(
        &self,
        nom: &GoughStewartNominal<S::Base>,
        _d: &[S; 6],
        t: &[S; 6],
    ) -> Vec<S> {
        stroke::leg_length_conditions(&nom.q0, &nom.stroke, t)
    }

    fn condition_name(&self, k: usize) -> String {
        stroke::leg_length_condition_name(&self.params.stroke, k)
    }

    fn actual_pose(&self, nom: &GoughStewartNominal<f64>, d: &[f64; 6]) -> [f64; 6] {
        let g = [d[3], d[4], d[5]];
        let mut r1 = [[0.0; 3]; 3];
        for j in 0..3 {
            let mut e = [0.0; 3];
            e[j] = 1.0;
            let de = gibbs_increment(&g, &e);
            // Column j of R0 r = R0 (e_j + (r − I) e_j).
            for i in 0..3 {
                r1[i][j] = (0..3).map(|k| nom.r0f[i][k] * (e[k] + de[k])).sum();
            }
        }
        let [phi, theta, sigma] = tt_angles(&r1);
        [
            nom.p0[0] + d[0],
            nom.p0[1] + d[1],
            nom.p0[2] + d[2],
            phi,
            theta,
            sigma,
        ]
    }

    /// `(s_x, s_y, s_z, u_g)`: the position increment is the offset of the tool centre point
    /// (base frame), `u_g` the Gibbs vector of `R0ᵀ R(p0 + s)` ([`tt_pose_offset`]).
    fn pose_offset<S: Scalar>(
        &self,
        nom: &GoughStewartNominal<S::Base>,
        s: &[S; 6],
    ) -> Option<[S; 6]> {
        let g = tt_pose_offset(nom.half_tilt, nom.psi, &[s[3], s[4], s[5]]);
        Some([s[0], s[1], s[2], g[0], g[1], g[2]])
    }

    /// `(d_p, g)`: positions subtract (base frame), `g` the Gibbs vector of
    /// `rot(u_g)ᵀ rot(u_g + d_g)` ([`gibbs_relative_increment`]).
    fn relative_increment<S: Scalar>(
        &self,
        _nom: &GoughStewartNominal<S::Base>,
        u: &[S; 6],
        d: &[S; 6],
    ) -> Option<[S; 6]> {
        let g = gibbs_relative_increment(&[u[3], u[4], u[5]], &[d[3], d[4], d[5]]);
        Some([d[0], d[1], d[2], g[0], g[1], g[2]])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hexapod() -> GoughStewart {
        let d = |x: &str| Real::decimal(x).unwrap();
        let pt = |r: &str, deg: f64| {
            let a = Real::degrees(deg);
            let (s, c) = a.iv.sin_cos();
            let rr = d(r);
            [
                rr.scaled(Real {
                    iv: c,
                    f: a.f.cos(),
                }),
                rr.scaled(Real {
                    iv: s,
                    f: a.f.sin(),
                }),
                d("0"),
            ]
        };
        let a = [10.0, 110.0, 130.0, 230.0, 250.0, 350.0];
        let c = [50.0, 70.0, 170.0, 190.0, 290.0, 310.0];
        GoughStewart::new(GoughStewartParams {
            base: a.map(|x| pt("0.5", x)),
            platform: c.map(|x| pt("0.3", x)),
            stroke: [None; 6],
            tool: [d("0"); 3],
            tool_axis: [d("0"), d("0"), d("1")],
            eps: [d("1e-5"); 6],
        })
        .unwrap()
    }

    #[test]
    fn home_check_value_and_zero_residual() {
        let m = hexapod();
        let d = |x: &str| Real::decimal(x).unwrap();
        let pose = [d("0"), d("0"), d("0.5"), d("0"), d("0"), d("0")];
        let nf = m.nominal::<f64>(&pose).unwrap();
        for q in m.nominal_joints(&nf) {
            assert!((q - 0.600155535727).abs() < 1e-11, "{q}");
        }
        let ni = m.nominal::<Interval>(&pose).unwrap();
        let g = m.residual(&ni, &[Interval::ZERO; 6], &[Interval::ZERO; 6]);
        assert!(g.iter().all(|v| *v == Interval::ZERO), "exactly zero");
        // actual_pose at δ = 0 is the nominal pose.
        let p = m.actual_pose(&nf, &[0.0; 6]);
        assert!((p[2] - 0.5).abs() < 1e-15 && p[3].abs() < 1e-15);
    }

    #[test]
    fn tilted_tool_axis_moves_the_frame_exactly_onto_it() {
        let d = |x: &str| Real::decimal(x).unwrap();
        let mut p = hexapod().params().clone();
        p.tool = [d("0"), d("0"), d("0.1")];
        p.tool_axis = [d("1"), d("0"), d("0")];
        let m = GoughStewart::new(p).unwrap();
        // Axis x: helper e_y; x̂ = e_y, ŷ = e_x × e_y... the tool z-coordinate of every
        // platform point is its platform x-coordinate.
        for i in 0..6 {
            let b = m.tool_points()[i];
            let orig = m.params().platform[i];
            assert!((b[2].f - orig[0].f).abs() < 1e-15, "{i}");
            assert!(b[2].iv.contains(orig[0].f));
            // The distance to the tool centre point is preserved.
            let n2: f64 = b.iter().map(|x| x.f * x.f).sum();
            let o2 = orig[0].f.powi(2) + orig[1].f.powi(2) + 0.01;
            assert!((n2 - o2).abs() < 1e-15);
        }
        let mut z = m.params().clone();
        z.tool_axis = [d("0"); 3];
        assert_eq!(GoughStewart::new(z).unwrap_err(), GeometryError::ZeroAxis);
    }
}
