//! The general spherical 3-RRR with actuated base revolutes — `spherical-3rrr` — as in
//! the README ("The robots and their conventions"); the Agile Eye is one of its designs ([`Srrr3Params::agile_eye`]).
//!
//! # Geometry
//! All axes pass through the centre of rotation. Leg `i`: base axis `û_i`, zero direction
//! `x̂_i` (the normalised component of `x_i` orthogonal to `û_i`), proximal and distal link
//! angles `α1_i`, `α2_i`, platform axis `v̂_i` in tool-frame coordinates, working mode `s_i`.
//! Intermediate axis `w_i(q_i) = cos α1 û + sin α1 (cos q_i x̂ + sin q_i (û × x̂))`; constraint
//! `w_i · (R v̂_i) = cos α2`, with the platform rotation `R = F R_S`,
//! `R_S = Rz(φ) Ry(θ) Rz(σ − φ)` from the Tilt-and-Torsion pose `(φ, θ, σ)`.
//! Inverse kinematics: with `A = sin α1 (x̂·Rv̂)`, `B = sin α1 ((û × x̂)·Rv̂)`,
//! `C = cos α2 − cos α1 (û·Rv̂)`, `q_i = atan2(B, A) + s_i acos(C/√(A² + B²))`, evaluated as
//! `cos q_i = (AC − s_i B h)/ρ²`, `sin q_i = (BC + s_i A h)/ρ²` (`ρ² = A² + B²`,
//! `h = √(ρ² − C²)`): rational and square roots only, so the enclosures of the exact nominal
//! joints are tight.
//!
//! # The frame F
//! The measures use `r = R_S0ᵀ R_S1`, which is the platform's physical relative rotation
//! `R0ᵀ R1` only when `F` is a rotation. A frame written as decimals (`0.7071…` for `1/√2`)
//! is not exactly orthonormal, so [`Srrr3::new`] accepts a frame whose normalised axes are
//! orthogonal within [`FRAME_TOLERANCE`] and right-handed, and then uses the exact
//! Gram–Schmidt rotation of it: `ẑ = z/|z|`, `x̂ = normalised(x − (x·ẑ)ẑ)`, `ŷ = ẑ × x̂`,
//! enclosed in intervals. For an exactly orthonormal frame (such as the Agile Eye's, built from
//! interval square roots) this is the frame itself; otherwise it is a rotation within the
//! tolerance of the given one, and every certificate is exact for that rotation. `F` enters
//! only through the constants `Fᵀû_i`, `Fᵀx̂_i`, `Fᵀ(û_i × x̂_i)`, precomputed once.
//!
//! # Residual
//! Pose increment: the Gibbs vector `g` of `r` (`r = I + 2([g]× + [g]×²)/(1 + |g|²)`,
//! rational). With `M0 = F R_S0` the residual is `G_i = (M0ᵀ w_i) · (r v̂_i) − cos α2`,
//! written without its constant term as `a_i0 · Δv_i + (M0ᵀ Δw_i) · (v̂_i + Δv_i)`, using
//! `a_i0 · v̂_i = cos α2` for `a_i0 = M0ᵀ w_i(q_i0)` (`Δv_i = (r − I)v̂_i`,
//! `Δw_i = sin α1 ((cos q − cos q0) x̂ + (sin q − sin q0)(û × x̂))`, the small joint offsets
//! through [`Scalar::sin_vers_small`]). `cos α2` and `cos α1` appear only in the nominal data,
//! so the residual costs the same for every design.
//!
//! # Validity conditions
//! Leg `i` stays in its working mode: `−s_i ∂G_i/∂q_i > 0`, i.e.
//! `s_i sin α1 (sin q (x̂·Rv̂) − cos q ((û × x̂)·Rv̂)) > 0`. It is zero exactly at the leg's
//! Type 1 singularity (`u_i`, `w_i`, `R v_i` coplanar), where the two IK roots meet; positive
//! over the branch, the joint keeps the root `s_i` it has at the nominal pose. Reachability
//! (`|C| < ρ`) is checked at the nominal pose; along the branch the constraint holds, so the
//! leg is assembled.
//!
//! # Tolerances
//! [`Model::geometric_parameters`]: per leg `i` (legs counted from 1), in this order, all
//! angles (rad):
//! - `leg.i.base_axis`, components `a`, `b`: the base axis becomes
//!   `û' = normalised(û + a x̂ + b ŷ)` (`x̂` the leg's normalised zero direction, `ŷ = û × x̂`,
//!   base frame; `a`, `b` are the tangents of the axis's tilt toward `x̂`, `ŷ`). The joint's
//!   zero direction becomes `x̂' = normalised(x̂ − (x̂·û')û')`, the design's rule applied to
//!   the same zero vector `x̂` (an actuator zero stays where the design put it), and
//!   `ŷ' = û' × x̂'`;
//! - `leg.i.proximal` (one component): `α1' = α1 + Δ`;
//! - `leg.i.distal` (one component): `α2' = α2 + Δ`;
//! - `leg.i.platform_axis`, components `a`, `b`: `v̂' = normalised(v̂ + a e1 + b e2)` in
//!   tool-frame coordinates, with `e1 = normalised(e − (e·v̂)v̂)`, `e = (1, 0, 0)` unless
//!   `|v̂_x| > 0.9` (then `(0, 1, 0)`), `e2 = v̂ × e1` (fixed once per design).
//!
//! So `g` has 6 components per leg, 18 in all: `g[6i..6i+2]` the base axis `(a, b)`,
//! `g[6i+2]` proximal, `g[6i+3]` distal, `g[6i+4..6i+6]` the platform axis `(a, b)` (`i`
//! 0-based here). The perturbed constraint is `G_i = w_i'(q_i0 + t_i)·(R1 v̂_i') − cos α2_i'`,
//! `w'(q) = cos α1' û' + sin α1' (cos q x̂' + sin q ŷ')`, `R1 = F R_S0 r`, in the frame-S
//! coordinates of the residual: with `U, X, Y = M0ᵀ(û, x̂, ŷ)` (orthonormal, `U × X = Y`),
//! exactly `U' = (U + aX + bY)/n`, `X' = (m²X − aU − abY)/(nm)`, `Y' = (Y − bU)/m`
//! (`n = √(1 + a² + b²)`, `m = √(1 + b²)`), and
//! `G_i = a_i0·ΔV + (W' − a_i0)·(v̂ + ΔV) − (cos α2' − cos α2)` with `ΔV = r v̂' − v̂` and
//! `W' − a_i0` written term by term from the increments `U' − U`, `X' − X`, `Y' − Y` (the
//! differences `1/n − 1 = −(a² + b²)/(n(1 + n))`, `m/n − 1 = −a²/(n(m + n))`,
//! `1/m − 1 = −b²/(m(1 + m))`), the angle increments by [`Scalar::sin_vers_small`]: every
//! term is small and `G(0, 0, 0) = 0` exactly. With `g = 0` the values are those of the
//! residual, bit for bit. The working-mode condition is `−s_i ∂G_i/∂q_i` of the perturbed
//! constraint, `s_i sin α1' (sin q (x̂'·R v̂') − cos q (ŷ'·R v̂'))`.
//!
//! No clearance joints ([`Model::clearance_joints`] is empty): a clearance would displace a
//! joint's centre, and in this model every axis passes through the one centre of rotation;
//! tilting an axis (the parameters above) is what keeps them concurrent.

use thiserror::Error;

use crate::arith::interval::Interval;
use crate::arith::scalar::{Base, Real, Scalar};
use crate::model::measure::Measure;
use crate::model::rotation::{
    cross, dot, gibbs_increment, gibbs_increment_matrix, gibbs_relative_increment, lift3,
    tt_actual_pose, tt_pose_offset, tt_rotation,
};
use crate::model::srrr3_params::{Srrr3Leg, Srrr3Params};
use crate::model::{check_pose, leg_params, GeoParam, Model, PoseError, ONE};

/// Largest accepted `|x̂_S·ŷ_S|`, `|x̂_S·ẑ_S|`, `|ŷ_S·ẑ_S|` of the normalised frame axes.
pub const FRAME_TOLERANCE: f64 = 1e-9;

/// Smallest accepted sine of the angle between a leg's zero direction and its base axis.
pub const ZERO_DIRECTION_TOLERANCE: f64 = 1e-9;

/// Why a spherical 3-RRR design is not a valid geometry. `leg` is the 0-based leg index.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum GeometryError {
    /// A coordinate is not a finite number.
    #[error("{}: a coordinate is not a finite number", place(*.leg, .key))]
    NotFinite {
        /// Leg index, `None` for the frame.
        leg: Option<usize>,
        /// The design-file key (`base_axis`, `zero`, `platform_axis`, `frame`, …).
        key: &'static str,
    },
    /// A direction vector has length zero.
    #[error("{}: the vector has length zero", place(*.leg, .key))]
    ZeroVector {
        /// Leg index, `None` for the frame.
        leg: Option<usize>,
        /// The design-file key.
        key: &'static str,
    },
    /// The zero direction is parallel to the base axis.
    #[error(
        "{}: the zero direction is parallel to the base axis (it must have a component \
         orthogonal to it)",
        place(Some(*.leg), "zero")
    )]
    ZeroParallel {
        /// Leg index.
        leg: usize,
    },
    /// A link angle is not strictly between 0° and 180°.
    #[error(
        "{}: the link angle must be strictly between 0deg and 180deg, got {value_deg}deg",
        place(Some(*.leg), .key)
    )]
    LinkAngle {
        /// Leg index.
        leg: usize,
        /// `proximal` or `distal`.
        key: &'static str,
        /// The value given (estimate, degrees).
        value_deg: f64,
    },
    /// The working mode is not +1 or −1.
    #[error("{}: the working mode must be +1 or -1, got {value}", place(Some(*.leg), "mode"))]
    Mode {
        /// Leg index.
        leg: usize,
        /// The value given.
        value: i8,
    },
    /// The frame's axes are not orthogonal within [`FRAME_TOLERANCE`].
    #[error(
        "frame: the axes are not orthogonal (|{pair}| = {value:e} after normalisation, \
         tolerance 1e-9)"
    )]
    FrameNotOrthogonal {
        /// Which pair (`x_S·y_S`, …).
        pair: &'static str,
        /// The estimate of the normalised dot product.
        value: f64,
    },
    /// The frame is left-handed.
    #[error("frame: the axes are left-handed (x_S × y_S must be z_S, not −z_S)")]
    FrameLeftHanded,
}

