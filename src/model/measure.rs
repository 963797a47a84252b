//! Error measures, as smooth functions of the pose increment `δ`.
//!
//! The solver maximises a smooth *merit* `s(δ)`; the measure is a strictly increasing
//! function of it, `m = g(s)`, so the maximiser is the same and bounds on `s` map to bounds
//! on `m` by outward-rounded evaluation of `g`:
//!
//! | measure | δ layout | merit `s` | `m = g(s)` |
//! |---|---|---|---|
//! | position ΔX | `(dx, dy, …)` | `dx² + dy²` | `√s` |
//! | orientation Δφ | `τ = tan(Δφ/2)` at `offset` | `τ²` | `2·atan(√s)` |
//! | tilt α | Gibbs vector `g` of `r = R0ᵀR1` | `(g1²+g2²)/(1+|g|²) = sin²(α/2)` | `2·asin(√s)` |
//! | torsion β | Gibbs vector `g` | `g3² = tan²(β/2)` | `2·atan(√s)` |
//!
//! For tilt and torsion: the unit quaternion of `r` is `(1, g)/√(1+|g|²)`, so
//! `r33 = 1 − 2(x²+y²)` gives `sin²(α/2) = (g1²+g2²)/(1+|g|²)`, and
//! `r21 − r12 = 4wz`, `r11 + r22 = 2(w² − z²)` give
//! `atan2(r21 − r12, r11 + r22) = 2·atan2(z, w) = 2·atan(g3)`: exactly the torsion of
//! the README ("The robots and their conventions"), with no division by `sin α`.

use serde::Serialize;

use crate::arith::interval::Interval;
use crate::arith::scalar::Scalar;

/// Which physical quantity a measure is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum MeasureKind {
    /// Planar position error ΔX (m).
    Position,
    /// Planar orientation error Δφ (rad).
    Orientation,
    /// Tilt α of the symmetry axis (rad).
    Tilt,
    /// Torsion β about the symmetry axis (rad).
    Torsion,
}

/// The SI unit of a measure: metres (lengths) or radians (angles). Not a unit suffix
/// ([`crate::quantity::Unit`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SiUnit {
    /// metres
    Length,
    /// radians
    Angle,
}

/// An error measure over the pose increment: a kind and where its coordinates start in δ.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Measure {
    /// The quantity.
    pub kind: MeasureKind,
    /// Index in δ of its first coordinate.
    pub offset: usize,
    /// Number of position coordinates (position only: 2 planar, 3 spatial).
    pub dim: usize,
}

impl Measure {
    /// Planar position error from `δ[0..2]`.
    pub const PLANAR_POSITION: Measure = Measure {
        kind: MeasureKind::Position,
        offset: 0,
        dim: 2,
    };
    /// Planar orientation error from `δ[2] = tan(Δφ/2)`.
    pub const PLANAR_ORIENTATION: Measure = Measure {
        kind: MeasureKind::Orientation,
        offset: 2,
        dim: 1,
    };
    /// Spatial position error from `δ[0..3]` (Gough–Stewart).
    pub const SPATIAL_POSITION: Measure = Measure {
        kind: MeasureKind::Position,
        offset: 0,
        dim: 3,
    };
    /// Tilt from the Gibbs vector `δ[3..6]` (Gough–Stewart).
    pub const SPATIAL_TILT: Measure = Measure {
        kind: MeasureKind::Tilt,
        offset: 3,
        dim: 3,
    };
    /// Torsion from the Gibbs vector `δ[3..6]` (Gough–Stewart).
    pub const SPATIAL_TORSION: Measure = Measure {
        kind: MeasureKind::Torsion,
        offset: 3,
        dim: 3,
    };
    /// Tilt from the Gibbs vector `δ[0..3]`.
    pub const TILT: Measure = Measure {
        kind: MeasureKind::Tilt,
        offset: 0,
        dim: 3,
    };
    /// Torsion from the Gibbs vector `δ[0..3]`.
    pub const TORSION: Measure = Measure {
        kind: MeasureKind::Torsion,
        offset: 0,
        dim: 3,
    };

