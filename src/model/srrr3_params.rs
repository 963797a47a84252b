//! Design-file data of the `spherical-3rrr` family (parsed and validated by
//! [`crate::design`]; the model takes it as its input).

use crate::scalar::Real;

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
    /// Base (actuated) axis `u_i`, base frame.
    pub base_axis: [Real; 3],
    /// Zero direction `x_i` of the joint angle (its component orthogonal to `u_i` is used).
    pub zero: [Real; 3],
    /// Proximal link angle `α1_i` (rad).
    pub proximal: Real,
    /// Distal link angle `α2_i` (rad).
    pub distal: Real,
    /// Platform axis `v_i`, tool-frame coordinates.
    pub platform_axis: [Real; 3],
    /// +1 or -1.
    pub mode: i8,
}