fn place(leg: Option<usize>, key: &str) -> String {
    match leg {
        Some(i) => format!("leg {} {key}", i + 1),
        None => key.to_string(),
    }
}

impl GeometryError {
    /// The design-file key path, with the 0-based leg index (`leg[1].zero`, `frame`).
    pub fn key_path(&self) -> String {
        let (leg, key) = match self {
            GeometryError::NotFinite { leg, key } | GeometryError::ZeroVector { leg, key } => {
                (*leg, *key)
            }
            GeometryError::ZeroParallel { leg } => (Some(*leg), "zero"),
            GeometryError::LinkAngle { leg, key, .. } => (Some(*leg), *key),
            GeometryError::Mode { leg, .. } => (Some(*leg), "mode"),
            GeometryError::FrameNotOrthogonal { .. } | GeometryError::FrameLeftHanded => {
                (None, "frame")
            }
        };
        match leg {
            Some(i) => format!("leg[{i}].{key}"),
            None => key.to_string(),
        }
    }
}

/// Per-leg constants of a design, in frame-S coordinates, each a [`Real`] (the float estimate
/// and the enclosure, computed by the same formulas).
#[derive(Clone, Debug)]
struct LegConstants {
    /// `cos α1 · Fᵀû`.
    cu: [Real; 3],
    /// `sin α1 · Fᵀx̂`.
    sx: [Real; 3],
    /// `sin α1 · Fᵀ(û × x̂)`.
    sy: [Real; 3],
    /// `v̂`, the normalised platform axis.
    v: [Real; 3],
    /// `cos α2`.
    cos2: Real,
    /// For the tolerances: `Fᵀû`, `Fᵀx̂`, `Fᵀ(û × x̂)` (unscaled), `cos α1`, `sin α1`,
    /// `sin α2`, and the platform axis's tangent directions `e1`, `e2` (tool frame).
    tol: TolConstants,
}

/// The constants the tolerances use (module docs, "Tolerances"), as [`Real`]s.
#[derive(Clone, Debug)]
struct TolConstants {
    u: [Real; 3],
    x: [Real; 3],
    y: [Real; 3],
    cos1: Real,
    sin1: Real,
    sin2: Real,
    e1: [Real; 3],
    e2: [Real; 3],
}

/// A spherical 3-RRR with actuated base revolutes.
#[derive(Clone, Debug)]
pub struct Srrr3 {
    params: Srrr3Params,
    legs: [LegConstants; 3],
    /// Name used in reports (`spherical-3rrr` unless set).
    name: &'static str,
    /// Reference ε (0.01° unless set).
    eps: Real,
}

/// Nominal data of a spherical 3-RRR.
#[derive(Clone, Debug)]
pub struct Srrr3Nominal<B> {
    /// `v̂_i`, the platform axes in the tool frame.
    v: [[B; 3]; 3],
    /// `sin α1 · M0ᵀ x̂_i`.
    p: [[B; 3]; 3],
    /// `sin α1 · M0ᵀ (û_i × x̂_i)`.
    q: [[B; 3]; 3],
    /// `(cos q_i0, sin q_i0)`.
    cs0: [[B; 2]; 3],
    /// `a_i0 = M0ᵀ w_i(q_i0)`.
    a0: [[B; 3]; 3],
    /// `s_i`.
    sign: [B; 3],
    /// Per leg, the data of the perturbed constraint ([`Model::residual_src`]).
    tol: [TolNominal<B>; 3],
    /// `(sin(θ0/2), cos(θ0/2))` and `(sin ψ0, cos ψ0)`, `ψ0 = σ0 − φ0`, of the nominal pose
    /// (for [`Model::pose_offset`]).
    half_tilt: [B; 2],
    psi: [B; 2],
    /// Nominal `R_S0` (estimate, for reports).
    rs0: [[f64; 3]; 3],
    q0: [f64; 3],
}

/// One leg's nominal data for the tolerances: `U = M0ᵀû`, `X = M0ᵀx̂`, `Y = M0ᵀ(û × x̂)`
/// (frame-S coordinates at the nominal pose, orthonormal and right-handed), `cos α1`,
/// `sin α1`, `cos α2`, `sin α2`, and the platform axis's tangent directions `e1`, `e2` (tool
/// frame).
#[derive(Clone, Copy, Debug)]
struct TolNominal<B> {
    u: [B; 3],
    x: [B; 3],
    y: [B; 3],
    c1: B,
    s1: B,
    c2: B,
    s2: B,
    e1: [B; 3],
    e2: [B; 3],
}

/// `Mᵀ a`.
fn mat_t_vec<B: Base>(m: &[[B; 3]; 3], a: &[B; 3]) -> [B; 3] {
    std::array::from_fn(|i| m[0][i] * a[0] + m[1][i] * a[1] + m[2][i] * a[2])
}

/// `(r − I)·v̂_k` for the three platform axes: over intervals through the shared matrix of
/// [`gibbs_increment_matrix`] (fewer interval products), in floating point leg by leg.
#[inline]
fn axis_increments<S: Scalar>(nom: &Srrr3Nominal<S::Base>, g: &[S; 3]) -> [[S; 3]; 3] {
    if <S::Base as Base>::RIGOROUS {
        let rm = gibbs_increment_matrix(g);
        std::array::from_fn(|k| {
            let v = lift3::<S>(&nom.v[k]);
            std::array::from_fn(|i| rm[i][0] * v[0] + rm[i][1] * v[1] + rm[i][2] * v[2])
        })
    } else {
        std::array::from_fn(|k| gibbs_increment(g, &lift3::<S>(&nom.v[k])))
    }
}

/// `v/|v|`, or `None` when `|v|²` is not certainly positive.
fn normalised<B: Base>(v: &[B; 3]) -> Option<[B; 3]> {
    let n2 = dot(v, v);
    if !n2.certainly_positive() {
        return None;
    }
    let n = n2.sqrt();
    Some(v.map(|x| x / n))
}

/// The components of a tilted axis: the tangents of its tilt toward the two directions
/// orthogonal to it.
const AB: &[&str] = &["a", "b"];

/// The number of components of `g` per leg: base axis `(a, b)`, proximal, distal, platform
/// axis `(a, b)`.
const PER_LEG: usize = 6;

/// `(cos(α + Δ) − cos α, sin(α + Δ) − sin α)` from `(cos α, sin α)`, with no cancellation
/// for small `Δ` ([`Scalar::sin_vers_small`]).
#[inline]
fn angle_increment<S: Scalar>(c: S, s: S, delta: S) -> (S, S) {
    let (sn, vr) = delta.sin_vers_small();
    (c * vr - s * sn, s * vr + c * sn)
}

/// `(n, 1/n − 1)` for `n = √(1 + k)`, `k ≥ 0` small: `1/n − 1 = −k/(n(1 + n))`.
#[inline]
fn inv_norm_increment<S: Scalar>(k: S) -> (S, S) {
    let one = S::cst(1.0);
    let n = (one + k).sqrt();
    (n, -k / (n * (one + n)))
}

/// `Σ_j c_j·a_j` over three vectors.
#[inline]
fn comb3<S: Scalar>(c: [S; 3], a: [&[S; 3]; 3]) -> [S; 3] {
    std::array::from_fn(|j| c[0] * a[0][j] + c[1] * a[1][j] + c[2] * a[2][j])
}

/// The increments of the tilted base-axis frame of a leg: for `û' = (û + a x̂ + b ŷ)/n`
/// (`n = √(1 + a² + b²)`), `x̂' = normalised(x̂ − (x̂·û')û')` and `ŷ' = û' × x̂'`, in the
/// orthonormal frame `(û, x̂, ŷ)` (`û × x̂ = ŷ`) with `m = √(1 + b²)`:
/// `û' = (û + a x̂ + b ŷ)/n`, `x̂' = (m² x̂ − a û − ab ŷ)/(nm)`, `ŷ' = (ŷ − b û)/m`.
/// Returns `(û' − û, x̂' − x̂, ŷ' − ŷ)` with the differences `1/n − 1 = −(a² + b²)/(n(1 + n))`,
/// `m/n − 1 = −a²/(n(m + n))`, `1/m − 1 = −b²/(m(1 + m))` (no cancellation).
#[inline]
fn base_frame_increments<S: Scalar>(u: &[S; 3], x: &[S; 3], y: &[S; 3], a: S, b: S) -> [[S; 3]; 3] {
    let one = S::cst(1.0);
    let (a2, b2) = (a.sqr(), b.sqr());
    let (n, n_m1) = inv_norm_increment(a2 + b2);
    let m = (one + b2).sqrt();
    let nm = n * m;
    let du = comb3([n_m1, a / n, b / n], [u, x, y]);
    let dx = comb3([-(a / nm), -(a2 / (n * (m + n))), -(a * b / nm)], [u, x, y]);
    let dy: [S; 3] = std::array::from_fn(|j| -(b / m) * u[j] - (b2 / (m * (one + m))) * y[j]);
    [du, dx, dy]
}

