//! Sets of nominal poses, what the design files' requirements and the studies share:
//! planar regions ([`Region`]: `disk:`, `box:`, `polygon:`), ranges `a..b` ([`parse_range`])
//! and the sets a worst-case study covers ([`PoseSet`]: a region with an orientation range,
//! a Tilt-and-Torsion cap, a path). Every limit is kept as the enclosure of its exact decimal.
//! Knows no robot beyond its pose coordinates ([`PoseCoordinates`]) and no solver.

mod region;

pub use region::Region;
pub(crate) use region::{polygon_parity, segment_misses_box};

use crate::arith::quantity::{parse_quantity, Kind};
use crate::arith::scalar::Real;

/// A malformed set (bad input: the message names the field and what is wrong).
#[derive(Clone, Debug, thiserror::Error, PartialEq)]
pub enum SetError {
    /// A malformed region, range or path.
    #[error("{0}")]
    Spec(String),
    /// The set does not fit the robot (a planar region for a spherical robot...).
    #[error("{0}")]
    Robot(String),
}

/// What a set needs to know of a robot: its name (for messages) and which of its pose
/// coordinates are angles (planar `x, y, φ`; spherical `φ, θ, σ`).
pub trait PoseCoordinates {
    /// The robot's name.
    fn name(&self) -> &str;
    /// Which pose coordinates are angles.
    fn pose_is_angle(&self) -> Vec<bool>;
}

/// A set of nominal poses (SI units: metres, radians). Every limit is a [`Real`], an
/// enclosure of the exact value as written: the study covers the exact set, and takes lower
/// bounds only at poses proved to lie in it.
#[derive(Clone, Debug, PartialEq)]
pub enum PoseSet {
    /// Planar robots: positions `(x, y)` in `region`, orientation `φ ∈ [phi[0], phi[1]]`.
    Planar {
        /// The positions.
        region: Region,
        /// The orientation range (rad), `phi[0] ≤ phi[1]`; `phi[0] == phi[1]` (the same
        /// [`Real`]) is the single orientation `phi[0]`.
        phi: [Real; 2],
    },
    /// Spherical robots: Tilt-and-Torsion orientations with tilt `θ ≤ theta_max`, any
    /// azimuth `φ ∈ [0, 2π)` and torsion `σ ∈ [sigma[0], sigma[1]]`.
    Polar {
        /// Largest tilt (rad), in `(0, π)`.
        theta_max: Real,
        /// The torsion range (rad); `sigma[0] == sigma[1]`: the single torsion `sigma[0]`.
        sigma: [Real; 2],
    },
    /// Six-coordinate robots (the hexapod, `gough-stewart` designs): positions `(x, y, z)` in
    /// a box (each range `[a, b]`, a single value when `a == b`) and an orientation (fixed,
    /// or a Tilt-and-Torsion cap).
    Spatial {
        /// The ranges of `x`, `y`, `z` (m); `[a, a]` (the same [`Real`]) is the value `a`.
        position: [[Real; 2]; 3],
        /// The orientations.
        orientation: Orientation,
    },
    /// A polyline in pose space: straight segments between consecutive vertices (the robot's
    /// user-facing pose coordinates, one value per coordinate), at least two vertices.
    Path {
        /// The vertices (exact values), each with as many coordinates as the robot's pose.
        vertices: Vec<Vec<Real>>,
    },
}

/// The orientations of a [`PoseSet::Spatial`] set, in the robot's Tilt-and-Torsion angles
/// `(φ, θ, σ)` (azimuth, tilt, torsion).
#[derive(Clone, Debug, PartialEq)]
pub enum Orientation {
    /// One orientation `(φ, θ, σ)` (rad).
    Fixed([Real; 3]),
    /// Every orientation with tilt `θ ≤ theta_max`, any azimuth `φ` and torsion
    /// `σ ∈ [sigma[0], sigma[1]]`.
    Cap {
        /// Largest tilt (rad), in `(0, π)`.
        theta_max: Real,
        /// The torsion range (rad); `sigma[0] == sigma[1]`: the single torsion `sigma[0]`.
        sigma: [Real; 2],
    },
}

