//! Robot models: the kinematic constraints, written once over [`Scalar`].
//!
//! A model describes a robot with `N` actuated joints and an `N`-dimensional pose by
//! - its *nominal data* at a nominal pose (inverse kinematics, computed in `f64` for
//!   estimates and in intervals for certificates);
//! - the constraint residual `G(δ, t) = 0` in terms of the pose increment `δ` (relative to
//!   the nominal pose, in the parameterisation the measures expect) and the joint offsets
//!   `t = q − q0`; `G(0, 0) = 0` exactly;
//! - *validity conditions*, functions that must stay positive on the branch (working mode,
//!   no Type 1 singularity, stroke limits).
//!
//! The solver knows robots only through this trait: adding a robot is adding a file here
//! and a line in [`crate::certify::robots`].

use std::fmt::Debug;

use thiserror::Error;

use crate::arith::scalar::{Base, Real, Scalar};
use crate::model::measure::Measure;

/// The [`Model`] methods that are the same in every planar family, written once inside each
/// planar `impl Model<3>`: the pose labels and kinds ([`PLANAR_LABELS`], `x, y` lengths and
/// `phi` an angle), the measures (planar position and orientation), the reference ε
/// (`self.eps[0]`) and the actual pose ([`planar_actual_pose`] of the nominal data's `pose`).
macro_rules! planar_model_common {
    () => {
        fn pose_labels(&self) -> [&'static str; 3] {
            $crate::model::PLANAR_LABELS
        }
        fn pose_is_angle(&self) -> [bool; 3] {
            $crate::model::PLANAR_IS_ANGLE
        }
        fn measures(&self) -> &'static [$crate::model::measure::Measure] {
            $crate::model::PLANAR_MEASURES
        }
        fn reference_eps(&self) -> $crate::arith::scalar::Real {
            self.eps[0]
        }
        fn actual_pose(&self, nom: &Self::Nominal<f64>, d: &[f64; 3]) -> [f64; 3] {
            $crate::model::planar_actual_pose(&nom.pose, d)
        }
        fn pose_offset<S: $crate::arith::scalar::Scalar>(
            &self,
            _nom: &Self::Nominal<S::Base>,
            s: &[S; 3],
        ) -> Option<[S; 3]> {
            Some($crate::model::planar_pose_offset(s))
        }
        fn relative_increment<S: $crate::arith::scalar::Scalar>(
            &self,
            _nom: &Self::Nominal<S::Base>,
            u: &[S; 3],
            d: &[S; 3],
        ) -> Option<[S; 3]> {
            Some($crate::model::planar_relative_increment(u, d))
        }
    };
}

pub mod agile_eye;
pub mod gough_stewart;
#[cfg(test)]
mod legacy;
pub mod measure;
pub mod prr3;
pub mod rotation;
pub mod rpr3;
pub mod rpr3_prismatic;
pub mod rrr3;
pub mod srrr3;
pub mod srrr3_params;
mod stroke;

/// Why a nominal pose cannot be used.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum PoseError {
    /// A pose coordinate is not a finite number.
    #[error("pose coordinate {index} is not a finite number")]
    NotFinite {
        /// Index of the coordinate.
        index: usize,
    },
    /// The inverse kinematics has no solution in the working mode.
    #[error("pose is not reachable: {0}")]
    Unreachable(String),
    /// The pose is (or may be, within rounding) on a singularity.
    #[error("pose is on a singularity: {0}")]
    Singular(String),
}

/// A geometric parameter of a design that a tolerance may bound (a point, a direction or a
/// length of one leg): its name (`leg.2.base`), its kind (`base`: the leg key, the name of
/// the default of all legs), the names of its components, and its unit.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GeoParam {
    /// The parameter's name, `leg.<i>.<key>` (legs counted from 1).
    pub name: String,
    /// Its kind: the leg key (`base`, `platform`, `guide_origin`, …).
    pub kind: &'static str,
    /// The names of its components (`x`, `y`; a single component: `""`).
    pub components: &'static [&'static str],
    /// Whether its components are angles (rad); else lengths (m).
    pub angle: bool,
}