    /// The JSON key of the measure (`position`, `orientation`, `tilt`, `torsion`).
    pub fn key(&self) -> &'static str {
        match self.kind {
            MeasureKind::Position => "position",
            MeasureKind::Orientation => "orientation",
            MeasureKind::Tilt => "tilt",
            MeasureKind::Torsion => "torsion",
        }
    }

    /// The unit of [`Measure::value`].
    pub fn unit(&self) -> SiUnit {
        match self.kind {
            MeasureKind::Position => SiUnit::Length,
            _ => SiUnit::Angle,
        }
    }

    /// The smooth merit `s(δ)` that the solver maximises.
    #[inline]
    pub fn merit<S: Scalar, const N: usize>(&self, d: &[S; N]) -> S {
        let o = self.offset;
        match self.kind {
            MeasureKind::Position => {
                let mut s = d[o].sqr();
                for k in 1..self.dim {
                    s = s + d[o + k].sqr();
                }
                s
            }
            MeasureKind::Orientation => d[o].sqr(),
            MeasureKind::Tilt => {
                let a = d[o].sqr() + d[o + 1].sqr();
                a / (S::cst(1.0) + a + d[o + 2].sqr())
            }
            MeasureKind::Torsion => d[o + 2].sqr(),
        }
    }

    /// Enclosure of the measure `g(s)` for merits `s` in the given interval (clamped to
    /// the merit's range; `g` is increasing, so bounds map to bounds).
    pub fn value(&self, s: Interval) -> Interval {
        let s = s.intersect(Interval::new(0.0, f64::INFINITY).unwrap_or(Interval::ENTIRE));
        if s.is_empty() {
            return Interval::EMPTY;
        }
        let r = s.sqrt();
        let two = Interval::point(2.0);
        match self.kind {
            MeasureKind::Position => r,
            MeasureKind::Orientation | MeasureKind::Torsion => two * atan_nonneg(r),
            // `sin(α/2) ≤ 1`: an enclosure reaching above 1 (rounding) means `α ≤ π` there; the
            // monotone extension `min(r, 1)` keeps an upper bound from such an enclosure sound
            // (the intersection would be empty, and an empty upper bound claims nothing).
            MeasureKind::Tilt => two * asin_nonneg(r.min(Interval::ONE)),
        }
    }

    /// Float estimate of the measure for a merit value.
    pub fn value_f64(&self, s: f64) -> f64 {
        let r = s.max(0.0).sqrt();
        match self.kind {
            MeasureKind::Position => r,
            MeasureKind::Orientation | MeasureKind::Torsion => 2.0 * r.atan(),
            MeasureKind::Tilt => 2.0 * r.min(1.0).asin(),
        }
    }
}

/// Enclosure of `atan z` for `z ≥ 0`. For small `z` the alternating Taylor series gives
/// `p(z) − z⁷/7 ≤ atan z ≤ p(z)` with `p(z) = z − z³/3 + z⁵/5` (no general atan call); where that
/// enclosure would be wider than a few ulps, the general enclosure of `Interval::atan`.
fn atan_nonneg(z: Interval) -> Interval {
    if !(z.sup() <= 0.01) {
        return z.atan();
    }
    let p = |x: Interval| {
        let x2 = x.sqr();
        x - x2 * x / Interval::point(3.0) + x2.sqr() * x / Interval::point(5.0)
    };
    let (lo, hi) = (Interval::point(z.inf()), Interval::point(z.sup()));
    let r7 = lo.sqr().sqr() * lo.sqr() * lo / Interval::point(7.0);
    let lower = (p(lo) - r7).inf().max(0.0);
    // Both bounds are increasing in z on [0, 1].
    let out = Interval::new(lower, p(hi).sup()).unwrap_or(Interval::ENTIRE);
    if out.wid() <= z.wid() + 1e-15 * z.sup() {
        out
    } else {
        z.atan()
    }
}

/// Enclosure of `asin z` for `0 ≤ z ≤ 1`. The Taylor coefficients of `asin` are positive and
/// decreasing (1, 1/6, 3/40, 5/112, …), so with `p(z) = z + z³/6 + 3z⁵/40`,
/// `p(z) ≤ asin z ≤ p(z) + (5/112)·z⁷/(1 − z²)` (no general asin call); where that enclosure would be
/// wider than a few ulps, the general enclosure of `Interval::asin`.
fn asin_nonneg(z: Interval) -> Interval {
    if !(z.sup() <= 0.01) {
        return z.asin();
    }
    let p = |x: Interval| {
        let x2 = x.sqr();
        x + x2 * x / Interval::point(6.0)
            + Interval::point(3.0) * x2.sqr() * x / Interval::point(40.0)
    };
    let (lo, hi) = (Interval::point(z.inf()), Interval::point(z.sup()));
    let h2 = hi.sqr();
    let tail =
        Interval::point(5.0) * h2.sqr() * h2 * hi / (Interval::point(112.0) * (Interval::ONE - h2));
    let out = Interval::new(p(lo).inf().max(0.0), (p(hi) + tail).sup()).unwrap_or(Interval::ENTIRE);
    if out.wid() <= z.wid() * 1.01 + 1e-15 * z.sup() {
        out
    } else {
        z.asin()
    }
}