/// The perturbed data of leg `k` shared by [`Model::residual_src`] and
/// [`Model::conditions_src`].
struct LegSrc<S> {
    /// `û' − û`, `x̂' − x̂`, `ŷ' − ŷ` (frame S at the nominal pose).
    dframe: [[S; 3]; 3],
    /// `cos α1' − cos α1`, `sin α1' − sin α1`.
    dc1: S,
    ds1: S,
    /// `ΔV = r v̂' − v̂` and `V' = r v̂'` (tool frame).
    dv: [S; 3],
    vv: [S; 3],
}

/// Leg `k`'s perturbed vectors for the perturbation `g` (layout of
/// [`Model::geometric_parameters`]); `rot` applies `r − I`.
#[inline]
fn leg_src<S: Scalar>(
    nom: &Srrr3Nominal<S::Base>,
    k: usize,
    g: &[S],
    rot: &impl Fn(&[S; 3]) -> [S; 3],
) -> LegSrc<S> {
    let tn = &nom.tol[k];
    let gk = &g[PER_LEG * k..PER_LEG * (k + 1)];
    let (u, x, y) = (lift3::<S>(&tn.u), lift3::<S>(&tn.x), lift3::<S>(&tn.y));
    let dframe = base_frame_increments(&u, &x, &y, gk[0], gk[1]);
    let (dc1, ds1) = angle_increment(S::lift(tn.c1), S::lift(tn.s1), gk[2]);
    // v̂' − v̂ = (1/n − 1) v̂ + (a e1 + b e2)/n.
    let v = lift3::<S>(&nom.v[k]);
    let (e1, e2) = (lift3::<S>(&tn.e1), lift3::<S>(&tn.e2));
    let (pa, pb) = (gk[4], gk[5]);
    let (n, n_m1) = inv_norm_increment(pa.sqr() + pb.sqr());
    let dvh = comb3([n_m1, pa / n, pb / n], [&v, &e1, &e2]);
    let vh: [S; 3] = std::array::from_fn(|j| v[j] + dvh[j]);
    let dr = rot(&vh);
    let dv: [S; 3] = std::array::from_fn(|j| dvh[j] + dr[j]);
    let vv = std::array::from_fn(|j| v[j] + dv[j]);
    LegSrc {
        dframe,
        dc1,
        ds1,
        dv,
        vv,
    }
}

/// `r − I` applied to a vector: over intervals through the matrix of
/// [`gibbs_increment_matrix`] (as [`axis_increments`]), in floating point directly.
#[inline]
fn rotation_increment<S: Scalar>(d: &[S; 3]) -> impl Fn(&[S; 3]) -> [S; 3] + '_ {
    let rm = <S::Base as Base>::RIGOROUS.then(|| gibbs_increment_matrix(d));
    move |v: &[S; 3]| match &rm {
        Some(m) => std::array::from_fn(|i| m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2]),
        None => gibbs_increment(d, v),
    }
}

/// One leg's derived constants in one number type (as in [`LegConstants`]).
#[derive(Clone, Copy)]
struct DerivedLeg<B> {
    cu: [B; 3],
    sx: [B; 3],
    sy: [B; 3],
    v: [B; 3],
    cos2: B,
    /// `Fᵀû`, `Fᵀx̂`, `Fᵀŷ`, `cos α1`, `sin α1`, `sin α2`, `e1`, `e2` ([`TolConstants`]).
    fu: [B; 3],
    fx: [B; 3],
    fy: [B; 3],
    cos1: B,
    sin1: B,
    sin2: B,
    e1: [B; 3],
    e2: [B; 3],
}

/// The index of the base vector `e` of a platform axis's tangent directions: `e = (1, 0, 0)`
/// unless `|v̂_x| > 0.9`, then `e = (0, 1, 0)`. Decided on the float estimate of the given
/// axis, so that the float and interval constants use the same `e`.
fn tangent_reference(v: &[Real; 3]) -> usize {
    let f = v.map(|r| r.f);
    let n = (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt();
    usize::from((f[0] / n).abs() > 0.9)
}

/// The design's derived constants in one number type.
struct Derived<B> {
    legs: [DerivedLeg<B>; 3],
    /// Estimates for the tolerance checks: `x̂·ŷ`, `x̂·ẑ`, `ŷ·ẑ` and `det` of the normalised
    /// given axes, and per leg the sine of the angle between the zero direction and `û`.
    frame_dots: [f64; 3],
    frame_det: f64,
    zero_sines: [f64; 3],
}

fn derive<B: Base>(p: &Srrr3Params) -> Result<Derived<B>, GeometryError> {
    let vec = |v: &[Real; 3]| v.map(B::real);
    let unit = |v: &[Real; 3], leg: Option<usize>, key: &'static str| {
        if v.iter()
            .any(|x| !x.f.is_finite() || !x.iv.is_bounded_nonempty())
        {
            return Err(GeometryError::NotFinite { leg, key });
        }
        normalised(&vec(v)).ok_or(GeometryError::ZeroVector { leg, key })
    };
    let xs = unit(&p.frame[0], None, "frame")?;
    let ys = unit(&p.frame[1], None, "frame")?;
    let zs = unit(&p.frame[2], None, "frame")?;
    let frame_dots = [
        dot(&xs, &ys).estimate(),
        dot(&xs, &zs).estimate(),
        dot(&ys, &zs).estimate(),
    ];
    let frame_det = dot(&cross(&xs, &ys), &zs).estimate();
    // Gram–Schmidt: an exact rotation, equal to the given frame when that is orthonormal.
    let c = dot(&xs, &zs);
    let xp: [B; 3] = std::array::from_fn(|i| xs[i] - c * zs[i]);
    let xh = normalised(&xp).ok_or(GeometryError::FrameNotOrthogonal {
        pair: "x_S·z_S",
        value: c.estimate(),
    })?;
    let yh = cross(&zs, &xh);
    let ft = [xh, yh, zs];
    let leg = |i: usize, l: &Srrr3Leg| -> Result<(DerivedLeg<B>, f64), GeometryError> {
        let u = unit(&l.base_axis, Some(i), "base_axis")?;
        let x0 = unit(&l.zero, Some(i), "zero")?;
        let v = unit(&l.platform_axis, Some(i), "platform_axis")?;
        let ux = dot(&u, &x0);
        let xp: [B; 3] = std::array::from_fn(|j| x0[j] - ux * u[j]);
        let zero_sine = dot(&xp, &xp).estimate().max(0.0).sqrt();
        let x = normalised(&xp).ok_or(GeometryError::ZeroParallel { leg: i })?;
        let y = cross(&u, &x);
        let mut sc = [(B::cst(0.0), B::cst(0.0)); 2];
        for (k, (a, key)) in [(l.proximal, "proximal"), (l.distal, "distal")]
            .into_iter()
            .enumerate()
        {
            let pi = Interval::PI;
            if !(a.f > 0.0
                && a.f < std::f64::consts::PI
                && a.iv.certainly_positive()
                && a.iv.certainly_below(pi.inf()))
            {
                return Err(GeometryError::LinkAngle {
                    leg: i,
                    key,
                    value_deg: a.f.to_degrees(),
                });
            }
            sc[k] = B::real(a).sin_cos();
        }
        let [(s1, c1), (s2, c2)] = sc;
        let fu0: [B; 3] = std::array::from_fn(|r| dot(&ft[r], &u));
        let fx0: [B; 3] = std::array::from_fn(|r| dot(&ft[r], &x));
        let fy0: [B; 3] = std::array::from_fn(|r| dot(&ft[r], &y));
        let fu = std::array::from_fn(|r| c1 * dot(&ft[r], &u));
        let fx = std::array::from_fn(|r| s1 * dot(&ft[r], &x));
        let fy = std::array::from_fn(|r| s1 * dot(&ft[r], &y));
        // The platform axis's tangent directions: e1 = normalised(e − (e·v̂)v̂), e2 = v̂ × e1.
        let j = tangent_reference(&l.platform_axis);
        let ev = v[j];
        let ep: [B; 3] = std::array::from_fn(|r| {
            let e = B::cst(if r == j { 1.0 } else { 0.0 });
            e - ev * v[r]
        });
        let e1 = normalised(&ep).ok_or(GeometryError::ZeroVector {
            leg: Some(i),
            key: "platform_axis",
        })?;
        let e2 = cross(&v, &e1);
        let d = DerivedLeg {
            cu: fu,
            sx: fx,
            sy: fy,
            v,
            cos2: c2,
            fu: fu0,
            fx: fx0,
            fy: fy0,
            cos1: c1,
            sin1: s1,
            sin2: s2,
            e1,
            e2,
        };
        Ok((d, zero_sine))
    };
    let mut legs = Vec::with_capacity(3);
    let mut zero_sines = [0.0; 3];
    for (i, l) in p.legs.iter().enumerate() {
        if l.mode != 1 && l.mode != -1 {
            return Err(GeometryError::Mode {
                leg: i,
                value: l.mode,
            });
        }
        let (d, zs) = leg(i, l)?;
        zero_sines[i] = zs;
        legs.push(d);
    }
    let legs: [_; 3] = std::array::from_fn(|i| legs[i]);
    Ok(Derived {
        legs,
        frame_dots,
        frame_det,
        zero_sines,
    })
}

fn pair3(f: [f64; 3], iv: [Interval; 3]) -> [Real; 3] {
    std::array::from_fn(|i| Real { iv: iv[i], f: f[i] })
}