/// A passive joint whose centre may lie anywhere in a disk (planar) or a ball (spatial) of
/// a clearance radius about its nominal place.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ClearanceJoint {
    /// The joint's name, `leg.<i>.<key>`.
    pub name: String,
    /// Its kind (the name of the default of all legs).
    pub kind: &'static str,
    /// The dimension of the disk (2) or ball (3).
    pub dim: usize,
}

/// The planar components of a point.
pub(crate) const XY: &[&str] = &["x", "y"];

/// The spatial components of a point.
pub(crate) const XYZ: &[&str] = &["x", "y", "z"];

/// A parameter with a single component.
pub(crate) const ONE: &[&str] = &[""];

/// The parameters of three legs, leg by leg: for each leg, one parameter per
/// `(kind, components, angle)` of `spec`, in order.
pub(crate) fn leg_params(spec: &[(&'static str, &'static [&'static str], bool)]) -> Vec<GeoParam> {
    let mut out = Vec::with_capacity(3 * spec.len());
    for i in 1..=3 {
        for &(kind, components, angle) in spec {
            out.push(GeoParam {
                name: format!("leg.{i}.{kind}"),
                kind,
                components,
                angle,
            });
        }
    }
    out
}

/// Planar points (two length components) of three legs, leg by leg.
pub(crate) fn planar_points(kinds: &[&'static str]) -> Vec<GeoParam> {
    let spec: Vec<_> = kinds.iter().map(|&k| (k, XY, false)).collect();
    leg_params(&spec)
}

/// Planar passive joints of three legs, leg by leg (disks).
pub(crate) fn planar_joints(kinds: &[&'static str]) -> Vec<ClearanceJoint> {
    let mut out = Vec::with_capacity(3 * kinds.len());
    for i in 1..=3 {
        for &kind in kinds {
            out.push(ClearanceJoint {
                name: format!("leg.{i}.{kind}"),
                kind,
                dim: 2,
            });
        }
    }
    out
}

/// A robot model with `N` active joints and `N` pose coordinates.
pub trait Model<const N: usize>: Send + Sync {
    /// Data computed once per nominal pose (inverse kinematics and derived constants).
    type Nominal<B: Base>: Clone + Debug + Send + Sync;

    /// Short name used on the command line (`3rpr`, `3prr`, `agile-eye`).
    fn name(&self) -> &'static str;
    /// Names of the user-facing pose coordinates (e.g. `x`, `y`, `phi`).
    fn pose_labels(&self) -> [&'static str; N];
    /// Whether each pose coordinate is an angle (radians) or a length (metres).
    fn pose_is_angle(&self) -> [bool; N];
    /// Whether each joint is revolute (radians) or prismatic (metres).
    fn joint_is_angle(&self) -> [bool; N];
    /// The error measures of this robot, in report order.
    fn measures(&self) -> &'static [Measure];
    /// The reference input error bound ε of the robot (SI units).
    fn reference_eps(&self) -> Real;

    /// Inverse kinematics and constants at a nominal pose (user-facing coordinates).
    fn nominal<B: Base>(&self, pose: &[Real; N]) -> Result<Self::Nominal<B>, PoseError>;
    /// Nominal joint values `q0` (estimates, for reports).
    fn nominal_joints(&self, nom: &Self::Nominal<f64>) -> [f64; N];
    /// The constraint residual `G(δ, t)`.
    fn residual<S: Scalar>(&self, nom: &Self::Nominal<S::Base>, d: &[S; N], t: &[S; N]) -> [S; N];
    /// Validity conditions: each must be positive on the certified branch.
    fn conditions<S: Scalar>(&self, nom: &Self::Nominal<S::Base>, d: &[S; N], t: &[S; N])
        -> Vec<S>;
    /// Human description of condition `k` (what it means when it may fail).
    fn condition_name(&self, k: usize) -> String;
    /// The actual user-facing pose for an increment `δ` (estimate).
    fn actual_pose(&self, nom: &Self::Nominal<f64>, d: &[f64; N]) -> [f64; N];

    /// The increment `u` (relative to the nominal pose `p_c` of `nom`) of the pose `p_c + s`,
    /// for a user-coordinate offset `s`: exact formulas (no estimate), so that over an
    /// interval `s` it encloses every increment. `None` when the model does not provide it:
    /// the second-order bounds over cells of nominal poses (the solver's `pose_cell` module) are
    /// then not used for it.
    fn pose_offset<S: Scalar>(&self, _nom: &Self::Nominal<S::Base>, _s: &[S; N]) -> Option<[S; N]> {
        None
    }

    /// The geometric parameters that tolerances may bound, in the order of their components
    /// in the perturbation vector `g` of [`Model::residual_src`] (default: none).
    fn geometric_parameters(&self) -> Vec<GeoParam> {
        Vec::new()
    }

    /// The passive joints that may have a clearance; their displacements follow the
    /// geometric parameters' components in `g` (default: none).
    fn clearance_joints(&self) -> Vec<ClearanceJoint> {
        Vec::new()
    }

    /// The residual with the geometry perturbed: `g` holds the perturbations of the
    /// components of [`Model::geometric_parameters`] (SI units, in the frame each parameter
    /// is written in), then the displacements of the centres of [`Model::clearance_joints`]
    /// (base frame). `G(0, 0, 0) = 0` exactly. The default (no sources) is
    /// [`Model::residual`]; a model with sources must override it and
    /// [`Model::conditions_src`].
    fn residual_src<S: Scalar>(
        &self,
        nom: &Self::Nominal<S::Base>,
        d: &[S; N],
        t: &[S; N],
        _g: &[S],
    ) -> [S; N] {
        self.residual(nom, d, t)
    }

    /// The validity conditions with the geometry perturbed (as [`Model::residual_src`]).
    fn conditions_src<S: Scalar>(
        &self,
        nom: &Self::Nominal<S::Base>,
        d: &[S; N],
        t: &[S; N],
        _g: &[S],
    ) -> Vec<S> {
        self.conditions(nom, d, t)
    }

    /// For increments relative to the nominal pose `p_c` of `nom`: the increment, relative to
    /// the pose `p_c ⊕ u`, of the pose `p_c ⊕ (u + d)` (what a measure sees when `p_c ⊕ u` is
    /// the nominal pose), written with `d` explicit so that its derivatives in `u` carry the
    /// factor `d`. `None` as for [`Model::pose_offset`].
    fn relative_increment<S: Scalar>(
        &self,
        _nom: &Self::Nominal<S::Base>,
        _u: &[S; N],
        _d: &[S; N],
    ) -> Option<[S; N]> {
        None
    }
}

/// A length in metres as millimetres for messages, to 6 significant digits without trailing
/// zeros (`0.019999999999999962` → `20 mm`, `1.044030650891055` → `1044.03 mm`).
pub(crate) fn mm(x_m: f64) -> String {
    let x = x_m * 1e3;
    if !x.is_finite() || x == 0.0 {
        return format!("{} mm", if x == 0.0 { 0.0 } else { x });
    }
    let decimals = (5 - x.abs().log10().floor() as i32).max(0) as usize;
    let t = format!("{x:.decimals$}");
    let t = if t.contains('.') {
        t.trim_end_matches('0').trim_end_matches('.')
    } else {
        &t
    };
    format!("{} mm", if t == "-0" { "0" } else { t })
}

/// Rejects pose coordinates that are not finite or absurdly large (|x| > 1e3 m, |angle| > 1e3
/// rad), before any kinematics: such inputs would otherwise overflow into misleading
/// singularity reports.
pub(crate) fn check_pose<const N: usize>(
    pose: &[Real; N],
    labels: [&str; N],
    is_angle: [bool; N],
) -> Result<(), PoseError> {
    for (index, p) in pose.iter().enumerate() {
        if !p.f.is_finite() || !p.iv.is_bounded_nonempty() {
            return Err(PoseError::NotFinite { index });
        }
        if p.f.abs() > 1e3 {
            let unit = if is_angle[index] { "rad" } else { "m" };
            return Err(PoseError::Unreachable(format!(
                "coordinate {} ({}) = {:e} {unit} is far outside any workspace",
                index + 1,
                labels[index],
                p.f
            )));
        }
    }
    Ok(())
}

/// Exact constants shared by the planar models: the polar angles 90°, 210°, 330° as
/// `(cos, sin)` pairs, enclosed exactly (`±√3/2`, `±1/2`).
#[cfg(test)]
pub(crate) fn planar_directions<B: Base>() -> [[B; 2]; 3] {
    let h = B::cst(0.5);
    let r3 = B::cst(3.0).sqrt() * h;
    [[B::cst(0.0), B::cst(1.0)], [-r3, -h], [r3, -h]]
}

/// `(cos a, sin a)` for an angle of a whole number of degrees that is a multiple of 30°,
/// enclosed exactly (`0`, `±1/2`, `±√3/2`, `±1`, the same enclosures as
/// `planar_directions`); `None` for other angles.
pub fn exact_unit_deg(deg: i64) -> Option<[Real; 2]> {
    if deg % 30 != 0 {
        return None;
    }
    let h = Real::from_f64(0.5);
    let r3 = Real {
        iv: crate::arith::interval::Interval::point(3.0).sqrt() * h.iv,
        f: 3f64.sqrt() * 0.5,
    };
    let neg = |r: Real| Real { iv: -r.iv, f: -r.f };
    let zero = Real::from_f64(0.0);
    let one = Real::from_f64(1.0);
    // cos and sin of k·30° for k = 0..11.
    let table = [
        [one, zero],
        [r3, h],
        [h, r3],
        [zero, one],
        [neg(h), r3],
        [neg(r3), h],
        [neg(one), zero],
        [neg(r3), neg(h)],
        [neg(h), neg(r3)],
        [zero, neg(one)],
        [h, neg(r3)],
        [r3, neg(h)],
    ];
    Some(table[(deg / 30).rem_euclid(12) as usize])
}

/// The point `radius·(cos a, sin a)` for an angle `a` of a whole number of degrees that is a
/// multiple of 30°, exactly (products of the exact enclosures of [`exact_unit_deg`]).
pub fn polar_point(radius: Real, deg: i64) -> Option<[Real; 2]> {
    exact_unit_deg(deg).map(|[c, s]| [radius.scaled(c), radius.scaled(s)])
}

/// Pose labels, kinds and actual pose shared by the planar families.
pub(crate) const PLANAR_LABELS: [&str; 3] = ["x", "y", "phi"];

/// The planar pose coordinates `x, y` are lengths, `phi` an angle.
pub(crate) const PLANAR_IS_ANGLE: [bool; 3] = [false, false, true];

/// The measures of the planar families, in report order.
pub(crate) const PLANAR_MEASURES: &[Measure] =
    &[Measure::PLANAR_POSITION, Measure::PLANAR_ORIENTATION];

/// A planar nominal pose in one number type, for the nominal set-up of the planar families.
pub(crate) struct PlanarFrame<B> {
    /// `(x0, y0)`.
    p: [B; 2],
    /// `sin φ0`, `cos φ0`.
    s: B,
    c: B,
    /// The pose (estimates, for reports).
    pub pose: [f64; 3],
}

impl<B: Base> PlanarFrame<B> {
    /// The pose `(x0, y0, φ0)`, once [`check_pose`] accepts it.
    pub(crate) fn new(pose: &[Real; 3]) -> Result<PlanarFrame<B>, PoseError> {
        check_pose(pose, PLANAR_LABELS, PLANAR_IS_ANGLE)?;
        let (s, c) = B::pose_coordinate(pose[2], 2).sin_cos();
        Ok(PlanarFrame {
            p: [
                B::pose_coordinate(pose[0], 0),
                B::pose_coordinate(pose[1], 1),
            ],
            s,
            c,
            pose: [pose[0].f, pose[1].f, pose[2].f],
        })
    }

    /// The platform vector `Rot(φ0)·b` of a platform point `b`, and the vector
    /// `(x0, y0) + Rot(φ0)·b − a` to the platform point from the base point `a`.
    pub(crate) fn leg(&self, a: [Real; 2], b: [Real; 2]) -> ([B; 2], [B; 2]) {
        let a = a.map(B::real);
        let rb = rotate(self.s, self.c, b.map(B::real));
        (rb, [self.p[0] + rb[0] - a[0], self.p[1] + rb[1] - a[1]])
    }
}

/// `(x0 + dx, y0 + dy, φ0 + 2·atan(τ))`.
pub(crate) fn planar_actual_pose(pose: &[f64; 3], d: &[f64; 3]) -> [f64; 3] {
    [pose[0] + d[0], pose[1] + d[1], pose[2] + 2.0 * d[2].atan()]
}

/// The planar increment `(Δx, Δy, tan(Δφ/2))` of the pose offset `s = (Δx, Δy, Δφ)`:
/// `tan(Δφ/2) = sin Δφ / (2 + (cos Δφ − 1))`.
pub(crate) fn planar_pose_offset<S: Scalar>(s: &[S; 3]) -> [S; 3] {
    let (sn, vers) = s[2].sin_vers_small();
    [s[0], s[1], sn / (S::cst(2.0) + vers)]
}

/// The planar increment relative to `p_c ⊕ u` of `p_c ⊕ (u + d)`: positions subtract; the
/// half-angle tangents compose as `tan((β − α)/2) = (τ_β − τ_α)/(1 + τ_α·τ_β)` with
/// `τ_β − τ_α = d₂`: `d₂ / (1 + u₂·(u₂ + d₂))`.
pub(crate) fn planar_relative_increment<S: Scalar>(u: &[S; 3], d: &[S; 3]) -> [S; 3] {
    [d[0], d[1], d[2] / (S::cst(1.0) + u[2] * (u[2] + d[2]))]
}

/// `Rot(φ0)·b` and `(sin φ0, cos φ0)` helpers: `Rot(φ0)` applied to a platform point.
pub(crate) fn rotate<B: Base>(s: B, c: B, b: [B; 2]) -> [B; 2] {
    [c * b[0] - s * b[1], s * b[0] + c * b[1]]
}

/// The increment of a platform point: `(dx, dy) + (Rot(Δφ) − I)·rb` with `(cm1, sn)` from
/// [`half_angle_rotation`].
#[inline]
pub(crate) fn platform_increment<S: Scalar>(d: &[S; 3], cm1: S, sn: S, rb: [S; 2]) -> [S; 2] {
    [
        d[0] + cm1 * rb[0] - sn * rb[1],
        d[1] + sn * rb[0] + cm1 * rb[1],
    ]
}

/// The increment of a platform point `b` whose platform-frame coordinates are perturbed by
/// `db`, with `(sr, cr) = (sin φ0, cos φ0)` and `rb = Rot(φ0)·b`:
/// `(dx, dy) + (Rot(Δφ) − I)·(rb + w) + w`, `w = Rot(φ0)·db`.
#[inline]
pub(crate) fn platform_increment_src<S: Scalar>(
    d: &[S; 3],
    cm1: S,
    sn: S,
    rot: [S::Base; 2],
    rb: [S::Base; 2],
    db: [S; 2],
) -> [S; 2] {
    let (sr, cr) = (S::lift(rot[0]), S::lift(rot[1]));
    let w = [cr * db[0] - sr * db[1], sr * db[0] + cr * db[1]];
    let rb: [S; 2] = lift2(rb);
    let dl = platform_increment(d, cm1, sn, [rb[0] + w[0], rb[1] + w[1]]);
    [dl[0] + w[0], dl[1] + w[1]]
}

/// Two consecutive components of `g` from index `k`.
#[inline]
pub(crate) fn pair<S: Scalar>(g: &[S], k: usize) -> [S; 2] {
    [g[k], g[k + 1]]
}

/// `u(q0 + t) − u(q0)` for the unit vector `u0 = u(q0) = (cos q0, sin q0)`:
/// `(c0 (cos t − 1) − s0 sin t, s0 (cos t − 1) + c0 sin t)`.
#[inline]
pub(crate) fn unit_increment<S: Scalar>(u0: [S; 2], t: S) -> [S; 2] {
    let (st, vt) = t.sin_vers_small();
    [u0[0] * vt - u0[1] * st, u0[1] * vt + u0[0] * st]
}

/// `u(q0 + t)` for the unit vector `u0 = u(q0)`, as `u0 + u0 (cos t − 1) ∓ …` term by term
/// (the validity conditions' form).
#[inline]
pub(crate) fn rotated_unit<S: Scalar>(u0: [S; 2], t: S) -> [S; 2] {
    let (st, vt) = t.sin_vers_small();
    [
        u0[0] + u0[0] * vt - u0[1] * st,
        u0[1] + u0[1] * vt + u0[0] * st,
    ]
}

/// Lifts a base-type pair.
#[inline]
pub(crate) fn lift2<S: Scalar>(v: [S::Base; 2]) -> [S; 2] {
    [S::lift(v[0]), S::lift(v[1])]
}

/// `Rot(τ) − I` for the half-angle tangent `τ = tan(Δφ/2)`: returns `(cos Δφ − 1, sin Δφ)`
/// as rational functions, with no cancellation for small `τ`.
#[inline]
pub(crate) fn half_angle_rotation<S: Scalar>(tau: S) -> (S, S) {
    let t2 = tau.sqr();
    let den = S::cst(1.0) + t2;
    // `x + x` is `2·x` exactly (as an interval too: both bounds double exactly), one sum
    // instead of a product.
    (-(t2 + t2) / den, (tau + tau) / den)
}

#[cfg(test)]
mod tests {

    //! The check values of the README ("The robots and their conventions"), through the generic models (float estimates
    //! and interval enclosures), independently of `crate::kin`.
    use super::agile_eye::AgileEye;
    use super::prr3::Prr3;
    use super::rpr3::Rpr3;
    use super::Model;
    use crate::arith::interval::Interval;
    use crate::arith::scalar::Real;

    fn deg(x: &str) -> Real {
        Real::decimal(x).unwrap().scaled(Real::deg())
    }

    #[test]
    fn rpr3_check_value() {
        let m = Rpr3::default();
        let pose = [
            Real::decimal("0.05").unwrap(),
            Real::decimal("-0.03").unwrap(),
            deg("10"),
        ];
        let q = m.nominal_joints(&m.nominal::<f64>(&pose).unwrap());
        for (qi, want) in q.iter().zip([-83.3875, 16.2744, 145.1532]) {
            assert!(
                (qi.to_degrees() - want).abs() < 1e-4,
                "{} vs {want}",
                qi.to_degrees()
            );
        }
        // The residual vanishes at the nominal pose, in intervals.
        let nom = m.nominal::<Interval>(&pose).unwrap();
        let g = m.residual(&nom, &[Interval::ZERO; 3], &[Interval::ZERO; 3]);
        assert!(g.iter().all(|v| v.contains(0.0) && v.mag() < 1e-15));
    }

    #[test]
    fn prr3_check_value_and_unreachable() {
        let m = Prr3::default();
        let zero = Real::decimal("0").unwrap();
        let q = m.nominal_joints(&m.nominal::<f64>(&[zero; 3]).unwrap());
        // 0.31225 m = t·d + sqrt(0.4² − (n·d)²) with d = −0.25 n: 0 + sqrt(0.16 − 0.0625).
        for qi in q {
            assert!((qi - 0.0975f64.sqrt()).abs() < 1e-15 && (qi - 0.31225).abs() < 1e-5);
        }
        let far = [
            Real::decimal("0.3").unwrap(),
            Real::decimal("0.3").unwrap(),
            zero,
        ];
        assert!(m.nominal::<f64>(&far).is_err());
    }

    #[test]
    fn agile_eye_check_value_and_reference_configuration() {
        let m = AgileEye::default();
        let q = m.nominal_joints(
            &m.nominal::<f64>(&[deg("30"), deg("20"), deg("60")])
                .unwrap(),
        );
        for (qi, want) in q.iter().zip([14.0019, -14.4328, -1.7808]) {
            assert!(
                (qi.to_degrees() - want).abs() < 1e-4,
                "{} vs {want}",
                qi.to_degrees()
            );
        }
        let q = m.nominal_joints(&m.nominal::<f64>(&[deg("0"), deg("0"), deg("60")]).unwrap());
        assert!(q.iter().all(|x| x.abs() < 1e-12), "{q:?}");
        let nom = m
            .nominal::<Interval>(&[deg("30"), deg("20"), deg("60")])
            .unwrap();
        let g = m.residual(&nom, &[Interval::ZERO; 3], &[Interval::ZERO; 3]);
        assert!(g.iter().all(|v| v.contains(0.0) && v.mag() < 1e-14));
    }

    #[test]
    fn millimetres_for_messages() {
        use super::mm;
        assert_eq!(mm(0.019999999999999962), "20 mm");
        assert_eq!(mm(0.5800000000000001), "580 mm");
        assert_eq!(mm(1.044030650891055), "1044.03 mm");
        assert_eq!(mm(0.583095189), "583.095 mm");
        assert_eq!(mm(0.0), "0 mm");
        assert_eq!(mm(-1.2e-6), "-0.0012 mm");
    }
}