#[cfg(test)]
mod tests {
    /// An upper bound of the merit above the tilt's range (`sin²(α/2) > 1`, possible only by
    /// rounding) still gives a sound upper bound of the tilt, `π`, not an empty set.
    #[test]
    fn tilt_value_of_a_merit_above_one_is_pi() {
        use super::Measure;
        let v = Measure::TILT.value(Interval::point(1.0 + 1e-9));
        assert!(v.sup() >= std::f64::consts::PI && v.sup() < 3.2, "{v}");
        let q = Measure::TILT.value(Interval::point(0.25));
        assert!(
            q.contains(std::f64::consts::FRAC_PI_3) && q.wid() < 1e-15,
            "{q}"
        );
    }

    #[test]
    fn series_enclosures_contain_the_reference_values() {
        use super::{asin_nonneg, atan_nonneg};
        for z in [0.0, 1e-9, 3e-4, 2e-3, 0.0099, 0.2, 0.7] {
            let iz = Interval::point(z);
            let (a, b) = (atan_nonneg(iz), iz.atan());
            assert!(b.subset(a.inflate(0.0)) || (a.inf() <= b.sup() && b.inf() <= a.sup()));
            assert!(a.inf() <= z.atan() && z.atan() <= a.sup(), "atan {z}: {a}");
            let (c, d) = (asin_nonneg(iz), iz.asin());
            assert!(
                c.inf() <= d.sup() && d.inf() <= c.sup(),
                "asin {z}: {c} vs {d}"
            );
            assert!(c.inf() <= z.asin() && z.asin() <= c.sup(), "asin {z}: {c}");
            assert!(a.wid() <= 1.1e-15 * z + 1e-300, "atan {z}: {a}");
            assert!(c.wid() <= 1.1e-15 * z + 1e-300, "asin {z}: {c}");
        }
        let z = Interval::new(1e-4, 2e-4).unwrap();
        assert!(
            atan_nonneg(z).contains((1e-4f64).atan()) && atan_nonneg(z).contains((2e-4f64).atan())
        );
    }

    use super::*;

    /// Quaternion-free check of the tilt/torsion formulas against MODELS.md's definitions on
    /// the rotation matrix of a Gibbs vector.
    #[test]
    fn tilt_and_torsion_match_matrix_definitions() {
        for g in [[1e-4, -2e-4, 3e-4], [0.3, 0.1, -0.2], [-0.05, 0.4, 0.7]] {
            let n2: f64 = g.iter().map(|x| x * x).sum();
            // Cayley: R = I + 2([g]x + [g]x^2)/(1+|g|^2)
            let gx = [[0.0, -g[2], g[1]], [g[2], 0.0, -g[0]], [-g[1], g[0], 0.0]];
            let mut r = [[0.0; 3]; 3];
            for i in 0..3 {
                for j in 0..3 {
                    let gx2: f64 = (0..3).map(|k| gx[i][k] * gx[k][j]).sum();
                    r[i][j] = f64::from(u8::from(i == j)) + 2.0 * (gx[i][j] + gx2) / (1.0 + n2);
                }
            }
            let alpha = r[2][2].acos();
            let beta = (r[1][0] - r[0][1]).atan2(r[0][0] + r[1][1]).abs();
            let t = Measure::TILT;
            let b = Measure::TORSION;
            assert!((t.value_f64(t.merit(&g)) - alpha).abs() < 1e-12);
            assert!((b.value_f64(b.merit(&g)) - beta).abs() < 1e-12);
            let ti = t.value(Interval::point(t.merit(&g)).inflate(1e-18));
            assert!(ti.inflate(1e-12).contains(alpha));
        }
    }

    #[test]
    fn orientation_is_twice_atan() {
        let d = [0.0, 0.0, (0.25f64).tan()];
        let m = Measure::PLANAR_ORIENTATION;
        assert!((m.value_f64(m.merit(&d)) - 0.5).abs() < 1e-15);
        assert!(m
            .value(Interval::point(m.merit(&d)))
            .inflate(1e-15)
            .contains(0.5));
    }
}