impl PoseSet {
    /// The set of a region description, as the `region` command and the gate's requirements
    /// write it: planar robots take `region` (`disk:R[@x,y]`, `box:x0,x1,y0,y1`,
    /// `polygon:x,y;...`) and `phi` (`a..b` or a single angle; default `0`); spherical
    /// robots take `theta_max` (an angle) and `sigma` (`a..b` or a single angle; default
    /// `0`). Six-coordinate robots take `region` as `box:x0,x1,y0,y1,z0,z1` (`a..a` ranges:
    /// write `x0 = x1` for one value) and either `orientation` (`φ,θ,σ`, one orientation;
    /// default `0,0,0`) or `theta_max` and `sigma` (a Tilt-and-Torsion cap). Angles and
    /// lengths take the usual unit suffixes.
    pub fn from_texts(
        robot: &impl PoseCoordinates,
        region: Option<&str>,
        phi: Option<&str>,
        theta_max: Option<&str>,
        sigma: Option<&str>,
    ) -> Result<PoseSet, SetError> {
        PoseSet::from_texts_oriented(robot, region, phi, theta_max, sigma, None)
    }

    /// [`PoseSet::from_texts`] with the fixed orientation of a six-coordinate robot's set
    /// (`φ,θ,σ`; refused for other robots).
    pub fn from_texts_oriented(
        robot: &impl PoseCoordinates,
        region: Option<&str>,
        phi: Option<&str>,
        theta_max: Option<&str>,
        sigma: Option<&str>,
        orientation: Option<&str>,
    ) -> Result<PoseSet, SetError> {
        let angles = robot.pose_is_angle();
        let spec = SetError::Spec;
        if angles == [false, false, false, true, true, true] {
            return spatial_from_texts(robot, region, phi, theta_max, sigma, orientation);
        }
        if orientation.is_some() {
            return Err(SetError::Spec(format!(
                "orientation (φ,θ,σ) is for six-coordinate robots, not for robot {}",
                robot.name()
            )));
        }
        if angles == [false, false, true] {
            if theta_max.is_some() || sigma.is_some() {
                return Err(SetError::Robot(format!(
                    "robot {} is planar: give a region and phi, not theta_max/sigma",
                    robot.name()
                )));
            }
            let region = region.ok_or_else(|| {
                spec(
                    "a region is required (disk:R[@x,y], box:x0,x1,y0,y1 or polygon:x,y;...)"
                        .into(),
                )
            })?;
            let region = Region::parse(region).map_err(|e| spec(e.to_string()))?;
            let phi = match phi {
                Some(t) => parse_range(t, Kind::Angle, "phi")?,
                None => [Real::from_f64(0.0); 2],
            };
            Ok(PoseSet::Planar { region, phi })
        } else if angles == [true, true, true] {
            if region.is_some() || phi.is_some() {
                return Err(SetError::Robot(format!(
                    "robot {} is spherical: give theta_max and sigma, not a region/phi",
                    robot.name()
                )));
            }
            let tm = theta_max.ok_or_else(|| spec("theta_max is required (e.g. 60deg)".into()))?;
            let (theta_max, sigma) = parse_cap(tm, sigma)?;
            Ok(PoseSet::Polar { theta_max, sigma })
        } else {
            Err(SetError::Robot(format!(
                "robot {}: worst-case studies are for the planar, spherical and six-coordinate \
                 robots",
                robot.name()
            )))
        }
    }
}

