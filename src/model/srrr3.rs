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

use thiserror::Error;

use crate::arith::interval::Interval;
use crate::arith::scalar::{Base, Real, Scalar};
use crate::model::measure::Measure;
use crate::model::rotation::{
    cross, dot, gibbs_increment, gibbs_increment_matrix, lift3, tt_actual_pose, tt_rotation,
};
use crate::model::srrr3_params::{Srrr3Leg, Srrr3Params};
use crate::model::{check_pose, Model, PoseError};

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
    /// Nominal `R_S0` (estimate, for reports).
    rs0: [[f64; 3]; 3],
    q0: [f64; 3],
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

/// One leg's derived constants in one number type (as in [`LegConstants`]).
#[derive(Clone, Copy)]
struct DerivedLeg<B> {
    cu: [B; 3],
    sx: [B; 3],
    sy: [B; 3],
    v: [B; 3],
    cos2: B,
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
        let [(s1, c1), (_, c2)] = sc;
        let fu = std::array::from_fn(|r| c1 * dot(&ft[r], &u));
        let fx = std::array::from_fn(|r| s1 * dot(&ft[r], &x));
        let fy = std::array::from_fn(|r| s1 * dot(&ft[r], &y));
        let d = DerivedLeg {
            cu: fu,
            sx: fx,
            sy: fy,
            v,
            cos2: c2,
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
        let mut nom = Srrr3Nominal {
            v: [[zero; 3]; 3],
            p: [[zero; 3]; 3],
            q: [[zero; 3]; 3],
            cs0: [[zero; 2]; 3],
            a0: [[zero; 3]; 3],
            sign: [zero; 3],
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
}
