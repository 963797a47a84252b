//! The design-file data of a spherical 3-RRR (`spherical-3rrr`), exact values as written.

use crate::arith::scalar::Real;

/// Geometry of a spherical 3-RRR (design-file data, exact values; vectors not yet normalised).
#[derive(Clone, Debug, PartialEq)]
pub struct Srrr3Params {
    /// Axes x_S, y_S, z_S of the frame S of the Tilt-and-Torsion angles, in base coordinates.
    pub frame: [[Real; 3]; 3],
    /// The three legs, in joint order.
    pub legs: [Srrr3Leg; 3],
}
/// One leg of a spherical 3-RRR.
#[derive(Clone, Debug, PartialEq)]
pub struct Srrr3Leg {
    /// The actuated base axis `u_i` (base frame).
    pub base_axis: [Real; 3],
    /// The zero direction `x_i` of the joint (its component orthogonal to `u_i` is used).
    pub zero: [Real; 3],
    /// The proximal link angle `α1_i` (rad), between `u_i` and `w_i`.
    pub proximal: Real,
    /// The distal link angle `α2_i` (rad), between `w_i` and the platform axis.
    pub distal: Real,
    /// The platform axis `v_i` (tool-frame coordinates).
    pub platform_axis: [Real; 3],
    /// +1 or -1.
    pub mode: i8,
}