/// A Tilt-and-Torsion cap's largest tilt (in `(0°, 180°)`) and torsion range (default `0`).
fn parse_cap(tm: &str, sigma: Option<&str>) -> Result<(Real, [Real; 2]), SetError> {
    let spec = SetError::Spec;
    let tm_v =
        parse_quantity(tm, Kind::Angle).map_err(|e| spec(format!("theta_max {tm:?}: {e}")))?;
    if !(tm_v.iv.inf() > 0.0 && tm_v.iv.sup() < std::f64::consts::PI) {
        return Err(spec(format!(
            "theta_max {tm:?}: the largest tilt must be in (0°, 180°)"
        )));
    }
    let sigma = match sigma {
        Some(t) => parse_range(t, Kind::Angle, "sigma")?,
        None => [Real::from_f64(0.0); 2],
    };
    Ok((tm_v, sigma))
}

/// The set of a six-coordinate robot (see [`PoseSet::from_texts`]).
fn spatial_from_texts(
    robot: &impl PoseCoordinates,
    region: Option<&str>,
    phi: Option<&str>,
    theta_max: Option<&str>,
    sigma: Option<&str>,
    orientation: Option<&str>,
) -> Result<PoseSet, SetError> {
    let spec = SetError::Spec;
    if phi.is_some() {
        return Err(SetError::Spec(format!(
            "phi does not apply to robot {} (six pose coordinates): give the orientation as \
             φ,θ,σ (--orientation) or a Tilt-and-Torsion cap (theta_max, sigma)",
            robot.name()
        )));
    }
    let region = region.ok_or_else(|| {
        spec("a region is required: box:x0,x1,y0,y1,z0,z1 (x0 = x1 for a single x)".into())
    })?;
    let t = region.trim();
    let bad = |m: &str| spec(format!("region {t:?}: {m}"));
    let rest = t
        .strip_prefix("box:")
        .ok_or_else(|| bad("expected box:x0,x1,y0,y1,z0,z1 for a six-coordinate robot"))?;
    let texts: Vec<&str> = rest.split(',').map(str::trim).collect();
    if texts.len() != 6 {
        return Err(bad("expected box:x0,x1,y0,y1,z0,z1 (six lengths)"));
    }
    let v = texts
        .iter()
        .map(|s| parse_quantity(s, Kind::Length).map_err(|e| bad(&format!("{s:?}: {e}"))))
        .collect::<Result<Vec<Real>, SetError>>()?;
    let mut position = [[Real::from_f64(0.0); 2]; 3];
    for (k, name) in ["x", "y", "z"].iter().enumerate() {
        let (a, b) = (v[2 * k], v[2 * k + 1]);
        if !(a.iv.is_bounded_nonempty() && b.iv.is_bounded_nonempty()) {
            return Err(bad(&format!("{name} must be finite")));
        }
        // One value: the same text twice (or the same double); else certainly ordered.
        position[k] = if texts[2 * k] == texts[2 * k + 1] || (a == b && a.iv.inf() == a.iv.sup()) {
            [a, a]
        } else if a.iv.sup() < b.iv.inf() {
            [a, b]
        } else {
            return Err(bad(&format!(
                "expected {name}0 < {name}1 (or equal for one value)"
            )));
        };
    }
    let orientation = match (theta_max, orientation) {
        (Some(_), Some(_)) => {
            return Err(spec(
                "give either an orientation φ,θ,σ or a Tilt-and-Torsion cap (theta_max, sigma), \
                 not both"
                    .into(),
            ))
        }
        (Some(tm), None) => {
            let (theta_max, sigma) = parse_cap(tm, sigma)?;
            Orientation::Cap { theta_max, sigma }
        }
        (None, o) => {
            if sigma.is_some() {
                return Err(spec(
                    "sigma (a torsion range) goes with theta_max (a Tilt-and-Torsion cap); for \
                     one orientation give φ,θ,σ"
                        .into(),
                ));
            }
            match o {
                None => Orientation::Fixed([Real::from_f64(0.0); 3]),
                Some(o) => {
                    let parts: Vec<&str> = o.split(',').map(str::trim).collect();
                    if parts.len() != 3 {
                        return Err(spec(format!(
                            "orientation {o:?}: expected φ,θ,σ (three angles, e.g. 0,5deg,0)"
                        )));
                    }
                    let mut a = [Real::from_f64(0.0); 3];
                    for (k, p) in parts.iter().enumerate() {
                        a[k] = parse_quantity(p, Kind::Angle)
                            .map_err(|e| spec(format!("orientation {o:?}: {p:?}: {e}")))?;
                        if !a[k].iv.is_bounded_nonempty() {
                            return Err(spec(format!("orientation {o:?}: {p:?} is not finite")));
                        }
                    }
                    Orientation::Fixed(a)
                }
            }
        }
    };
    Ok(PoseSet::Spatial {
        position,
        orientation,
    })
}