impl Srrr3 {
    /// Validates a design and precomputes its constants (normalised axes, enclosed exactly).
    ///
    /// Rejects non-finite coordinates, zero vectors, a zero direction parallel to its base
    /// axis (sine of the angle below [`ZERO_DIRECTION_TOLERANCE`], or not certainly nonzero),
    /// link angles not strictly between 0° and 180°, modes other than ±1, and a frame whose
    /// normalised axes are not orthogonal within [`FRAME_TOLERANCE`] or are left-handed. The
    /// frame used is the exact Gram–Schmidt rotation of the given one (module docs).
    pub fn new(params: Srrr3Params) -> Result<Srrr3, GeometryError> {
        let di = derive::<Interval>(&params)?;
        let df = derive::<f64>(&params)?;
        let names = ["x_S·y_S", "x_S·z_S", "y_S·z_S"];
        for (k, d) in df.frame_dots.iter().enumerate() {
            if !(d.abs() <= FRAME_TOLERANCE) {
                return Err(GeometryError::FrameNotOrthogonal {
                    pair: names[k],
                    value: *d,
                });
            }
        }
        if !(df.frame_det > 0.0) {
            return Err(GeometryError::FrameLeftHanded);
        }
        for (i, s) in df.zero_sines.iter().enumerate() {
            if !(*s >= ZERO_DIRECTION_TOLERANCE) {
                return Err(GeometryError::ZeroParallel { leg: i });
            }
        }
        let legs = std::array::from_fn(|i| {
            let (fi, ff) = (&di.legs[i], &df.legs[i]);
            LegConstants {
                cu: pair3(ff.cu, fi.cu),
                sx: pair3(ff.sx, fi.sx),
                sy: pair3(ff.sy, fi.sy),
                v: pair3(ff.v, fi.v),
                cos2: Real {
                    iv: fi.cos2,
                    f: ff.cos2,
                },
                tol: TolConstants {
                    u: pair3(ff.fu, fi.fu),
                    x: pair3(ff.fx, fi.fx),
                    y: pair3(ff.fy, fi.fy),
                    cos1: Real {
                        iv: fi.cos1,
                        f: ff.cos1,
                    },
                    sin1: Real {
                        iv: fi.sin1,
                        f: ff.sin1,
                    },
                    sin2: Real {
                        iv: fi.sin2,
                        f: ff.sin2,
                    },
                    e1: pair3(ff.e1, fi.e1),
                    e2: pair3(ff.e2, fi.e2),
                },
            }
        });
        Ok(Srrr3 {
            params,
            legs,
            name: "spherical-3rrr",
            eps: Real::decimal("0.01").expect("literal").scaled(Real::deg()),
        })
    }

    /// The same robot reported under another name (e.g. `agile-eye`).
    pub fn with_name(mut self, name: &'static str) -> Srrr3 {
        self.name = name;
        self
    }

    /// The same robot with another reference ε (SI units).
    pub fn with_reference_eps(mut self, eps: Real) -> Srrr3 {
        self.eps = eps;
        self
    }

    /// The design as given.
    pub fn params(&self) -> &Srrr3Params {
        &self.params
    }

    /// The working modes as text: `+,-,+`.
    pub fn working_mode(&self) -> String {
        self.params
            .legs
            .iter()
            .map(|l| if l.mode > 0 { "+" } else { "-" })
            .collect::<Vec<_>>()
            .join(",")
    }
}

impl Srrr3Params {
    /// The Agile Eye (MODELS.md, section `spherical-3rrr`) in working mode `(+,+,+)`: frame
    /// `x_S = (0, 1, −1)/√2`, `y_S = (2, −1, −1)/√6`, `z_S = −(1, 1, 1)/√3`; `u_i = e_i`,
    /// `x_i = u_(i−1)`, `α1 = α2 = 90°`, `v_1 = (0, −√(2/3), −1/√3)`,
    /// `v_2 = (−1/√2, 1/√6, −1/√3)`, `v_3 = (1/√2, 1/√6, −1/√3)`. The square roots are
    /// enclosed by interval square roots (exact values, not decimal text).
    pub fn agile_eye() -> Srrr3Params {
        Srrr3Params::agile_eye_in_mode([1; 3])
    }

    /// The Agile Eye in working mode `mode` (signs ±1 per leg).
    pub fn agile_eye_in_mode(mode: [i8; 3]) -> Srrr3Params {
        // 1/√n as a Real: the double estimate and the interval enclosure.
        let isq = |n: f64| Real {
            iv: Interval::point(n).sqrt().recip(),
            f: 1.0 / n.sqrt(),
        };
        let neg = |r: Real| Real { iv: -r.iv, f: -r.f };
        let two = |r: Real| Real {
            iv: Interval::point(2.0) * r.iv,
            f: 2.0 * r.f,
        };
        let z = Real::from_f64(0.0);
        let one = Real::from_f64(1.0);
        let (i2, i3, i6) = (isq(2.0), isq(3.0), isq(6.0));
        let frame = [
            [z, i2, neg(i2)],
            [two(i6), neg(i6), neg(i6)],
            [neg(i3), neg(i3), neg(i3)],
        ];
        // √(2/3) = 2/√6.
        let v = [
            [z, neg(two(i6)), neg(i3)],
            [neg(i2), i6, neg(i3)],
            [i2, i6, neg(i3)],
        ];
        let e = |k: usize| std::array::from_fn(|j| if j == k { one } else { z });
        let right = Real::degrees(90.0);
        let legs = std::array::from_fn(|i| Srrr3Leg {
            base_axis: e(i),
            zero: e((i + 2) % 3),
            proximal: right,
            distal: right,
            platform_axis: v[i],
            mode: mode[i],
        });
        Srrr3Params { frame, legs }
    }
}

impl Model<3> for Srrr3 {
    type Nominal<B: Base> = Srrr3Nominal<B>;