/// Parses a range `a..b` (or a single value `a`, the range `[a, a]` of two equal [`Real`]s)
/// of quantities of `kind` into SI, exactly; `a ≤ b` is required (refused when the exact
/// values are certainly reversed). `what` names the field in errors.
pub fn parse_range(text: &str, kind: Kind, what: &str) -> Result<[Real; 2], SetError> {
    let one = |s: &str| -> Result<Real, SetError> {
        parse_quantity(s.trim(), kind).map_err(|e| SetError::Spec(format!("{what} {text:?}: {e}")))
    };
    if text.contains(',') && !text.contains("..") {
        return Err(SetError::Spec(format!(
            "{what} {text:?}: expected a range a..b (e.g. 0deg..10deg) or one value, not a \
             list: a study covers every value from a to b; a list of layers (one map each) is \
             for `map`"
        )));
    }
    let r = match text.split_once("..") {
        Some((a, b)) => {
            let r = [one(a)?, one(b)?];
            // Equal enclosures (and doubles) of two different texts: the exact values are
            // within one double of each other and their order is not decided, while two equal
            // `Real`s stand for one value ([`PoseSet`]).
            if r[0] == r[1] && a.trim() != b.trim() && r[0].iv.inf() != r[0].iv.sup() {
                return Err(SetError::Spec(format!(
                    "{what} {text:?}: the ends are within one double of each other (their \
                     order cannot be decided); write a single value"
                )));
            }
            r
        }
        None => {
            let v = one(text)?;
            [v, v]
        }
    };
    if !(r[0].iv.inf() <= r[1].iv.sup()) {
        return Err(SetError::Spec(format!(
            "{what} {text:?}: expected a..b with a ≤ b"
        )));
    }
    Ok(r)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_parse_with_units_and_refuse_reversed_ends() {
        let r = parse_range("0deg..10deg", Kind::Angle, "phi").unwrap();
        assert_eq!(r[0], Real::from_f64(0.0));
        assert!((r[1].f - 10f64.to_radians()).abs() < 1e-16);
        // The exact value, enclosed (10° is not a double).
        assert!(r[1].iv.inf() < r[1].iv.sup());
        let five = Real::decimal("0.005").unwrap();
        assert_eq!(parse_range("5mm", Kind::Length, "x").unwrap(), [five, five]);
        let e = parse_range("0deg,10deg", Kind::Angle, "phi").unwrap_err();
        assert!(e.to_string().contains("expected a range a..b"), "{e}");
        let e = parse_range("10deg..0deg", Kind::Angle, "phi").unwrap_err();
        assert!(e.to_string().contains("a ≤ b"), "{e}");
        // Ends in the same gap between two doubles: not ordered exactly, refused (reversed
        // here: the set would be empty); the same text twice is one value.
        let e = parse_range("0.10000000000000000001..0.1", Kind::Angle, "phi").unwrap_err();
        assert!(e.to_string().contains("within one double"), "{e}");
        let r = parse_range("0.1..0.1", Kind::Angle, "phi").unwrap();
        assert_eq!(r[0], r[1]);
        // Ends around a double: that double is in the range.
        let r = parse_range(
            "0.10000000000000000001..0.100000000000000006",
            Kind::Angle,
            "phi",
        );
        let r = r.unwrap();
        assert!(r[0].iv.sup() <= 0.1 && 0.1 <= r[1].iv.inf());
        assert!(parse_range("1..x", Kind::Angle, "phi").is_err());
    }
}