    fn name(&self) -> &'static str {
        self.name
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
        self.eps
    }

    fn nominal<B: Base>(&self, pose: &[Real; 3]) -> Result<Srrr3Nominal<B>, PoseError> {
        check_pose(pose, self.pose_labels(), self.pose_is_angle())?;
        let rs0 = tt_rotation::<B>(pose);
        let zero = B::cst(0.0);
        // θ0/2 exactly (as in `tt_rotation`), ψ0 = σ0 − φ0.
        let (sh, ch) = (B::pose_coordinate(pose[1], 1) * B::cst(0.5)).sin_cos();
        let psi = B::pose_coordinate(pose[2], 2) - B::pose_coordinate(pose[0], 0);
        let (sp, cp) = psi.sin_cos();
        let mut nom = Srrr3Nominal {
            v: [[zero; 3]; 3],
            p: [[zero; 3]; 3],
            q: [[zero; 3]; 3],
            cs0: [[zero; 2]; 3],
            a0: [[zero; 3]; 3],
            sign: [zero; 3],
            tol: [TolNominal {
                u: [zero; 3],
                x: [zero; 3],
                y: [zero; 3],
                c1: zero,
                s1: zero,
                c2: zero,
                s2: zero,
                e1: [zero; 3],
                e2: [zero; 3],
            }; 3],
            half_tilt: [sh, ch],
            psi: [sp, cp],
            rs0: std::array::from_fn(|i| std::array::from_fn(|j| rs0[i][j].estimate())),
            q0: [0.0; 3],
        };
        for (k, l) in self.legs.iter().enumerate() {
            let v = l.v.map(B::real);
            // M0ᵀ a = R_S0ᵀ (Fᵀ a).
            let cu = mat_t_vec(&rs0, &l.cu.map(B::real));
            let p = mat_t_vec(&rs0, &l.sx.map(B::real));
            let q = mat_t_vec(&rs0, &l.sy.map(B::real));
            let a = dot(&p, &v);
            let b = dot(&q, &v);
            let c = B::real(l.cos2) - dot(&cu, &v);
            let rho2 = a.sqr() + b.sqr();
            let h2 = rho2 - c.sqr();
            if !h2.certainly_positive() || h2.maybe_zero(1e-24) || rho2.maybe_zero(1e-24) {
                let n = k + 1;
                return Err(if h2.estimate() < -1e-12 {
                    PoseError::Unreachable(format!(
                        "leg {n} cannot reach the pose: the angle between the platform axis \
                         v{n} and the base axis u{n} is outside the range of the link angles"
                    ))
                } else {
                    PoseError::Singular(format!(
                        "leg {n} is at (or within rounding of) its Type 1 singularity: u{n}, \
                         w{n} and R·v{n} are coplanar"
                    ))
                });
            }
            let h = h2.sqrt();
            let s = self.params.legs[k].mode;
            let sign = B::cst(f64::from(s));
            let c0 = (a * c - sign * b * h) / rho2;
            let s0 = (b * c + sign * a * h) / rho2;
            nom.a0[k] = std::array::from_fn(|j| cu[j] + c0 * p[j] + s0 * q[j]);
            nom.v[k] = v;
            nom.p[k] = p;
            nom.q[k] = q;
            nom.cs0[k] = [c0, s0];
            nom.sign[k] = sign;
            let tc = &l.tol;
            nom.tol[k] = TolNominal {
                u: mat_t_vec(&rs0, &tc.u.map(B::real)),
                x: mat_t_vec(&rs0, &tc.x.map(B::real)),
                y: mat_t_vec(&rs0, &tc.y.map(B::real)),
                c1: B::real(tc.cos1),
                s1: B::real(tc.sin1),
                c2: B::real(l.cos2),
                s2: B::real(tc.sin2),
                e1: tc.e1.map(B::real),
                e2: tc.e2.map(B::real),
            };
            nom.q0[k] = s0.estimate().atan2(c0.estimate());
        }
        Ok(nom)
    }

    fn nominal_joints(&self, nom: &Srrr3Nominal<f64>) -> [f64; 3] {
        nom.q0
    }

    #[inline]
    fn residual<S: Scalar>(&self, nom: &Srrr3Nominal<S::Base>, d: &[S; 3], t: &[S; 3]) -> [S; 3] {
        let dvs = axis_increments(nom, d);
        std::array::from_fn(|k| {
            let v = lift3::<S>(&nom.v[k]);
            let dv = dvs[k];
            let (c0, s0) = (S::lift(nom.cs0[k][0]), S::lift(nom.cs0[k][1]));
            let (st, vt) = t[k].sin_vers_small();
            let dc = c0 * vt - s0 * st;
            let ds = s0 * vt + c0 * st;
            let p = lift3::<S>(&nom.p[k]);
            let q = lift3::<S>(&nom.q[k]);
            let dw: [S; 3] = std::array::from_fn(|j| dc * p[j] + ds * q[j]);
            let vv: [S; 3] = std::array::from_fn(|j| v[j] + dv[j]);
            dot(&lift3::<S>(&nom.a0[k]), &dv) + dot(&dw, &vv)
        })
    }

    fn conditions<S: Scalar>(&self, nom: &Srrr3Nominal<S::Base>, d: &[S; 3], t: &[S; 3]) -> Vec<S> {
        let dvs = axis_increments(nom, d);
        (0..3)
            .map(|k| {
                let v = lift3::<S>(&nom.v[k]);
                let dv = dvs[k];
                let vv: [S; 3] = std::array::from_fn(|j| v[j] + dv[j]);
                let (c0, s0) = (S::lift(nom.cs0[k][0]), S::lift(nom.cs0[k][1]));
                let (st, vt) = t[k].sin_vers_small();
                let c = c0 + c0 * vt - s0 * st;
                let s = s0 + s0 * vt + c0 * st;
                let a = dot(&vv, &lift3::<S>(&nom.p[k]));
                let b = dot(&vv, &lift3::<S>(&nom.q[k]));
                S::lift(nom.sign[k]) * (s * a - c * b)
            })
            .collect()
    }

    fn geometric_parameters(&self) -> Vec<GeoParam> {
        leg_params(&[
            ("base_axis", AB, true),
            ("proximal", ONE, true),
            ("distal", ONE, true),
            ("platform_axis", AB, true),
        ])
    }

    /// `G_i = a_i0·ΔV_i + ΔW_i·V_i' − (cos α2' − cos α2)` (module docs, "Tolerances").
    fn residual_src<S: Scalar>(
        &self,
        nom: &Srrr3Nominal<S::Base>,
        d: &[S; 3],
        t: &[S; 3],
        g: &[S],
    ) -> [S; 3] {
        if g.is_empty() {
            return self.residual(nom, d, t);
        }
        let rot = rotation_increment(d);
        std::array::from_fn(|k| {
            let tn = &nom.tol[k];
            let ls = leg_src(nom, k, g, &rot);
            let [du, dx, dy] = ls.dframe;
            let (c0, s0) = (S::lift(nom.cs0[k][0]), S::lift(nom.cs0[k][1]));
            let (st, vt) = t[k].sin_vers_small();
            let dc = c0 * vt - s0 * st;
            let ds = s0 * vt + c0 * st;
            let (c, s) = (c0 + dc, s0 + ds);
            let (u, x, y) = (lift3::<S>(&tn.u), lift3::<S>(&tn.x), lift3::<S>(&tn.y));
            let p = lift3::<S>(&nom.p[k]);
            let q = lift3::<S>(&nom.q[k]);
            let (c1, s1) = (S::lift(tn.c1), S::lift(tn.s1));
            // W' − a0 = (cos α1' − cos α1) û' + cos α1 (û' − û) + (sin α1' − sin α1) P'
            //   + sin α1 (C (x̂' − x̂) + S (ŷ' − ŷ)) + (C − c0) sin α1 x̂ + (S − s0) sin α1 ŷ,
            // P' = C x̂' + S ŷ'.
            let dw: [S; 3] = std::array::from_fn(|j| {
                let pp = c * (x[j] + dx[j]) + s * (y[j] + dy[j]);
                let extra = ls.dc1 * (u[j] + du[j])
                    + c1 * du[j]
                    + ls.ds1 * pp
                    + s1 * (c * dx[j] + s * dy[j]);
                extra + (dc * p[j] + ds * q[j])
            });
            let (dc2, _) = angle_increment(S::lift(tn.c2), S::lift(tn.s2), g[PER_LEG * k + 3]);
            dot(&lift3::<S>(&nom.a0[k]), &ls.dv) + dot(&dw, &ls.vv) - dc2
        })
    }

    /// `s_i sin α1' (sin q (x̂'·V') − cos q (ŷ'·V'))`.
    fn conditions_src<S: Scalar>(
        &self,
        nom: &Srrr3Nominal<S::Base>,
        d: &[S; 3],
        t: &[S; 3],
        g: &[S],
    ) -> Vec<S> {
        if g.is_empty() {
            return self.conditions(nom, d, t);
        }
        let rot = rotation_increment(d);
        (0..3)
            .map(|k| {
                let tn = &nom.tol[k];
                let ls = leg_src(nom, k, g, &rot);
                let [_, dx, dy] = ls.dframe;
                let (x, y) = (lift3::<S>(&tn.x), lift3::<S>(&tn.y));
                let s1 = S::lift(tn.s1);
                let p = lift3::<S>(&nom.p[k]);
                let q = lift3::<S>(&nom.q[k]);
                // sin α1' x̂' = sin α1 x̂ + (sin α1' − sin α1) x̂' + sin α1 (x̂' − x̂), as ŷ'.
                let pp: [S; 3] =
                    std::array::from_fn(|j| p[j] + (ls.ds1 * (x[j] + dx[j]) + s1 * dx[j]));
                let qq: [S; 3] =
                    std::array::from_fn(|j| q[j] + (ls.ds1 * (y[j] + dy[j]) + s1 * dy[j]));
                let (c0, s0) = (S::lift(nom.cs0[k][0]), S::lift(nom.cs0[k][1]));
                let (st, vt) = t[k].sin_vers_small();
                let c = c0 + c0 * vt - s0 * st;
                let s = s0 + s0 * vt + c0 * st;
                let a = dot(&ls.vv, &pp);
                let b = dot(&ls.vv, &qq);
                S::lift(nom.sign[k]) * (s * a - c * b)
            })
            .collect()
    }

    fn condition_name(&self, k: usize) -> String {
        format!(
            "leg {} stays in its working mode (its Type 1 singularity, u{}, w{} and R·v{} \
             coplanar, excluded)",
            k + 1,
            k + 1,
            k + 1,
            k + 1
        )
    }

    fn actual_pose(&self, nom: &Srrr3Nominal<f64>, d: &[f64; 3]) -> [f64; 3] {
        tt_actual_pose(&nom.rs0, d)
    }

    /// The Gibbs vector of `R_S0ᵀ R_S(p0 + s)` ([`tt_pose_offset`]).
    fn pose_offset<S: Scalar>(&self, nom: &Srrr3Nominal<S::Base>, s: &[S; 3]) -> Option<[S; 3]> {
        Some(tt_pose_offset(nom.half_tilt, nom.psi, s))
    }

    /// The Gibbs vector of `rot(u)ᵀ rot(u + d)` ([`gibbs_relative_increment`]).
    fn relative_increment<S: Scalar>(
        &self,
        _nom: &Srrr3Nominal<S::Base>,
        u: &[S; 3],
        d: &[S; 3],
    ) -> Option<[S; 3]> {
        Some(gibbs_relative_increment(u, d))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn deg(x: &str) -> Real {
        Real::decimal(x).unwrap().scaled(Real::deg())
    }

    fn ae() -> Srrr3 {
        Srrr3::new(Srrr3Params::agile_eye()).unwrap()
    }

    /// MODELS.md's check value (Agile Eye T&T (30°, 20°, 60°) → q = (14.0019°, −14.4328°,
    /// −1.7808°)) and q = 0 at the reference configuration (0°, 0°, 60°), through the general
    /// model; the residual vanishes at the nominal pose in intervals.
    #[test]
    fn agile_eye_check_value_and_reference_configuration() {
        let m = ae();
        let pose = [deg("30"), deg("20"), deg("60")];
        let q = m.nominal_joints(&m.nominal::<f64>(&pose).unwrap());
        for (qi, want) in q.iter().zip([14.0019, -14.4328, -1.7808]) {
            assert!((qi.to_degrees() - want).abs() < 1e-4, "{q:?}");
        }
        let nom = m.nominal::<Interval>(&pose).unwrap();
        for k in 0..3 {
            let angle = nom.cs0[k][1].atan2(nom.cs0[k][0]);
            assert!(angle.contains(q[k]) || (angle.mid() - q[k]).abs() < 1e-15);
            assert!(angle.wid() < 1e-13, "{angle}");
        }
        let g = m.residual(&nom, &[Interval::ZERO; 3], &[Interval::ZERO; 3]);
        assert!(g.iter().all(|v| v.contains(0.0) && v.mag() < 1e-14));
        let q = m.nominal_joints(&m.nominal::<f64>(&[deg("0"), deg("0"), deg("60")]).unwrap());
        assert!(q.iter().all(|x| x.abs() < 1e-15), "{q:?}");
        // The other root of each leg: mode (−,−,−) gives q + π at the same pose (C = 0).
        let mm = Srrr3::new(Srrr3Params::agile_eye_in_mode([-1; 3])).unwrap();
        let qm = mm.nominal_joints(&mm.nominal::<f64>(&pose).unwrap());
        let q = m.nominal_joints(&m.nominal::<f64>(&pose).unwrap());
        for k in 0..3 {
            let d = (qm[k] - q[k]).rem_euclid(2.0 * std::f64::consts::PI);
            assert!((d - std::f64::consts::PI).abs() < 1e-12, "{q:?} {qm:?}");
        }
        assert_eq!(mm.working_mode(), "-,-,-");
        assert_eq!(m.working_mode(), "+,+,+");
    }

    /// `tt_rotation` (axis–angle form) encloses the plain product `Rz(φ) Ry(θ) Rz(σ − φ)`
    /// computed in floats, at point poses and over wide poses (every float product at sampled
    /// poses of the box lies in the enclosure); over φ ∈ [0, 2π] at θ ≤ 1e-3 the enclosure
    /// stays as narrow as the tilt (the product form would enclose `Rz(φ)` over the circle).
    /// The Agile Eye's frame and axes are exactly orthonormal, so the enclosures of the
    /// Gram–Schmidt frame contain the given axes, and the precomputed constants are tight
    /// (a few tens of ulps: normalisations, Gram–Schmidt, products).
    #[test]
    fn agile_eye_constants_are_tight() {
        let m = ae();
        for l in &m.legs {
            for r in l.sx.iter().chain(&l.sy).chain(&l.v).chain(&l.cu) {
                assert!(r.iv.wid() < 1e-14 && r.iv.contains(r.f), "{}", r.iv);
            }
            // cos 90° is enclosed, not exactly zero.
            assert!(l.cos2.iv.contains(0.0) && l.cos2.iv.mag() < 1e-15);
        }
    }

    /// The working-mode condition is positive at the nominal pose and changes sign with the
    /// mode.
    #[test]
    fn conditions_have_the_mode_sign() {
        let pose = [deg("60"), deg("25"), deg("45")];
        for mode in [[1, 1, 1], [1, -1, 1], [-1, -1, 1]] {
            let m = Srrr3::new(Srrr3Params::agile_eye_in_mode(mode)).unwrap();
            let nom = m.nominal::<Interval>(&pose).unwrap();
            let c = m.conditions(&nom, &[Interval::ZERO; 3], &[Interval::ZERO; 3]);
            assert!(c.iter().all(|v| v.inf() > 0.1), "{c:?}");
        }
    }

    #[test]
    fn invalid_designs_are_rejected() {
        let base = Srrr3Params::agile_eye();
        let zero = Real::from_f64(0.0);
        let check = |p: Srrr3Params, want: GeometryError, path: &str| {
            let e = Srrr3::new(p).unwrap_err();
            assert_eq!(e, want);
            assert_eq!(e.key_path(), path);
            assert!(!e.to_string().is_empty());
        };
        let mut p = base.clone();
        p.legs[1].base_axis = [zero; 3];
        check(
            p,
            GeometryError::ZeroVector {
                leg: Some(1),
                key: "base_axis",
            },
            "leg[1].base_axis",
        );
        let mut p = base.clone();
        p.legs[2].zero = p.legs[2].base_axis.map(|r| r.scaled(Real::from_f64(-3.0)));
        check(p, GeometryError::ZeroParallel { leg: 2 }, "leg[2].zero");
        let mut p = base.clone();
        p.legs[0].distal = Real::degrees(180.0);
        check(
            p,
            GeometryError::LinkAngle {
                leg: 0,
                key: "distal",
                value_deg: 180.0,
            },
            "leg[0].distal",
        );
        let mut p = base.clone();
        p.legs[0].mode = 0;
        check(p, GeometryError::Mode { leg: 0, value: 0 }, "leg[0].mode");
        let mut p = base.clone();
        p.frame[1] = p.frame[0];
        assert!(matches!(
            Srrr3::new(p),
            Err(GeometryError::FrameNotOrthogonal {
                pair: "x_S·y_S",
                ..
            })
        ));
        let mut p = base.clone();
        p.frame.swap(0, 1);
        check(p, GeometryError::FrameLeftHanded, "frame");
        let mut p = base.clone();
        p.legs[0].platform_axis[0] = Real::from_f64(f64::NAN);
        assert!(matches!(
            Srrr3::new(p),
            Err(GeometryError::NotFinite { leg: Some(0), .. })
        ));
        // A frame written as 16-digit decimals is accepted (orthogonal within 1e-9), and
        // the nominal joints agree with the exact frame's to rounding.
        let mut p = base.clone();
        let dec = |x: f64| Real::decimal(&format!("{x:.16}")).unwrap();
        p.frame = p.frame.map(|a| a.map(|r| dec(r.f)));
        let md = Srrr3::new(p).unwrap();
        let pose = [deg("30"), deg("20"), deg("60")];
        let (qa, qb) = (
            ae().nominal_joints(&ae().nominal::<f64>(&pose).unwrap()),
            md.nominal_joints(&md.nominal::<f64>(&pose).unwrap()),
        );
        assert!(
            (0..3).all(|k| (qa[k] - qb[k]).abs() < 1e-14),
            "{qa:?} {qb:?}"
        );
        let nom = md.nominal::<Interval>(&pose).unwrap();
        let g = md.residual(&nom, &[Interval::ZERO; 3], &[Interval::ZERO; 3]);
        assert!(g.iter().all(|v| v.contains(0.0)));
        // A frame off by 1e-6 is refused.
        let mut p = base;
        p.frame[0][0] = Real::decimal("0.000001").unwrap();
        assert!(matches!(
            Srrr3::new(p),
            Err(GeometryError::FrameNotOrthogonal { .. })
        ));
    }

    // ------------------------------------------------------------------ tolerances ---

    /// A fixed pseudo-random generator (splitmix64), uniform in `[-1, 1)`.
    struct Lcg(u64);
    impl Lcg {
        fn next(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^= z >> 31;
            2.0 * ((z >> 11) as f64 / (1u64 << 53) as f64) - 1.0
        }
        fn vec<const K: usize>(&mut self, r: f64) -> [f64; K] {
            std::array::from_fn(|_| r * self.next())
        }
    }

    /// A non-symmetric design (link angles, tilted base axes, a skew platform axis, mixed
    /// modes) and a pose it reaches, for the tolerance tests; and the Agile Eye.
    fn designs() -> Vec<(Srrr3, [Real; 3])> {
        let mut p = Srrr3Params::agile_eye_in_mode([1, -1, 1]);
        let r = |x: f64| Real::from_f64(x);
        p.legs[0].proximal = Real::degrees(80.0);
        p.legs[1].distal = Real::degrees(97.0);
        p.legs[2].proximal = Real::degrees(95.0);
        p.legs[0].base_axis = [r(1.0), r(0.1), r(-0.05)];
        p.legs[1].zero = [r(0.3), r(0.2), r(1.0)];
        p.legs[2].platform_axis = [r(0.75), r(0.2), r(-0.6)];
        let skew = Srrr3::new(p).unwrap();
        vec![
            (ae(), [deg("30"), deg("20"), deg("60")]),
            (skew, [deg("10"), deg("15"), deg("50")]),
        ]
    }

    /// The parameters, their names, components, kinds and the layout of `g` (6 per leg), as
    /// the module docs give them; no clearance joints.
    #[test]
    fn tolerance_parameters_and_layout() {
        let m = ae();
        let ps = m.geometric_parameters();
        let names: Vec<&str> = ps.iter().map(|p| p.name.as_str()).collect();
        let mut want = Vec::new();
        for i in 1..=3 {
            for k in ["base_axis", "proximal", "distal", "platform_axis"] {
                want.push(format!("leg.{i}.{k}"));
            }
        }
        assert_eq!(names, want);
        for p in &ps {
            assert!(p.angle, "{}", p.name);
            let want: &[&str] = if p.kind.ends_with("axis") {
                &["a", "b"]
            } else {
                &[""]
            };
            assert_eq!(p.components, want, "{}", p.name);
        }
        assert_eq!(ps.iter().map(|p| p.components.len()).sum::<usize>(), 18);
        assert!(m.clearance_joints().is_empty());
    }

    /// With `g = 0` (all 18 components), `residual_src` is `residual` and `conditions_src` is
    /// `conditions`, bit for bit in floats and in intervals (points and boxes of `d`, `t`);
    /// `G(0, 0, 0) = 0` exactly in floats.
    #[test]
    fn zero_perturbation_is_the_nominal_path() {
        let mut rng = Lcg(7);
        for (m, pose) in designs() {
            let nf = m.nominal::<f64>(&pose).unwrap();
            let ni = m.nominal::<Interval>(&pose).unwrap();
            let g0 = [0.0; 18];
            let gi = [Interval::ZERO; 18];
            let z = m.residual_src(&nf, &[0.0; 3], &[0.0; 3], &g0);
            assert!(z.iter().all(|v| *v == 0.0), "{z:?}");
            for _ in 0..50 {
                let d: [f64; 3] = rng.vec(1e-3);
                let t: [f64; 3] = rng.vec(1e-3);
                assert_eq!(m.residual_src(&nf, &d, &t, &g0), m.residual(&nf, &d, &t));
                assert_eq!(m.residual_src(&nf, &d, &t, &[]), m.residual(&nf, &d, &t));
                assert_eq!(
                    m.conditions_src(&nf, &d, &t, &g0),
                    m.conditions(&nf, &d, &t)
                );
                let di = d.map(|x| Interval::point(x).inflate(1e-5));
                let ti = t.map(|x| Interval::point(x).inflate(2e-5));
                for (di, ti) in [(di, ti), (d.map(Interval::point), t.map(Interval::point))] {
                    assert_eq!(
                        m.residual_src(&ni, &di, &ti, &gi),
                        m.residual(&ni, &di, &ti)
                    );
                    assert_eq!(
                        m.conditions_src(&ni, &di, &ti, &gi),
                        m.conditions(&ni, &di, &ti)
                    );
                }
            }
        }
    }

    /// Over a box of `(d, t, g)` the interval `residual_src` and `conditions_src` contain the
    /// float values at random points of the box (and at its centre, for a point box); the
    /// first derivatives in `g` (float duals) agree with central differences of the float
    /// residual, and the interval duals at the point contain them.
    #[test]
    fn perturbed_residual_enclosures_and_derivatives() {
        use crate::arith::ad::Dual;
        let mut rng = Lcg(11);
        for (m, pose) in designs() {
            let nf = m.nominal::<f64>(&pose).unwrap();
            let ni = m.nominal::<Interval>(&pose).unwrap();
            for _ in 0..10 {
                let gc: [f64; 18] = rng.vec(1e-3);
                let dc: [f64; 3] = rng.vec(1e-3);
                let tc: [f64; 3] = rng.vec(1e-3);
                let (rg, rd, rt) = (1e-4, 2e-5, 3e-5);
                let gi = gc.map(|x| Interval::point(x).inflate(rg));
                let di = dc.map(|x| Interval::point(x).inflate(rd));
                let ti = tc.map(|x| Interval::point(x).inflate(rt));
                let ri = m.residual_src(&ni, &di, &ti, &gi);
                let ci = m.conditions_src(&ni, &di, &ti, &gi);
                for _ in 0..40 {
                    let g: [f64; 18] = std::array::from_fn(|k| gc[k] + rg * rng.next());
                    let d: [f64; 3] = std::array::from_fn(|k| dc[k] + rd * rng.next());
                    let t: [f64; 3] = std::array::from_fn(|k| tc[k] + rt * rng.next());
                    let rf = m.residual_src(&nf, &d, &t, &g);
                    let cf = m.conditions_src(&nf, &d, &t, &g);
                    for k in 0..3 {
                        assert!(ri[k].inflate(1e-15).contains(rf[k]), "{} {}", ri[k], rf[k]);
                        assert!(ci[k].inflate(1e-14).contains(cf[k]), "{} {}", ci[k], cf[k]);
                    }
                }
                // At a point: the enclosure is tight and contains the float value.
                let rp = m.residual_src(
                    &ni,
                    &dc.map(Interval::point),
                    &tc.map(Interval::point),
                    &gc.map(Interval::point),
                );
                let rf = m.residual_src(&nf, &dc, &tc, &gc);
                for k in 0..3 {
                    assert!(rp[k].inflate(1e-16).contains(rf[k]), "{} {}", rp[k], rf[k]);
                    assert!(rp[k].wid() < 1e-15, "{}", rp[k]);
                }
                // Derivatives in g: float duals against central differences.
                let dd = dc.map(Dual::<f64, 18>::constant);
                let td = tc.map(Dual::<f64, 18>::constant);
                let gd: Vec<Dual<f64, 18>> = (0..18).map(|k| Dual::var(gc[k], k)).collect();
                let rdual = m.residual_src(&nf, &dd, &td, &gd);
                let ddi = dc.map(|x| Dual::<Interval, 18>::constant(Interval::point(x)));
                let tdi = tc.map(|x| Dual::<Interval, 18>::constant(Interval::point(x)));
                let gdi: Vec<Dual<Interval, 18>> = (0..18)
                    .map(|k| Dual::var(Interval::point(gc[k]), k))
                    .collect();
                let rduali = m.residual_src(&ni, &ddi, &tdi, &gdi);
                let h = 1e-6;
                for j in 0..18 {
                    let (mut gp, mut gm) = (gc, gc);
                    gp[j] += h;
                    gm[j] -= h;
                    let (fp, fm) = (
                        m.residual_src(&nf, &dc, &tc, &gp),
                        m.residual_src(&nf, &dc, &tc, &gm),
                    );
                    for k in 0..3 {
                        let fd = (fp[k] - fm[k]) / (2.0 * h);
                        let ad = rdual[k].d[j];
                        assert!((fd - ad).abs() < 1e-8, "leg {k}, g[{j}]: {fd} vs {ad}");
                        assert!(rduali[k].d[j].inflate(1e-14).contains(ad));
                        // Only leg k's own six components move G_k.
                        if j / 6 != k {
                            assert_eq!(ad, 0.0, "leg {k}, g[{j}]");
                        }
                    }
                }
            }
        }
    }

    /// The perturbed working-mode condition is `−s_i ∂G_i/∂q_i` of the perturbed residual
    /// (float duals in `t`), positive (the mode's sign) for small perturbations, in every
    /// working mode; at a mode's opposite sign the residual's derivative changes sign.
    #[test]
    fn perturbed_conditions_are_the_mode_derivative() {
        use crate::arith::ad::Dual;
        let mut rng = Lcg(5);
        let pose = [deg("60"), deg("25"), deg("45")];
        for mode in [[1, 1, 1], [1, -1, 1], [-1, -1, 1]] {
            let m = Srrr3::new(Srrr3Params::agile_eye_in_mode(mode)).unwrap();
            let nf = m.nominal::<f64>(&pose).unwrap();
            let ni = m.nominal::<Interval>(&pose).unwrap();
            for _ in 0..20 {
                let g: [f64; 18] = rng.vec(1e-3);
                let d: [f64; 3] = rng.vec(1e-3);
                let t: [f64; 3] = rng.vec(1e-3);
                let c = m.conditions_src(&nf, &d, &t, &g);
                let dd = d.map(Dual::<f64, 3>::constant);
                let td: [Dual<f64, 3>; 3] = std::array::from_fn(|k| Dual::var(t[k], k));
                let gd: Vec<Dual<f64, 3>> = g.iter().map(|&x| Dual::constant(x)).collect();
                let r = m.residual_src(&nf, &dd, &td, &gd);
                for k in 0..3 {
                    let want = -f64::from(mode[k]) * r[k].d[k];
                    assert!((c[k] - want).abs() < 1e-14, "{} vs {want}", c[k]);
                    assert!(c[k] > 0.1, "{c:?}");
                }
                let gi = g.map(|x| Interval::point(x).inflate(1e-4));
                let ci =
                    m.conditions_src(&ni, &d.map(Interval::point), &t.map(Interval::point), &gi);
                assert!(ci.iter().all(|v| v.inf() > 0.1), "{ci:?}");
            }
        }
    }

    /// A pose that a leg cannot reach: link angles of 30° cannot bring `v` to 90° from `u`.
    #[test]
    fn unreachable_pose_is_refused() {
        let mut p = Srrr3Params::agile_eye();
        for l in &mut p.legs {
            l.proximal = Real::degrees(30.0);
            l.distal = Real::degrees(30.0);
        }
        let m = Srrr3::new(p).unwrap();
        let e = m.nominal::<Interval>(&[deg("0"), deg("0"), deg("60")]);
        assert!(matches!(e, Err(PoseError::Unreachable(_))), "{e:?}");
        let e = m.nominal::<f64>(&[deg("0"), deg("0"), deg("60")]);
        assert!(matches!(e, Err(PoseError::Unreachable(_))), "{e:?}");
    }

    // ------------------------------------------------- second-order cells: the hooks ---

    type M3 = [[f64; 3]; 3];

    fn mul3(a: &M3, b: &M3) -> M3 {
        std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| a[i][k] * b[k][j]).sum()))
    }

    fn tr3(a: &M3) -> M3 {
        std::array::from_fn(|i| std::array::from_fn(|j| a[j][i]))
    }

    use crate::model::rotation::tests::tt_product;

    /// The Gibbs vector of a rotation matrix: `(m32 − m23, m13 − m31, m21 − m12)/(1 + tr M)`.
    fn gibbs_of(m: &M3) -> [f64; 3] {
        let den = 1.0 + m[0][0] + m[1][1] + m[2][2];
        [
            (m[2][1] - m[1][2]) / den,
            (m[0][2] - m[2][0]) / den,
            (m[1][0] - m[0][1]) / den,
        ]
    }

    /// `rot(g) = I + 2([g]× + [g]×²)/(1 + |g|²)`, the crate's convention
    /// ([`gibbs_increment_matrix`]).
    fn rot_of(g: &[f64; 3]) -> M3 {
        let m = gibbs_increment_matrix(g);
        std::array::from_fn(|i| std::array::from_fn(|j| m[i][j] + f64::from(u8::from(i == j))))
    }

    /// The offset `s` (user coordinates) of random sizes: 1e-7 .. 0.5 rad.
    fn random_offset(rng: &mut Lcg) -> [f64; 3] {
        let size = 10f64.powf(-0.3 - 6.7 * (0.5 + 0.5 * rng.next()));
        rng.vec(size)
    }

    fn half_tilt_psi(p: &[f64; 3]) -> ([f64; 2], [f64; 2]) {
        let (sh, ch) = (0.5 * p[1]).sin_cos();
        let (sp, cp) = (p[2] - p[0]).sin_cos();
        ([sh, ch], [sp, cp])
    }

    /// `gibbs_of` recovers `g` from `rot(g)` (the sign convention of the matrix formula), and
    /// the composition rule `(a + b + a×b)/(1 − a·b)` is the Gibbs vector of `rot(a)·rot(b)`
    /// (its sign determined numerically: the other sign fails).
    #[test]
    fn gibbs_composition_sign() {
        use crate::model::rotation::gibbs_compose;
        let mut rng = Lcg(71);
        for _ in 0..200 {
            let (a, b): ([f64; 3], [f64; 3]) = (rng.vec(0.8), rng.vec(0.8));
            let g = gibbs_of(&rot_of(&a));
            assert!((0..3).all(|i| (g[i] - a[i]).abs() < 1e-14), "{g:?} {a:?}");
            let want = gibbs_of(&mul3(&rot_of(&a), &rot_of(&b)));
            let got = gibbs_compose(&a, &b);
            let scale = 1.0 + dot(&want, &want);
            assert!(
                (0..3).all(|i| (got[i] - want[i]).abs() < 1e-12 * scale),
                "{got:?} {want:?}"
            );
            // The other sign of the cross product is wrong (when a×b is not tiny).
            let c = cross(&a, &b);
            let den = 1.0 - dot(&a, &b);
            let wrong: [f64; 3] = std::array::from_fn(|i| (a[i] + b[i] - c[i]) / den);
            if dot(&c, &c) > 1e-4 {
                assert!((0..3).any(|i| (wrong[i] - want[i]).abs() > 1e-6));
            }
        }
    }

    /// `pose_offset` (the Gibbs vector of `R_S0ᵀ R_S(p0 + s)`) and `relative_increment` (that of
    /// `rot(u)ᵀ rot(u + d)`) against the matrix products in f64, at random poses (tilts up to
    /// 170°) and offsets of every size, to 1e-12; through the model's hooks at reachable poses.
    #[test]
    fn pose_offset_and_relative_increment_match_matrix_products() {
        use crate::model::rotation::{gibbs_relative_increment, tt_pose_offset};
        let mut rng = Lcg(72);
        for _ in 0..2000 {
            let p0 = [
                std::f64::consts::PI * rng.next(),
                1.5 + 1.45 * rng.next(),
                std::f64::consts::PI * rng.next(),
            ];
            let s = random_offset(&mut rng);
            let p1: [f64; 3] = std::array::from_fn(|k| p0[k] + s[k]);
            let want = gibbs_of(&mul3(&tr3(&tt_product(&p0)), &tt_product(&p1)));
            let (ht, psi) = half_tilt_psi(&p0);
            let got = tt_pose_offset::<f64>(ht, psi, &s);
            assert!(
                (0..3).all(|i| (got[i] - want[i]).abs() < 1e-12),
                "p0 {p0:?} s {s:?}: {got:?} vs {want:?}"
            );
            let u: [f64; 3] = rng.vec(0.6);
            let d: [f64; 3] = random_offset(&mut rng);
            let ud: [f64; 3] = std::array::from_fn(|i| u[i] + d[i]);
            let want = gibbs_of(&mul3(&tr3(&rot_of(&u)), &rot_of(&ud)));
            let got = gibbs_relative_increment(&u, &d);
            assert!(
                (0..3).all(|i| (got[i] - want[i]).abs() < 1e-12),
                "u {u:?} d {d:?}: {got:?} vs {want:?}"
            );
        }
        // Through the model, at reachable poses of the Agile Eye and the skew design.
        for (m, pose) in designs() {
            let p0 = pose.map(|r| r.f);
            let nom = m.nominal::<f64>(&pose).unwrap();
            let nom_i = m.nominal::<Interval>(&pose).unwrap();
            for _ in 0..200 {
                let s = random_offset(&mut rng).map(|x| 0.1 * x);
                let p1: [f64; 3] = std::array::from_fn(|k| p0[k] + s[k]);
                let want = gibbs_of(&mul3(&tr3(&tt_product(&p0)), &tt_product(&p1)));
                let got = m.pose_offset(&nom, &s).unwrap();
                let enc = m.pose_offset(&nom_i, &s.map(Interval::point)).unwrap();
                for i in 0..3 {
                    assert!((got[i] - want[i]).abs() < 1e-12, "{s:?}: {got:?} {want:?}");
                    assert!(enc[i].inflate(1e-15).contains(want[i]) && enc[i].wid() < 1e-14);
                }
                let u = m.pose_offset(&nom, &s).unwrap();
                let d: [f64; 3] = rng.vec(1e-3);
                let ud: [f64; 3] = std::array::from_fn(|i| u[i] + d[i]);
                let want = gibbs_of(&mul3(&tr3(&rot_of(&u)), &rot_of(&ud)));
                let got = m.relative_increment(&nom, &u, &d).unwrap();
                assert!((0..3).all(|i| (got[i] - want[i]).abs() < 1e-12));
            }
        }
    }

    /// Over an interval offset `s`, `pose_offset` encloses the matrix-product value at the
    /// vertices and random points of the box, small and wide boxes, a wide azimuth range at a
    /// small tilt too (narrow there: of the size of `θ0·Δφ`); its derivatives (`Dual`) agree
    /// with central differences; and `relative_increment` over interval `u`, `d` encloses its
    /// point values.
    #[test]
    fn pose_offset_encloses_every_increment_of_an_interval_offset() {
        use crate::arith::ad::Dual;
        use crate::model::rotation::{gibbs_relative_increment, tt_pose_offset};
        let mut rng = Lcg(73);
        let check = |p0: [f64; 3], lo: [f64; 3], hi: [f64; 3], rng: &mut Lcg| {
            // Enclosures of the exact constants at the double pose p0 (as the model's nominal).
            let (sh, ch) = (Interval::point(p0[1]) * Interval::point(0.5)).sin_cos();
            let (sp, cp) = (Interval::point(p0[2]) - Interval::point(p0[0])).sin_cos();
            let (hti, psii) = ([sh, ch], [sp, cp]);
            let sbox: [Interval; 3] = std::array::from_fn(|k| Interval::new(lo[k], hi[k]).unwrap());
            let enc = tt_pose_offset::<Interval>(hti, psii, &sbox);
            let mut pts: Vec<[f64; 3]> = (0..8)
                .map(|m| std::array::from_fn(|k| if m >> k & 1 == 1 { hi[k] } else { lo[k] }))
                .collect();
            for _ in 0..20 {
                pts.push(std::array::from_fn(|k| {
                    lo[k] + (hi[k] - lo[k]) * (0.5 + 0.5 * rng.next())
                }));
            }
            for s in &pts {
                let p1: [f64; 3] = std::array::from_fn(|k| p0[k] + s[k]);
                let want = gibbs_of(&mul3(&tr3(&tt_product(&p0)), &tt_product(&p1)));
                for i in 0..3 {
                    assert!(
                        enc[i].inflate(1e-13).contains(want[i]),
                        "p0 {p0:?} s {s:?}: {} not in {}",
                        want[i],
                        enc[i]
                    );
                }
            }
            enc
        };
        for _ in 0..300 {
            let p0 = [
                std::f64::consts::PI * rng.next(),
                1.2 + 1.1 * rng.next(),
                std::f64::consts::PI * rng.next(),
            ];
            let c = random_offset(&mut rng);
            let w: [f64; 3] =
                std::array::from_fn(|_| 10f64.powf(-2.0 - 5.0 * (0.5 + 0.5 * rng.next())));
            let lo: [f64; 3] = std::array::from_fn(|k| c[k] - w[k]);
            let hi: [f64; 3] = std::array::from_fn(|k| c[k] + w[k]);
            let enc = check(p0, lo, hi, &mut rng);
            assert!(enc
                .iter()
                .all(|v| v.wid() < 100.0 * (w[0] + w[1] + w[2]) + 1e-13));
        }
        // A wide azimuth range at a small tilt: the enclosure is of the size of θ0·Δφ.
        let enc = check(
            [0.3, 1e-3, 0.5],
            [-0.3, 0.0, 0.0],
            [0.3, 1e-5, 1e-5],
            &mut rng,
        );
        assert!(enc[0].mag() < 1e-3 && enc[1].mag() < 1e-3, "{enc:?}");
        // Derivatives: Dual against central differences.
        for _ in 0..200 {
            let p0 = [rng.next(), 0.9 + 0.8 * rng.next(), rng.next()];
            let (ht, psi) = half_tilt_psi(&p0);
            let s = random_offset(&mut rng).map(|x| 0.1 * x);
            let sd: [Dual<f64, 3>; 3] = std::array::from_fn(|k| Dual::var(s[k], k));
            let u = tt_pose_offset::<Dual<f64, 3>>(ht, psi, &sd);
            let h = 1e-6;
            for k in 0..3 {
                let (mut a, mut b) = (s, s);
                a[k] += h;
                b[k] -= h;
                let (ua, ub) = (
                    tt_pose_offset::<f64>(ht, psi, &a),
                    tt_pose_offset::<f64>(ht, psi, &b),
                );
                for i in 0..3 {
                    let fd = (ua[i] - ub[i]) / (2.0 * h);
                    assert!((u[i].d[k] - fd).abs() < 1e-7, "{p0:?} {s:?} ∂u{i}/∂s{k}");
                }
            }
        }
        // The relative increment over boxes.
        for _ in 0..300 {
            let (uc, dc): ([f64; 3], [f64; 3]) = (rng.vec(0.5), rng.vec(1e-3));
            let (wu, wd) = (1e-4, 1e-5);
            let ub: [Interval; 3] = uc.map(|x| Interval::new(x - wu, x + wu).unwrap());
            let db: [Interval; 3] = dc.map(|x| Interval::new(x - wd, x + wd).unwrap());
            let enc = gibbs_relative_increment(&ub, &db);
            for _ in 0..10 {
                let u: [f64; 3] = std::array::from_fn(|i| uc[i] + wu * rng.next());
                let d: [f64; 3] = std::array::from_fn(|i| dc[i] + wd * rng.next());
                let ud: [f64; 3] = std::array::from_fn(|i| u[i] + d[i]);
                let want = gibbs_of(&mul3(&tr3(&rot_of(&u)), &rot_of(&ud)));
                assert!((0..3).all(|i| enc[i].inflate(1e-15).contains(want[i])));
            }
        }
    }
}
